#pragma once
// Output files are written to a temporary name beside the target and renamed over it, so an
// interrupted run never leaves a half-written file and a failed run leaves the old one untouched.
#include <string>
#include <string_view>

namespace fopid {

// Creates missing parent folders. Throws InputError "<what> = <path>: cannot write: <reason>";
// `what` names what the path came from (a field, or the program's flag).
void write_file_atomically(const std::string& path, std::string_view content,
                           const std::string& what);

// Throws InputError "<what> = <path>: cannot write: <reason>" unless a file can be written at
// `path` (the folders are created, and a probe file beside it is created and removed); leaves
// an existing file at `path` untouched. Used before long work so that a bad output fails at once.
void check_writable_file(const std::string& path, const std::string& what);

// Throws InputError unless `dir` exists as a folder (or can be created) and a file can be
// created in it; used before long work so that a bad output fails at once. Messages as above.
void ensure_writable_directory(const std::string& dir, const std::string& what);

}  // namespace fopid
