#include <iostream>

#include "commands.hpp"
#include "flag_checks.hpp"
#include "output_plan.hpp"
#include "shell_words.hpp"
#include "fopid/outputs/report.hpp"

namespace fopid::cli {

void add_report_command(CLI::App& app, ReportCommand& command) {
  CLI::App* sub = app.add_subcommand(
      "report", "write the Markdown report of result files: Table 1, per-scenario costs and errors, "
                "the comparison with the paper and the figures of fopid_tune plot");
  sub->add_option("results", command.result_files,
                  "result JSON files of fopid_tune tune, and analysis files of fopid_tune analyze (a "
                  "section on stability)")
      ->required()
      ->check(not_empty());
  sub->add_option("--figures", command.figures_dir,
                  "folder holding <result stem>/*.png, as drawn by fopid_tune plot")
      ->check(not_empty())
      ->capture_default_str();
  sub->add_option("--out", command.out_file, "the Markdown file to write (-: standard output)")
      ->check(not_empty())
      ->capture_default_str();
  sub->add_option("--settle", command.settle_time_s, "steady errors: largest |e| from this time on, s")
      ->check(finite_number())
      ->capture_default_str();
}

int run_report(const ReportCommand& command) {
  ReportOptions options;
  options.figures_dir = command.figures_dir;
  // The figures are linked relative to the report's folder; on standard output, the current one.
  options.out_file = command.out_file == "-" ? "./-" : command.out_file;
  options.settle_time_s = command.settle_time_s;
  std::vector<std::string> arguments = {"report"};
  arguments.insert(arguments.end(), command.result_files.begin(), command.result_files.end());
  for (const std::string& a : {std::string("--figures"), command.figures_dir, std::string("--out"), command.out_file}) {
    arguments.push_back(a);
  }
  if (command.settle_time_s != ReportCommand{}.settle_time_s) {
    arguments.push_back("--settle");
    arguments.push_back(std::to_string(command.settle_time_s));
  }
  options.command = shell_command("fopid_tune", arguments);
  OutputPlan outputs;
  outputs.file("--out", command.out_file);
  for (const std::string& f : command.result_files) outputs.input("result file", f);
  outputs.check();
  std::vector<ReportInput> inputs;
  for (const std::string& f : command.result_files) add_report_file(f, inputs, options);
  write_output(command.out_file, results_report(inputs, options), "--out");
  if (command.out_file != "-") std::cout << "wrote " << command.out_file << "\n";
  return 0;
}

}  // namespace fopid::cli
