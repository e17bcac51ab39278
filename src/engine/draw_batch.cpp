#include "engine/draw_batch.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "engine/batch_kind.hpp"
#include "engine/simulation_batch.hpp"

namespace fopid {

namespace {

// The description: kind, the seed's two 32-bit halves (a double holds 53 bits exactly, a seed
// has 64), stream, first draw, draw count, then 5 numbers a candidate.
constexpr std::size_t kHeaderNumbers = 6;
constexpr double kTwoTo32 = 4294967296.0;
constexpr double kTwoTo53 = 9007199254740992.0;

// A whole number in [0, limit), or std::invalid_argument naming `what`.
std::uint64_t whole(double value, double limit, const char* what) {
  if (!(value >= 0.0 && value < limit) || std::floor(value) != value) {
    throw std::invalid_argument(std::string("DrawBatch: ") + what + " is no whole number in range");
  }
  return static_cast<std::uint64_t>(value);
}

}  // namespace

DrawBatch::DrawBatch(const std::vector<CompiledScenario>& scenarios, const SimOptions& options,
                     std::vector<Gains> gains, const DrawSet& draws, std::shared_ptr<const DrawSet> keep)
    : scenarios_(scenarios),
      options_(options),
      gains_(std::move(gains)),
      draws_(draws),
      keep_(std::move(keep)),
      run_count_(gains_.size() * draws.draws()),
      groups_((run_count_ + kSimulationLanes - 1) / kSimulationLanes),
      runs_(run_count_ * scenarios_.size()) {}

DrawBatch::Slice DrawBatch::slice(std::size_t item) const {
  const std::size_t first = (item % groups_) * kSimulationLanes;
  return {item / groups_, first, std::min(kSimulationLanes, run_count_ - first)};
}

double DrawBatch::estimated_cost(std::size_t item) const {
  const Slice s = slice(item);
  return static_cast<double>(scenarios_[s.scenario].sample_count()) * static_cast<double>(s.count);
}

void DrawBatch::run(std::size_t item) {
  const Slice s = slice(item);
  const std::size_t D = draws_.draws();
  Gains lane_gains[kSimulationLanes];
  const DrawnScenario* lane_draws[kSimulationLanes];
  for (std::size_t i = 0; i < s.count; ++i) {
    lane_gains[i] = gains_[(s.first + i) / D];
    lane_draws[i] = &draws_.at((s.first + i) % D, s.scenario);
  }
  SimResult results[kSimulationLanes];
  simulate_drawn_batch(scenarios_[s.scenario], std::span<const Gains>(lane_gains, s.count),
                       std::span<const DrawnScenario* const>(lane_draws, s.count), options_,
                       std::span<SimResult>(results, s.count));
  for (std::size_t i = 0; i < s.count; ++i) {
    runs_[s.scenario * run_count_ + s.first + i] = {results[i].cost, results[i].metrics.diverged};
  }
}

std::size_t DrawBatch::result_size(std::size_t item) const { return 2 * slice(item).count; }

void DrawBatch::write_result(std::size_t item, std::span<double> out) const {
  const Slice s = slice(item);
  for (std::size_t i = 0; i < s.count; ++i) {
    const DrawRun& r = runs_[s.scenario * run_count_ + s.first + i];
    out[2 * i] = r.cost;
    out[2 * i + 1] = r.diverged ? 1.0 : 0.0;
  }
}

void DrawBatch::read_result(std::size_t item, std::span<const double> in) {
  const Slice s = slice(item);
  for (std::size_t i = 0; i < s.count; ++i) {
    runs_[s.scenario * run_count_ + s.first + i] = {in[2 * i], in[2 * i + 1] != 0.0};
  }
}

std::vector<double> DrawBatch::description() const {
  std::vector<double> numbers = {static_cast<double>(BatchKind::draws),
                                 static_cast<double>(draws_.seed() >> 32),
                                 static_cast<double>(draws_.seed() & 0xffffffffu),
                                 static_cast<double>(draws_.stream()),
                                 static_cast<double>(draws_.first()),
                                 static_cast<double>(draws_.draws())};
  numbers.reserve(kHeaderNumbers + gains_.size() * kParameterCount);
  for (const Gains& g : gains_) {
    for (double v : g.to_vector()) numbers.push_back(v);
  }
  return numbers;
}

DrawBatchKey DrawBatch::key_from_description(std::span<const double> description) {
  if (description.size() < kHeaderNumbers || description[0] != static_cast<double>(BatchKind::draws)) {
    throw std::invalid_argument("DrawBatch: the numbers are no description of a batch of draws");
  }
  DrawBatchKey key;
  key.seed = (whole(description[1], kTwoTo32, "the seed's high half") << 32) |
             whole(description[2], kTwoTo32, "the seed's low half");
  const std::uint64_t stream = whole(description[3], kTwoTo32, "the stream");
  if (stream != static_cast<std::uint64_t>(DrawStream::training) &&
      stream != static_cast<std::uint64_t>(DrawStream::validation)) {
    throw std::invalid_argument("DrawBatch: stream " + std::to_string(stream) + " is none");
  }
  key.stream = static_cast<DrawStream>(stream);
  key.first = whole(description[4], kTwoTo53, "the first draw");
  key.count = whole(description[5], kTwoTo53, "the draw count");
  if (key.count == 0) throw std::invalid_argument("DrawBatch: no draws");
  key.gains = SimulationBatch::candidates_from_description(description.subspan(kHeaderNumbers));
  return key;
}

}  // namespace fopid
