#include "fopid/control/export.hpp"

#include "fopid/control/controller.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "fopid/control/fractional.hpp"
#include "fopid/support/errors.hpp"
#include "fopid/support/version.hpp"
#include "support/text.hpp"

namespace fopid {

std::size_t ControllerExport::checked_memory_length(long long requested) {
  if (requested < 1 || static_cast<unsigned long long>(requested) > kMaxMemoryLength) {
    throw InputError("ControllerExport::memory_length = " + std::to_string(requested) +
                     ": must be in [1, " + std::to_string(kMaxMemoryLength) + "]");
  }
  return static_cast<std::size_t>(requested);
}

void ControllerExport::validate() const {
  // Any M above the limit breaks the rule alike; capped, it stays a long long.
  checked_memory_length(
      static_cast<long long>(std::min<std::size_t>(memory_length, kMaxMemoryLength + 1)));
  controller.validate();
  if (!(std::isfinite(sample_time_s) && sample_time_s > 0)) {
    throw InputError("ControllerExport::sample_time_s = " + format_double(sample_time_s) +
                     ": must be > 0");
  }
  const ParameterVector p = gains.to_vector();
  for (std::size_t i = 0; i < kParameterCount; ++i) {
    if (!std::isfinite(p[i])) {
      throw InputError("ControllerExport::gains " + std::string(kParameterNames[i]) + " = " +
                       format_double(p[i]) + ": must be a finite number");
    }
  }
}

ControllerExport controller_export_for(const std::vector<Scenario>& scenarios, const Gains& gains,
                                       std::size_t memory_length, const std::string& tuned_with,
                                       const ControllerSettings& controller) {
  if (scenarios.empty()) throw InputError("controller_export_for: no scenario given");
  const Scenario& first = scenarios.front();
  for (const Scenario& s : scenarios) {
    if (s.sample_time_s != first.sample_time_s) {
      throw InputError("ControllerExport::sample_time_s: scenarios " + first.id + " and " + s.id +
                       " have different sample times (" + format_double(first.sample_time_s) + " s, " +
                       format_double(s.sample_time_s) + " s): one header is for one T0");
    }
    if (!(s.robot == first.robot)) {
      throw InputError("ControllerExport::robot: scenarios " + first.id + " and " + s.id +
                       " have different robots: one header is for one robot");
    }
  }
  ControllerExport e;
  e.gains = gains;
  e.robot = first.robot;
  e.sample_time_s = first.sample_time_s;
  e.memory_length = memory_length;
  e.tuned_with = tuned_with;
  e.controller = controller;
  e.validate();
  return e;
}

std::string gains_json_text(const Gains& gains) { return gains_to_json(gains).dump(2) + "\n"; }

namespace {

// A C double literal that reads back as the same double.
std::string c_double(double value) {
  std::string text = format_double(value);
  if (text.find_first_of(".en") == std::string::npos) text += ".0";
  return text;
}

std::string c_array(const char* name, const std::vector<double>& values, const char* comment) {
  std::string out = std::string("/* ") + comment + " */\nstatic const double " + name +
                    "[FOPID_MEMORY_LENGTH] = {\n";
  for (std::size_t j = 0; j < values.size(); ++j) {
    if (j % 4 == 0) out += "   ";
    out += ' ';
    out += c_double(values[j]);
    if (j + 1 < values.size()) out += ',';
    if (j % 4 == 3 || j + 1 == values.size()) out += "\n";
  }
  return out + "};\n\n";
}

std::string define(const std::string& name, const std::string& value, const std::string& comment) {
  std::string line = "#define " + name + " " + value;
  if (line.size() < 44) line.resize(44, ' ');
  return line + " /* " + comment + " */\n";
}

// Everything after the tables: the controller's state and its functions (docs/model.md §2).
const char* kFunctions = R"(/* The controller's state: the last FOPID_MEMORY_LENGTH posture errors of each channel. */
typedef struct {
  double history[3][FOPID_MEMORY_LENGTH]; /* ring buffers of e_x (m), e_y (m), e_theta (rad) */
  unsigned long filled;                   /* samples held, at most FOPID_MEMORY_LENGTH */
  unsigned long next;                     /* slot of the next sample */
} fopid_controller;

/* Forgets the error history (a new run from t = 0). */
static inline void fopid_reset(fopid_controller *c) {
  unsigned long j;
  int channel;
  for (channel = 0; channel < 3; ++channel) {
    for (j = 0; j < FOPID_MEMORY_LENGTH; ++j) c->history[channel][j] = 0.0;
  }
  c->filled = 0;
  c->next = 0;
}

/* The angle brought into (-pi, pi], for the heading error. */
static inline double fopid_wrap_angle(double angle) {
  const double pi = 3.14159265358979323846;
  const double r = remainder(angle, 2.0 * pi);
  return r <= -pi ? r + 2.0 * pi : r;
}

/* u_c = sum_j fopid_kernel[j] e_c,k-j for c = x, y, theta: Kp e + Ki I^a e + Kd D^b e. Stores the
   new error e = q_d - q (e[2] wrapped into (-pi, pi]). u in m/s^2, m/s^2, rad/s^2. */
static inline void fopid_control(fopid_controller *c, const double error[3], double u[3]) {
  const unsigned long newest = c->next;
  unsigned long j;
  int channel;
  if (c->filled < FOPID_MEMORY_LENGTH) c->filled++;
  c->next = newest + 1 == FOPID_MEMORY_LENGTH ? 0 : newest + 1;
  for (channel = 0; channel < 3; ++channel) {
    const double *h = c->history[channel];
    unsigned long slot = newest;
    double sum = 0.0;
    c->history[channel][newest] = error[channel];
    for (j = 0; j < c->filled; ++j) {
      sum += fopid_kernel[j] * h[slot];
      slot = slot == 0 ? FOPID_MEMORY_LENGTH - 1 : slot - 1;
    }
    u[channel] = sum;
  }
}

/* The wheel torques (r/2)(F +- N/L) of a forward force F (N) and a yaw moment N (N m), each
   clipped to +-FOPID_TAU_MAX_N_M if the robot has a limit. */
static inline void fopid_wheel_torques(double force, double moment, double *tau_right, double *tau_left) {
  const double half_radius = 0.5 * FOPID_WHEEL_RADIUS_M;
  double right = half_radius * (force + moment / FOPID_HALF_AXLE_M);
  double left = half_radius * (force - moment / FOPID_HALF_AXLE_M);
#if FOPID_HAS_TAU_MAX
  if (right > FOPID_TAU_MAX_N_M) right = FOPID_TAU_MAX_N_M;
  if (right < -FOPID_TAU_MAX_N_M) right = -FOPID_TAU_MAX_N_M;
  if (left > FOPID_TAU_MAX_N_M) left = FOPID_TAU_MAX_N_M;
  if (left < -FOPID_TAU_MAX_N_M) left = -FOPID_TAU_MAX_N_M;
#endif
  *tau_right = right;
  *tau_left = left;
}

/* The computed torque for the commanded acceleration q_d'' + u, each wheel clipped to
   +-FOPID_TAU_MAX_N_M if the robot has a limit. omega: measured yaw rate (rad/s). N m. */
static inline void fopid_torques(const double u[3], const double reference_acceleration[3],
                                 double cos_theta, double sin_theta, double omega,
                                 double *tau_right, double *tau_left) {
  const double m = FOPID_MASS_KG, d = FOPID_CG_OFFSET_M;
  const double acc_x = reference_acceleration[0] + u[0];
  const double acc_y = reference_acceleration[1] + u[1];
  const double acc_theta = reference_acceleration[2] + u[2];
  const double force = m * (cos_theta * acc_x + sin_theta * acc_y) + m * d * omega * omega;
  const double moment = m * d * (sin_theta * acc_x - cos_theta * acc_y) + FOPID_INERTIA_KG_M2 * acc_theta;
  fopid_wheel_torques(force, moment, tau_right, tau_left);
}

/* One control sample, every FOPID_T0_S seconds (hold the torques in between):
   error = q_d - q (error[2] wrapped, see fopid_wrap_angle), theta and omega measured (rad, rad/s),
   reference_acceleration = q_d'' at this sample (m/s^2, m/s^2, rad/s^2). */
static inline void fopid_step(fopid_controller *c, const double error[3], double theta, double omega,
                              const double reference_acceleration[3], double *tau_right,
                              double *tau_left) {
  double u[3];
  fopid_control(c, error, u);
  fopid_torques(u, reference_acceleration, cos(theta), sin(theta), omega, tau_right, tau_left);
}

/* The offset point (FOPID_OFFSET_POINT 1; docs/model.md section 9): the point P = (x + l cos theta,
   y + l sin theta) at l = FOPID_LOOKAHEAD_M ahead of the axle is linearised exactly. From the
   reference q_d, q_d', q_d'' (x, y, theta each) and the measured pose: error = P_d - P on x and
   y (error[2] = 0: the theta channel is not used) and P_d'' (m/s^2). */
static inline void fopid_offset_point_error(const double q_d[3], const double dq_d[3], const double ddq_d[3],
                                            double x, double y, double theta, double error[3],
                                            double reference_acceleration[2]) {
  const double l = FOPID_LOOKAHEAD_M;
  const double c = cos(q_d[2]), s = sin(q_d[2]), w2 = dq_d[2] * dq_d[2];
  error[0] = (q_d[0] + l * c) - (x + l * cos(theta));
  error[1] = (q_d[1] + l * s) - (y + l * sin(theta));
  error[2] = 0.0;
  reference_acceleration[0] = ddq_d[0] - l * (ddq_d[2] * s + w2 * c);
  reference_acceleration[1] = ddq_d[1] + l * (ddq_d[2] * c - w2 * s);
}

/* The offset point's torques for a_P = P_d'' + u: v'_cmd = cos a_x + sin a_y + l omega^2,
   omega'_cmd = (-sin a_x + cos a_y - v omega) / l, F = m (v'_cmd + d omega^2),
   N = I omega'_cmd - m d v omega, tau = (r/2)(F +- N/L), clipped like fopid_torques. */
static inline void fopid_offset_point_torques(const double u[3], const double reference_acceleration[2],
                                              double cos_theta, double sin_theta, double v, double omega,
                                              double *tau_right, double *tau_left) {
  const double m = FOPID_MASS_KG, d = FOPID_CG_OFFSET_M, l = FOPID_LOOKAHEAD_M;
  const double acc_x = reference_acceleration[0] + u[0];
  const double acc_y = reference_acceleration[1] + u[1];
  const double v_dot = cos_theta * acc_x + sin_theta * acc_y + l * omega * omega;
  const double omega_dot = (-sin_theta * acc_x + cos_theta * acc_y - v * omega) / l;
  const double force = m * (v_dot + d * omega * omega);
  const double moment = FOPID_INERTIA_KG_M2 * omega_dot - m * d * v * omega;
  fopid_wheel_torques(force, moment, tau_right, tau_left);
}

/* One sample of the offset-point controller, every FOPID_T0_S seconds: the reference q_d, q_d',
   q_d'' and the measured pose x, y, theta, speed v (m/s) and yaw rate omega (rad/s). */
static inline void fopid_offset_point_step(fopid_controller *c, const double q_d[3], const double dq_d[3],
                                           const double ddq_d[3], double x, double y, double theta,
                                           double v, double omega, double *tau_right, double *tau_left) {
  double error[3], reference_acceleration[2], u[3];
  fopid_offset_point_error(q_d, dq_d, ddq_d, x, y, theta, error, reference_acceleration);
  fopid_control(c, error, u);
  fopid_offset_point_torques(u, reference_acceleration, cos(theta), sin(theta), v, omega, tau_right, tau_left);
}

#endif /* FOPID_CONTROLLER_H */
)";

// The note as the text of a C99 `//` comment: verbatim (so a "*/" in a path stays as it is,
// which a /* */ comment could not hold), except what would end the line or join the next one
// to it: a control character, and a backslash (or the trigraph ??/) at the end, are written as
// \xNN.
std::string line_comment_text(const std::string& note) {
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

}  // namespace

std::string controller_c_header(const ControllerExport& e) {
  e.validate();
  const Gains& g = e.gains;
  const std::size_t M = e.memory_length;
  std::string h;
  h += "/* fopid_controller.h: a tuned fractional PI^a D^b computed-torque controller, C99.\n"
       " * Generated by fopid_tune " + std::string(version()) + ".\n";
  h += " *\n"
       " * Usage, once per sample period FOPID_T0_S (no allocation; link with -lm):\n"
       " *   static fopid_controller c;  fopid_reset(&c);\n"
       " *   each sample: e = q_d - q (e[2] = fopid_wrap_angle(theta_d - theta));\n"
       " *                fopid_step(&c, e, theta, omega, qdd_d, &tau_right, &tau_left);\n"
       " *   or, with FOPID_OFFSET_POINT 1 (the offset-point law the gains were tuned for):\n"
       " *                fopid_offset_point_step(&c, q_d, qd_d, qdd_d, x, y, theta, v, omega,\n"
       " *                                        &tau_right, &tau_left);\n"
       " *\n"
       " * u = Kp e + Ki I^a e + Kd D^b e on x, y and theta, with Grunwald-Letnikov sums over the\n"
       " * last FOPID_MEMORY_LENGTH samples, fused into one kernel:\n"
       " *   fopid_kernel[j] = Kp [j == 0] + Ki T0^a fopid_integral_weights[j]\n"
       " *                                 + Kd T0^-b fopid_derivative_weights[j]\n"
       " * with fopid_integral_weights[j] = w_j(-a), fopid_derivative_weights[j] = w_j(b),\n"
       " * w_0 = 1, w_j = w_j-1 (1 - (alpha + 1) / j). The functions use fopid_kernel only; the two\n"
       " * weight sets are there to check it or to re-scale the gains on the target.\n"
       " * Memory: 3 * FOPID_MEMORY_LENGTH doubles of state, 3 * FOPID_MEMORY_LENGTH of tables.\n"
       " */\n";
  if (!e.tuned_with.empty()) h += "// Tuned with: " + line_comment_text(e.tuned_with) + "\n";
  h += "#ifndef FOPID_CONTROLLER_H\n#define FOPID_CONTROLLER_H\n\n#include <math.h>\n\n";
  h += define("FOPID_KP", c_double(g.Kp), "proportional gain, 1/s^2");
  h += define("FOPID_KI", c_double(g.Ki), "integral gain, 1/s^(2+a)");
  h += define("FOPID_KD", c_double(g.Kd), "derivative gain, 1/s^(2-b)");
  h += define("FOPID_A", c_double(g.a), "integral order a");
  h += define("FOPID_B", c_double(g.b), "derivative order b");
  h += define("FOPID_T0_S", c_double(e.sample_time_s), "sample period T0, s");
  h += define("FOPID_MEMORY_LENGTH", std::to_string(M), "samples of error history");
  h += define("FOPID_OFFSET_POINT", e.controller.structure == ControlStructure::offset_point ? "1" : "0",
              "1: tuned for fopid_offset_point_step, 0: for fopid_step");
  h += define("FOPID_LOOKAHEAD_M", c_double(e.controller.lookahead_m), "l, the offset point's look-ahead, m");
  h += "\n/* The robot the computed torque is for. */\n";
  h += define("FOPID_MASS_KG", c_double(e.robot.mass_kg), "m");
  h += define("FOPID_INERTIA_KG_M2", c_double(e.robot.inertia_kg_m2), "I, yaw inertia about c");
  h += define("FOPID_HALF_AXLE_M", c_double(e.robot.half_axle_m), "L, half the wheel distance");
  h += define("FOPID_WHEEL_RADIUS_M", c_double(e.robot.wheel_radius_m), "r");
  h += define("FOPID_CG_OFFSET_M", c_double(e.robot.cg_offset_m), "d, centre of mass behind c");
  h += define("FOPID_HAS_TAU_MAX", e.robot.tau_max_N_m ? "1" : "0", "1: torques are clipped");
  h += define("FOPID_TAU_MAX_N_M", c_double(e.robot.tau_max_N_m.value_or(0.0)),
              "per-wheel torque limit, N m (if FOPID_HAS_TAU_MAX)");
  h += "\n";
  h += c_array("fopid_integral_weights", grunwald_letnikov_weights(-g.a, M),
               "w_j(-a): Grunwald-Letnikov weights of the integral I^a = D^-a");
  h += c_array("fopid_derivative_weights", grunwald_letnikov_weights(g.b, M),
               "w_j(b): Grunwald-Letnikov weights of the derivative D^b");
  h += c_array("fopid_kernel", fused_gl_kernel(g, e.sample_time_s, M),
               "the fused kernel c_j = Kp [j == 0] + Ki T0^a w_j(-a) + Kd T0^-b w_j(b)");
  h += kFunctions;
  return h;
}

}  // namespace fopid
