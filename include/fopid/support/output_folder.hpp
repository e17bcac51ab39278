#pragma once
// A folder of outputs written all at once (`simulate --out DIR`, `plot --out DIR`).
//
// The files are made in a hidden staging folder inside DIR (".fopid_tune-staging-XXXXXX"), by
// write() or by another program (gnuplot) that is then told about them with add(). commit()
// moves them into DIR, each with one rename, while SIGINT and SIGTERM are held back, so DIR
// never shows half of a set. Without commit() (an error, an interruption) the destructor removes
// the staging folder, and DIR itself if this object created it: DIR is left as it was.
//
// Reused folders: commit() records the files it placed in a manifest, DIR/.fopid_tune-<kind>-files
// (one relative path a line). The next commit of the same kind into DIR removes the files of the
// old manifest that it did not write again (an old line.csv after a circle-only simulate, the
// PNGs of an earlier plot drawn as SVG now), and nothing else: a file the tool did not list is
// never deleted. A file of the same name as one written is replaced, as any output is.
// Commands of different kinds (simulate, plot) keep separate manifests and can share a folder.
//
// DIR may be a link to a folder, and a file of DIR a link to a file: both are written through. A
// device, a FIFO or a file as DIR, and a folder, a device or a FIFO where a file goes, are
// refused (atomic_file.hpp), never replaced.
//
// SIGKILL or a power cut between the start and commit() can leave the staging folder behind; the
// next OutputFolder in DIR removes it. Each staging folder holds a lock file (.lock) that its
// process holds locked (flock) while it lives, so a staging folder whose lock can be taken
// belongs to a process that is gone: it is removed, while one in use by a running process is
// left alone. (One without a lock file, made by an earlier version, is removed once it is a
// minute old.)
#include <string>
#include <string_view>
#include <vector>

namespace fopid {

class OutputFolder {
 public:
  // `kind` names the manifest ("plot", "simulate"); `what` names the folder's source in
  // messages (the program passes its flag, "--out").
  // Creates DIR (and missing parents) and the staging folder. Throws InputError
  // "<what> = <dir>: cannot write: <reason>" if DIR cannot be made or written.
  OutputFolder(std::string dir, std::string kind, std::string what = "output folder");
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  // The staging folder (absolute): where write() puts files and another program may make them.
  const std::string& staging() const { return staging_; }
  // Writes `relative` (e.g. "data/circle.csv"; folders are created) into the staging folder and
  // lists it for commit(). Throws InputError.
  void write(const std::string& relative, std::string_view content);
  // Lists a file another program made in the staging folder. Throws std::logic_error if it is
  // not there or the path leaves the folder.
  void add(const std::string& relative);

  // Moves every listed file into DIR, writes the manifest, removes the files of the old manifest
  // not written again and the staging folder. Throws InputError if a file cannot be placed.
  void commit();

  // The manifest's path for `kind` in `dir`.
  static std::string manifest_path(const std::string& dir, const std::string& kind);

 private:
  void discard() noexcept;

  std::string dir_;    // the folder, its links resolved
  std::string shown_;  // the folder as given, for messages
  std::string kind_;
  std::string what_;
  std::string staging_;
  std::vector<std::string> created_;  // folders made by the constructor, innermost first
  std::vector<std::string> files_;    // relative paths, in the order listed
  int lock_fd_ = -1;                  // the staging folder's lock, held while this object lives
  bool committed_ = false;
};

}  // namespace fopid
