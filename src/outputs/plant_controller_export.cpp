#include "fopid/outputs/plant_controller_export.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "fopid/control/export.hpp"
#include "fopid/model/siso_plant.hpp"
#include "fopid/outputs/siso_report.hpp"
#include "fopid/support/errors.hpp"
#include "outputs/wording.hpp"

namespace fopid {

PlantControllerImplementation implement_plant_controller(const SisoController& controller, double sample_time_s,
                                                         std::size_t memory, const ActuatorLimits& limits,
                                                         const std::string& tuned_with) {
  if (memory < 1 || memory > kMaxExportMemory) {
    throw InputError("ControllerExport::memory = " + std::to_string(memory) + ": must be in [1, " +
                     std::to_string(kMaxExportMemory) + "]");
  }
  controller.validate("ControllerExport::gains");
  DiscreteSisoKernels kernels = discrete_siso_kernels(controller, sample_time_s, memory);
  // A whole-order stencil ends in zeros: they add nothing (e and c are finite), so they go.
  for (std::vector<double>* kernel : {&kernels.error, &kernels.output}) {
    while (kernel->size() > 1 && kernel->back() == 0.0) kernel->pop_back();
  }
  return {controller, sample_time_s, memory, std::move(kernels.error), std::move(kernels.output), limits, tuned_with};
}

ExportedPlantController::ExportedPlantController(const PlantControllerImplementation& implementation)
    : implementation_(implementation),
      errors_(implementation.error_kernel.size(), 0.0),
      outputs_(implementation.output_kernel.size(), 0.0) {}

void ExportedPlantController::reset() {
  std::fill(errors_.begin(), errors_.end(), 0.0);
  std::fill(outputs_.begin(), outputs_.end(), 0.0);
  count_ = 0;
}

// The same sums, in the same order, as fopid_plant_step of the header: lag 1 first.
double ExportedPlantController::past() const {
  const std::vector<double>& a = implementation_.error_kernel;
  const std::vector<double>& b = implementation_.output_kernel;
  double sum = 0.0;
  for (std::size_t j = 1; j < a.size() && j <= count_; ++j) sum += a[j] * errors_[(count_ - j) % a.size()];
  for (std::size_t j = 1; j < b.size() && j <= count_; ++j) sum -= b[j] * outputs_[(count_ - j) % b.size()];
  return sum;
}

void ExportedPlantController::push(double error, double output) {
  errors_[count_ % errors_.size()] = error;
  outputs_[count_ % outputs_.size()] = output;
  ++count_;
}

double ExportedPlantController::step(double error) {
  const double c = (implementation_.error_kernel[0] * error + past()) / implementation_.output_kernel[0];
  push(error, c);
  return c;
}

double ExportedPlantController::clip(double output) const {
  return std::min(std::max(output, implementation_.limits.min.value_or(-std::numeric_limits<double>::infinity())),
                  implementation_.limits.max.value_or(std::numeric_limits<double>::infinity()));
}

namespace {

// Σ_{k>=1} kernel_k x_{n−k}, x holding samples 0 … n − 1.
double past_sum(const std::vector<double>& kernel, const std::vector<double>& x, std::size_t n) {
  double sum = 0.0;
  for (std::size_t k = 1; k < kernel.size() && k <= n; ++k) sum += kernel[k] * x[n - k];
  return sum;
}

// One task's loop with the exported controller against the simulator's discrete plant: the
// sections of CompiledSisoScenario in cascade behind the exact delay, every sample of the steps
// the mean of its jump at n = 0 (the limits then apply to twice the sample), as the simulator runs
// it (sim/siso_simulate.hpp). Returns the metrics of the run.
SisoMetrics exported_loop(const CompiledSisoScenario& compiled, const PlantControllerImplementation& implementation,
                          const SisoOptions& options) {
  const std::size_t samples = compiled.samples(), delay = compiled.delay_steps();
  const std::vector<PlantSection>& sections = compiled.sections();
  std::vector<std::vector<double>> histories(sections.size() + 1, std::vector<double>(samples, 0.0));  // x_0 … x_S
  std::vector<double> errors(samples, 0.0), inputs(samples, 0.0), plant_inputs(samples, 0.0);
  double cascade_gain = 1.0;  // the plant's x_S per unit of x_0 at this sample
  for (const PlantSection& s : sections) cascade_gain *= s.input[0] / s.output[0];
  ExportedPlantController controller(implementation);
  const double a0 = implementation.error_kernel[0], b0 = implementation.output_kernel[0];
  std::optional<std::size_t> diverged_at;
  for (std::size_t n = 0; n < samples && !diverged_at; ++n) {
    const double r = compiled.reference(n), d = compiled.load(n);
    const double scale = n == 0 ? 0.5 : 1.0;
    const auto clip = [&](double c) {
      const ActuatorLimits& limits = implementation.limits;
      return std::min(std::max(c, scale * limits.min.value_or(-std::numeric_limits<double>::infinity())),
                      scale * limits.max.value_or(std::numeric_limits<double>::infinity()));
    };
    // Each section's part that does not depend on this sample: x_i = g_i x_{i−1} + offset_i.
    std::vector<double> offsets(sections.size());
    for (std::size_t i = 0; i < sections.size(); ++i) {
      offsets[i] = (past_sum(sections[i].input, histories[i], n) - past_sum(sections[i].output, histories[i + 1], n)) /
                   sections[i].output[0];
    }
    const auto run_cascade = [&](double x0) {
      histories[0][n] = x0;
      for (std::size_t i = 0; i < sections.size(); ++i) {
        histories[i + 1][n] = sections[i].input[0] / sections[i].output[0] * histories[i][n] + offsets[i];
      }
      return histories.back()[n];
    };
    const double past = controller.past();
    double c = 0.0, u = 0.0, e = 0.0;
    if (delay > 0) {
      e = r - run_cascade(n >= delay ? plant_inputs[n - delay] : 0.0);
      c = (a0 * e + past) / b0;
      u = clip(c);
    } else {
      // y_n = α (u_n + d_n) + β: c_n = (a0 (r − α d − β) + past) / (b0 + a0 α) unclipped; clipped, the
      // output is that of the limit, and c the controller's answer to the error it makes.
      double composed = 0.0;
      for (std::size_t i = 0; i < sections.size(); ++i) {
        composed = sections[i].input[0] / sections[i].output[0] * composed + offsets[i];
      }
      c = (a0 * (r - (cascade_gain * d + composed)) + past) / (b0 + a0 * cascade_gain);
      u = clip(c);
      e = r - run_cascade(u + d);
      if (u != c) c = (a0 * e + past) / b0;
    }
    controller.push(e, c);
    errors[n] = e;
    inputs[n] = u;
    plant_inputs[n] = u + d;
    if (!(std::fabs(e) <= options.error_cap) || !std::isfinite(u) || !std::isfinite(histories.back()[n])) diverged_at = n;
  }
  return siso_metrics(errors.data(), inputs.data(), 1, samples, compiled.sample_time_s(), compiled.scenario().task,
                      options.error_cap, diverged_at);
}

std::string literal(double value) { return format_number("%.17g", value); }

std::string table(const std::string& name, const std::string& size, const std::vector<double>& values) {
  std::string out = "static const double " + name + "[" + size + "] = {\n";
  for (std::size_t i = 0; i < values.size(); ++i) {
    out += (i % 4 == 0 ? "  " : " ") + literal(values[i]) + (i + 1 < values.size() ? "," : "");
    if (i % 4 == 3 || i + 1 == values.size()) out += "\n";
  }
  return out + "};\n";
}

nlohmann::json optional_json(const std::optional<double>& value) { return value ? nlohmann::json(*value) : nlohmann::json(); }

}  // namespace

std::string PlantExportCheck::summary() const {
  return upper(to_string(criterion)) + " " + six_digits(tool_cost) + " (tool) vs " + six_digits(exported_cost) +
         " (exported), relative difference " + format_number("%.2g", relative_difference);
}

PlantExportCheck plant_closed_loop_check(const PlantRecord& loop, const PlantControllerImplementation& implementation) {
  PlantExportCheck check;
  check.criterion = loop.options.criterion;
  for (const SisoScenario& scenario : loop.scenarios) {
    const CompiledSisoScenario compiled(scenario);
    const SisoResult tool = simulate_siso(compiled, loop.controller.gains, loop.options);
    const double exported = exported_loop(compiled, implementation, loop.options).value(loop.options.criterion);
    check.tasks.push_back({std::string(to_string(scenario.task)), tool.cost, exported});
    check.tool_cost += tool.cost;
    check.exported_cost += exported;
  }
  const double difference = std::abs(check.exported_cost - check.tool_cost);
  check.relative_difference = difference == 0.0 ? 0.0 : difference / std::abs(check.tool_cost);
  return check;
}

nlohmann::json plant_export_json(const PlantRecord& loop, const PlantControllerImplementation& implementation,
                                 const PlantExportCheck& check) {
  nlohmann::json gains = nlohmann::json::object();
  const auto& names = siso_parameter_names(implementation.controller.spec.form);
  for (std::size_t i = 0; i < names.size(); ++i) gains[std::string(names[i])] = implementation.controller.gains[i];
  nlohmann::json tasks = nlohmann::json::array();
  for (const PlantExportCheck::Task& t : check.tasks) {
    tasks.push_back({{"id", t.id}, {"tool_cost", t.tool_cost}, {"exported_cost", t.exported_cost}});
  }
  return {{"schema", kPlantExportSchema},
          {"plant", siso_plant_to_json(loop.scenarios.front().plant)},
          {"controller",
           {{"form", std::string(to_string(implementation.controller.spec.form))},
            {"derivative_filter_s", optional_json(implementation.controller.spec.derivative_filter_s)}}},
          {"gains", gains},
          {"sample_time_s", implementation.sample_time_s},
          {"memory_samples", implementation.memory},
          {"error_kernel", implementation.error_kernel},
          {"output_kernel", implementation.output_kernel},
          {"u_min", optional_json(implementation.limits.min)},
          {"u_max", optional_json(implementation.limits.max)},
          {"closed_loop",
           {{"criterion", std::string(to_string(check.criterion))},
            {"tasks", tasks},
            {"tool_cost", check.tool_cost},
            {"exported_cost", check.exported_cost},
            {"relative_difference", check.relative_difference}}},
          {"tuned_with", implementation.tuned_with}};
}

std::string plant_controller_c_header(const PlantRecord& loop, const PlantControllerImplementation& im,
                                      const std::vector<std::string>& notes) {
  const std::size_t na = im.error_kernel.size(), nb = im.output_kernel.size();
  std::string h =
      "/* The controller of a transfer-function plant, written by fopid_tune export (docs/export.md, \"Plants\").\n"
      "   Call fopid_plant_reset once, then fopid_plant_step every FOPID_PLANT_SAMPLE_TIME_S seconds with the\n"
      "   error e = r - y; it returns the plant input u, clipped to the actuator's limits where the plant has\n"
      "   them. c_k = (sum_{j<ERROR_TAPS} A_j e_{k-j} - sum_{1<=j<OUTPUT_TAPS} B_j c_{k-j}) / B_0, the\n"
      "   second-order convolution quadrature of the controller at the sample time (its memory runs on c,\n"
      "   before the clip). Past FOPID_PLANT_MEMORY samples the oldest leaves. */\n";
  h += "// Plant: " + c_line_comment_text(siso_plant_label(loop.scenarios.front().plant)) + "\n";
  h += "// Controller: " + std::string(to_string(im.controller.spec.form)) + " " + siso_gains_text(im.controller) +
       (im.controller.spec.derivative_filter_s ? ", Tf " + literal(*im.controller.spec.derivative_filter_s) + " s" : "") +
       "\n";
  if (!im.tuned_with.empty()) h += "// Tuned with: " + c_line_comment_text(im.tuned_with) + "\n";
  for (const std::string& note : notes) h += "// " + c_line_comment_text(note) + "\n";
  h += "#ifndef FOPID_PLANT_CONTROLLER_H\n#define FOPID_PLANT_CONTROLLER_H\n\n";
  h += "#define FOPID_PLANT_SAMPLE_TIME_S " + literal(im.sample_time_s) + "\n";
  h += "#define FOPID_PLANT_MEMORY " + std::to_string(im.memory) + "UL\n";
  h += "#define FOPID_PLANT_ERROR_TAPS " + std::to_string(na) + "UL\n";
  h += "#define FOPID_PLANT_OUTPUT_TAPS " + std::to_string(nb) + "UL\n";
  h += "#define FOPID_PLANT_HAS_U_MIN " + std::string(im.limits.min ? "1" : "0") + "\n";
  h += "#define FOPID_PLANT_HAS_U_MAX " + std::string(im.limits.max ? "1" : "0") + "\n";
  h += "#define FOPID_PLANT_U_MIN " + literal(im.limits.min.value_or(0.0)) + "\n";
  h += "#define FOPID_PLANT_U_MAX " + literal(im.limits.max.value_or(0.0)) + "\n\n";
  h += "/* A_j, the weights on the error. */\n" + table("fopid_plant_error_kernel", "FOPID_PLANT_ERROR_TAPS", im.error_kernel);
  h += "/* B_j, the weights on the controller's output before the clip. */\n" +
       table("fopid_plant_output_kernel", "FOPID_PLANT_OUTPUT_TAPS", im.output_kernel);
  h += R"(
typedef struct {
  double errors[FOPID_PLANT_ERROR_TAPS];   /* e_k, a ring */
  double outputs[FOPID_PLANT_OUTPUT_TAPS]; /* c_k, a ring */
  unsigned long count;                     /* samples stepped */
} fopid_plant_state;

static inline void fopid_plant_reset(fopid_plant_state *s) {
  unsigned long j;
  for (j = 0; j < FOPID_PLANT_ERROR_TAPS; ++j) s->errors[j] = 0.0;
  for (j = 0; j < FOPID_PLANT_OUTPUT_TAPS; ++j) s->outputs[j] = 0.0;
  s->count = 0;
}

/* e_k in, u_k out. */
static inline double fopid_plant_step(fopid_plant_state *s, double error) {
  double sum = 0.0, c, u;
  unsigned long j;
  for (j = 1; j < FOPID_PLANT_ERROR_TAPS && j <= s->count; ++j) {
    sum += fopid_plant_error_kernel[j] * s->errors[(s->count - j) % FOPID_PLANT_ERROR_TAPS];
  }
  for (j = 1; j < FOPID_PLANT_OUTPUT_TAPS && j <= s->count; ++j) {
    sum -= fopid_plant_output_kernel[j] * s->outputs[(s->count - j) % FOPID_PLANT_OUTPUT_TAPS];
  }
  c = (fopid_plant_error_kernel[0] * error + sum) / fopid_plant_output_kernel[0];
  s->errors[s->count % FOPID_PLANT_ERROR_TAPS] = error;
  s->outputs[s->count % FOPID_PLANT_OUTPUT_TAPS] = c;
  s->count += 1;
  u = c;
#if FOPID_PLANT_HAS_U_MIN
  if (u < FOPID_PLANT_U_MIN) u = FOPID_PLANT_U_MIN;
#endif
#if FOPID_PLANT_HAS_U_MAX
  if (u > FOPID_PLANT_U_MAX) u = FOPID_PLANT_U_MAX;
#endif
  return u;
}

#endif /* FOPID_PLANT_CONTROLLER_H */
)";
  return h;
}

}  // namespace fopid
