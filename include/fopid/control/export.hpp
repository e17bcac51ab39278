#pragma once
// The tuned controller exported whole (issue 20, item 2; docs/export.md): what another program or
// a microcontroller needs to run exactly the controller the gains were tuned with.
//
// ControllerImplementation holds every number of it, computed once from the gains and the
// controller's parts (law, operator, loop elements, robot, T0): the tables the C header and the
// JSON export write, and that ExportedController (exported_controller.hpp) runs as the C code
// does. What each operator becomes:
//
//   gl, gl_fft   the full Grünwald–Letnikov sum over a history of `memory` samples (the longest
//                run tuned on, so those runs are reproduced exactly; beyond it the oldest sample
//                leaves, as gl_short's): kernel c_j = Kp δ_j0 + Ki T0^a w_j(−a) + Kd T0^−b w_j(b),
//                j < memory (gl_fft is the same sum, computed another way);
//   gl_short     the same kernel over the last memory_length samples;
//   gl_blocked   the kernel over the last memory_length samples exactly, then blocks of
//                block_length lags up to the longest run (rounded up to whole blocks), each with
//                the mean kernel over its lags times the sliding sum of its samples. A run that
//                ends inside a block is simulated with that block as short as the run leaves it,
//                and the export's last block is whole: equal unless (N − memory_length) is not a
//                multiple of block_length for a scenario of N samples;
//   oustaloup    the integral and derivative filters as second-order sections (the 2N+1 Tustin
//                sections of fractional.hpp multiplied in pairs, the last one alone), each
//                y = b0 x + b1 x1 + b2 x2 − a1 y1 − a2 y2, times ωh^α.
// With a derivative filter the derivative part is kept apart (split_gl_kernel) and filtered; the
// latency and the torque-rate limit act on the clipped torques (loop_elements.hpp). In float, every
// table and every operation is single precision.
#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "fopid/control/control_structure.hpp"
#include "fopid/control/fractional.hpp"
#include "fopid/control/gains.hpp"
#include "fopid/control/loop_elements.hpp"
#include "fopid/model/robot.hpp"

namespace fopid {

// The schema of an exported gains file (export_json in outputs/controller_export.hpp), and the
// keys it has besides the five gains (parse_gains reads the gains alone).
inline constexpr const char* kExportSchema = "fopid-tune/export/1";
inline constexpr std::array<const char*, 5> kExportedControllerKeys = {"schema", "controller_spec", "implementation",
                                                                       "closed_loop", "tuned"};

enum class Precision { double_precision, single_precision };
std::string_view to_string(Precision precision);  // "double", "float"
// Throws InputError "<where> = "x": unknown precision (expected one of: double, float)".
Precision precision_from_string(const std::string& name, const std::string& where);

// y = b0 x + b1 x1 + b2 x2 − a1 y1 − a2 y2 (x1, y1: the previous sample's; x2, y2: the one before).
struct Biquad {
  double b0 = 1.0, b1 = 0.0, b2 = 0.0, a1 = 0.0, a2 = 0.0;
  bool operator==(const Biquad&) const = default;
};

// Oustaloup's 2N+1 first-order Tustin sections of s^α (fractional.hpp) as second-order sections:
// sections 2i and 2i+1 multiplied, the last one alone (b2 = a2 = 0).
std::vector<Biquad> oustaloup_biquads(double alpha, const FractionalSettings& settings, double sample_time_s);

struct ControllerImplementation {
  Gains gains;
  Robot robot;  // the law's robot, with the torque limit of the actuators
  double sample_time_s = 0.1;
  ControllerSettings law;
  FractionalSettings fractional;  // as tuned; its method names the operator
  LoopElements loop;
  Precision precision = Precision::double_precision;
  // GL operators: u_c = Σ_{j < window} kernel[j] e_c,k−j (+ the blocked tail), the history a
  // ring of history_length samples.
  std::size_t window = 0;
  std::size_t history_length = 0;
  std::vector<double> kernel;             // fused; with a derivative filter its PI part
  std::vector<double> derivative_kernel;  // with a derivative filter: the derivative part
  std::size_t block_length = 0;           // gl_blocked: lags per block
  std::vector<double> block_weights;      // gl_blocked: the mean kernel of each block (PI part)
  std::vector<double> derivative_block_weights;
  // Oustaloup: the integral I^a ≈ integral_gain Π integral_sections, the derivative likewise.
  double integral_gain = 1.0, derivative_gain = 1.0;
  std::vector<Biquad> integral_sections, derivative_sections;
  DerivativeFilter filter;  // D_k = pole D_{k−1} + gain d_k (pole 0, gain 1: none)
  // How the gains were made (the command, shell-quoted), for the C header's line
  // "// Tuned with: ..." ("*/" included); control characters, and a final backslash that would
  // join the next line to the comment, are written as \xNN.
  std::string tuned_with;

  bool gl() const { return fractional.method != FractionalMethod::oustaloup; }
  bool blocked() const { return fractional.method == FractionalMethod::gl_blocked; }
  std::size_t block_count() const { return block_weights.size(); }
  bool operator==(const ControllerImplementation&) const = default;
};

// The largest history an export keeps, in samples (3 of them per channel are in the C state).
inline constexpr std::size_t kMaxExportMemory = 1000000;

// The controller of `gains` with these parts. `memory`: the samples of history of full-memory GL
// (gl, gl_fft), and how far gl_blocked's blocks reach: the longest run it was tuned on. Throws
// InputError naming the field: memory outside [1, kMaxExportMemory] ("ControllerExport::memory =
// 0: must be in [1, 1000000]"), T0 not > 0, a gain not finite, bad settings.
ControllerImplementation implement_controller(const Gains& gains, const Robot& robot, double sample_time_s,
                                              const ControllerSettings& law, const FractionalSettings& fractional,
                                              const LoopElements& loop, std::size_t memory, Precision precision,
                                              const std::string& tuned_with = "");

// The numbers of `implementation` as JSON: {"precision", "operator", "memory_samples" (GL),
// "window", "history_length", "kernel", "derivative_kernel", "block_length", "block_weights",
// "derivative_block_weights", "integral_gain", "integral_sections" [[b0, b1, b2, a1, a2], ...],
// "derivative_gain", "derivative_sections", "derivative_filter" {"pole", "gain"},
// "latency_samples", "torque_rate_limit_N_m_s", "tau_max_N_m", "lookahead_m"} (an operator's
// fields only; in float, the float values).
nlohmann::json implementation_json(const ControllerImplementation& implementation);

// The C99 header (no allocation, no library but <math.h>): the tables, the state and static
// inline functions fopid_reset, fopid_step (the paper's law), fopid_offset_point_step (the offset
// point; FOPID_OFFSET_POINT says which law the gains were tuned for), fopid_wrap_angle.
// `notes` are added to the header's comment, one line each.
std::string controller_c_header(const ControllerImplementation& implementation,
                                const std::vector<std::string>& notes = {});

// `note` as the text of a C99 `//` comment: verbatim (so a "*/" in a path stays as it is, which a
// /* */ comment could not hold), except what would end the line or join the next one to it: a
// control character, and a backslash (or the trigraph ??/) at the end, written as \xNN.
std::string c_line_comment_text(const std::string& note);

}  // namespace fopid
