#include <charconv>
#include <cmath>
#include <iostream>

#include "commands.hpp"
#include "flag_checks.hpp"

#include <limits>

#include "fopid/control/fractional.hpp"
#include "fopid/sim/cost.hpp"
#include "fopid/support/errors.hpp"

namespace fopid::cli {

namespace {

// The shortest text that reads back as the same double.
std::string number_text(double value) {
  char buffer[32];
  const auto end = std::to_chars(buffer, buffer + sizeof buffer, value).ptr;
  return std::string(buffer, end);
}

std::string weights_text(const ChannelValues& w) {
  return number_text(w[0]) + "," + number_text(w[1]) + "," + number_text(w[2]);
}

std::string limit_text(const std::optional<double>& limit) { return limit ? number_text(*limit) : "none"; }

std::string ids_text(const std::vector<Scenario>& scenarios) {
  std::string out;
  for (const Scenario& s : scenarios) out += (out.empty() ? "" : ",") + s.id;
  return out;
}

// "x,y,theta": three finite weights; the library checks the rule (SimOptions::channel_weights).
ChannelValues parse_channel_weights(const std::string& text) {
  ChannelValues weights{};
  std::size_t at = 0;
  for (std::size_t c = 0; c < 3; ++c) {
    const std::size_t comma = c < 2 ? text.find(',', at) : text.size();
    const std::string item = comma == std::string::npos ? "" : text.substr(at, comma - at);
    const char* first = item.data();
    const char* last = item.data() + item.size();
    const auto [end, error] = std::from_chars(first, last, weights[c]);
    if (comma == std::string::npos || item.empty() || error != std::errc() || end != last || !std::isfinite(weights[c])) {
      throw InputError("--channel-weights = \"" + text +
                       "\": expected three finite numbers x,y,theta (e.g. 1,1,0.5: the weights of the x, y and "
                       "heading errors in the cost)");
    }
    at = comma + 1;
  }
  return weights;
}

// One line per recorded value a flag changes.
class Overrides {
 public:
  Overrides(std::vector<std::string>& out, std::string source) : out_(out), source_(std::move(source)) {}
  void note(const std::string& flag, const std::string& given, const std::string& recorded) const {
    if (given != recorded) {
      out_.push_back("fopid_tune: warning: " + flag + " = " + given + " overrides " + recorded + " recorded in " +
                     source_);
    }
  }
  void say(const std::string& line) const { out_.push_back("fopid_tune: warning: " + line); }

