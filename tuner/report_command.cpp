#include <iostream>

#include "commands.hpp"
#include "flag_checks.hpp"
#include "output_plan.hpp"
#include "program.hpp"
#include "shell_words.hpp"
#include "fopid/outputs/plant_report.hpp"
#include "fopid/outputs/report.hpp"
#include "fopid/outputs/study_figures.hpp"
#include "fopid/outputs/study_file.hpp"
#include "fopid/outputs/study_report.hpp"
#include "fopid/support/input_file.hpp"

namespace fopid::cli {

namespace {

// A study file's section: where it comes from, the statistics' tables (study_report.hpp) and, with
// --figures, the study figures drawn into <figures>/<stem>/ (by `plot STUDY.json` or `study --plot`),
// each required as a result file's are.
std::string study_section(const nlohmann::json& j, const std::string& path, const ReportOptions& options) {
  const StudyFile file = study_file_from_json(j, path);
  const StudyStatistics statistics = statistics_of(file);
  std::string out = "# Optimiser study: `" + path + "`\n\n";
  out += "Made by `" + file.command + "`; " + std::to_string(file.runs.size()) + " runs.";
  if (file.robust) {
    out += " Every run minimises the robust objective: the " + file.robust->risk + " of a candidate's costs on " +
           std::to_string(file.robust->samples) + " training draws of the uncertainty set, the same draws (draw seed " +
           std::to_string(file.robust->draw_seed) + ") in every run.";
  }
  if (file.interrupted) out += " **Interrupted**: only the runs that finished are counted.";
  out += "\n\n" + study_report_markdown(statistics);
  if (options.figures_dir.empty()) return out;
  out += "\n### Figures\n\n";
  for (const std::string& name : study_figure_names()) out += report_figure_link(options, path, name, name) + "\n\n";
  return out;
}

}  // namespace

void add_report_command(CLI::App& app, ReportCommand& command) {
  CLI::App* sub = app.add_subcommand(
      "report", "write the Markdown report of result files: Table 1, per-scenario costs and errors, "
                "the comparison with the paper and the figures of fopid_tune plot");
  sub->add_option("results", command.result_files,
                  "result JSON files of fopid_tune tune, study JSON files of fopid_tune study, analysis files "
                  "of fopid_tune analyze (a section on stability), or results of tune --plant (a plant's section "
                  "with its warnings)")
      ->required()
      ->check(not_empty());
  sub->add_option("--figures", command.figures_dir,
                  "folder holding <file stem>/*.png of every file, as drawn by fopid_tune plot; without it the "
                  "report has no figures")
      ->check(not_empty());
  sub->add_option("--out", command.out_file, "the Markdown file to write (-: standard output)")
      ->check(not_empty())
      ->capture_default_str();
  sub->add_option("--settle", command.settle_time_s, "steady errors: largest |e| from this time on, s")
      ->check(finite_number())
      ->capture_default_str();
}

int run_report(const ReportCommand& command, const std::string& program) {
  ReportOptions options;
  options.figures_dir = command.figures_dir;
  // The figures are linked relative to the report's folder; on standard output, the current one.
  options.out_file = command.out_file == "-" ? "./-" : command.out_file;
  options.settle_time_s = command.settle_time_s;
  std::vector<std::string> arguments = {"report"};
  arguments.insert(arguments.end(), command.result_files.begin(), command.result_files.end());
  if (!command.figures_dir.empty()) {
    arguments.push_back("--figures");
    arguments.push_back(command.figures_dir);
  }
  arguments.push_back("--out");
  arguments.push_back(command.out_file);
  if (command.settle_time_s != ReportCommand{}.settle_time_s) {
    arguments.push_back("--settle");
    arguments.push_back(std::to_string(command.settle_time_s));
  }
  options.command = shell_command(program, arguments);
  OutputPlan outputs;
  outputs.file("--out", command.out_file);
  for (const std::string& f : command.result_files) outputs.input("result file", f);
  outputs.check();
  std::vector<ReportInput> inputs;
  std::vector<std::pair<std::string, nlohmann::json>> studies;
  std::vector<std::pair<std::string, PlantReport>> plants;
  for (const std::string& f : command.result_files) {
    nlohmann::json j = read_json_file(f);  // once: the file may be a pipe
    if (is_study_json(j)) {
      studies.emplace_back(f, std::move(j));
    } else if (is_plant_tune_json(j)) {
      plants.emplace_back(f, plant_tune_report(j, f, options));
    } else {
      add_report_input(j, f, inputs, options);  // a result file, or an analysis of analyze
    }
  }
  if (checks_only()) return 0;
  std::string report = inputs.empty() ? "" : results_report(inputs, options);
  for (const auto& [f, j] : studies) report += (report.empty() ? "" : "\n") + study_section(j, f, options);
  for (const auto& [f, p] : plants) report += (report.empty() ? "" : "\n") + p.markdown;
  // The terminal first: what the gains of a plant cannot do.
  for (const auto& [f, p] : plants) {
    for (const std::string& line : p.warnings) std::cerr << "Warning: " << f << ": " << line << ".\n";
  }
  if (write_output(command.out_file, report, "--out") && command.out_file != "-") {
    std::cout << "wrote " << command.out_file << "\n";
  }
  return 0;
}

}  // namespace fopid::cli
