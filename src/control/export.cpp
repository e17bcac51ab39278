#include "fopid/control/export.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

#include "fopid/control/controller.hpp"
#include "fopid/support/errors.hpp"
#include "fopid/support/version.hpp"
#include "support/text.hpp"

namespace fopid {

std::string_view to_string(Precision precision) {
  return precision == Precision::double_precision ? "double" : "float";
}

Precision precision_from_string(const std::string& name, const std::string& where) {
  if (name == "double") return Precision::double_precision;
  if (name == "float") return Precision::single_precision;
  throw InputError(where + " = \"" + name + "\": unknown precision (expected one of: double, float)");
}

std::vector<Biquad> oustaloup_biquads(double alpha, const FractionalSettings& settings, double sample_time_s) {
  const OustaloupFilter filter =
      OustaloupFilter::design(alpha, settings.oustaloup_order, settings.band_low_rad_s, settings.band_high_rad_s);
  std::vector<DiscreteSection> first_order;
  for (std::size_t k = 0; k < filter.zeros.size(); ++k) {
    first_order.push_back(DiscreteSection::tustin(filter.zeros[k], filter.poles[k], sample_time_s));
  }
  // (b0 + b1 z⁻¹)(c0 + c1 z⁻¹) / ((1 + a1 z⁻¹)(1 + d1 z⁻¹)), multiplied out.
  std::vector<Biquad> out;
  for (std::size_t k = 0; k < first_order.size(); k += 2) {
    const DiscreteSection& p = first_order[k];
    if (k + 1 == first_order.size()) {
      out.push_back({p.b0, p.b1, 0.0, p.a1, 0.0});
      break;
    }
    const DiscreteSection& q = first_order[k + 1];
    out.push_back({p.b0 * q.b0, p.b0 * q.b1 + p.b1 * q.b0, p.b1 * q.b1, p.a1 + q.a1, p.a1 * q.a1});
  }
  return out;
}

ControllerImplementation implement_controller(const Gains& gains, const Robot& robot, double sample_time_s,
                                              const ControllerSettings& law, const FractionalSettings& fractional,
                                              const LoopElements& loop, std::size_t memory, Precision precision,
                                              const std::string& tuned_with) {
  if (memory < 1 || memory > kMaxExportMemory) {
    throw InputError("ControllerExport::memory = " + std::to_string(memory) + ": must be in [1, " +
                     std::to_string(kMaxExportMemory) + "]");
  }
  if (!(std::isfinite(sample_time_s) && sample_time_s > 0)) {
    throw InputError("ControllerExport::sample_time_s = " + format_double(sample_time_s) + ": must be > 0");
  }
  const ParameterVector p = gains.to_vector();
  for (std::size_t i = 0; i < kParameterCount; ++i) {
    if (!std::isfinite(p[i])) {
      throw InputError("ControllerExport::gains " + std::string(kParameterNames[i]) + " = " + format_double(p[i]) +
                       ": must be a finite number");
    }
  }
  fractional.validate(sample_time_s);
  loop.validate();
  law.validate();
  ControllerImplementation out;
  out.gains = gains;
  out.robot = robot;
  out.sample_time_s = sample_time_s;
  out.law = law;
  out.fractional = fractional;
  out.loop = loop;
  out.precision = precision;
  out.tuned_with = tuned_with;
  out.filter = DerivativeFilter::of(loop.derivative_filter_s, sample_time_s);
  if (fractional.method == FractionalMethod::oustaloup) {
    out.integral_gain = OustaloupFilter::design(-gains.a, fractional.oustaloup_order, fractional.band_low_rad_s,
                                                fractional.band_high_rad_s).gain;
    out.derivative_gain = OustaloupFilter::design(gains.b, fractional.oustaloup_order, fractional.band_low_rad_s,
                                                  fractional.band_high_rad_s).gain;
    out.integral_sections = oustaloup_biquads(-gains.a, fractional, sample_time_s);
    out.derivative_sections = oustaloup_biquads(gains.b, fractional, sample_time_s);
    return out;
  }
  const bool full = fractional.method == FractionalMethod::gl || fractional.method == FractionalMethod::gl_fft;
  out.window = full ? memory : static_cast<std::size_t>(fractional.memory_length);
  if (out.window > kMaxExportMemory) {
    throw InputError("FractionalSettings::memory_length = " + std::to_string(out.window) + ": an export keeps at most " +
                     std::to_string(kMaxExportMemory) + " samples");
  }
  std::size_t reach = out.window;  // the lags the kernel covers
  if (out.blocked()) {
    out.block_length = static_cast<std::size_t>(fractional.block_length);
    const std::size_t older = memory > out.window ? memory - out.window : 0;
    const std::size_t blocks = (older + out.block_length - 1) / out.block_length;
    reach = out.window + blocks * out.block_length;
    // The lag that leaves the last block, too.
    out.history_length = reach + 1;
  } else {
    out.history_length = out.window;
  }
  if (loop.filtered()) {
    SplitKernel kernel = split_gl_kernel(gains, sample_time_s, reach);
    if (out.blocked()) {
      out.block_weights = BlockedTail(kernel.proportional_integral, out.window, out.block_length).block_weights();
      out.derivative_block_weights = BlockedTail(kernel.derivative, out.window, out.block_length).block_weights();
    }
    kernel.proportional_integral.resize(out.window);
    kernel.derivative.resize(out.window);
    out.kernel = std::move(kernel.proportional_integral);
    out.derivative_kernel = std::move(kernel.derivative);
  } else {
    std::vector<double> kernel = fused_gl_kernel(gains, sample_time_s, reach);
    if (out.blocked()) out.block_weights = BlockedTail(kernel, out.window, out.block_length).block_weights();
    kernel.resize(out.window);
    out.kernel = std::move(kernel);
  }
  return out;
}

namespace {

// A number as the export's precision holds it.
double in_precision(double value, Precision precision) {
  return precision == Precision::single_precision ? static_cast<double>(static_cast<float>(value)) : value;
}

nlohmann::json numbers_json(const std::vector<double>& values, Precision precision) {
  nlohmann::json out = nlohmann::json::array();
  for (const double v : values) out.push_back(in_precision(v, precision));
  return out;
}

nlohmann::json sections_json(const std::vector<Biquad>& sections, Precision precision) {
  nlohmann::json out = nlohmann::json::array();
  for (const Biquad& b : sections) {
    out.push_back({in_precision(b.b0, precision), in_precision(b.b1, precision), in_precision(b.b2, precision),
                   in_precision(b.a1, precision), in_precision(b.a2, precision)});
  }
  return out;
}

}  // namespace

nlohmann::json implementation_json(const ControllerImplementation& im) {
  const Precision p = im.precision;
  nlohmann::json j = {{"precision", std::string(to_string(p))},
                      {"operator", std::string(to_string(im.fractional.method))},
                      {"law", std::string(to_string(im.law.structure))},
                      {"lookahead_m", im.law.lookahead_m},
                      {"sample_time_s", im.sample_time_s},
                      {"tau_max_N_m", im.robot.tau_max_N_m ? nlohmann::json(*im.robot.tau_max_N_m) : nlohmann::json(nullptr)},
                      {"derivative_filter", {{"time_constant_s", im.loop.derivative_filter_s},
                                             {"pole", in_precision(im.filter.pole, p)},
                                             {"gain", in_precision(im.filter.gain, p)}}},
                      {"latency_samples", im.loop.latency_samples},
                      {"torque_rate_limit_N_m_s", im.loop.torque_rate_limit_N_m_s
                                                      ? nlohmann::json(*im.loop.torque_rate_limit_N_m_s)
                                                      : nlohmann::json(nullptr)}};
  if (!im.gl()) {
    j["integral_gain"] = in_precision(im.integral_gain, p);
    j["integral_sections"] = sections_json(im.integral_sections, p);
    j["derivative_gain"] = in_precision(im.derivative_gain, p);
    j["derivative_sections"] = sections_json(im.derivative_sections, p);
    j["sections_form"] = "y = b0 x + b1 x1 + b2 x2 - a1 y1 - a2 y2, rows [b0, b1, b2, a1, a2], in cascade, times the gain";
    return j;
  }
  j["window"] = im.window;
  j["history_length"] = im.history_length;
  j[im.loop.filtered() ? "proportional_integral_kernel" : "kernel"] = numbers_json(im.kernel, p);
  if (im.loop.filtered()) j["derivative_kernel"] = numbers_json(im.derivative_kernel, p);
  if (im.blocked()) {
    j["block_length"] = im.block_length;
    j[im.loop.filtered() ? "proportional_integral_block_weights" : "block_weights"] = numbers_json(im.block_weights, p);
    if (im.loop.filtered()) j["derivative_block_weights"] = numbers_json(im.derivative_block_weights, p);
  }
  return j;
}

namespace {

// A C literal of the export's type that reads back as the same value (for float, the float
// nearest the double: what static_cast<float> gives).
std::string c_literal(double value, Precision precision) {
  std::string text;
  if (precision == Precision::single_precision) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.9g", static_cast<double>(static_cast<float>(value)));
    text = buffer;
  } else {
    text = format_double(value);
  }
  if (text.find_first_of(".en") == std::string::npos) text += ".0";
  return precision == Precision::single_precision ? text + "f" : text;
}

// The text with every $(x) (x a decimal literal) written as a literal of the export's type.
std::string with_literals(const std::string& text, Precision precision) {
  std::string out;
  std::size_t at = 0;
  for (std::size_t found = text.find("$("); found != std::string::npos; found = text.find("$(", at)) {
    const std::size_t end = text.find(')', found);
    out += text.substr(at, found - at);
    const std::string literal = text.substr(found + 2, end - found - 2);
    out += precision == Precision::single_precision ? literal + "f" : literal;
    at = end + 1;
  }
  return out + text.substr(at);
}

std::string c_array(const std::string& name, const std::string& size, const std::vector<double>& values,
                    Precision precision, const std::string& comment) {
  std::string out = "/* " + comment + " */\nstatic const fopid_real " + name + "[" + size + "] = {\n";
  for (std::size_t j = 0; j < values.size(); ++j) {
    if (j % 4 == 0) out += "   ";
    out += ' ';
    out += c_literal(values[j], precision);
    if (j + 1 < values.size()) out += ',';
    if (j % 4 == 3 || j + 1 == values.size()) out += "\n";
  }
  return out + "};\n\n";
}

std::string c_sections(const std::string& name, const std::string& size, const std::vector<Biquad>& sections,
                       Precision precision, const std::string& comment) {
  std::string out = "/* " + comment + " */\nstatic const fopid_real " + name + "[" + size + "][5] = {\n";
  for (std::size_t i = 0; i < sections.size(); ++i) {
    const Biquad& b = sections[i];
    out += "    {" + c_literal(b.b0, precision) + ", " + c_literal(b.b1, precision) + ", " + c_literal(b.b2, precision) +
           ", " + c_literal(b.a1, precision) + ", " + c_literal(b.a2, precision) + "}" +
           (i + 1 < sections.size() ? "," : "") + "\n";
  }
  return out + "};\n\n";
}

std::string define(const std::string& name, const std::string& value, const std::string& comment) {
  std::string line = "#define " + name + " " + value;
  if (line.size() < 44) line.resize(44, ' ');
  return line + " /* " + comment + " */\n";
}


// ---- the C code, piece by piece; $(x) is a literal of fopid_real ---------------------------------

const char* kReset = R"(/* Forgets the error history, the filter, the torques in flight (a new run from t = 0, at rest). */
static inline void fopid_reset(fopid_controller *c) {
  unsigned char *byte = (unsigned char *)c;
  unsigned long i;
  for (i = 0; i < sizeof *c; ++i) byte[i] = 0; /* all bits zero: 0.0 in IEEE arithmetic */
}

/* The angle brought into (-pi, pi], for the heading error. */
static inline fopid_real fopid_wrap_angle(fopid_real angle) {
  const fopid_real pi = $(3.14159265358979323846);
  const fopid_real r = FOPID_REMAINDER(angle, $(2.0) * pi);
  return r <= -pi ? r + $(2.0) * pi : r;
}

)";

