#include "fopid/tuning/schema_v1.hpp"

#include "fopid/tuning/optimizers/nlopt.hpp"

namespace fopid {

std::optional<StopRecord> stop_from_schema_v1(std::string_view text, std::int64_t evaluations,
                                              std::int64_t budget) {
  for (const StopReason ours : {StopReason::budget_spent, StopReason::interrupted}) {
    if (text == to_string(ours)) {
      return StopRecord{ours, stop_message_of(ours, evaluations, budget)};
    }
  }
  constexpr std::string_view failure = "failure: ";
  if (text.starts_with(failure)) {
    const SearchEnd end = nlopt_search_end(*nlopt_result_code_of("failure"),
                                           std::string(text.substr(failure.size())));
    return StopRecord{end.reason, end.message};
  }
  if (const std::optional<int> code = nlopt_result_code_of(text)) {
    const SearchEnd end = nlopt_search_end(*code, "");
    return StopRecord{end.reason, end.message};
  }
  return std::nullopt;
}

nlohmann::json details_from_schema_v1(int nlopt_result_code) {
  // NLopt has no result 0: it is what /1 wrote for the EA, which has no details.
  if (nlopt_result_code == 0) return nlohmann::json::object();
  return NloptDetails{nlopt_result_code}.to_json();
}

}  // namespace fopid
