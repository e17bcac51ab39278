#pragma once
// What a libFuzzer target of the project checks of every input: that a loader answers a bad input
// with an InputError and nothing else, and that a broken property aborts the run (libFuzzer
// then keeps the input); and the JSON document of an input, parsed as the tool parses files.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "fopid/support/errors.hpp"
#include "support/json_reader.hpp"  // parse_json_text, as read_json_file parses

namespace fopid::fuzzing {

template <typename Load>
void expect_only_input_errors(const char* what, Load load) {
  try {
    load();
  } catch (const InputError&) {
    // the expected answer to a bad input
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s threw something else than InputError: %s\n", what, e.what());
    std::abort();
  } catch (...) {
    std::fprintf(stderr, "%s threw something else than an exception\n", what);
    std::abort();
  }
}

[[noreturn]] inline void broken(const char* what) {
  std::fprintf(stderr, "%s\n", what);
  std::abort();
}

// The document of a file's text as read_json_file reads it, or none: parse errors and number
// overflows are InputErrors there, and a key given twice is one here already.
inline std::optional<nlohmann::json> json_document(const std::string& text) {
  try {
    return parse_json_text(text, "fuzz.json");
  } catch (const nlohmann::json::exception&) {
    return std::nullopt;
  } catch (const InputError&) {
    return std::nullopt;
  }
}

}  // namespace fopid::fuzzing