// GL: the sums over the ring of errors (oldest first), the blocked tail, the filter.
const char* kGlHistoryAt = R"(/* e of channel `channel` `lag` samples before the newest (lag < FOPID_HISTORY_LENGTH). */
static inline fopid_real fopid_at_lag(const fopid_controller *c, int channel, unsigned long newest, unsigned long lag) {
  return c->history[channel][newest >= lag ? newest - lag : newest + FOPID_HISTORY_LENGTH - lag];
}

)";

const char* kOustaloupCascade = R"(/* One cascade of second-order sections y = b0 x + b1 x1 + b2 x2 - a1 y1 - a2 y2 (state: x1, x2,
   y1, y2 of each section), times its gain. */
static inline fopid_real fopid_cascade(const fopid_real s[][5], fopid_real z[][4], int count, fopid_real gain, fopid_real x) {
  int i;
  for (i = 0; i < count; ++i) {
    const fopid_real y = s[i][0] * x + s[i][1] * z[i][0] + s[i][2] * z[i][1] - s[i][3] * z[i][2] - s[i][4] * z[i][3];
    z[i][1] = z[i][0];
    z[i][0] = x;
    z[i][3] = z[i][2];
    z[i][2] = y;
    x = y;
  }
  return gain * x;
}

)";

const char* kLaws = R"(/* The wheel torques (r/2)(F +- N/L) of a forward force F (N) and a yaw moment N (N m), each
   clipped to +-FOPID_TAU_MAX_N_M if the robot has a limit. */
