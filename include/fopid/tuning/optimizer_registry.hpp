#pragma once
// The optimisers by name: the one place that knows them all (each optimiser depends only on the
// interface in optimizer.hpp).
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "fopid/tuning/optimizer.hpp"

namespace fopid {

// "ea", "crs2", "isres", "esch". Throws InputError prefixed by `where` (what named it),
// naming the valid names: "optimizer = "pso": unknown optimiser (expected one of: ea, ...)".
std::unique_ptr<Optimizer> make_optimizer(std::string_view name,
                                          const std::string& where = "optimizer");
const std::vector<std::string>& optimizer_names();

}  // namespace fopid
