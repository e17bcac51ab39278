#include "fopid/engine/draw_set.hpp"

namespace fopid {

DrawSet::DrawSet(const std::vector<CompiledScenario>& scenarios, const UncertaintySet& set,
                 std::uint64_t seed, DrawStream stream, std::size_t first, std::size_t count)
    : scenarios_(&scenarios),
      set_(set),
      seed_(seed),
      stream_(stream),
      first_(first),
      count_(count),
      made_(std::make_unique<std::once_flag[]>(count * scenarios.size())),
      drawn_(count * scenarios.size()) {}

const DrawnScenario& DrawSet::at(std::size_t d, std::size_t s) const {
  const std::size_t slot = d * scenarios_->size() + s;
  std::call_once(made_[slot], [&] {
    const CompiledScenario& compiled = (*scenarios_)[s];
    drawn_[slot].emplace(compiled, draw_scenario(set_, compiled.scenario(), DrawKey{seed_, stream_, first_ + d}));
  });
  return *drawn_[slot];
}

}  // namespace fopid