static inline void fopid_wheel_torques(fopid_real force, fopid_real moment, fopid_real *tau_right, fopid_real *tau_left) {
  const fopid_real half_radius = $(0.5) * FOPID_WHEEL_RADIUS_M;
  fopid_real right = half_radius * (force + moment / FOPID_HALF_AXLE_M);
  fopid_real left = half_radius * (force - moment / FOPID_HALF_AXLE_M);
#if FOPID_HAS_TAU_MAX
  if (right > FOPID_TAU_MAX_N_M) right = FOPID_TAU_MAX_N_M;
  if (right < -FOPID_TAU_MAX_N_M) right = -FOPID_TAU_MAX_N_M;
  if (left > FOPID_TAU_MAX_N_M) left = FOPID_TAU_MAX_N_M;
  if (left < -FOPID_TAU_MAX_N_M) left = -FOPID_TAU_MAX_N_M;
#endif
  *tau_right = right;
  *tau_left = left;
}

/* What the actuators do with the torques computed at this sample: with a latency of
   FOPID_LATENCY_SAMPLES samples they apply those of that many samples ago (0 before the first
   ones), and with a rate limit each wheel's torque moves by at most FOPID_RATE_STEP_N_M a sample. */
static inline void fopid_actuate(fopid_controller *c, fopid_real *tau_right, fopid_real *tau_left) {
  fopid_real right = *tau_right, left = *tau_left;
#if FOPID_LATENCY_SAMPLES > 0
  {
    const unsigned long k = c->samples - 1;
    const unsigned long slot = k % FOPID_LATENCY_SAMPLES;
    right = k >= FOPID_LATENCY_SAMPLES ? c->in_flight[slot][0] : $(0.0);
    left = k >= FOPID_LATENCY_SAMPLES ? c->in_flight[slot][1] : $(0.0);
    c->in_flight[slot][0] = *tau_right;
    c->in_flight[slot][1] = *tau_left;
  }
#endif
#if FOPID_HAS_RATE_LIMIT
  {
    const fopid_real right_low = c->applied[0] - FOPID_RATE_STEP_N_M, right_high = c->applied[0] + FOPID_RATE_STEP_N_M;
    const fopid_real left_low = c->applied[1] - FOPID_RATE_STEP_N_M, left_high = c->applied[1] + FOPID_RATE_STEP_N_M;
    right = right < right_low ? right_low : right;
    right = right_high < right ? right_high : right;
    left = left < left_low ? left_low : left;
    left = left_high < left ? left_high : left;
  }
#endif
  c->applied[0] = right;
  c->applied[1] = left;
  *tau_right = right;
  *tau_left = left;
}

