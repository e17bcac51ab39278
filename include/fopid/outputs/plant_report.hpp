#pragma once
// The report of a plant tuning (`fopid_tune report RESULT.json` on a result of `tune --plant`;
// docs/plants.md, "report"): a Markdown section with the plant, the controller's gains in their
// box, the loop's margins (continuous and discrete), every task's metrics and the warnings, and
// the same warnings for the terminal. The loop is re-simulated and re-analysed from what the file
// records (plant_record.hpp), so the numbers are those `simulate --plant` and `analyze --plant`
// print for the same gains.
//
// The warnings say what the gains cannot do, where a user about to deploy them would want to know:
//   - a gain at (within 1 % of the box's width from) a bound of the box searched: the optimum may
//     lie outside it;
//   - the --max-sensitivity constraint the tuning asked for not met;
//   - the closed loop not stable, or its stability not decided (analysis/plant_loop.hpp);
//   - Ms above kWarnedSensitivity (2: the upper end of the 1.2–2 Åström and Hägglund give for a
//     robust loop), a phase margin below kWarnedPhaseMarginDeg (30°);
//   - a set-point overshoot above kWarnedOvershootPercent (25 %);
//   - a task that diverged or did not settle within 2 % by the end of its horizon;
//   - the actuator at a limit (the plant's largest |u| equal to it): the loop saturates.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fopid/outputs/plant_record.hpp"
#include "fopid/outputs/report.hpp"

namespace fopid {

inline constexpr double kWarnedSensitivity = 2.0;
inline constexpr double kWarnedPhaseMarginDeg = 30.0;
inline constexpr double kWarnedOvershootPercent = 25.0;

struct PlantReport {
  std::string markdown;               // the section, "# Plant tuning: `FILE`" first
  std::vector<std::string> warnings;  // one sentence each, "Warning: " not included
};

// Whether `j` is a result of `tune --plant`.
bool is_plant_tune_json(const nlohmann::json& j);

// The section of the result `j` read from `path`; with options.figures_dir, the figures of `plot`
// (<figures>/<stem>/<task>_response.png, bode.png, nyquist.png) linked, each required. Throws
// InputError naming the file and the field for a file that is not a result of tune --plant.
PlantReport plant_tune_report(const nlohmann::json& j, const std::string& path, const ReportOptions& options);

}  // namespace fopid
