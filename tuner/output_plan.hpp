#pragma once
// The files and folders one command writes, checked together before any work: each output on a
// path of its own (after following symbolic links), none replacing a file the command reads,
// every one writable. "-" as a file output is standard output.
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace fopid::cli {

class OutputPlan {
 public:
  // A file the command writes. "-" is standard output unless `standard_output_allowed` is
  // false (a file rewritten during the run, such as --checkpoint).
  void file(const std::string& flag, const std::string& path, bool standard_output_allowed = true);
  // A folder the command fills with files of its own. "-" is refused. `create`: check() makes
  // it (when missing) and probes it; otherwise check() only refuses what is not a folder, and
  // the command makes it (OutputFolder, which removes it again if the command fails).
  void folder(const std::string& flag, const std::string& path, bool create = true);
  // A file the command reads (paths that are not existing files are ignored, e.g. "paper").
  // No output may replace it, except the one named `may_be_replaced_by` (--checkpoint may
  // rewrite the --resume file: that is how a run goes on checkpointing).
  void input(const std::string& flag, const std::string& path, const std::string& may_be_replaced_by = "");

  // Throws InputError, naming the flag, its path and the rule: two outputs on one path (or one
  // file inside an output folder), an output over an input, "-" twice or where it is refused,
  // an output that cannot be written (atomic_file.hpp: folders are created, nothing else is
  // written, but folders that are to be created). Call it before any work.
  void check() const;

  // True when some file output is "-" (then nothing else may go to standard output).
  bool uses_standard_output() const;

 private:
  struct Entry {
    std::string flag;
    std::string path;
    bool is_folder = false;
    bool standard_output_allowed = true;
    bool create = true;              // folders only
    std::string may_be_replaced_by;  // inputs only
  };
  std::vector<Entry> outputs_;
  std::vector<Entry> inputs_;
};

// Writes `content` to the file output `path` of `flag`, atomically; "-": to standard output.
void write_output(const std::string& path, std::string_view content, const std::string& flag);

// --plot DIR with --gnuplot PROGRAM (study, analyze): without --plot a given --gnuplot is refused
// (it would be ignored); with it the program must be there. Throws InputError.
void check_plot_program(const std::string& plot_dir, const std::string& gnuplot, std::size_t gnuplot_given);

// The items of a --scenario selector that name files ("all,my.json" gives "my.json").
std::vector<std::string> scenario_files(const std::string& selector);

}  // namespace fopid::cli
