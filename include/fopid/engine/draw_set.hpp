#pragma once
// Draws first … first + count − 1 of one stream of an uncertainty set, prepared for every
// scenario of a problem (sim/drawn_scenario.hpp): the training draws that score every candidate
// of a run (made once, shared by all), or a chunk of the held-out validation draws.
//
// Each (draw, scenario) is made when it is first asked for (at()), once, by whichever thread asks
// first, and then shared: so a batch's items make their draws on the threads and ranks that run
// them, in parallel, and a rank makes only the draws its items use (making the five scenarios of
// one draw of the default set costs about 0.55 ms: bench/README.md). A draw is a pure function of
// its key, so when and where it is made changes no bit.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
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
  std::uint64_t seed() const { return seed_; }
  DrawStream stream() const { return stream_; }
  // Whether this set holds exactly draws first … first + count − 1 of `stream` under `seed`.
  bool holds(std::uint64_t seed, DrawStream stream, std::size_t first, std::size_t count) const {
    return seed == seed_ && stream == stream_ && first == first_ && count == count_;
  }
  // Draw first + d of scenario s, d < draws(), s < the scenario count (made now if it was not
  // yet). Any number of threads may call it at once.
  const DrawnScenario& at(std::size_t d, std::size_t s) const;

 private:
  const std::vector<CompiledScenario>* scenarios_;
  UncertaintySet set_;
  std::uint64_t seed_;
  DrawStream stream_;
  std::size_t first_, count_;
  // Slot d · scenarios + s, made under its flag.
  std::unique_ptr<std::once_flag[]> made_;
  mutable std::vector<std::optional<DrawnScenario>> drawn_;
};

// One candidate's run on one draw of one scenario: all that the robust objective, the validation
// and `eval` use of it, and two numbers to carry between ranks.
struct DrawRun {
  double cost = 0.0;
  bool diverged = false;
};

}  // namespace fopid