/* The computed torque for the commanded acceleration q_d'' + u, each wheel clipped to
   +-FOPID_TAU_MAX_N_M if the robot has a limit. omega: measured yaw rate (rad/s). N m. */
static inline void fopid_torques(const fopid_real u[3], const fopid_real reference_acceleration[3],
                                 fopid_real cos_theta, fopid_real sin_theta, fopid_real omega,
                                 fopid_real *tau_right, fopid_real *tau_left) {
  const fopid_real m = FOPID_MASS_KG, d = FOPID_CG_OFFSET_M;
  const fopid_real acc_x = reference_acceleration[0] + u[0];
  const fopid_real acc_y = reference_acceleration[1] + u[1];
  const fopid_real acc_theta = reference_acceleration[2] + u[2];
  const fopid_real force = m * (cos_theta * acc_x + sin_theta * acc_y) + m * d * omega * omega;
  const fopid_real moment = m * d * (sin_theta * acc_x - cos_theta * acc_y) + FOPID_INERTIA_KG_M2 * acc_theta;
  fopid_wheel_torques(force, moment, tau_right, tau_left);
}

/* One control sample of the paper's law, every FOPID_T0_S seconds (hold the torques in between):
   error = q_d - q (error[2] wrapped, see fopid_wrap_angle), theta and omega measured (rad, rad/s),
   reference_acceleration = q_d'' at this sample (m/s^2, m/s^2, rad/s^2). */
static inline void fopid_step(fopid_controller *c, const fopid_real error[3], fopid_real theta, fopid_real omega,
                              const fopid_real reference_acceleration[3], fopid_real *tau_right,
                              fopid_real *tau_left) {
  fopid_real u[3];
  fopid_control(c, error, u);
  fopid_torques(u, reference_acceleration, FOPID_COS(theta), FOPID_SIN(theta), omega, tau_right, tau_left);
  fopid_actuate(c, tau_right, tau_left);
}

/* The offset point (FOPID_OFFSET_POINT 1; docs/model.md section 9): the point P = (x + l cos theta,
   y + l sin theta) at l = FOPID_LOOKAHEAD_M ahead of the axle is linearised exactly. From the
   reference q_d, q_d', q_d'' (x, y, theta each) and the measured pose: error = P_d - P on x and
   y (error[2] = 0: the theta channel is not used) and P_d'' (m/s^2). */
static inline void fopid_offset_point_error(const fopid_real q_d[3], const fopid_real dq_d[3], const fopid_real ddq_d[3],
                                            fopid_real x, fopid_real y, fopid_real theta, fopid_real error[3],
                                            fopid_real reference_acceleration[2]) {
  const fopid_real l = FOPID_LOOKAHEAD_M;
  const fopid_real c = FOPID_COS(q_d[2]), s = FOPID_SIN(q_d[2]), w2 = dq_d[2] * dq_d[2];
  error[0] = (q_d[0] + l * c) - (x + l * FOPID_COS(theta));
  error[1] = (q_d[1] + l * s) - (y + l * FOPID_SIN(theta));
  error[2] = $(0.0);
  reference_acceleration[0] = ddq_d[0] - l * (ddq_d[2] * s + w2 * c);
  reference_acceleration[1] = ddq_d[1] + l * (ddq_d[2] * c - w2 * s);
}

