#pragma once
// A batch of candidates on a list of scenarios as work items, for any loop kind of
// sim/lane_loop.hpp (RobotLoop: TuningProblem's nominal batches; PlantLoop: PlantTuningProblem's
// nominal, training-draw and validation batches). Every (group of up to kSimulationLanes
// candidates, scenario) pair is one item, which runs Loop::run on its lanes and writes its
// candidates' results by index. A worker rebuilds the same batch from its description: the
// batch's kind (engine/batch_kind.hpp, which says the problem's scenario list), any numbers the
// kind needs (`header`), then Loop::kCandidateNumbers numbers a candidate; an item's results
// travel as Loop::kResultNumbers numbers a candidate, never a trace.
#include <algorithm>
#include <cstddef>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/batch_kind.hpp"
#include "fopid/engine/work_batch.hpp"
#include "fopid/sim/lane_loop.hpp"

namespace fopid {

template <typename Loop>
class LaneBatch final : public WorkBatch {
 public:
  using Scenario = typename Loop::Scenario;
  using Candidate = typename Loop::Candidate;
  using Result = typename Loop::Result;

  // Not owned: `scenarios` and `options` outlive the batch, unless `keep` holds the scenarios (a
  // list made for this batch, e.g. on another process). `header`: the numbers after the kind in
  // the description.
  LaneBatch(BatchKind kind, std::vector<double> header, const std::vector<Scenario>& scenarios,
            const typename Loop::Options& options, std::vector<Candidate> candidates,
            std::shared_ptr<const std::vector<Scenario>> keep = nullptr)
      : kind_(kind),
        header_(std::move(header)),
        scenarios_(scenarios),
        options_(options),
        candidates_(std::move(candidates)),
        keep_(std::move(keep)),
        groups_((candidates_.size() + kSimulationLanes - 1) / kSimulationLanes),
        results_(candidates_.size() * scenarios_.size()) {}

  std::size_t item_count() const override { return groups_ * scenarios_.size(); }
  double estimated_cost(std::size_t item) const override {
    const Slice s = slice(item);
    return static_cast<double>(Loop::samples(scenarios_[s.scenario])) * static_cast<double>(s.count);
  }
  void run(std::size_t item) override {
    const Slice s = slice(item);
    Loop::run(scenarios_[s.scenario], std::span<const Candidate>(candidates_).subspan(s.first, s.count), options_,
              std::span<Result>(results_).subspan(s.scenario * candidates_.size() + s.first, s.count));
  }
  std::size_t result_size(std::size_t item) const override { return slice(item).count * Loop::kResultNumbers; }
  void write_result(std::size_t item, std::span<double> out) const override {
    const Slice s = slice(item);
    for (std::size_t c = 0; c < s.count; ++c) {
      Loop::write_result(results_[s.scenario * candidates_.size() + s.first + c],
                         out.subspan(c * Loop::kResultNumbers, Loop::kResultNumbers));
    }
  }
  void read_result(std::size_t item, std::span<const double> in) override {
    const Slice s = slice(item);
    for (std::size_t c = 0; c < s.count; ++c) {
      results_[s.scenario * candidates_.size() + s.first + c] =
          Loop::read_result(in.subspan(c * Loop::kResultNumbers, Loop::kResultNumbers));
    }
  }
  std::vector<double> description() const override {
    std::vector<double> numbers = {static_cast<double>(kind_)};
    numbers.insert(numbers.end(), header_.begin(), header_.end());
    numbers.resize(1 + header_.size() + candidates_.size() * Loop::kCandidateNumbers);
    for (std::size_t c = 0; c < candidates_.size(); ++c) {
      Loop::write_candidate(candidates_[c], std::span<double>(numbers).subspan(
                                                1 + header_.size() + c * Loop::kCandidateNumbers, Loop::kCandidateNumbers));
    }
    return numbers;
  }

  // The candidates of a description's numbers after its kind and header. Throws
  // std::invalid_argument if they are no whole number of candidates.
  static std::vector<Candidate> candidates_from_description(std::span<const double> numbers) {
    if (numbers.size() % Loop::kCandidateNumbers != 0) {
      throw std::invalid_argument("LaneBatch: " + std::to_string(numbers.size()) +
                                  " numbers are no whole number of candidates");
    }
    std::vector<Candidate> candidates;
    for (std::size_t i = 0; i < numbers.size(); i += Loop::kCandidateNumbers) {
      candidates.push_back(Loop::read_candidate(numbers.subspan(i, Loop::kCandidateNumbers)));
    }
    return candidates;
  }

  // results()[s · candidates + c] for scenario s and candidate c.
  std::vector<Result>& results() { return results_; }

 private:
  struct Slice {
    std::size_t scenario, first, count;
  };
  Slice slice(std::size_t item) const {
    const std::size_t first = (item % groups_) * kSimulationLanes;
    return {item / groups_, first, std::min(kSimulationLanes, candidates_.size() - first)};
  }

  BatchKind kind_;
  std::vector<double> header_;
  const std::vector<Scenario>& scenarios_;
  const typename Loop::Options& options_;
  std::vector<Candidate> candidates_;
  std::shared_ptr<const std::vector<Scenario>> keep_;
  std::size_t groups_;
  std::vector<Result> results_;
};

}  // namespace fopid
