#pragma once
// Deployable gains: the tuned controller as a file another program or a microcontroller reads.
//
//  * gains JSON: {"Kp":..,"Ki":..,"Kd":..,"a":..,"b":..} alone, readable back by `--gains FILE`.
//  * a C99 header (no allocation, no library but <math.h>) holding the gains, the orders, T0,
//    the robot's parameters and the Grünwald–Letnikov weights for a memory of M samples, and
//    static inline functions that run the controller one sample at a time:
//
//      fopid_integral_weights[j]   = w_j(−a)    (j = 0 … M−1, as grunwald_letnikov_weights)
//      fopid_derivative_weights[j] = w_j(b)
//      fopid_kernel[j] = Kp δ_j0 + Ki T0^a w_j(−a) + Kd T0^−b w_j(b)   (the fused form)
//      u_c,k = Σ_{j=0..min(k, M−1)} fopid_kernel[j] e_c,k−j          (c = x, y, θ)
//
//    then the computed torque of controller.hpp, or (FOPID_OFFSET_POINT 1, a controller tuned
//    with the offset point, docs/model.md §9) the offset point's error and torques of
//    control_structure.hpp (fopid_offset_point_step; both laws are in every header). Both weight sets are there to check or re-scale
//    the gains on the target; the functions use the fused kernel only (one dot product per
//    channel). This is the `gl_short` operator with memory_length M (controller.hpp), which is
//    the full-memory `gl` one for the first M samples; a controller tuned with another operator
//    is exported in this form too (the header says which operator it was tuned with).
#include <cstddef>
#include <string>
#include <vector>

#include "fopid/control/control_structure.hpp"
#include "fopid/control/gains.hpp"
#include "fopid/model/robot.hpp"
#include "fopid/model/scenario.hpp"

namespace fopid {

struct ControllerExport {
  Gains gains;
  Robot robot;
  double sample_time_s = 0.1;     // T0
  std::size_t memory_length = 200;  // M, samples of error history (20 s at T0 = 0.1 s)
  ControllerSettings controller;    // the law the gains were tuned for (and its look-ahead)
  // How the gains were made (the command, shell-quoted), written verbatim as the header's line
  // "// Tuned with: ..." ("*/" included); control characters, and a final backslash that would
  // join the next line to the comment, are written as \xNN.
  std::string tuned_with;

  static constexpr std::size_t kMaxMemoryLength = 100000;
  // The one rule for M: `requested` in [1, kMaxMemoryLength], returned as a size. Throws
  // InputError "ControllerExport::memory_length = 0: must be in [1, 100000]".
  static std::size_t checked_memory_length(long long requested);
  // Throws InputError naming the field: M outside [1, kMaxMemoryLength], T0 not > 0, a gain
  // not finite.
  void validate() const;
};

// The export of `gains` tuned on `scenarios` with `controller`: the first scenario's robot and
// T0; `tuned_with` as given. Throws InputError if the scenarios differ in T0 or robot (one header is for one
// robot and one sample period: "ControllerExport::robot: scenarios a and b have different
// robots ...") or the export is invalid.
ControllerExport controller_export_for(const std::vector<Scenario>& scenarios, const Gains& gains,
                                       std::size_t memory_length, const std::string& tuned_with,
                                       const ControllerSettings& controller = {});

// The header's kernel is fused_gl_kernel (controller.hpp), as FopidController computes it.

// The gains JSON text (ends with a newline).
std::string gains_json_text(const Gains& gains);

// The C header text. Calls validate().
std::string controller_c_header(const ControllerExport& controller);

}  // namespace fopid
