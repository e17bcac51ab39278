#pragma once
// The Markdown report of `fopid_tune report` (results/README.md): the Table 1 of one or more
// result files, per-scenario costs and steady errors, the comparison with the paper's claims, and
// the figures drawn by `fopid_tune plot` (plots.hpp), if a figures folder is given. The report is
// titled as the paper's reproduction only for results that make the paper's Table 1 again (its
// scenarios, its law, one objective, the nominal robot); robust, offset-point and Pareto results
// are headed for what they are.
//
// Every number in the report comes from the result files: the Table-1 rows from their runs,
// the rest from re-simulating what they record (scenarios, settings, torque limit) with the
// paper's gains and with the tuned ones. Only the explanations are fixed text, and a sentence
// that states a finding (a parameter on a bound, a claim of the paper met or not) is written
// only when the numbers say so.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fopid/outputs/result_file.hpp"

namespace fopid {

struct ReportOptions {
  // The figures of result file "<dir>/<stem>.json" are looked for in "<figures_dir>/<stem>/",
  // and every figure a section shows must be there. Empty: a report without figures.
  std::string figures_dir;
  // Where the report will be written: image links are made relative to its folder.
  std::string out_file = "results/README.md";
  double settle_time_s = 20.0;  // steady errors are the largest |e| from this time on
  std::string command;          // how to regenerate the report, quoted in its header
  // Analysis files of `fopid_tune analyze` (paths and their JSON): a section on stability at the
  // end (stability_report.hpp); none: no such section.
  std::vector<std::string> analysis_files;
  std::vector<nlohmann::json> analyses;
  // Throws InputError naming the field (settle time negative or not finite).
  void validate() const;
};

struct ReportInput {
  std::string path;  // the result file as named on the command line (for the text and figures)
  ResultFile result;
};

// Reads one file named to `report`: an analysis file of `fopid_tune analyze` (its schema) goes
// to options.analysis_files/analyses, any other file is read as a result file into `inputs`.
// Throws InputError naming the file.
void add_report_file(const std::string& path, std::vector<ReportInput>& inputs, ReportOptions& options);

// Throws InputError if a figure a section needs is missing (run `fopid_tune plot` first) or an
// option is bad.
std::string results_report(const std::vector<ReportInput>& inputs, const ReportOptions& options);

// The Markdown image of figure `name` of the file `path` (a result or a study file):
// "<figures_dir>/<stem>/<name>.png", linked relative to the report's folder. Throws InputError
// naming the missing figure and the command that draws it ("fopid_tune plot PATH --out DIR").
std::string report_figure_link(const ReportOptions& options, const std::string& path, const std::string& name,
                               const std::string& alt);

}  // namespace fopid
