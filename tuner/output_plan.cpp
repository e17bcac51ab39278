#include "output_plan.hpp"

#include <filesystem>
#include <iostream>

#include "fopid/support/atomic_file.hpp"
#include "fopid/outputs/plots.hpp"
#include "fopid/support/errors.hpp"

namespace fopid::cli {

namespace fs = std::filesystem;

namespace {

constexpr const char* kStandardOutput = "-";

std::string named(const std::string& flag, const std::string& path) { return flag + " = " + path; }

// The path an entry's file or folder really has ("out/" is the folder "out").
std::string identity(const std::string& flag, std::string path) {
  while (path.size() > 1 && path.back() == '/') path.pop_back();
  return resolve_output_path(path, flag);
}

// `inner` lies inside the folder `outer` (both resolved).
bool inside(const std::string& inner, const std::string& outer) {
  const fs::path relative = fs::path(inner).lexically_relative(outer);
  return !relative.empty() && *relative.begin() != ".." && relative != ".";
}

}  // namespace

void OutputPlan::file(const std::string& flag, const std::string& path, bool standard_output_allowed) {
  outputs_.push_back({flag, path, false, standard_output_allowed, true, ""});
}

void OutputPlan::folder(const std::string& flag, const std::string& path, bool create) {
  outputs_.push_back({flag, path, true, false, create, ""});
}

void OutputPlan::input(const std::string& flag, const std::string& path,
                       const std::string& may_be_replaced_by) {
  std::error_code ec;
  if (path.empty() || !fs::is_regular_file(path, ec)) return;
  inputs_.push_back({flag, path, false, false, false, may_be_replaced_by});
}

bool OutputPlan::uses_standard_output() const {
  for (const Entry& o : outputs_) {
    if (!o.is_folder && o.path == kStandardOutput) return true;
  }
  return false;
}

void OutputPlan::check() const {
  // First the paths alone, so that nothing is created for a plan that is refused.
  std::vector<std::string> ids(outputs_.size());
  const Entry* standard_output = nullptr;
  for (std::size_t i = 0; i < outputs_.size(); ++i) {
    const Entry& o = outputs_[i];
    if (o.path == kStandardOutput) {
      if (o.is_folder) {
        throw InputError(o.flag + " = \"-\": must be a folder (standard output cannot hold one; "
                         "write ./- for a folder named \"-\")");
      }
      if (!o.standard_output_allowed) {
        throw InputError(o.flag + " = \"-\": must be a file (it is rewritten during the run; "
                         "write ./- for a file named \"-\")");
      }
      if (standard_output != nullptr) {
        throw InputError(o.flag + " = \"-\": standard output is already taken by " +
                         standard_output->flag + " (one output at most goes there)");
      }
      standard_output = &o;
      continue;
    }
    if (o.path.empty()) continue;  // refused with its own message by check_writable_file below
    ids[i] = identity(o.flag, o.path);
    for (std::size_t j = 0; j < i; ++j) {
      const Entry& earlier = outputs_[j];
      if (ids[j].empty()) continue;
      if (ids[i] == ids[j]) {
        throw InputError(named(o.flag, o.path) + ": the same " + (o.is_folder ? "folder" : "file") +
                         " as " + named(earlier.flag, earlier.path) +
                         " (every output needs a path of its own)");
      }
      const Entry* folder = earlier.is_folder ? &earlier : o.is_folder ? &o : nullptr;
      const Entry* within = folder == &earlier ? &o : &earlier;
      const std::string& folder_id = folder == &earlier ? ids[j] : ids[i];
      const std::string& within_id = folder == &earlier ? ids[i] : ids[j];
      if (folder != nullptr && inside(within_id, folder_id)) {
        throw InputError(named(within->flag, within->path) + ": inside the " + folder->flag +
                         " folder " + folder->path +
                         ", which fopid_tune fills with files of its own (choose a path outside it)");
      }
    }
    for (const Entry& in : inputs_) {
      if (in.may_be_replaced_by == o.flag || identity(in.flag, in.path) != ids[i]) continue;
      throw InputError(named(o.flag, o.path) + ": would replace the input " + named(in.flag, in.path) +
                       " (an output must not overwrite what the command reads)");
    }
  }
  for (const Entry& o : outputs_) {
    if (o.path == kStandardOutput) continue;
    if (o.is_folder && o.create) {
      ensure_writable_directory(o.path, o.flag);
    } else if (o.is_folder) {
      check_folder_path(o.path, o.flag);
    } else {
      check_writable_file(o.path, o.flag);
    }
  }
}

void write_output(const std::string& path, std::string_view content, const std::string& flag) {
  if (path == kStandardOutput) {
    std::cout << content << std::flush;
    return;
  }
  write_file_atomically(path, content, flag);
}

void check_plot_program(const std::string& plot_dir, const std::string& gnuplot, std::size_t gnuplot_given) {
  if (!plot_dir.empty()) {
    require_gnuplot(gnuplot);
  } else if (gnuplot_given > 0) {
    throw InputError("--gnuplot = " + gnuplot +
                     ": only used with --plot (it sets the program that draws the figures); give --plot too, "
                     "or leave it out");
  }
}

std::vector<std::string> scenario_files(const std::string& selector) {
  // The rule of resolve_scenarios (scenario.hpp): an item with a '/' or ending in .json is a file.
  std::vector<std::string> files;
  std::string item;
  for (std::size_t at = 0; at <= selector.size(); ++at) {
    if (at < selector.size() && selector[at] != ',') {
      item += selector[at];
      continue;
    }
    const auto first = item.find_first_not_of(" \t");
    const auto last = item.find_last_not_of(" \t");
    if (first != std::string::npos) item = item.substr(first, last - first + 1);
    if (item.find('/') != std::string::npos || item.ends_with(".json")) files.push_back(item);
    item.clear();
  }
  return files;
}

}  // namespace fopid::cli
