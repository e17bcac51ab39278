#pragma once
// Reading a file the user named as an input (--scenario, --robot, --uncertainty, --gains,
// --initial, --resume, --validate-gains, --reference-gains, the result, metrics, study and
// analysis files of plot, report and analyze): every one goes through read_input_file, so every
// input flag answers a device, a huge file or a silent pipe the same way.
//
// What is read:
//   - a regular file (a symbolic link is followed), of at most kMaxInputFileBytes;
//   - a pipe or FIFO (named pipe), such as bash's process substitution `--scenario <(cat x.json)`
//     (/dev/fd/63): read to its end, at most kMaxInputFileBytes. A pipe that stays silent for
//     `wait_s` (kInputWaitSeconds by default) — no writer opens it, or its writer sends nothing
//     more and does not close it — is refused rather than waited on for ever: a FIFO nobody
//     writes to would hang the program silently.
// What is refused, with an InputError naming the path and the rule:
//   - a path that does not exist, a folder, a character or block device (/dev/zero,
//     /dev/urandom, a terminal), a socket: a device can be endless and reading it is never what
//     was meant;
//   - a file or pipe larger than kMaxInputFileBytes (a study file of about 19 000 runs; the
//     committed study of 210 runs is 2.9 MB), refused before it is read when its size is known;
//   - a file that cannot be read (permissions, an I/O error), with the system's reason.
#include <cstddef>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace fopid {

inline constexpr std::size_t kMaxInputFileBytes = std::size_t{256} << 20;  // 256 MiB
inline constexpr double kInputWaitSeconds = 10.0;

// The whole content of `path`. `expected` names what the file should be, for the messages
// ("x: is a directory, not a JSON file"). Throws InputError.
std::string read_input_file(const std::string& path, std::string_view expected = "JSON file",
                            double wait_s = kInputWaitSeconds);

// The JSON document of the input file `path`, read with read_input_file and parsed strictly (a key
// given twice in one object is refused: JSON leaves it undefined). Throws InputError naming the
// file when it cannot be read as an input, is empty, is not valid JSON (with the parser's
// position; bytes that are not UTF-8 shown as \xHH) or has a duplicate key.
nlohmann::json read_json_file(const std::string& path);

}  // namespace fopid