/* The offset point's torques for a_P = P_d'' + u: v'_cmd = cos a_x + sin a_y + l omega^2,
   omega'_cmd = (-sin a_x + cos a_y - v omega) / l, F = m (v'_cmd + d omega^2),
   N = I omega'_cmd - m d v omega, tau = (r/2)(F +- N/L), clipped like fopid_torques. */
static inline void fopid_offset_point_torques(const fopid_real u[3], const fopid_real reference_acceleration[2],
                                              fopid_real cos_theta, fopid_real sin_theta, fopid_real v, fopid_real omega,
                                              fopid_real *tau_right, fopid_real *tau_left) {
  const fopid_real m = FOPID_MASS_KG, d = FOPID_CG_OFFSET_M, l = FOPID_LOOKAHEAD_M;
  const fopid_real acc_x = reference_acceleration[0] + u[0];
  const fopid_real acc_y = reference_acceleration[1] + u[1];
  const fopid_real v_dot = cos_theta * acc_x + sin_theta * acc_y + l * omega * omega;
  const fopid_real omega_dot = (-sin_theta * acc_x + cos_theta * acc_y - v * omega) / l;
  const fopid_real force = m * (v_dot + d * omega * omega);
  const fopid_real moment = FOPID_INERTIA_KG_M2 * omega_dot - m * d * v * omega;
  fopid_wheel_torques(force, moment, tau_right, tau_left);
}

/* One sample of the offset-point controller, every FOPID_T0_S seconds: the reference q_d, q_d',
   q_d'' and the measured pose x, y, theta, speed v (m/s) and yaw rate omega (rad/s). */
static inline void fopid_offset_point_step(fopid_controller *c, const fopid_real q_d[3], const fopid_real dq_d[3],
                                           const fopid_real ddq_d[3], fopid_real x, fopid_real y, fopid_real theta,
                                           fopid_real v, fopid_real omega, fopid_real *tau_right, fopid_real *tau_left) {
  fopid_real error[3], reference_acceleration[2], u[3];
  fopid_offset_point_error(q_d, dq_d, ddq_d, x, y, theta, error, reference_acceleration);
  fopid_control(c, error, u);
  fopid_offset_point_torques(u, reference_acceleration, FOPID_COS(theta), FOPID_SIN(theta), v, omega, tau_right,
                             tau_left);
  fopid_actuate(c, tau_right, tau_left);
}

#endif /* FOPID_CONTROLLER_H */
)";

// The state of this controller: only what its operator and loop elements need.
std::string state_struct(const ControllerImplementation& im) {
  std::string s = "/* The controller's state. */\ntypedef struct {\n";
  if (im.gl()) {
    s += "  fopid_real history[3][FOPID_HISTORY_LENGTH]; /* rings of e_x (m), e_y (m), e_theta (rad) */\n"
         "  unsigned long filled;                        /* samples held, at most FOPID_HISTORY_LENGTH */\n"
         "  unsigned long next;                          /* slot of the next sample */\n";
    if (im.blocked()) s += "  fopid_real block_sums[3][FOPID_BLOCKS];      /* sliding sums of each block's samples */\n";
  } else {
    s += "  fopid_real integral_state[3][FOPID_INTEGRAL_SECTIONS][4];     /* x1, x2, y1, y2 of each section */\n"
         "  fopid_real derivative_state[3][FOPID_DERIVATIVE_SECTIONS][4];\n";
  }
  if (im.loop.latency_samples > 0) {
    s += "  fopid_real in_flight[FOPID_LATENCY_SAMPLES][2]; /* torques computed, not yet applied */\n";
  }
  s += "  fopid_real filtered[3];                      /* the filtered derivative term D of each channel */\n"
       "  fopid_real applied[2];                       /* the torques applied at the last sample */\n"
       "  unsigned long samples;                       /* samples since the reset */\n"
       "} fopid_controller;\n\n";
  return s;
}

