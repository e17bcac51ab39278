#include "fopid/tuning/draw_set.hpp"

namespace fopid {

DrawSet::DrawSet(const std::vector<CompiledScenario>& scenarios, const UncertaintySet& set,
                 std::uint64_t seed, DrawStream stream, std::size_t first, std::size_t count)
    : first_(first), count_(count), scenarios_(scenarios.size()) {
  drawn_.reserve(count * scenarios.size());
  for (std::size_t d = 0; d < count; ++d) {
    const DrawKey key{seed, stream, first + d};
    for (const CompiledScenario& compiled : scenarios) {
      drawn_.emplace_back(compiled, draw_scenario(set, compiled.scenario(), key));
    }
  }
}

}  // namespace fopid
