#include <iostream>

#include "commands.hpp"
#include "flag_checks.hpp"
#include "fopid/outputs/report.hpp"
#include "fopid/support/atomic_file.hpp"

namespace fopid::cli {

void add_report_command(CLI::App& app, ReportCommand& command) {
  CLI::App* sub = app.add_subcommand(
      "report", "write the Markdown report of result files: Table 1, per-scenario costs and errors, "
                "the comparison with the paper and the figures of fopid_tune plot");
  sub->add_option("results", command.result_files, "result JSON files of fopid_tune tune")
      ->required()
      ->check(not_empty());
  sub->add_option("--figures", command.figures_dir,
                  "folder holding <result stem>/*.png, as drawn by fopid_tune plot")
      ->check(not_empty())
      ->capture_default_str();
  sub->add_option("--out", command.out_file, "the Markdown file to write")
      ->check(not_empty())
      ->capture_default_str();
  sub->add_option("--settle", command.settle_time_s, "steady errors: largest |e| from this time on, s")
      ->check(finite_number())
      ->capture_default_str();
}

int run_report(const ReportCommand& command) {
  ReportOptions options;
  options.figures_dir = command.figures_dir;
  options.out_file = command.out_file;
  options.settle_time_s = command.settle_time_s;
  options.command = "fopid_tune report";
  for (const std::string& f : command.result_files) options.command += " " + f;
  options.command += " --figures " + command.figures_dir + " --out " + command.out_file;
  if (command.settle_time_s != ReportCommand{}.settle_time_s) {
    options.command += " --settle " + std::to_string(command.settle_time_s);
  }
  std::vector<ReportInput> inputs;
  for (const std::string& f : command.result_files) inputs.push_back({f, read_result_file(f)});
  write_file_atomically(command.out_file, results_report(inputs, options), "--out");
  std::cout << "wrote " << command.out_file << "\n";
  return 0;
}

}  // namespace fopid::cli