// fopid_control: u of this sample from its error, for this controller's operator.
std::string control_function(const ControllerImplementation& im) {
  const bool filtered = im.loop.filtered();
  std::string s =
      "/* u_c for c = x, y, theta: Kp e + Ki I^a e + Kd D^b e (the derivative term filtered if\n"
      "   FOPID_DERIVATIVE_FILTER_S > 0). Stores the new error e = q_d - q (e[2] wrapped into (-pi, pi]).\n"
      "   u in m/s^2, m/s^2, rad/s^2. */\n"
      "static inline void fopid_control(fopid_controller *c, const fopid_real error[3], fopid_real u[3]) {\n";
  if (!im.gl()) {
    s += "  int channel;\n  c->samples++;\n  for (channel = 0; channel < 3; ++channel) {\n"
         "    const fopid_real e = error[channel];\n"
         "    const fopid_real integral = fopid_cascade(fopid_integral_sections, c->integral_state[channel],\n"
         "                                              FOPID_INTEGRAL_SECTIONS, FOPID_INTEGRAL_GAIN, e);\n"
         "    const fopid_real derivative = fopid_cascade(fopid_derivative_sections, c->derivative_state[channel],\n"
         "                                                FOPID_DERIVATIVE_SECTIONS, FOPID_DERIVATIVE_GAIN, e);\n";
    if (filtered) {
      s += "    const fopid_real proportional_integral = FOPID_KP * e + FOPID_KI * integral;\n"
           "    c->filtered[channel] = FOPID_FILTER_POLE * c->filtered[channel] + FOPID_FILTER_GAIN * (FOPID_KD * derivative);\n"
           "    u[channel] = proportional_integral + c->filtered[channel];\n";
    } else {
      s += "    u[channel] = FOPID_KP * e + FOPID_KI * integral + FOPID_KD * derivative;\n";
    }
    return s + "  }\n}\n\n";
  }
  s += "  const unsigned long newest = c->next;\n"
       "  unsigned long terms, j;\n"
       "  int channel;\n"
       "  c->samples++;\n"
       "  if (c->filled < FOPID_HISTORY_LENGTH) c->filled++;\n"
       "  c->next = newest + 1 == FOPID_HISTORY_LENGTH ? 0 : newest + 1;\n"
       "  terms = c->filled < FOPID_MEMORY_LENGTH ? c->filled : FOPID_MEMORY_LENGTH;\n"
       "  for (channel = 0; channel < 3; ++channel) {\n"
       "    fopid_real sum = $(0.0), derivative = $(0.0);\n"
       "    c->history[channel][newest] = error[channel];\n"
       "    for (j = terms; j-- > 0;) { /* the oldest sample first */\n"
       "      const fopid_real e = fopid_at_lag(c, channel, newest, j);\n"
       "      sum += fopid_kernel[j] * e;\n";
  if (filtered) s += "      derivative += fopid_derivative_kernel[j] * e;\n";
  s += "    }\n";
  if (im.blocked()) {
    s += "    { /* the older history in blocks: each block's sum slides, (sum + entering) - leaving */\n"
         "      const unsigned long k = c->samples - 1;\n"
         "      fopid_real tail = $(0.0), derivative_tail = $(0.0);\n"
         "      unsigned long b;\n"
         "      for (b = 0; b < FOPID_BLOCKS && FOPID_MEMORY_LENGTH + b * FOPID_BLOCK_LENGTH <= k; ++b) {\n"
         "        const unsigned long first = FOPID_MEMORY_LENGTH + b * FOPID_BLOCK_LENGTH;\n"
         "        const fopid_real leaving = k >= first + FOPID_BLOCK_LENGTH\n"
         "                                       ? fopid_at_lag(c, channel, newest, first + FOPID_BLOCK_LENGTH) : $(0.0);\n"
         "        c->block_sums[channel][b] = (c->block_sums[channel][b] + fopid_at_lag(c, channel, newest, first)) - leaving;\n"
         "        tail += fopid_block_weights[b] * c->block_sums[channel][b];\n";
    if (filtered) s += "        derivative_tail += fopid_derivative_block_weights[b] * c->block_sums[channel][b];\n";
    s += "      }\n"
         "      sum += tail;\n"
         "      derivative += derivative_tail;\n"
         "    }\n";
  }
  if (filtered) {
    s += "    c->filtered[channel] = FOPID_FILTER_POLE * c->filtered[channel] + FOPID_FILTER_GAIN * derivative;\n"
         "    u[channel] = sum + c->filtered[channel];\n";
  } else {
    s += "    (void)derivative;\n    u[channel] = sum;\n";
  }
  return s + "  }\n}\n\n";
}

std::string operator_description(const ControllerImplementation& im) {
  switch (im.fractional.method) {
    case FractionalMethod::gl:
    case FractionalMethod::gl_fft:
      return "full-memory Grunwald-Letnikov over the last FOPID_MEMORY_LENGTH = " + std::to_string(im.window) +
             " samples (the longest run tuned on" +
             std::string(im.fractional.method == FractionalMethod::gl_fft ? "; tuned with gl_fft, the same sum" : "") + ")";
    case FractionalMethod::gl_short:
      return "short-memory Grunwald-Letnikov over the last " + std::to_string(im.window) + " samples";
    case FractionalMethod::gl_blocked:
      return "Grunwald-Letnikov, the last " + std::to_string(im.window) + " samples exactly, then " +
             std::to_string(im.block_count()) + " blocks of " + std::to_string(im.block_length) + " lags";
    case FractionalMethod::oustaloup:
      return "Oustaloup's filters of order " + std::to_string(im.fractional.oustaloup_order) + " over [" +
             format_double(im.fractional.band_low_rad_s) + ", " + format_double(im.fractional.band_high_rad_s) +
             "] rad/s, as second-order sections";
  }
  return "";
}

}  // namespace

