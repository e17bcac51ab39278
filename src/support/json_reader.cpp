#include "support/json_reader.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "fopid/support/errors.hpp"
#include "support/text.hpp"

namespace fopid {

bool NumberRule::accepts(double v) const {
  if (!std::isfinite(v)) return false;
  if (min && (min_inclusive ? v < *min : v <= *min)) return false;
  if (max && (max_inclusive ? v > *max : v >= *max)) return false;
  return true;
}

std::string NumberRule::describe() const {
  if (min && max) {
    return "must be in " + std::string(min_inclusive ? "[" : "(") + format_double(*min) + ", " +
           format_double(*max) + (max_inclusive ? "]" : ")");
  }
  if (min) return std::string("must be ") + (min_inclusive ? ">= " : "> ") + format_double(*min);
  if (max) return std::string("must be ") + (max_inclusive ? "<= " : "< ") + format_double(*max);
  return "must be a finite number";
}

std::string json_type_name(const nlohmann::json& value) {
  if (value.is_number()) return "number";
  return value.type_name();
}

std::string json_excerpt(const nlohmann::json& value) {
  std::string text = value.dump();
  if (text.size() > 60) text = text.substr(0, 57) + "...";
  return text;
}

ObjectReader::ObjectReader(const nlohmann::json& j, std::string file, std::string path)
    : json_(j), file_(std::move(file)), path_(std::move(path)) {
  if (!json_.is_object()) {
    const std::string name = path_.empty() ? std::string("top level") : path_;
    throw InputError(file_ + ": " + name + " = " + json_excerpt(json_) +
                     ": must be a JSON object, got " + json_type_name(json_));
  }
}

std::string ObjectReader::where(const std::string& key) const {
  return file_ + ": " + (path_.empty() ? key : path_ + "." + key);
}

void ObjectReader::fail(const std::string& key, const std::string& message) const {
  throw InputError(where(key) + message);
}

bool ObjectReader::has(const std::string& key) const { return json_.contains(key); }

const nlohmann::json& ObjectReader::require(const std::string& key) const {
  used_.insert(key);
  const auto it = json_.find(key);
  if (it == json_.end()) fail(key, ": missing (a required field)");
  return *it;
}

double ObjectReader::check_number(const std::string& key, const nlohmann::json& value,
                                  const NumberRule& rule) const {
  if (!value.is_number()) {
    fail(key, " = " + json_excerpt(value) + ": must be a number, got " + json_type_name(value));
  }
  const double v = value.get<double>();
  if (!rule.accepts(v)) {
    fail(key, " = " + json_excerpt(value) + ": " + (std::isfinite(v) ? rule.describe()
                                                                      : "must be a finite number"));
  }
  return v;
}

double ObjectReader::number(const std::string& key, const NumberRule& rule) const {
  return check_number(key, require(key), rule);
}

std::optional<double> ObjectReader::optional_number(const std::string& key,
                                                    const NumberRule& rule) const {
  used_.insert(key);
  const auto it = json_.find(key);
  if (it == json_.end() || it->is_null()) return std::nullopt;
  return check_number(key, *it, rule);
}

namespace {

// "[min, max]". Appended piece by piece: `"[" + std::to_string(min)` trips a false -Wrestrict
// in g++ 12.
template <typename Integer>
std::string closed_range(Integer min, Integer max) {
  std::string range = "[";
  range.append(std::to_string(min)).append(", ").append(std::to_string(max)).append("]");
  return range;
}

}  // namespace

long long ObjectReader::integer(const std::string& key, long long min, long long max) const {
  const nlohmann::json& value = require(key);
  const std::string range = closed_range(min, max);
  if (!value.is_number()) {
    fail(key, " = " + json_excerpt(value) + ": must be a whole number, got " +
                  json_type_name(value));
  }
  // Integers as written are compared exactly: through a double, 2^53 + 1 would read as 2^53.
  if (value.is_number_unsigned()) {
    const auto v = value.get<std::uint64_t>();
    if (max < 0 || v > static_cast<std::uint64_t>(max) || static_cast<long long>(v) < min) {
      fail(key, " = " + json_excerpt(value) + ": must be in " + range);
    }
    return static_cast<long long>(v);
  }
  if (value.is_number_integer()) {
    const auto v = value.get<long long>();
    if (v < min || v > max) fail(key, " = " + json_excerpt(value) + ": must be in " + range);
    return v;
  }
  const double v = value.get<double>();
  if (!std::isfinite(v) || v != std::floor(v)) {
    fail(key, " = " + json_excerpt(value) + ": must be a whole number in " + range);
  }
  // A whole number written as a float ("4e3"): only where a double holds it exactly.
  if (v < static_cast<double>(min) || v > static_cast<double>(max) || std::fabs(v) > 0x1p53) {
    fail(key, " = " + json_excerpt(value) + ": must be in " + range);
  }
  return static_cast<long long>(v);
}

std::uint64_t ObjectReader::unsigned_integer(const std::string& key, std::uint64_t max) const {
  const nlohmann::json& value = require(key);
  const std::string range = closed_range(std::uint64_t{0}, max);
  if (value.is_number_unsigned()) {
    const auto v = value.get<std::uint64_t>();
    if (v > max) fail(key, " = " + json_excerpt(value) + ": must be in " + range);
    return v;
  }
  if (value.is_number_integer()) {  // nlohmann keeps non-negative integers unsigned: v < 0
    fail(key, " = " + json_excerpt(value) + ": must be in " + range);
  }
  if (value.is_number_float()) {
    const double v = value.get<double>();
    if (std::isfinite(v) && v == std::floor(v) && v >= 0 && v <= 0x1p53 &&
        static_cast<std::uint64_t>(v) <= max) {
      return static_cast<std::uint64_t>(v);
    }
    fail(key, " = " + json_excerpt(value) + ": must be a whole number in " + range);
  }
  fail(key, " = " + json_excerpt(value) + ": must be a whole number, got " + json_type_name(value));
}

std::string ObjectReader::string(const std::string& key) const {
  const nlohmann::json& value = require(key);
  if (!value.is_string()) {
    fail(key, " = " + json_excerpt(value) + ": must be a string, got " + json_type_name(value));
  }
  return value.get<std::string>();
}

std::optional<std::string> ObjectReader::optional_string(const std::string& key) const {
  if (!json_.contains(key)) {
    used_.insert(key);
    return std::nullopt;
  }
  return string(key);
}

const nlohmann::json& ObjectReader::field(const std::string& key) const { return require(key); }

ObjectReader ObjectReader::object(const std::string& key) const {
  const nlohmann::json& value = require(key);
  if (!value.is_object()) {
    fail(key, " = " + json_excerpt(value) + ": must be a JSON object, got " +
                  json_type_name(value));
  }
  return ObjectReader(value, file_, path_.empty() ? key : path_ + "." + key);
}

std::optional<ObjectReader> ObjectReader::optional_object(const std::string& key) const {
  if (!json_.contains(key)) {
    used_.insert(key);
    return std::nullopt;
  }
  return object(key);
}

std::vector<ObjectReader> ObjectReader::object_array(const std::string& key) const {
  const nlohmann::json& value = require(key);
  if (!value.is_array() || value.empty()) {
    fail(key, " = " + json_excerpt(value) + ": must be a non-empty array of objects");
  }
  std::vector<ObjectReader> readers;
  const std::string prefix = path_.empty() ? key : path_ + "." + key;
  for (std::size_t i = 0; i < value.size(); ++i) {
    readers.emplace_back(value[i], file_, prefix + "[" + std::to_string(i) + "]");
  }
  return readers;
}

std::vector<double> ObjectReader::numbers(const std::string& key, std::size_t count,
                                          const NumberRule& rule) const {
  const nlohmann::json& value = require(key);
  if (!value.is_array() || value.size() != count) {
    fail(key, " = " + json_excerpt(value) + ": must be an array of " + std::to_string(count) +
                  " numbers");
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < count; ++i) {
    out.push_back(check_number(key + "[" + std::to_string(i) + "]", value[i], rule));
  }
  return out;
}

void ObjectReader::finish() const {
  for (const auto& [key, value] : json_.items()) {
    if (used_.count(key) == 0) {
      std::string known;
      for (const std::string& k : used_) known += (known.empty() ? "" : ", ") + k;
      fail(key, " = " + json_excerpt(value) + ": unknown field (known here: " + known + ")");
    }
  }
}

namespace {

// Builds the document from nlohmann's SAX events as its own parser does, and refuses a key given
// twice in one object, naming its path ("reference.segments[1].v_m_s"). (nlohmann's parse
// callback could see the keys too, but its parser with a callback takes quadratic time in an
// array's length: 16 s instead of 0.35 s for a 7 MB eval batch line.)
class StrictDocumentBuilder {
 public:
  using json = nlohmann::json;

