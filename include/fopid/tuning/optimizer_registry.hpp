#pragma once
// The optimisers by name: the one place that knows them all (each optimiser depends only on the
// interface in optimizer.hpp).
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "fopid/tuning/optimizer.hpp"

namespace fopid {

// Every name of optimizer_names(). Throws InputError prefixed by `where` (what named it),
// naming the valid names: "optimizer = "foo": unknown optimiser (expected one of: ea, ...)".
std::unique_ptr<Optimizer> make_optimizer(std::string_view name,
                                          const std::string& where = "optimizer");
// The optimisers of a list, in its order: for each name in turn, make_optimizer's error if it is
// unknown, or InputError "<where>: "ea" is given twice (its second run, on the same seed, would
// repeat the first)" if an earlier entry has it. For the lists of tune and study jobs.
std::vector<std::unique_ptr<Optimizer>> make_optimizers(const std::vector<std::string>& names,
                                                        const std::string& where);
// Every optimiser: our "ea"; NLopt's "crs2", "isres", "esch" (global) and "neldermead", "sbplx"
// (local); pagmo's "cmaes", "xnes", "pso", "sade", "de1220", "gaco", "nsga2"; and "random".
const std::vector<std::string>& optimizer_names();
// The four the tool had first, "ea", "crs2", "isres", "esch": what the program's
// `--optimizer all` runs (the committed results use it); `--optimizer every` runs them all.
const std::vector<std::string>& classic_optimizer_names();

}  // namespace fopid