std::string controller_c_header(const ControllerImplementation& im, const std::vector<std::string>& notes) {
  const Precision p = im.precision;
  const Gains& g = im.gains;
  const bool single = p == Precision::single_precision;
  std::string h;
  h += "/* fopid_controller.h: a tuned fractional PI^a D^b controller, C99, in " + std::string(single ? "float" : "double") +
       ".\n * Generated by fopid_tune " + std::string(version()) + " (docs/export.md).\n";
  h += " *\n"
       " * Usage, once per sample period FOPID_T0_S (no allocation; link with -lm):\n"
       " *   static fopid_controller c;  fopid_reset(&c);\n"
       " *   each sample: e = q_d - q (e[2] = fopid_wrap_angle(theta_d - theta));\n"
       " *                fopid_step(&c, e, theta, omega, qdd_d, &tau_right, &tau_left);\n"
       " *   or, with FOPID_OFFSET_POINT 1 (the offset-point law the gains were tuned for):\n"
       " *                fopid_offset_point_step(&c, q_d, qd_d, qdd_d, x, y, theta, v, omega,\n"
       " *                                        &tau_right, &tau_left);\n"
       " *\n"
       " * u = Kp e + Ki I^a e + Kd D^b e on x, y and theta: " + operator_description(im) + ".\n";
  if (im.gl()) {
    h += " * The GL sums are fused into one kernel, fopid_kernel[j] = Kp [j == 0] + Ki T0^a w_j(-a) + Kd T0^-b w_j(b)\n"
         " * with w_j(alpha) = fopid_integral_weights[j] (alpha = -a) or fopid_derivative_weights[j] (alpha = b),\n"
         " * w_0 = 1, w_j = w_j-1 (1 - (alpha + 1) / j)";
    h += im.loop.filtered() ? "; with the derivative filter the derivative part is fopid_derivative_kernel.\n" : ".\n";
  }
  h += " * Then the law's torques, clipped to the torque limit, delayed by the latency and rate-limited.\n";
  for (const std::string& note : notes) h += " * " + note + "\n";
  h += " */\n";
  if (!im.tuned_with.empty()) h += "// Tuned with: " + c_line_comment_text(im.tuned_with) + "\n";
  h += "#ifndef FOPID_CONTROLLER_H\n#define FOPID_CONTROLLER_H\n\n#include <math.h>\n\n";
  h += std::string("typedef ") + (single ? "float" : "double") + " fopid_real;\n";
  h += define("FOPID_PRECISION", single ? "\"float\"" : "\"double\"", "the type of every number and operation");
  h += define("FOPID_COS", single ? "cosf" : "cos", "the maths of that type");
  h += define("FOPID_SIN", single ? "sinf" : "sin", "");
  h += define("FOPID_REMAINDER", single ? "remainderf" : "remainder", "");
  h += define("FOPID_OPERATOR", "\"" + std::string(to_string(im.fractional.method)) + "\"", "the operator tuned with");
  h += define("FOPID_KP", c_literal(g.Kp, p), "proportional gain, 1/s^2");
  h += define("FOPID_KI", c_literal(g.Ki, p), "integral gain, 1/s^(2+a)");
  h += define("FOPID_KD", c_literal(g.Kd, p), "derivative gain, 1/s^(2-b)");
  h += define("FOPID_A", c_literal(g.a, p), "integral order a");
  h += define("FOPID_B", c_literal(g.b, p), "derivative order b");
  h += define("FOPID_T0_S", c_literal(im.sample_time_s, p), "sample period T0, s");
  h += define("FOPID_OFFSET_POINT", im.law.structure == ControlStructure::offset_point ? "1" : "0",
              "1: tuned for fopid_offset_point_step, 0: for fopid_step");
  h += define("FOPID_LOOKAHEAD_M", c_literal(im.law.lookahead_m, p), "l, the offset point's look-ahead, m");
  h += define("FOPID_DERIVATIVE_FILTER_S", c_literal(im.loop.derivative_filter_s, p),
              "tau_f of the derivative term's filter, s (0: none)");
  h += define("FOPID_FILTER_POLE", c_literal(im.filter.pole, p), "tau_f / (tau_f + T0)");
  h += define("FOPID_FILTER_GAIN", c_literal(im.filter.gain, p), "T0 / (tau_f + T0)");
  h += define("FOPID_LATENCY_SAMPLES", std::to_string(im.loop.latency_samples), "samples from measurement to torque");
  h += define("FOPID_HAS_RATE_LIMIT", im.loop.torque_rate_limit_N_m_s ? "1" : "0", "1: torque rates are limited");
  h += define("FOPID_RATE_STEP_N_M",
              c_literal(im.loop.torque_rate_limit_N_m_s.value_or(0.0) * im.sample_time_s, p),
              "the largest change of a wheel's torque per sample, N m");
  h += "\n/* The robot the law is computed for, and its actuators' limit. */\n";
  h += define("FOPID_MASS_KG", c_literal(im.robot.mass_kg, p), "m");
  h += define("FOPID_INERTIA_KG_M2", c_literal(im.robot.inertia_kg_m2, p), "I, yaw inertia about c");
  h += define("FOPID_HALF_AXLE_M", c_literal(im.robot.half_axle_m, p), "L, half the wheel distance");
  h += define("FOPID_WHEEL_RADIUS_M", c_literal(im.robot.wheel_radius_m, p), "r");
  h += define("FOPID_CG_OFFSET_M", c_literal(im.robot.cg_offset_m, p), "d, centre of mass behind c");
  h += define("FOPID_HAS_TAU_MAX", im.robot.tau_max_N_m ? "1" : "0", "1: torques are clipped");
  h += define("FOPID_TAU_MAX_N_M", c_literal(im.robot.tau_max_N_m.value_or(0.0), p),
              "per-wheel torque limit, N m (if FOPID_HAS_TAU_MAX)");
  h += "\n";
  if (im.gl()) {
    h += define("FOPID_MEMORY_LENGTH", std::to_string(im.window) + "UL", "lags summed exactly");
    h += define("FOPID_HISTORY_LENGTH", std::to_string(im.history_length) + "UL", "samples of error history");
    if (im.blocked()) {
      h += define("FOPID_BLOCK_LENGTH", std::to_string(im.block_length) + "UL", "lags per block of the older history");
      h += define("FOPID_BLOCKS", std::to_string(im.block_count()) + "UL", "blocks");
    }
    h += "\n";
    h += c_array("fopid_integral_weights", "FOPID_MEMORY_LENGTH", grunwald_letnikov_weights(-g.a, im.window), p,
                 "w_j(-a): Grunwald-Letnikov weights of the integral I^a = D^-a");
    h += c_array("fopid_derivative_weights", "FOPID_MEMORY_LENGTH", grunwald_letnikov_weights(g.b, im.window), p,
                 "w_j(b): Grunwald-Letnikov weights of the derivative D^b");
    h += c_array("fopid_kernel", "FOPID_MEMORY_LENGTH", im.kernel, p,
                 im.loop.filtered() ? "the kernel's proportional-integral part Kp [j == 0] + Ki T0^a w_j(-a)"
                                    : "the fused kernel c_j = Kp [j == 0] + Ki T0^a w_j(-a) + Kd T0^-b w_j(b)");
    if (im.loop.filtered()) {
      h += c_array("fopid_derivative_kernel", "FOPID_MEMORY_LENGTH", im.derivative_kernel, p,
                   "the kernel's derivative part Kd T0^-b w_j(b), filtered");
    }
    if (im.blocked()) {
      h += c_array("fopid_block_weights", "FOPID_BLOCKS", im.block_weights, p, "the mean kernel over each block's lags");
      if (im.loop.filtered()) {
        h += c_array("fopid_derivative_block_weights", "FOPID_BLOCKS", im.derivative_block_weights, p,
                     "the mean derivative kernel over each block's lags");
      }
    }
  } else {
    h += define("FOPID_INTEGRAL_SECTIONS", std::to_string(im.integral_sections.size()), "second-order sections of I^a");
    h += define("FOPID_DERIVATIVE_SECTIONS", std::to_string(im.derivative_sections.size()), "of D^b");
    h += define("FOPID_INTEGRAL_GAIN", c_literal(im.integral_gain, p), "w_h^-a");
    h += define("FOPID_DERIVATIVE_GAIN", c_literal(im.derivative_gain, p), "w_h^b");
    h += "\n";
    h += c_sections("fopid_integral_sections", "FOPID_INTEGRAL_SECTIONS", im.integral_sections, p,
                    "I^a: rows b0, b1, b2, a1, a2 of y = b0 x + b1 x1 + b2 x2 - a1 y1 - a2 y2");
    h += c_sections("fopid_derivative_sections", "FOPID_DERIVATIVE_SECTIONS", im.derivative_sections, p, "D^b: the same");
  }
  h += state_struct(im);
  std::string code = kReset;
  code += im.gl() ? kGlHistoryAt : kOustaloupCascade;
  code += control_function(im);
  code += kLaws;
  return h + with_literals(code, p);
}

std::string c_line_comment_text(const std::string& note) {
  std::string out;
  for (std::size_t i = 0; i < note.size(); ++i) {
    const auto byte = static_cast<unsigned char>(note[i]);
    const bool last = i + 1 == note.size();
    const bool splices = last && (note[i] == '\\' || (note[i] == '/' && i >= 2 && note.compare(i - 2, 2, "??") == 0));
    if (byte < 0x20 || byte == 0x7f || splices) {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\x%02x", byte);
      out += escaped;
    } else {
      out += note[i];
    }
  }
  return out;
}

}  // namespace fopid
