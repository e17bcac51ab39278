#pragma once
// The line styles of figures that draw one line per optimiser (internal to outputs/): a result's
// convergence figure (one line per run) and a study's ECDF and regret figures (one per optimiser
// or variant). Each of the first kLineStyleCount lines has a colour and a dash pattern no other
// line has, so that up to 16 lines are told apart by colour alone (the libgd PNG terminal draws
// no dashes) and by dash alone (SVG, pngcairo; a grey-scale print). After 16 the styles repeat.
#include <cstddef>
#include <string>

namespace fopid {

inline constexpr std::size_t kLineStyleCount = 16;

// "#RRGGBB" of line i: Okabe and Ito's eight colour-blind-safe colours, then eight of Paul Tol's.
const char* line_colour(std::size_t i);
// gnuplot's dash type of line i: "1" (solid) for the first, then a dash pattern "(8,4)", ...
std::string line_dash(std::size_t i);
// "lc rgb '#RRGGBB' dt <dash>" of line i, for a plot clause.
std::string line_style(std::size_t i);

}  // namespace fopid
