#include "fopid/sim/controller_spec.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "support/json_reader.hpp"

namespace fopid {

namespace {

constexpr long long kLargestCount = std::numeric_limits<long long>::max() / 2;

template <class T>
nlohmann::json or_null(const std::optional<T>& value) {
  return value ? nlohmann::json(*value) : nlohmann::json(nullptr);
}

}  // namespace

nlohmann::json ControllerSpec::to_json() const {
  nlohmann::json settings = options.to_json();
  // Written out even at their defaults: a gains file says what it holds without a reader
  // knowing the defaults.
  settings["derivative_filter_s"] = options.loop.derivative_filter_s;
  settings["latency_samples"] = options.loop.latency_samples;
  settings["torque_rate_limit_N_m_s"] = or_null(options.loop.torque_rate_limit_N_m_s);
  settings["channel_weights"] = {
      {"x", options.channel_weights[0]}, {"y", options.channel_weights[1]}, {"theta", options.channel_weights[2]}};
  nlohmann::json robust_json = nullptr;
  if (robust) {
    robust_json = {{"uncertainty", uncertainty_to_json(robust->uncertainty)},
                   {"samples", robust->samples},
                   {"risk", robust->risk.to_string()},
                   {"draw_seed", robust->draw_seed}};
  }
  return {{"schema", kControllerSpecSchema},
          {"settings", settings},
          {"sample_time_s", or_null(sample_time_s)},
          {"robot", robot ? robot_to_json(*robot) : nlohmann::json(nullptr)},
          {"longest_run_samples", longest_run_samples},
          {"robust", robust_json}};
}

ControllerSpec ControllerSpec::from_json(const nlohmann::json& j, const std::string& file, const std::string& path) {
  const ObjectReader reader(j, file, path);
  const std::string schema = reader.string("schema");
  if (schema != kControllerSpecSchema) {
    reader.fail("schema", " = \"" + schema + "\": not a controller spec (expected \"" + kControllerSpecSchema + "\")");
  }
  const std::string prefix = path.empty() ? "" : path + ".";
  ControllerSpec spec;
  spec.options = SimOptions::from_json(reader.field("settings"), file, prefix + "settings");
  spec.sample_time_s = reader.optional_number("sample_time_s", NumberRule::positive());
  if (!reader.field("robot").is_null()) spec.robot = robot_from_json(reader.field("robot"), file, prefix + "robot");
  spec.longest_run_samples = static_cast<std::size_t>(reader.integer("longest_run_samples", 1, kLargestCount));
  if (!reader.field("robust").is_null()) {
    const ObjectReader r = reader.object("robust");
    RobustObjective objective;
    objective.uncertainty = uncertainty_from_json(r.field("uncertainty"), file + ": " + prefix + "robust.uncertainty");
    objective.uncertainty.file = file;
    objective.samples = r.integer("samples", 1, kLargestCount);
    objective.risk = parse_risk(r.string("risk"), r.where("risk"));
    objective.draw_seed = r.unsigned_integer("draw_seed", std::numeric_limits<std::uint64_t>::max());
    r.finish();
    spec.robust = std::move(objective);
  }
  reader.finish();
  if (spec.sample_time_s) spec.options.validate(*spec.sample_time_s);
  return spec;
}

ControllerSpec controller_spec_of(const std::vector<Scenario>& scenarios, const SimOptions& options,
                                  std::optional<RobustObjective> robust) {
  if (scenarios.empty()) throw std::logic_error("controller_spec_of: no scenario");
  ControllerSpec spec;
  spec.options = options;
  spec.options.record_trace = false;
  const Scenario& first = scenarios.front();
  const auto same = [&](auto field) {
    return std::all_of(scenarios.begin(), scenarios.end(), [&](const Scenario& s) { return field(s) == field(first); });
  };
  if (same([](const Scenario& s) { return s.sample_time_s; })) spec.sample_time_s = first.sample_time_s;
  if (same([](const Scenario& s) { return s.robot; })) spec.robot = first.robot;
  for (const Scenario& s : scenarios) spec.longest_run_samples = std::max(spec.longest_run_samples, s.sample_count());
  spec.robust = std::move(robust);
  return spec;
}

}  // namespace fopid
