#pragma once
// A plant's controller exported whole (`fopid_tune export` on a result of `tune --plant`, a
// metrics file of `simulate --plant`, or `--plant P --gains G`; docs/export.md, "Plants"): the
// discrete controller the simulator runs at its sample time h, as tables another program or a
// microcontroller steps once a sample,
//
//   c_k = (Σ_{j < error_taps} A_j e_{k−j} − Σ_{1 <= j < output_taps} B_j c_{k−j}) / B_0,
//   u_k = min(max(c_k, u_min), u_max)        (the actuator's limits, where the plant has them)
//
// with A_j, B_j the second-order convolution-quadrature weights of control/siso_controller.hpp
// (discrete_siso_kernels): for fopid A of Kp + Ki s^−a + Kd s^b and B = 1, with the derivative
// filter (Kp + Ki s^−a)(Tf s + 1) + Kd s^b over Tf s + 1; for fopid_series Kp (Ti s + 1)(Td s^ν + 1)
// over Ti s ((Td/N) s^ν + 1). The controller's history keeps `memory` samples (the longest run
// tuned or simulated, which the export then reproduces to rounding; past it the oldest sample
// leaves); trailing zero weights (a whole-order stencil) are dropped. Its own memory runs on c,
// before the clip, as the simulator's does (no anti-windup).
//
// The closed-loop check runs the exported controller (ExportedPlantController, the C header's
// arithmetic) in the loop of each task against the simulator's discrete plant (the same
// sections and exact sample delay), its own loop written here step by step (with no dead time the
// loop is algebraic at each step: solved for c_k as the simulator does), and compares its cost
// with the simulator's: equal to rounding in double.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fopid/outputs/plant_record.hpp"

namespace fopid {

inline constexpr const char* kPlantExportSchema = "fopid-tune/plant-export/1";

struct PlantControllerImplementation {
  SisoController controller;
  double sample_time_s = 0.0;
  std::size_t memory = 0;             // samples of history
  std::vector<double> error_kernel;   // A_0 … (trailing zeros dropped; at least one)
  std::vector<double> output_kernel;  // B_0 (> 0), B_1 …
  ActuatorLimits limits;
  std::string tuned_with;  // the command that made the gains, for the header's comment
};

// Throws InputError for bad gains, a step not > 0, or memory outside [1, kMaxExportMemory]
// ("ControllerExport::memory = 0: must be in [1, 1000000]").
PlantControllerImplementation implement_plant_controller(const SisoController& controller, double sample_time_s,
                                                         std::size_t memory, const ActuatorLimits& limits,
                                                         const std::string& tuned_with = "");

// The exported controller as the C header runs it (double precision, the same order of sums).
class ExportedPlantController {
 public:
  explicit ExportedPlantController(const PlantControllerImplementation& implementation);
  // c_k for the sample e_k (before the limits): (A_0 e_k + past()) / B_0, then remembered.
  double step(double error);
  // Σ_{j>=1} A_j e_{k−j} − Σ_{j>=1} B_j c_{k−j} over the history kept, for the sample k to come.
  double past() const;
  // Remembers e_k and c_k as the sample k (what step does after its sum).
  void push(double error, double output);
  // u_k = the clip of c_k.
  double clip(double output) const;
  void reset();

 private:
  const PlantControllerImplementation& implementation_;
  std::vector<double> errors_, outputs_;  // rings of error_taps and output_taps samples
  std::size_t count_ = 0;
};

struct PlantExportCheck {
  struct Task {
    std::string id;
    double tool_cost = 0.0, exported_cost = 0.0;
  };
  Criterion criterion = Criterion::iae;
  std::vector<Task> tasks;
  double tool_cost = 0.0, exported_cost = 0.0;  // summed over the tasks
  double relative_difference = 0.0;             // |exported − tool| / tool (0 when both are 0)
  // "IAE 2.50197 (tool) vs 2.50197 (exported), relative difference 1.2e-15".
  std::string summary() const;
};

// The tasks of `loop` run with the exported controller and with the simulator (file comment).
PlantExportCheck plant_closed_loop_check(const PlantRecord& loop, const PlantControllerImplementation& implementation);

// {"schema", "plant", "controller": {"form", "derivative_filter_s"}, "gains": {name: value},
//  "sample_time_s", "memory_samples", "error_kernel", "output_kernel", "u_min", "u_max" (null: none),
//  "closed_loop": {"criterion", "tasks": [{"id", "tool_cost", "exported_cost"}], "tool_cost",
//  "exported_cost", "relative_difference"}, "tuned_with"}.
nlohmann::json plant_export_json(const PlantRecord& loop, const PlantControllerImplementation& implementation,
                                 const PlantExportCheck& check);

// The C99 header (no allocation, no library): the tables, the state fopid_plant_state and static
// inline functions fopid_plant_reset and fopid_plant_step (e_k in, u_k out). `notes` are added to
// its comment, one line each.
std::string plant_controller_c_header(const PlantRecord& loop, const PlantControllerImplementation& implementation,
                                      const std::vector<std::string>& notes = {});

}  // namespace fopid
