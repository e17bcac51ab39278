#pragma once
// The figures of an optimiser study (study_statistics.hpp defines what they show), drawn with
// gnuplot as plots.hpp draws a result's: CSV data and one script, so that a figure can be
// restyled by hand and redrawn with `cd DIR && gnuplot study.gp`.
//
//   study_ecdf      share of (runs x the 51 ECDF targets) reached against evaluations, one step
//                   line per optimiser, logarithmic evaluation axis (COCO's runtime ECDF)
//   study_regret    median regret (best cost so far - best_known) against evaluations with its
//                   interquartile band, log-log; a regret <= 0 (a run at the best known cost)
//                   lies below a logarithmic axis and is not drawn
// In both, each of up to 16 optimisers (or variants) has a colour and a dash pattern of its own;
// the PNGs are drawn by pngcairo, which draws the dashes.
//   study_win_rate  heat map of W(row, column), the share of seed pairs in which the row's final
//                   cost beats the column's (ties count half), each cell labelled
//
// Data (in DIR/data/, numbers in their shortest exact form, "NaN" where there is no value):
//   study_ecdf.csv      evaluations,<optimiser>,...        (one column per optimiser)
//   study_regret.csv    evaluations,<optimiser>_q1,<optimiser>_median,<optimiser>_q3,...
//   study_win_rate.csv  ,<optimiser>,...  then one line <optimiser>,W,... per row
#include <string>
#include <utility>
#include <vector>

#include "fopid/outputs/plots.hpp"
#include "fopid/tuning/study_statistics.hpp"

namespace fopid {

// The figures' base names: study_ecdf, study_regret, study_win_rate.
std::vector<std::string> study_figure_names();

// The data files as (path inside the folder, content), in the order above.
std::vector<std::pair<std::string, std::string>> study_figure_data(const StudyStatistics& statistics);

// The gnuplot script (study.gp) that draws every figure in each format of `options`.
std::string study_figure_script(const StudyStatistics& statistics, const PlotOptions& options);

// Writes data/*.csv and study.gp, runs gnuplot and checks that every figure was made, all through
// an OutputFolder (support/output_folder.hpp, manifest kind "study_plot", so a study's figures
// can share a folder with `plot`'s): only a complete set is moved into `out_dir`. Returns the
// figure files (e.g. "study_ecdf.png"). Throws InputError, with nothing written, for no format,
// a missing gnuplot, an unwritable folder and a gnuplot that fails ("PlotOptions::gnuplot = PROGRAM: failed
// with status 1 on study.gp: ..."); PlotInterrupted if options.stop_flag is set.
std::vector<std::string> plot_study(const StudyStatistics& statistics, const std::string& out_dir,
                                    const PlotOptions& options = {});

}  // namespace fopid
