#pragma once
// Strict reading of JSON objects (internal).
//
// Every user-facing file goes through an ObjectReader: a field that is missing, of the wrong type,
// non-finite or out of range, and a key that nobody asked for (a typo), is an InputError that
// names the file, the field's path, the value and the rule:
//   circle.json: robot.mass_kg = -1: must be > 0
#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "fopid/support/input_file.hpp"  // read_json_file

namespace fopid {

// A range rule for numbers: lower/upper bounds, each inclusive or not.
struct NumberRule {
  std::optional<double> min;
  bool min_inclusive = true;
  std::optional<double> max;
  bool max_inclusive = true;

  static NumberRule any() { return {}; }
  static NumberRule positive() { return {0.0, false, std::nullopt, true}; }
  static NumberRule non_negative() { return {0.0, true, std::nullopt, true}; }
  static NumberRule closed(double lo, double hi) { return {lo, true, hi, true}; }
  bool accepts(double v) const;
  std::string describe() const;  // "must be > 0", "must be in [0, 1]", "must be a finite number"
};

// Reads the fields of one JSON object; the file name and the object's path make the messages.
class ObjectReader {
 public:
  // Throws InputError if `j` is not an object.
  ObjectReader(const nlohmann::json& j, std::string file, std::string path);

  double number(const std::string& key, const NumberRule& rule) const;
  // Absent or null gives nullopt.
  std::optional<double> optional_number(const std::string& key, const NumberRule& rule) const;
  // A whole number within [min, max]. Integers are compared exactly (no rounding through double).
  long long integer(const std::string& key, long long min, long long max) const;
  // A whole number within [0, max], for values that use the whole of uint64 (seeds).
  std::uint64_t unsigned_integer(const std::string& key, std::uint64_t max) const;
  std::string string(const std::string& key) const;
  std::optional<std::string> optional_string(const std::string& key) const;
  bool has(const std::string& key) const;
  // The raw value of a field, for nested objects and arrays; marks the key as used.
  const nlohmann::json& field(const std::string& key) const;
  // A reader for a nested object field.
  ObjectReader object(const std::string& key) const;
  // The same for an optional one: absent gives nullopt (and the key still counts as known).
  std::optional<ObjectReader> optional_object(const std::string& key) const;
  // Readers for the elements of a non-empty array of objects ("reference.segments[2]").
  std::vector<ObjectReader> object_array(const std::string& key) const;
  // A fixed-length array of numbers each following `rule`.
  std::vector<double> numbers(const std::string& key, std::size_t count, const NumberRule& rule) const;

  // Throws InputError for the first key that no call above asked for.
  void finish() const;

  // "circle.json: robot.mass_kg" — the prefix of every message about `key`.
  std::string where(const std::string& key) const;
  [[noreturn]] void fail(const std::string& key, const std::string& message) const;

 private:
  const nlohmann::json& require(const std::string& key) const;
  double check_number(const std::string& key, const nlohmann::json& value,
                      const NumberRule& rule) const;

  const nlohmann::json& json_;
  std::string file_;
  std::string path_;
  mutable std::set<std::string> used_;
};

// The value as the user wrote it, for messages: short, one line.
std::string json_excerpt(const nlohmann::json& value);
// "number", "string", "object", ... for "must be a number, got string".
std::string json_type_name(const nlohmann::json& value);

// Parses JSON text strictly: besides what the grammar refuses, a key given twice in one object
// is an InputError "<source>: robot.mass_kg: key given twice in one object (...)". (JSON leaves
// duplicates undefined and readers disagree on which one wins, so a file with one means two
// different things.) Throws nlohmann::json::parse_error / out_of_range for bad syntax and for
// numbers that overflow a double; read_json_file (input_file.hpp) turns those into InputErrors.
nlohmann::json parse_json_text(std::string_view text, const std::string& source);


}  // namespace fopid
