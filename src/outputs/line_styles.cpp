#include "outputs/line_styles.hpp"

#include <iterator>

namespace fopid {

namespace {

const char* const kColours[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9",
                                "#F0E442", "#000000", "#332288", "#117733", "#882255", "#999933",
                                "#AA4499", "#661100", "#888888", "#44AA99"};
// Dash and gap lengths (gnuplot's custom dash type): each pattern differs from every other in
// its lengths or in the number of its dashes.
const char* const kDashes[] = {"1",          "(8,4)",      "(2,3)",       "(8,3,2,3)", "(14,5)",      "(4,4)",
                               "(14,4,2,4)", "(8,3,2,3,2,3)", "(1,2)",    "(20,6)",    "(6,2)",       "(12,3,4,3)",
                               "(3,6)",      "(10,2,2,2)", "(16,4,2,4,2,4)", "(5,2,1,2)"};
static_assert(std::size(kColours) == kLineStyleCount && std::size(kDashes) == kLineStyleCount);

}  // namespace

const char* line_colour(std::size_t i) { return kColours[i % kLineStyleCount]; }

std::string line_dash(std::size_t i) { return kDashes[i % kLineStyleCount]; }

std::string line_style(std::size_t i) {
  return std::string("lc rgb '") + line_colour(i) + "' dt " + line_dash(i);
}

}  // namespace fopid
