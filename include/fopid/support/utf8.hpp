#pragma once
// UTF-8 text and the bytes that are not: JSON (every file the tool writes, every `eval` answer)
// holds UTF-8 only, and a terminal shows stray bytes as garbage, so text that came from a user
// (a file name, a flag's value, an input line) is checked or escaped before it is shown or
// recorded.
//
// Valid UTF-8 is RFC 3629's: sequences of 1 to 4 bytes, no overlong forms, no UTF-16
// surrogates (U+D800 … U+DFFF), nothing above U+10FFFF.
#include <string>
#include <string_view>

namespace fopid {

bool is_valid_utf8(std::string_view text);

// `text` with every byte that is not part of a valid UTF-8 sequence written as the four
// characters \xHH (two lower-case hex digits); valid sequences are kept as they are. The result
// is valid UTF-8, and equal to `text` when `text` is.
std::string escape_invalid_utf8(std::string_view text);

}  // namespace fopid