  StrictDocumentBuilder(json& root, const std::string& source) : root_(root), source_(source) {}

  bool null() { return add(nullptr); }
  bool boolean(bool value) { return add(value); }
  bool number_integer(json::number_integer_t value) { return add(value); }
  bool number_unsigned(json::number_unsigned_t value) { return add(value); }
  bool number_float(json::number_float_t value, const json::string_t& /*text*/) { return add(value); }
  bool string(json::string_t& value) { return add(std::move(value)); }
  bool binary(json::binary_t& value) { return add(json::binary(std::move(value))); }
  bool start_object(std::size_t /*size*/) { return open(json::object()); }
  bool start_array(std::size_t /*size*/) { return open(json::array()); }
  bool end_object() { return close(); }
  bool end_array() { return close(); }

  bool key(json::string_t& key) {
    auto& object = open_.back().value->get_ref<json::object_t&>();
    const auto [at, inserted] = object.emplace(std::move(key), nullptr);  // one look-up
    if (!inserted) {
      throw InputError(source_ + ": " + path(&at->first) + ": key given twice in one object (each "
                       "key must appear once; JSON readers disagree on which one counts)");
    }
    open_.back().key = &at->first;  // a map's keys stay where they are
    next_ = &at->second;
    return true;
  }

  // A syntax error or a number that overflows: the parser's own exception, as json::parse throws.
  [[noreturn]] bool parse_error(std::size_t /*position*/, const std::string& /*token*/,
                                const json::exception& error) {
    if (const auto* e = dynamic_cast<const json::parse_error*>(&error)) throw *e;
    if (const auto* e = dynamic_cast<const json::out_of_range*>(&error)) throw *e;
    throw std::runtime_error(error.what());
  }

