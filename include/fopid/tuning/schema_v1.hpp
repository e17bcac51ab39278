#pragma once
// What result and checkpoint files of schema /1 ("fopid-tune/result/1",
// "fopid-tune/checkpoint/1") wrote differently from /2, so that both readers still take them:
// the stop reason was a free string, and every run had NLopt's raw "nlopt_result_code".
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "fopid/tuning/run_result.hpp"

namespace fopid {

struct StopRecord {
  StopReason reason = StopReason::budget_spent;
  std::string message;
};

// A /1 stop reason: "budget", "interrupted", or NLopt's name of how it ended ("xtol_reached",
// "roundoff_limited", "failure: <NLopt's message>", ...), with the message /2 writes for it
// (the run made `evaluations` of `budget`). nullopt for any other text.
std::optional<StopRecord> stop_from_schema_v1(std::string_view text, std::int64_t evaluations,
                                              std::int64_t budget);

// RunResult::details for a /1 run's "nlopt_result_code": NloptDetails for an NLopt run's code,
// an empty object for the EA's 0.
nlohmann::json details_from_schema_v1(int nlopt_result_code);

}  // namespace fopid
