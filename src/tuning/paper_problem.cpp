#include "fopid/tuning/paper_problem.hpp"

#include <array>

namespace fopid {

Bounds paper_bounds() { return {{0, 0, 0, 0, 0}, {20, 5, 10, 1, 1}}; }

Gains paper_initial_gains() { return {1.0, 1.0, 1.0, 0.7, 0.1}; }

Gains paper_optimal_gains() { return {5.7632, 0.005596, 3.296, 0.893, 0.394}; }

RunOptions paper_run_options() {
  RunOptions options;
  options.initial = paper_initial_gains().to_vector();
  return options;
}

std::span<const NamedGains> paper_gains_names() {
  static const std::array<NamedGains, 2> names = {{{"paper", paper_optimal_gains()},
                                                    {"initial", paper_initial_gains()}}};
  return names;
}

}  // namespace fopid
