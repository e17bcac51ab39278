#pragma once
// Outputs: where a path really leads, whether it may be written, and writing it atomically.
//
// A file is written to a temporary name in the folder of its target and renamed over it, so an
// interrupted run never leaves a half-written file and a failed run leaves the old one untouched.
// A symbolic link is written through: its target (followed link by link, relative links from the
// link's folder, a dangling link's target created) is the file replaced, and the link stays. An
// existing path that is not a regular file (a device such as /dev/null, a FIFO, a socket, a
// folder) is refused: renaming over it would replace the device by a file. A replaced file keeps
// its permission bits.
//
// Every error is an InputError "<what> = <path>: cannot write: <reason>", <what> being the flag
// ("--out", "--export-header", ...).
#include <string>
#include <string_view>

namespace fopid {

// The file `path` leads to: symbolic links of the last component followed (at most 40), the
// folders made absolute and free of links, "." and "..". Two outputs that resolve to the same
// path are the same file. Throws InputError for a link loop.
std::string resolve_output_path(const std::string& path, const std::string& what);

// Throws InputError unless `path` (its links followed) is absent or a regular file: what an
// output may replace. Creates and writes nothing.
void check_replaceable_file(const std::string& path, const std::string& what);

// Creates missing parent folders of the target. Throws InputError "<what> = <path>: cannot
// write: <reason>"; `what` names what the path came from, in every function here (a field, or
// the program's flag).
void write_file_atomically(const std::string& path, std::string_view content,
                           const std::string& what);

// Throws InputError unless a file can be written at `path`: the name is not empty, does not end
// in '/', the target is absent or a regular file, its folders exist or can be made (they are
// made), and a probe file can be created (and is removed) beside the target. Leaves an existing
// file untouched. Used before long work so that a bad output fails at once.
void check_writable_file(const std::string& path, const std::string& what);

// Throws InputError if `dir` (its links followed) exists and is not a folder ("is a FIFO (named
// pipe), not a folder"). Creates nothing.
void check_folder_path(const std::string& dir, const std::string& what);

// Throws InputError unless `dir` is a folder (a link to one is followed) or can be created (it
// is), and a file can be created in it; used before long work so that a bad output fails at once.
void ensure_writable_directory(const std::string& dir, const std::string& what);

}  // namespace fopid
