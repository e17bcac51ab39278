#include "fopid/outputs/simulation_report.hpp"

#include "fopid/outputs/result_file.hpp"
#include "outputs/wording.hpp"
#include "support/json_reader.hpp"

namespace fopid {

namespace {

std::string format(const char* pattern, double value) { return format_number(pattern, value); }

}  // namespace

std::string trace_csv(const std::vector<TraceRow>& trace) {
  std::string out = "t,x_d,y_d,theta_d,x,y,theta,e_x,e_y,e_theta,v,omega,tau_R,tau_L\n";
  out.reserve(out.size() + trace.size() * 200);
  for (const TraceRow& r : trace) {
    const double values[] = {r.t, r.x_d, r.y_d, r.theta_d, r.x, r.y, r.theta,
                             r.e_x, r.e_y, r.e_theta, r.v, r.omega, r.tau_R, r.tau_L};
    for (std::size_t i = 0; i < std::size(values); ++i) {
      if (i > 0) out += ',';
      out += format("%.10g", values[i]);
    }
    out += '\n';
  }
  return out;
}

nlohmann::json simulation_metrics_json(const Gains& gains, const nlohmann::json& settings,
                                       const std::vector<ScenarioRun>& runs) {
  nlohmann::json ids = nlohmann::json::array();
  nlohmann::json scenarios = nlohmann::json::object();
  double total = 0.0;
  for (const ScenarioRun& run : runs) {
    ids.push_back(run.id);
    scenarios[run.id] = metrics_to_json(run.result.metrics, run.result.cost);
    total += run.result.cost;
  }
  return {{"schema", kSimulationSchema},
          {"gains", gains_to_json(gains)},
          {"settings", settings},
          {"scenario_ids", ids},
          {"scenarios", scenarios},
          {"metric_units", metric_units_json()},
          {"total_cost", total}};
}

SimulationRecord simulation_record_from_json(const nlohmann::json& j, const std::string& source) {
  const ObjectReader top(j, source, "");
  const std::string schema = top.string("schema");
  if (schema != kSimulationSchema && schema != kSimulationSchemaV1) {
    top.fail("schema", " = \"" + schema + "\": not a metrics file of fopid_tune simulate (expected \"" +
                           kSimulationSchema + "\" or \"" + kSimulationSchemaV1 + "\")");
  }
  SimulationRecord record;
  record.gains = gains_from_json(top.field("gains"), source + ": gains");
  const ObjectReader settings = top.object("settings");
  const ObjectReader definitions = settings.object("scenario_definitions");
  // The simulation settings are the rest of "settings", less what only documents the command.
  nlohmann::json options = top.field("settings");
  options.erase("scenario_definitions");
  options.erase("scenario_selector");
  record.options = SimOptions::from_json(options, source, "settings");
  const nlohmann::json& ids = top.field("scenario_ids");
  if (!ids.is_array() || ids.empty()) {
    top.fail("scenario_ids", " = " + json_excerpt(ids) + ": must be a non-empty array of ids");
  }
  for (const nlohmann::json& id : ids) {
    if (!id.is_string()) top.fail("scenario_ids", " = " + json_excerpt(ids) + ": ids must be strings");
    const std::string name = id.get<std::string>();
    if (!definitions.has(name)) definitions.fail(name, ": missing (listed in \"scenario_ids\")");
    record.scenarios.push_back(
        scenario_from_json(definitions.field(name), source + ": settings.scenario_definitions." + name));
    record.options.validate(record.scenarios.back().sample_time_s);
  }
  top.field("scenarios");
  if (schema == kSimulationSchema) top.field("metric_units");
  top.field("total_cost");
  top.finish();
  return record;
}

std::string metrics_table(const std::vector<ScenarioRun>& runs, Criterion criterion) {
  const std::string name(to_string(criterion));
  std::string out = "| scenario | " + name + " x | " + name + " y | " + name +
                    " theta | cost | max |e_x| (m) | max |e_y| (m) | max |e_theta| (rad) | diverged |\n"
                    "|---|---|---|---|---|---|---|---|---|\n";
  double total = 0.0;
  for (const ScenarioRun& run : runs) {
    const ScenarioMetrics& m = run.result.metrics;
    const ChannelValues& v = m.values(criterion);
    out += "| " + run.id;
    for (double x : v) out += " | " + format("%.6g", x);
    out += " | " + format("%.6g", run.result.cost);
    for (double x : m.max_abs_error) out += " | " + format("%.4g", x);
    out += std::string(" | ") + (m.diverged ? "yes" : "no") + " |\n";
    total += run.result.cost;
  }
  out += "| **total** | | | | " + format("%.6g", total) + " | | | | |\n";
  return out;
}

}  // namespace fopid
