#pragma once
// The data of the figures of a robust result (issue 10, item 4), which plot_figures draws beside
// the others when the result has held-out draws:
//
//   heldout_ecdf       the empirical distribution of the held-out draw costs of every gain set
//                      of robust.validation, on one axis (cost on a log scale)
//   worst_draw_path    on the held-out draw where the robust optimum costs most, in the scenario
//                      where that draw costs it most: the path of the robust gains beside that of
//                      the nominal gains (the first --validate-gains set, else the paper's)
//   worst_draw_errors  the posture errors of the same two runs
//
// Everything is re-simulated from what the result file records (scenarios, settings, the
// uncertainty set, the draw seed and the number of held-out draws), so the costs are those of the
// file's validation bit for bit.
#include <atomic>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "fopid/outputs/result_file.hpp"
#include "fopid/tuning/validation.hpp"

namespace fopid {

struct RobustFigureData {
  std::vector<GainSetValidation> validation;  // robust.validation's gain sets, with every cost
  std::size_t robust_set = 0;    // the index of the robust optimum in `validation`
  std::size_t nominal_set = 0;   // the index of the gains drawn beside it
  std::size_t worst_draw = 0;    // the robust optimum's worst held-out draw
  std::size_t scenario = 0;      // the scenario where that draw costs it most
  SimResult robust_run, nominal_run;  // both on that draw and scenario, with traces
};

// True if `result` is robust with held-out draws: then plot_figures adds the figures above.
bool has_robust_figures(const ResultFile& result);
std::vector<std::string> robust_figure_names();

// Throws std::logic_error unless has_robust_figures(result). `threads` as resolve_thread_count.
// `stop` (may be null) is polled before each chunk of held-out draws: once set, none is returned.
std::optional<RobustFigureData> robust_figure_data(const ResultFile& result, int threads = 0,
                                                   const std::atomic<bool>* stop = nullptr);

// "cost,probability": the sorted costs and i/N, i = 1 … N (a step function's corners).
std::string ecdf_csv(const std::vector<double>& costs);

}  // namespace fopid
