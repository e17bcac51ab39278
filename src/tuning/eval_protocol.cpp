#include "fopid/tuning/eval_protocol.hpp"


#include "fopid/support/errors.hpp"
#include "fopid/support/utf8.hpp"
#include "support/json_reader.hpp"
#include "support/text.hpp"

namespace fopid {

// No box, no budget: neither is used.
EvalSession::EvalSession(const std::vector<Scenario>& scenarios, const SimOptions& options, int threads,
                         BatchEvaluator* evaluator)
    : problem_(std::make_unique<TuningProblem>(scenarios, options, Bounds{}, 0, threads, evaluator)) {}

EvalSession::EvalSession(const std::vector<Scenario>& scenarios, const SimOptions& options, int threads,
                         const RobustSettings& robust, std::uint64_t seed, BatchEvaluator* evaluator)
    : problem_(std::make_unique<TuningProblem>(scenarios, options, Bounds{}, 0, threads, robust, seed, evaluator)) {}

std::vector<CandidateCost> EvalSession::evaluate(const std::vector<Gains>& gains) const {
  const std::size_t n_scenarios = problem_->scenarios().size();
  std::vector<CandidateCost> costs(gains.size());
  if (problem_->robust()) {
    const DrawSet& draws = problem_->training_draws();
    const std::size_t D = draws.draws();
    const std::vector<DrawRun> runs = problem_->simulate_draws_all(gains, draws);
    const DrawCosts drawn = problem_->draw_costs(runs, gains.size(), D);
    const RiskMeasure& risk = problem_->robust_settings().risk;
    for (std::size_t c = 0; c < gains.size(); ++c) {
      CandidateCost& out = costs[c];
      const std::span<const double> candidate(std::span<const double>(drawn.cost).subspan(c * D, D));
      out.cost = risk.of(candidate);
      // Each scenario's share: its mean over the draws the risk measure averages.
      const std::vector<std::size_t> weighed = risk.weighed_draws(candidate);
      for (std::size_t s = 0; s < n_scenarios; ++s) {
        const DrawRun* scenario_runs = &runs[s * gains.size() * D + c * D];
        for (std::size_t d = 0; d < D; ++d) out.diverged = out.diverged || scenario_runs[d].diverged;
        double total = 0.0;  // in draw order
        for (const std::size_t d : weighed) total += scenario_runs[d].cost;
        out.scenario_costs.push_back(total / static_cast<double>(weighed.size()));
      }
    }
    return costs;
  }
  const std::vector<SimResult> results = problem_->simulate_batch_all(gains);
  for (std::size_t c = 0; c < gains.size(); ++c) {
    CandidateCost& out = costs[c];
    for (std::size_t s = 0; s < n_scenarios; ++s) {
      const SimResult& r = results[s * gains.size() + c];
      out.cost += r.cost;  // in scenario order, as TuningProblem sums
      out.diverged = out.diverged || r.metrics.diverged;
      out.scenario_costs.push_back(r.cost);
    }
  }
  return costs;
}

namespace {

// The message may quote the line's bytes (nlohmann's "last read: ..."), which need not be UTF-8:
// they are escaped, as a JSON answer must be UTF-8 text.
std::string error_line(const std::string& message) {
  return nlohmann::json({{"error", escape_invalid_utf8(message)}}).dump();
}

// nlohmann's message without its "[json.exception.parse_error.101] " prefix.
std::string parse_message(const std::exception& e) {
  std::string text = e.what();
  const auto close = text.find("] ");
  if (!text.empty() && text[0] == '[' && close != std::string::npos) text = text.substr(close + 2);
  return text;
}

}  // namespace

std::vector<std::string> EvalSession::answer(std::string_view line, std::int64_t line_number) {
  const std::string where = "line " + std::to_string(line_number);
  if (line.size() > kMaxEvalLineBytes) {
    return {error_line(where + ": longer than " + std::to_string(kMaxEvalLineBytes) + " bytes (" +
                       std::to_string(kMaxEvalLineBytes >> 20) + " MiB), the longest line eval takes (send "
                       "a large batch as several lines)")};
  }
  if (trim(std::string(line)).empty()) return {};
  nlohmann::json input;
  try {
    input = parse_json_text(line, where);
  } catch (const nlohmann::json::exception& e) {  // parse_error, or out_of_range for 1e999
    return {error_line(where + ": not valid JSON: " + parse_message(e))};
  } catch (const InputError& e) {  // a key given twice
    return {error_line(e.what())};
  }
  const bool batch = input.is_array();
  if (!batch && !input.is_object()) {
    return {error_line(where + ": expected a gains object {\"Kp\":..,\"Ki\":..,\"Kd\":..,\"a\":..,\"b\":..} "
                               "or an array of them, got " +
                       std::string(input.type_name()))};
  }
  // An empty batch is answered by an empty batch, so that a client waiting for its answer line
  // gets one.
  if (batch && input.empty()) return {"[]"};
  const std::size_t n = batch ? input.size() : 1;
  std::vector<std::string> answers(n);
  std::vector<Gains> valid;
  std::vector<std::size_t> valid_index;
  for (std::size_t i = 0; i < n; ++i) {
    const nlohmann::json& item = batch ? input[i] : input;
    const std::string item_where = batch ? where + "[" + std::to_string(i) + "]" : where;
    try {
      const Gains g = gains_from_json(item, item_where);
      check_simulation_gains(g, item_where + ":");  // the rule of `simulate --gains`: "line 7: Kp = -1: ..."
      valid.push_back(g);
      valid_index.push_back(i);
    } catch (const InputError& e) {
      answers[i] = error_line(e.what());
    }
  }
  const std::vector<CandidateCost> costs = evaluate(valid);
  evaluations_ += static_cast<std::int64_t>(valid.size());
  for (std::size_t v = 0; v < valid.size(); ++v) {
    nlohmann::ordered_json scenarios = nlohmann::ordered_json::object();
    for (std::size_t s = 0; s < problem_->scenarios().size(); ++s) {
      scenarios[problem_->scenarios()[s].scenario().id] = costs[v].scenario_costs[s];
    }
    nlohmann::ordered_json out;
    out["cost"] = costs[v].cost;
    out["diverged"] = costs[v].diverged;
    out["scenarios"] = std::move(scenarios);
    answers[valid_index[v]] = out.dump();
  }
  return answers;
}

}  // namespace fopid
