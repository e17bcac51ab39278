#pragma once
// The Nyquist count from a boundary sweep already made (internal: loop_margins shares its sweep).
#include "analysis/loop_path.hpp"
#include "fopid/analysis/nyquist.hpp"

namespace fopid {

NyquistResult nyquist_from_sweep(const OpenLoop& loop, const LoopAnalysisSettings& settings,
                                 const loop_path::Path& sweep);

}  // namespace fopid
