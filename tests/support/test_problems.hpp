#pragma once
// Analytic problems for the optimiser tests: a Problem that records what it evaluates, 5-D test
// functions over the paper's box, an observer that records what it is told, and the check that
// two runs are the same.
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "fopid/tuning/optimizer.hpp"
#include "fopid/tuning/paper_problem.hpp"
#include "fopid/tuning/problem.hpp"
#include "fopid/tuning/run_observer.hpp"

namespace fopid::testing_support {

using Function = std::function<double(const ParameterVector&)>;

// An analytic problem that records every batch (its size) and point it is asked to evaluate.
class RecordingProblem : public Problem {
 public:
  RecordingProblem(Bounds bounds, std::int64_t budget, Function function)
      : Problem(bounds, budget), function_(std::move(function)) {}

  std::vector<ParameterVector> points;
  std::vector<double> costs;
  std::vector<std::size_t> batch_sizes;

 protected:
  void evaluate_batch(std::span<const ParameterVector> batch, std::span<double> out) override {
    batch_sizes.push_back(batch.size());
    for (std::size_t i = 0; i < batch.size(); ++i) {
      out[i] = function_(batch[i]);
      points.push_back(batch[i]);
      costs.push_back(out[i]);
    }
  }

 private:
  Function function_;
};

// Coordinates scaled to [0, 1] across the paper's box, so every parameter counts alike.
inline ParameterVector unit(const ParameterVector& x) {
  const Bounds box = paper_bounds();
  ParameterVector z{};
  for (std::size_t j = 0; j < kParameterCount; ++j) {
    z[j] = (x[j] - box.lower[j]) / (box.upper[j] - box.lower[j]);
  }
  return z;
}

inline double squared_distance(const ParameterVector& z, const ParameterVector& centre) {
  double sum = 0.0;
  for (std::size_t j = 0; j < kParameterCount; ++j) sum += (z[j] - centre[j]) * (z[j] - centre[j]);
  return sum;
}

// Minimum 0 inside the box.
inline double shifted_sphere(const ParameterVector& x) {
  return squared_distance(unit(x), {0.29, 0.11, 0.33, 0.89, 0.39});
}

// Rosenbrock on [-2, 2]^5; minimum 0 at unit coordinates 0.75, inside the box.
inline double rosenbrock(const ParameterVector& x) {
  const ParameterVector z = unit(x);
  double sum = 0.0;
  for (std::size_t j = 0; j + 1 < kParameterCount; ++j) {
    const double y = 4 * z[j] - 2, next = 4 * z[j + 1] - 2;
    sum += 100 * (next - y * y) * (next - y * y) + (1 - y) * (1 - y);
  }
  return sum;
}

// Minimum 0 on the edges Kp = 20, Kd = 0 and b = 1 (Ki = 0.005, a = 0.89 inside). The cost rises
// linearly off each edge, so that a point 1e-16 away from an edge costs visibly more than one on
// it; with a quadratic rise the two would round to the same cost and either could win.
inline double edge_optimum(const ParameterVector& x) {
  const ParameterVector z = unit(x);
  return (1 - z[0]) + z[2] + (1 - z[4]) + (z[1] - 0.001) * (z[1] - 0.001) +
         (z[3] - 0.89) * (z[3] - 0.89);
}

// Starting from the paper's initial point, as the tool's runs do.
inline RunOptions options_with(std::int64_t budget, std::uint64_t seed) {
  RunOptions options = paper_run_options();
  options.budget = budget;
  options.seed = seed;
  return options;
}

// An observer that stops the run once `stop_when` is true of the progress after a batch, and
// records what it is told.
class StoppingObserver : public RunObserver {
 public:
  explicit StoppingObserver(std::function<bool(const Progress&)> stop_when = nullptr)
      : stop_when_(std::move(stop_when)) {}

  void run_started(const RunStart& start) override { starts.push_back(std::string(start.optimizer)); }
  void batch_evaluated(const Progress& progress) override {
    batches.push_back(progress);
    if (stop_when_ && stop_when_(progress)) stop_ = true;
  }
  void generation_finished(const GenerationReport& report) override {
    generations.push_back(report.generations.back());
    with_state.push_back(report.state != nullptr);
  }
  void run_finished(const RunResult& result) override { finished.push_back(result.optimizer); }
  bool stop_requested() override { return stop_; }

  std::vector<std::string> starts;
  std::vector<Progress> batches;
  std::vector<GenerationStats> generations;
  std::vector<bool> with_state;
  std::vector<std::string> finished;

 private:
  std::function<bool(const Progress&)> stop_when_;
  bool stop_ = false;
};

// Two runs that are the same bit for bit: best point and cost, evaluations, every improvement.
inline void expect_same_run(const RunResult& a, const RunResult& b) {
  EXPECT_EQ(a.best_point, b.best_point);
  EXPECT_EQ(a.best_cost, b.best_cost);
  EXPECT_EQ(a.evaluations, b.evaluations);
  ASSERT_EQ(a.history.size(), b.history.size());
  for (std::size_t i = 0; i < a.history.size(); ++i) {
    EXPECT_EQ(a.history[i].evaluation, b.history[i].evaluation);
    EXPECT_EQ(a.history[i].best_cost, b.history[i].best_cost);
    EXPECT_EQ(a.history[i].point, b.history[i].point);
  }
}

}  // namespace fopid::testing_support
