#include "fopid/tuning/eval_protocol.hpp"

#include <algorithm>
#include <span>

#include "fopid/engine/batch_evaluator.hpp"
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

namespace {

// One input line of either session: candidates are parsed by `parse` (item, where; throws
// InputError for a bad one, answered as an error line), and the valid ones answered together by
// `evaluate` (one JSON text each, in order). `expected` names a candidate's fields for the message
// of a line that is neither an object nor an array.
template <typename Candidate, typename Parse, typename Evaluate>
std::vector<std::string> answer_line(std::string_view line, std::int64_t line_number, const std::string& expected,
                                     Parse parse, Evaluate evaluate, std::int64_t& evaluations) {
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
    return {error_line(where + ": expected a gains object " + expected + " or an array of them, got " +
                       std::string(input.type_name()))};
  }
  // An empty batch is answered by an empty batch, so that a client waiting for its answer line
  // gets one.
  if (batch && input.empty()) return {"[]"};
  const std::size_t n = batch ? input.size() : 1;
  std::vector<std::string> answers(n);
  std::vector<Candidate> valid;
  std::vector<std::size_t> valid_index;
  for (std::size_t i = 0; i < n; ++i) {
    const nlohmann::json& item = batch ? input[i] : input;
    const std::string item_where = batch ? where + "[" + std::to_string(i) + "]" : where;
    try {
      valid.push_back(parse(item, item_where));
      valid_index.push_back(i);
    } catch (const InputError& e) {
      answers[i] = error_line(e.what());
    }
  }
  const std::vector<std::string> costs = evaluate(valid);
  evaluations += static_cast<std::int64_t>(valid.size());
  for (std::size_t v = 0; v < valid.size(); ++v) answers[valid_index[v]] = costs[v];
  return answers;
}

}  // namespace

std::vector<std::string> EvalSession::answer(std::string_view line, std::int64_t line_number) {
  const auto parse = [](const nlohmann::json& item, const std::string& where) {
    const Gains g = gains_from_json(item, where);
    check_simulation_gains(g, where + ":");  // the rule of `simulate --gains`: "line 7: Kp = -1: ..."
    return g;
  };
  const auto evaluate = [this](const std::vector<Gains>& valid) {
    const std::vector<CandidateCost> costs = this->evaluate(valid);
    std::vector<std::string> out;
    for (const CandidateCost& cost : costs) {
      nlohmann::ordered_json scenarios = nlohmann::ordered_json::object();
      for (std::size_t s = 0; s < problem_->scenarios().size(); ++s) {
        scenarios[problem_->scenarios()[s].scenario().id] = cost.scenario_costs[s];
      }
      nlohmann::ordered_json answer;
      answer["cost"] = cost.cost;
      answer["diverged"] = cost.diverged;
      answer["scenarios"] = std::move(scenarios);
      out.push_back(answer.dump());
    }
    return out;
  };
  return answer_line<Gains>(line, line_number, "{\"Kp\":..,\"Ki\":..,\"Kd\":..,\"a\":..,\"b\":..}", parse, evaluate,
                            evaluations_);
}

PlantEvalSession::PlantEvalSession(const std::vector<SisoScenario>& scenarios, const SisoOptions& options, int threads,
                                   BatchEvaluator* evaluator)
    : controller_(options.controller) {
  options.validate();
  const int resolved = resolve_thread_count(threads, "PlantEvalSession::threads");
  if (scenarios.empty()) throw InputError("PlantEvalSession::scenarios: must not be empty");
  for (const SisoScenario& s : scenarios) tasks_.push_back(s.task);
  problem_ = std::make_unique<PlantTuningProblem>(scenarios, options, Bounds{}, 0, resolved, PlantConstraints{},
                                                  std::nullopt, evaluator);
}

std::vector<CandidateCost> PlantEvalSession::evaluate(const std::vector<ParameterVector>& gains) const {
  const std::vector<SisoResult> results = problem_->nominal_results(gains);
  std::vector<CandidateCost> costs(gains.size());
  for (std::size_t c = 0; c < gains.size(); ++c) {
    CandidateCost& out = costs[c];
    for (std::size_t t = 0; t < tasks_.size(); ++t) {
      const SisoResult& r = results[t * gains.size() + c];
      out.cost += r.cost;  // in task order from 0, as tune --plant and simulate --plant sum
      out.diverged = out.diverged || r.metrics.diverged;
      out.scenario_costs.push_back(r.cost);
    }
  }
  return costs;
}

std::vector<std::string> PlantEvalSession::answer(std::string_view line, std::int64_t line_number) {
  const SisoControllerSpec spec = controller_;
  const auto& names = siso_parameter_names(spec.form);
  const auto parse = [&](const nlohmann::json& item, const std::string& where) {
    const ObjectReader reader(item, where, "");
    SisoController controller{spec, {}};
    for (std::size_t i = 0; i < names.size(); ++i) controller.gains[i] = reader.number(std::string(names[i]), NumberRule::any());
    reader.finish();
    controller.validate(where + ":");
    return controller.gains;
  };
  const auto evaluate = [this](const std::vector<ParameterVector>& valid) {
    std::vector<std::string> out;
    for (const CandidateCost& cost : this->evaluate(valid)) {
      nlohmann::ordered_json tasks = nlohmann::ordered_json::object();
      for (std::size_t t = 0; t < tasks_.size(); ++t) tasks[std::string(to_string(tasks_[t]))] = cost.scenario_costs[t];
      nlohmann::ordered_json answer;
      answer["cost"] = cost.cost;
      answer["diverged"] = cost.diverged;
      answer["tasks"] = std::move(tasks);
      out.push_back(answer.dump());
    }
    return out;
  };
  std::string expected = "{";
  for (std::size_t i = 0; i < names.size(); ++i) expected += (i ? ",\"" : "\"") + std::string(names[i]) + "\":..";
  return answer_line<ParameterVector>(line, line_number, expected + "}", parse, evaluate, evaluations_);
}

}  // namespace fopid
