#pragma once
// Gains with the controller they belong to, as `--gains` takes them (issue 20, item 1): a name
// (paper, initial), a list of values, or a file that records the gains and, depending on its
// kind, the controller spec (sim/controller_spec.hpp) and the scenarios they were run on:
//
//   result file of tune (any schema)   table1.optimal; its spec (result_spec) and scenarios
//   metrics file of simulate           gains; its settings and scenarios as the spec (no robust)
//   gains file of export (tune --export, fopid_tune export)
//                                      the gains; "controller_spec"; no scenarios
//   gains file of an older export      the gains; "tuned.controller" and "tuned.criterion" over
//                                      the defaults (what the file meant then: gl, no limit, ...);
//                                      no T0, robot or run length
//   plain gains object                 the gains alone: no spec
// A file's settings that predate a field mean what they meant then (result_file.hpp).
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "fopid/control/gains.hpp"
#include "fopid/model/scenario.hpp"
#include "fopid/outputs/result_file.hpp"
#include "fopid/sim/controller_spec.hpp"

namespace fopid {

struct RecordedController {
  Gains gains;
  std::string source;                              // the file; empty for a name or a list
  std::optional<ControllerSpec> spec;              // none: the text names gains alone
  std::optional<std::vector<Scenario>> scenarios;  // a result's or metrics file's, as run
  nlohmann::json tuned;                            // where the gains come from (result_export.hpp): a
                                                   // result's, an export's "tuned"; null if unknown
  std::optional<Bounds> bounds;                    // a result's search box; none for other sources
};

// `text` as parse_gains (control/gains.hpp) takes it; `where` names it in messages. Throws
// InputError (a bad name, list or file, a bad field of a recorded spec).
RecordedController read_recorded_controller(const std::string& text, const std::string& where,
                                            std::span<const NamedGains> named = {});

// The optimum of a result with everything it records (`source` is result.source).
RecordedController recorded_controller_of(const ResultFile& result);

// The search box of gains as --gains names them, for the verdict's box check: a result file's
// (its `bounds`), the paper's for `paper`; none for other gains (no search stopped at a bound).
std::optional<Bounds> tuned_box(const std::string& gains_text, const RecordedController& recorded);

}  // namespace fopid