 private:
  struct Open {
    json* value;                     // an object or array being read
    const std::string* key = nullptr;  // objects: the key whose value is being read
  };

  // Places a value: the document itself, the next element of the open array, or the value of
  // the key just read.
  template <typename Value>
  json* place(Value&& value) {
    if (open_.empty()) {
      root_ = json(std::forward<Value>(value));
      return &root_;
    }
    json& container = *open_.back().value;
    if (container.is_array()) {
      container.emplace_back(std::forward<Value>(value));
      return &container.back();  // stays valid: nothing is added to the array while it is open
    }
    *next_ = json(std::forward<Value>(value));
    return next_;
  }

  template <typename Value>
  bool add(Value&& value) {
    place(std::forward<Value>(value));
    return true;
  }

  bool open(json&& empty) {
    open_.push_back({place(std::move(empty))});
    return true;
  }

  bool close() {
    open_.pop_back();
    return true;
  }

  std::string path(const std::string* last_key) const {
    std::string out;
    for (std::size_t i = 0; i < open_.size(); ++i) {
      const Open& o = open_[i];
      if (o.value->is_array()) {
        out += "[" + std::to_string(o.value->size() - 1) + "]";
      } else {
        const std::string& key = i + 1 == open_.size() ? *last_key : *o.key;
        out += (out.empty() ? "" : ".") + key;
      }
    }
    return out;
  }

  json& root_;
  const std::string& source_;
  std::vector<Open> open_;
  json* next_ = nullptr;
};

}  // namespace

nlohmann::json parse_json_text(std::string_view text, const std::string& source) {
  nlohmann::json document;
  StrictDocumentBuilder builder(document, source);
  nlohmann::json::sax_parse(text, &builder);
  return document;
}

}  // namespace fopid
