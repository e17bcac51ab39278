#pragma once
// loop_margins with a choice the public function does not offer (internal to analysis/).
#include "fopid/analysis/loop_margins.hpp"

namespace fopid {

// loop_margins(loop, settings), except that with `plant_peaks` false a plant loop's Mt and
// max |C S| are not searched for (left 0): their golden-section searches over every ripple of |T|
// and |C S| are most of the work on a loop with dead time, and a tuning constraint reads Ms, the
// margins and the Nyquist count alone, which are the same bits either way.
LoopMargins loop_margins_of(const OpenLoop& loop, const LoopAnalysisSettings& settings, bool plant_peaks);

}  // namespace fopid
