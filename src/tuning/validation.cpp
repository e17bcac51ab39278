#include "fopid/tuning/validation.hpp"

#include <algorithm>
#include <stdexcept>

namespace fopid {

std::vector<GainSetValidation> validate_gain_sets(const TuningProblem& problem, std::uint64_t seed,
                                                  std::size_t draws,
                                                  const std::vector<LabelledGains>& gain_sets,
                                                  const ValidationProgress& progress) {
  if (draws == 0) throw std::logic_error("validate_gain_sets: no draws");
  if (problem.uncertainty() == nullptr) throw std::logic_error("validate_gain_sets: no uncertainty set");
  const UncertaintySet& set = *problem.uncertainty();
  std::vector<Gains> gains;
  for (const LabelledGains& g : gain_sets) gains.push_back(g.gains);
  std::vector<GainSetValidation> out(gain_sets.size());
  std::vector<std::size_t> diverged(gain_sets.size(), 0);
  for (std::size_t i = 0; i < gain_sets.size(); ++i) {
    out[i].label = gain_sets[i].label;
    out[i].gains = gain_sets[i].gains;
    out[i].costs.reserve(draws);
  }
  std::size_t done = 0;
  for (; done < draws; done += kValidationChunkDraws) {
    if (progress && !progress(done, draws)) break;
    const DrawSet chunk(problem.scenarios(), set, seed, DrawStream::validation, done,
                        std::min(kValidationChunkDraws, draws - done));
    const DrawCosts costs = problem.draw_costs(gains, chunk);
    for (std::size_t c = 0; c < gains.size(); ++c) {
      for (std::size_t d = 0; d < chunk.draws(); ++d) {
        out[c].costs.push_back(costs.cost[c * chunk.draws() + d]);
        out[c].diverged.push_back(costs.diverged[c * chunk.draws() + d]);
        diverged[c] += costs.diverged[c * chunk.draws() + d] != 0 ? 1 : 0;
      }
    }
  }
  done = std::min(done, draws);
  if (done == draws && progress) progress(done, draws);
  if (done == 0) return out;  // stopped before the first chunk: nothing scored
  for (std::size_t c = 0; c < out.size(); ++c) {
    out[c].summary = summarize_costs(out[c].costs);
    out[c].diverged_fraction = static_cast<double>(diverged[c]) / static_cast<double>(done);
    out[c].worst_draw = static_cast<std::size_t>(
        std::max_element(out[c].costs.begin(), out[c].costs.end()) - out[c].costs.begin());
  }
  return out;
}

}  // namespace fopid
