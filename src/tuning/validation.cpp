#include "fopid/tuning/validation.hpp"

#include <algorithm>
#include <stdexcept>

namespace fopid {

namespace {

// Draws per chunk: their noise tables (3 values a sample and scenario) stay in the megabytes.
constexpr std::size_t kChunkDraws = 128;

}  // namespace

std::vector<GainSetValidation> validate_gain_sets(const TuningProblem& problem, const UncertaintySet& set,
                                                  std::uint64_t seed, std::size_t draws,
                                                  const std::vector<LabelledGains>& gain_sets) {
  if (draws == 0) throw std::logic_error("validate_gain_sets: no draws");
  std::vector<Gains> gains;
  for (const LabelledGains& g : gain_sets) gains.push_back(g.gains);
  std::vector<GainSetValidation> out(gain_sets.size());
  std::vector<std::size_t> diverged(gain_sets.size(), 0);
  for (std::size_t i = 0; i < gain_sets.size(); ++i) {
    out[i].label = gain_sets[i].label;
    out[i].gains = gain_sets[i].gains;
    out[i].costs.reserve(draws);
  }
  for (std::size_t first = 0; first < draws; first += kChunkDraws) {
    const DrawSet chunk(problem.scenarios(), set, seed, DrawStream::validation, first,
                        std::min(kChunkDraws, draws - first));
    const DrawCosts costs = problem.draw_costs(gains, chunk);
    for (std::size_t c = 0; c < gains.size(); ++c) {
      for (std::size_t d = 0; d < chunk.draws(); ++d) {
        out[c].costs.push_back(costs.cost[c * chunk.draws() + d]);
        out[c].diverged.push_back(costs.diverged[c * chunk.draws() + d]);
        diverged[c] += costs.diverged[c * chunk.draws() + d] != 0 ? 1 : 0;
      }
    }
  }
  for (std::size_t c = 0; c < out.size(); ++c) {
    out[c].summary = summarize_costs(out[c].costs);
    out[c].diverged_fraction = static_cast<double>(diverged[c]) / static_cast<double>(draws);
    out[c].worst_draw = static_cast<std::size_t>(
        std::max_element(out[c].costs.begin(), out[c].costs.end()) - out[c].costs.begin());
  }
  return out;
}

}  // namespace fopid
