#pragma once
// Figures drawn so that Ctrl-C stops them (plot, and the --plot of tune and study): a stop stops
// gnuplot and leaves no partial figure folder (OutputFolder), and the command says so.
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "stop_signal.hpp"
#include "fopid/outputs/plots.hpp"

namespace fopid::cli {

// `draw(options)` (returning the figure files written) with options.stop_flag set to the stop
// flag, a StopOnSignal living meanwhile (nested in the command's own, if it has one: a stop
// asked for before also stops these). The files, or none after "fopid_tune: interrupted; no
// figure written" on stderr.
template <typename Draw>
std::optional<std::vector<std::string>> draw_unless_interrupted(PlotOptions& options, Draw draw) {
  const StopOnSignal stop;
  options.stop_flag = &stop.flag();
  try {
    return draw(options);
  } catch (const PlotInterrupted& e) {
    std::cerr << "fopid_tune: " << e.what() << "\n";
    return std::nullopt;
  }
}

}  // namespace fopid::cli
