#pragma once
// Running a gnuplot script in a folder (internal to outputs/), with the contract of plots.hpp:
// a failing gnuplot is an InputError quoting it, a stop request ends it.
#include <string>
#include <vector>

#include "fopid/outputs/plots.hpp"

namespace fopid {

// Runs `options.gnuplot script` with `dir` as its working folder (stdin /dev/null, stdout and
// stderr into dir/gnuplot.log), then checks that each of `expected_files` (names inside `dir`)
// exists and is not empty. Throws InputError "PlotOptions::gnuplot = PROGRAM: failed with status N on
// SCRIPT: <gnuplot's first error line>; no figure was written" if it fails or draws nothing,
// std::runtime_error if it cannot be started, and PlotInterrupted (after ending gnuplot) once
// options.stop_flag is set.
// Text as a gnuplot double-quoted string: backslash and double quote escaped, a line break as \n.
std::string gnuplot_quoted(const std::string& text);

// The terminal line of the robot's and the plants' loop figures: PNG with libgd (no
// anti-aliasing, but files a fifth of pngcairo's, which matters for the figures committed under
// results/), enhanced text, or SVG; `width` by `height` pixels on white.
std::string gnuplot_terminal(const std::string& format, int width, int height);

void run_gnuplot_script(const PlotOptions& options, const std::string& dir, const std::string& script,
                        const std::vector<std::string>& expected_files);

}  // namespace fopid
