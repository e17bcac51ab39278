#pragma once
// Draws first … first + count − 1 of one stream of an uncertainty set, prepared for every
// scenario of a problem (sim/drawn_scenario.hpp): the training draws that score every candidate
// of a run (made once, shared by all), or a chunk of the held-out validation draws.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "fopid/model/draw.hpp"
#include "fopid/model/uncertainty.hpp"
#include "fopid/sim/drawn_scenario.hpp"
#include "fopid/sim/simulate.hpp"

namespace fopid {

class DrawSet {
 public:
  // `scenarios` must outlive the set. Pure: the same arguments give the same draws bit for bit.
  DrawSet(const std::vector<CompiledScenario>& scenarios, const UncertaintySet& set, std::uint64_t seed,
          DrawStream stream, std::size_t first, std::size_t count);

  std::size_t draws() const { return count_; }
  std::size_t first() const { return first_; }
  // Draw first + d of scenario s.
  const DrawnScenario& at(std::size_t d, std::size_t s) const { return drawn_[d * scenarios_ + s]; }

 private:
  std::size_t first_, count_, scenarios_;
  std::vector<DrawnScenario> drawn_;  // d · scenarios + s
};

}  // namespace fopid