 private:
  std::vector<std::string>& out_;
  std::string source_;
};

}  // namespace

void ModelFlags::add_to(CLI::App& command) {
  app = &command;
  command.add_option("--scenario", scenario,
                     "all, an id (circle, s_shape, lemniscate, line, line_disturbed; ids are "
                     "lower-case letters, digits, _ and -), a scenario .json file (an item with a / "
                     "or ending in .json), or a comma-separated list of these")
      ->capture_default_str();
  command.add_option("--robot", robot_file, "robot .json file replacing every scenario's robot")
      ->check(not_empty());
  substeps_option = command.add_option("--substeps", substeps,
                                       "RK4 steps per control sample (default: the scenario's, 10)")
                        ->check(whole_number_of<int>(whole_number_rule(1, kMaxSubsteps)));
  tau_max_option = command.add_option("--tau-max", tau_max,
                                      "per-wheel torque limit in N m (default: the robot's, none)")
                       ->check(finite_number());
  criterion_option = command.add_option("--criterion", criterion, "cost criterion: iae, ise, itae, itse")
                         ->capture_default_str();
  command.add_option("--fractional", fractional, "fractional operator: gl, gl_short, gl_blocked, gl_fft, oustaloup")
      ->capture_default_str();
  command.add_option("--memory-length", fractional_settings.memory_length,
                     "gl_short, gl_blocked: samples summed exactly")
      ->check(whole_number_of<int>(whole_number_rule(1, std::numeric_limits<int>::max())))
      ->capture_default_str();
  command.add_option("--block-length", fractional_settings.block_length,
                     "gl_blocked: lags per block of the older history")
      ->check(whole_number_of<int>(whole_number_rule(1, std::numeric_limits<int>::max())))
      ->capture_default_str();
  command.add_option("--oustaloup-order", fractional_settings.oustaloup_order,
                     "oustaloup: N (2N+1 sections)")
      ->check(whole_number_of<int>(whole_number_rule(1, kMaxOustaloupOrder)))
      ->capture_default_str();
  command.add_option("--band-low", fractional_settings.band_low_rad_s, "oustaloup: band low end, rad/s")
      ->check(finite_number())
      ->capture_default_str();
  command.add_option("--band-high", fractional_settings.band_high_rad_s,
                     "oustaloup: band high end, rad/s")
      ->check(finite_number())
      ->capture_default_str();
  command.add_option("--controller", controller,
                     "control law: paper (the paper's computed torque on the axle point) or "
                     "offset_point (exact linearisation of a point --lookahead ahead of the axle); with --plant: "
                     "fopid (default) or fopid_series")
      ->capture_default_str();
  command.add_option("--lookahead", lookahead_m, "offset_point: look-ahead l in m, > 0")
      ->check(finite_number())
      ->capture_default_str();
  command.add_option("--derivative-filter", derivative_filter_s,
                     "time constant in s of a first-order filter on the derivative term (0: none; docs/model.md "
                     "section 11)")
      ->check(finite_number())
      ->capture_default_str();
  command.add_option("--latency", latency_samples,
                     "whole samples from the measurement to the torque it gives, in [0, 1000]")
      ->check(whole_number_of<int>())
      ->capture_default_str();
  command.add_option("--torque-rate-limit", torque_rate_limit,
                     "largest rate of change of each wheel's torque, N m/s, > 0 (default: none)")
      ->check(finite_number());
  command.add_option("--channel-weights", channel_weights,
                     "weights of the x, y and heading errors in the cost, x,y,theta (each >= 0, not all 0)")
      ->capture_default_str();
  command.add_option("--error-cap", error_cap,
                     "cap on |e| and divergence threshold (m, rad; with --plant: the plant output's units, default 1000)")
      ->check(finite_number())
      ->capture_default_str();
  command.add_option("--uncertainty", uncertainty,
                     "the robot as it will be (plant mismatch, pose noise, torque limit, loop elements): default "
                     "(docs/model.md section 7's set, scenarios/uncertainty.json), an uncertainty .json file, or "
                     "none (the nominal robot, also for gains recorded with a set); not given: the nominal robot, "
                     "or the set recorded with --gains FILE; with tune --plant: relative spreads of the plant's "
                     "parameters, e.g. K=0.2,T=0.2,L=0.1 (docs/plants.md)")
      ->check(not_empty());
}

bool ModelFlags::given(const std::string& name) const {
  return app != nullptr && app->get_option(name)->count() > 0;
}

std::vector<Scenario> ModelFlags::scenarios() const {
  ScenarioOverrides overrides;
  overrides.robot_file = robot_file;
  if (substeps_option->count() > 0) overrides.substeps = substeps;
  if (tau_max_option->count() > 0) overrides.tau_max_N_m = tau_max;
  std::vector<Scenario> selected = resolve_scenarios(scenario, "--scenario");
  for (Scenario& s : selected) overrides.apply(s);
  return selected;
}

SimOptions ModelFlags::sim_options(const std::vector<Scenario>& selected) const {
  SimOptions options;
  options.criterion = criterion_from_string(criterion, "--criterion");
  options.fractional = fractional_settings;
  options.fractional.method = fractional_method_from_string(fractional, "--fractional");
  options.error_cap = error_cap;
  options.controller.structure = control_structure_from_string(controller, "--controller");
  options.controller.lookahead_m = lookahead_m;
  options.loop.derivative_filter_s = derivative_filter_s;
  options.loop.latency_samples = latency_samples;
  if (given("--torque-rate-limit")) options.loop.torque_rate_limit_N_m_s = torque_rate_limit;
  options.channel_weights = parse_channel_weights(channel_weights);
  for (const Scenario& s : selected) options.validate(s.sample_time_s);
  return options;
}

void print_warnings(const ModelRun& run) {
  for (const std::string& line : run.warnings) std::cerr << line << "\n";
}

ModelRun ModelFlags::run(const RecordedController& recorded) const {
  ModelRun run;
  if (!recorded.spec) {
    run.scenarios = scenarios();
    run.options = sim_options(run.scenarios);
    run.uncertainty = uncertainty_set(run.scenarios);
    return run;
  }
  const ControllerSpec& spec = *recorded.spec;
  const Overrides overrides(run.warnings, recorded.source);

  // The scenarios: as run when the file records them, else --scenario's with the recorded robot
  // and torque limit; the flags of either change them, saying what they change.
  ScenarioOverrides changes;
  if (given("--substeps")) changes.substeps = substeps;
  if (recorded.scenarios && !given("--scenario")) {
    run.scenarios = *recorded.scenarios;
  } else {
    run.scenarios = resolve_scenarios(scenario, "--scenario");
    if (recorded.scenarios) overrides.note("--scenario", ids_text(run.scenarios), ids_text(*recorded.scenarios));
    if (spec.robot) {
      // The recorded robot and limit stand (--robot replaces the robot below, keeping the limit).
      for (Scenario& s : run.scenarios) {
        Robot own = s.robot;
        own.tau_max_N_m = spec.robot->tau_max_N_m;
        if (!(own == *spec.robot) && !given("--robot")) {
          overrides.say("scenario " + s.id + ": its robot is replaced by the one recorded in " + recorded.source +
                        " (the law is computed for it); give --robot to simulate another");
        }
        s.robot = *spec.robot;
      }
    }
  }
  if (given("--robot")) {
    changes.robot_file = robot_file;
    if (spec.robot) {
      Robot replaced = load_robot(robot_file);
      replaced.tau_max_N_m = spec.robot->tau_max_N_m;
      if (!(replaced == *spec.robot)) overrides.note("--robot", robot_file, "the robot");
    }
  }
  if (given("--tau-max")) {
    changes.tau_max_N_m = tau_max;
    overrides.note("--tau-max", number_text(tau_max),
                   spec.robot ? limit_text(spec.robot->tau_max_N_m) : limit_text(run.scenarios.front().robot.tau_max_N_m));
  }
  if (given("--substeps") && recorded.scenarios && !given("--scenario")) {
    overrides.note("--substeps", std::to_string(substeps), std::to_string(run.scenarios.front().substeps));
  }
  for (Scenario& s : run.scenarios) {
    // --robot replaces the robot with its own limit; the recorded limit stays unless --tau-max.
    const std::optional<double> limit = s.robot.tau_max_N_m;
    changes.apply(s);
    if (!changes.robot_file.empty() && !changes.tau_max_N_m) s.robot.tau_max_N_m = limit;
  }
  if (spec.sample_time_s) {
    for (const Scenario& s : run.scenarios) {
      if (s.sample_time_s != *spec.sample_time_s) {
        throw InputError("--scenario = \"" + scenario + "\": scenario " + s.id + " samples at T0 = " +
                         number_text(s.sample_time_s) + " s, but the controller recorded in " + recorded.source +
                         " runs at T0 = " + number_text(*spec.sample_time_s) +
                         " s (its kernel and filters are those of that period): simulate it on scenarios of its T0");
      }
    }
  }

  // The settings: the recorded ones, each model flag given in place of its value.
  SimOptions o = spec.options;
  const SimOptions flags = [&] {
    SimOptions f;
    f.criterion = criterion_from_string(criterion, "--criterion");
    f.fractional = fractional_settings;
    f.fractional.method = fractional_method_from_string(fractional, "--fractional");
    f.controller.structure = control_structure_from_string(controller, "--controller");
    f.controller.lookahead_m = lookahead_m;
    f.channel_weights = parse_channel_weights(channel_weights);
    return f;
  }();
  if (given("--criterion")) {
    overrides.note("--criterion", criterion, std::string(to_string(o.criterion)));
    o.criterion = flags.criterion;
  }
  if (given("--fractional")) {
    overrides.note("--fractional", fractional, std::string(to_string(o.fractional.method)));
    o.fractional.method = flags.fractional.method;
  }
  if (given("--memory-length")) {
    overrides.note("--memory-length", std::to_string(fractional_settings.memory_length),
                   std::to_string(o.fractional.memory_length));
    o.fractional.memory_length = fractional_settings.memory_length;
  }
  if (given("--block-length")) {
    overrides.note("--block-length", std::to_string(fractional_settings.block_length),
                   std::to_string(o.fractional.block_length));
    o.fractional.block_length = fractional_settings.block_length;
  }
  if (given("--oustaloup-order")) {
    overrides.note("--oustaloup-order", std::to_string(fractional_settings.oustaloup_order),
                   std::to_string(o.fractional.oustaloup_order));
    o.fractional.oustaloup_order = fractional_settings.oustaloup_order;
  }
  if (given("--band-low")) {
    overrides.note("--band-low", number_text(fractional_settings.band_low_rad_s), number_text(o.fractional.band_low_rad_s));
    o.fractional.band_low_rad_s = fractional_settings.band_low_rad_s;
  }
  if (given("--band-high")) {
    overrides.note("--band-high", number_text(fractional_settings.band_high_rad_s),
                   number_text(o.fractional.band_high_rad_s));
    o.fractional.band_high_rad_s = fractional_settings.band_high_rad_s;
  }
  if (given("--controller")) {
    overrides.note("--controller", controller, std::string(to_string(o.controller.structure)));
    o.controller.structure = flags.controller.structure;
  }
  if (given("--lookahead")) {
    overrides.note("--lookahead", number_text(lookahead_m), number_text(o.controller.lookahead_m));
    o.controller.lookahead_m = lookahead_m;
  }
  if (given("--derivative-filter")) {
    overrides.note("--derivative-filter", number_text(derivative_filter_s), number_text(o.loop.derivative_filter_s));
    o.loop.derivative_filter_s = derivative_filter_s;
  }
  if (given("--latency")) {
    overrides.note("--latency", std::to_string(latency_samples), std::to_string(o.loop.latency_samples));
    o.loop.latency_samples = latency_samples;
  }
  if (given("--torque-rate-limit")) {
    overrides.note("--torque-rate-limit", number_text(torque_rate_limit), limit_text(o.loop.torque_rate_limit_N_m_s));
    o.loop.torque_rate_limit_N_m_s = torque_rate_limit;
  }
  if (given("--channel-weights")) {
    overrides.note("--channel-weights", weights_text(flags.channel_weights), weights_text(o.channel_weights));
    o.channel_weights = flags.channel_weights;
  }
  if (given("--error-cap")) {
    overrides.note("--error-cap", number_text(error_cap), number_text(o.error_cap));
    o.error_cap = error_cap;
  }
  for (const Scenario& s : run.scenarios) o.validate(s.sample_time_s);
  run.options = o;

  // The uncertainty set: the recorded one with its objective, unless --uncertainty names another
  // (or none).
  if (given("--uncertainty")) {
    run.uncertainty = uncertainty_set(run.scenarios);
    if (spec.robust && run.uncertainty == spec.robust->uncertainty) {
      run.robust = spec.robust;  // the same set: its recorded objective stands
    } else if (spec.robust) {
      overrides.note("--uncertainty", uncertainty, "the uncertainty set");
    } else if (run.uncertainty) {
      overrides.note("--uncertainty", uncertainty, "none");
    }
  } else if (spec.robust) {
    run.uncertainty = spec.robust->uncertainty;
    run.uncertainty->check_for_run(run.scenarios);
    run.robust = spec.robust;
  }
  return run;
}

nlohmann::json ModelFlags::to_json(const std::vector<Scenario>& selected,
                                   const SimOptions& options) const {
  nlohmann::json j = options.to_json();
  nlohmann::json scenario_settings = nlohmann::json::object();
  for (const Scenario& s : selected) scenario_settings[s.id] = scenario_to_json(s);
  j["scenario_selector"] = scenario;
  j["scenario_definitions"] = scenario_settings;
  return j;
}

}  // namespace fopid::cli
