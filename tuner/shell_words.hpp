#pragma once
// Command lines as a shell reads them back: the `command` recorded in result files and reports
// can be copied, pasted and run again, whatever the paths hold (spaces, quotes, $, *, newlines).
#include <string>
#include <vector>

namespace fopid::cli {

// `word` as one shell word that reads back as exactly `word`: as it is when made only of
// letters, digits and _ @ % + = : , . / - (and not empty); otherwise in single quotes, a quote
// inside written '\''; and a word with a control character (a newline, a tab, ...) or a byte that
// is not UTF-8 in bash's $'...' form (\n, \xff), so that the command stays on one line and is
// UTF-8 text (result files are JSON).
std::string shell_quote(const std::string& word);

// `program` and the quoted `arguments`, separated by spaces.
std::string shell_command(const std::string& program, const std::vector<std::string>& arguments);

}  // namespace fopid::cli
