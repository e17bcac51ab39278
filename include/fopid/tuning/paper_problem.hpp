#pragma once
// The paper's tuning problem, the one home of its numbers in the library: the search box of its
// section 5 and the initial values and optimum of its Table 1. The generic tuning types
// (Problem, RunOptions, the optimisers) know nothing of the paper; TuneJob (tuning.hpp) starts
// from this problem, and the program's --gains and --initial accept its names.
#include <span>

#include "fopid/control/gains.hpp"
#include "fopid/tuning/optimizer.hpp"
#include "fopid/tuning/problem.hpp"

namespace fopid {

// Kp in [0, 20], Ki in [0, 5], Kd in [0, 10], a in [0, 1], b in [0, 1].
Bounds paper_bounds();
// Table 1's initial values (1, 1, 1, 0.7, 0.1): they diverge on every scenario but the line.
Gains paper_initial_gains();
// Table 1's optimum (5.7632, 0.005596, 3.296, 0.893, 0.394).
Gains paper_optimal_gains();
// RunOptions' defaults with the search starting from paper_initial_gains().
RunOptions paper_run_options();
// The two by name, for parse_gains: "paper" (the optimum) and "initial" (the initial values).
std::span<const NamedGains> paper_gains_names();

}  // namespace fopid
