#include "fopid/model/plant_expression.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

#include "fopid/support/errors.hpp"
#include "support/text.hpp"

namespace fopid {

namespace {

constexpr std::size_t kMaxLength = 10000;
constexpr int kMaxDepth = 100;
constexpr std::size_t kMaxTerms = 256;
constexpr double kMaxWorkingExponent = 1000.0;  // |p| while parsing; the plant's own rule is tighter
constexpr double kMaxWholePower = 64.0;
constexpr double kExponentTolerance = 1e-12;

using Polynomial = std::vector<PowerTerm>;  // exponents strictly decreasing, no zero coefficient

// numerator / denominator · e^{−L s} (has_delay: an exp() factor was given, even exp(0)).
struct Ratio {
  Polynomial numerator;
  Polynomial denominator{{1.0, 0.0}};
  bool has_delay = false;
  double delay_s = 0.0;
};

// The text of the expression for messages: one line, printable, at most 120 characters.
std::string shown(std::string_view text) {
  std::string out;
  for (std::size_t i = 0; i < text.size() && out.size() < 117; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += static_cast<char>(c);
    } else if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02X", c);
      out += hex;
    }
  }
  if (out.size() >= 117 && text.size() > 117) out += "...";
  return out;
}

bool near(double a, double b) { return std::fabs(a - b) <= kExponentTolerance * std::max(1.0, std::fabs(a)); }

// An exponent as it was meant: a whole number within 1e-12 is that number, and one within a few
// ulps of a decimal of 12 places is that decimal (0.1 + 0.2 is 0.3), so that like powers written
// differently merge; other values are kept as they are (1/3 stays 1/3).
double tidy(double exponent) {
  const double whole = std::round(exponent);
  if (near(exponent, whole)) return whole;
  const double decimal = std::round(exponent * 1e12) / 1e12;  // |exponent| <= 1000: exact in a double
  return std::fabs(decimal - exponent) <= 4 * std::numeric_limits<double>::epsilon() * std::fabs(exponent) ? decimal
                                                                                                           : exponent;
}

class Parser {
 public:
  Parser(std::string_view text, const std::string& where) : text_(text), where_(where) {}

  TransferFunction parse() {
    if (text_.size() > kMaxLength) {
      throw InputError(prefix() + ": longer than " + std::to_string(kMaxLength) + " bytes");
    }
    skip_spaces();
    if (at_end()) fail(position_, "expected a transfer function in s, got the end");
    Ratio value = expression();
    skip_spaces();
    if (!at_end()) fail_unexpected(position_, "an operator (+ - * / ^) or the end");
    return finish(std::move(value));
  }

 private:
  // ---- messages --------------------------------------------------------------------------
  std::string prefix() const { return where_ + " = \"" + shown(text_) + "\""; }

  [[noreturn]] void fail(std::size_t column, const std::string& message) const {
    throw InputError(prefix() + ": column " + std::to_string(column + 1) + ": " + message);
  }

  std::string found(std::size_t at) const {
    if (at >= text_.size()) return "the end";
    const auto c = static_cast<unsigned char>(text_[at]);
    if (c >= 0x21 && c < 0x7f) return std::string("'") + static_cast<char>(c) + "'";
    char hex[16];
    std::snprintf(hex, sizeof hex, "byte 0x%02X", c);
    return hex;
  }

  [[noreturn]] void fail_unexpected(std::size_t at, const std::string& expected) const {
    if (at < text_.size() && text_[at] == '^') {
      fail(at, "expected " + expected + ", got a second '^' (write a power of a power with parentheses)");
    }
    fail(at, "expected " + expected + ", got " + found(at));
  }

  // ---- characters ------------------------------------------------------------------------
  bool at_end() const { return position_ >= text_.size(); }
  char peek() const { return at_end() ? '\0' : text_[position_]; }
  void skip_spaces() {
    while (!at_end() && (text_[position_] == ' ' || text_[position_] == '\t')) ++position_;
  }
  static bool letter(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; }
  static bool digit(char c) { return c >= '0' && c <= '9'; }

  // ---- grammar ---------------------------------------------------------------------------
  Ratio expression() {
    skip_spaces();
    bool negative = false;
    if (peek() == '+' || peek() == '-') {
      negative = peek() == '-';
      ++position_;
    }
    Ratio value = product();
    if (negative) negate(value);
    while (true) {
      skip_spaces();
      const char op = peek();
      if (op != '+' && op != '-') return value;
      const std::size_t column = position_++;
      Ratio rhs = product();
      if (op == '-') negate(rhs);
      value = add(std::move(value), std::move(rhs), column);
    }
  }

  Ratio product() {
    Ratio value = factor();
    while (true) {
      skip_spaces();
      const char op = peek();
      if (op != '*' && op != '/') return value;
      const std::size_t column = position_++;
      Ratio rhs = factor();
      value = op == '*' ? multiply(std::move(value), std::move(rhs), column)
                        : divide(std::move(value), std::move(rhs), column);
    }
  }

  Ratio factor() {
    skip_spaces();
    bool negative = false;
    while (peek() == '+' || peek() == '-') {
      if (peek() == '-') negative = !negative;
      ++position_;
      skip_spaces();
    }
    Ratio value = power();
    if (negative) negate(value);
    return value;
  }

  Ratio power() {
    Ratio base = primary();
    skip_spaces();
    if (peek() != '^') return base;
    const std::size_t column = position_++;
    const double exponent = power_exponent();
    return raise(std::move(base), exponent, column);
  }

  // "(" expression ")" from the '(' at the current position; `opened` names it in the message.
  Ratio parenthesised(const std::string& opened) {
    enter(position_);
    ++position_;
    Ratio value = expression();
    skip_spaces();
    if (peek() != ')') fail_unexpected(position_, "an operator or ')' closing " + opened);
    ++position_;
    leave();
    return value;
  }

  std::string column_of_paren() const { return "the '(' of column " + std::to_string(position_ + 1); }

  double power_exponent() {
    skip_spaces();
    if (peek() == '(') {
      const std::size_t open = position_;
      const Ratio value = parenthesised(column_of_paren());
      const auto constant = constant_of(value);
      if (!constant) fail(open, "expected a constant exponent (a number, without s or exp)");
      return *constant;
    }
    bool negative = false;
    if (peek() == '+' || peek() == '-') {
      negative = peek() == '-';
      ++position_;
      skip_spaces();
    }
    if (!digit(peek()) && peek() != '.') fail_unexpected(position_, "a number after '^'");
    const double value = number();
    return negative ? -value : value;
  }

  Ratio primary() {
    skip_spaces();
    const char c = peek();
    if (digit(c) || c == '.') {
      Ratio r;
      r.numerator = {{number(), 0.0}};
      drop_zeros(r.numerator);
      return r;
    }
    if (c == '(') return parenthesised(column_of_paren());
    if (letter(c)) return named();
    fail_unexpected(position_, "a number, s, exp( or '('");
  }

  Ratio named() {
    const std::size_t start = position_;
    while (!at_end() && (letter(peek()) || digit(peek()))) ++position_;
    const std::string_view name = text_.substr(start, position_ - start);
    if (name == "s") {
      Ratio r;
      r.numerator = {{1.0, 1.0}};
      return r;
    }
    if (name != "exp") {
      fail(start, "unknown name '" + shown(name) + "' (the variable is s, the one function exp)");
    }
    if (exp_seen_) fail(start, "a second exp(): one exp(-L*s) factor is allowed (the whole dead time)");
    exp_seen_ = true;
    skip_spaces();
    if (peek() != '(') fail_unexpected(position_, "'(' after exp");
    const std::size_t open = position_;
    const Ratio argument = parenthesised("exp( of column " + std::to_string(start + 1));
    Ratio r;
    r.numerator = {{1.0, 0.0}};
    r.has_delay = true;
    r.delay_s = dead_time_of(argument, open + 1);
    return r;
  }

  double number() {
    const std::size_t start = position_;
    const char* first = text_.data() + position_;
    const char* last = text_.data() + text_.size();
    double value = 0.0;
    std::from_chars_result result{};
    if (last - first >= 2 && first[0] == '0' && (first[1] == 'x' || first[1] == 'X')) {
      result = std::from_chars(first + 2, last, value, std::chars_format::hex);
      if (result.ec == std::errc::invalid_argument) fail(start + 2, "expected hexadecimal digits after 0x, got " + found(start + 2));
    } else {
      result = std::from_chars(first, last, value, std::chars_format::general);
      if (result.ec == std::errc::invalid_argument) fail(start, "expected a number, got " + found(start));
    }
    position_ = static_cast<std::size_t>(result.ptr - text_.data());
    if (result.ec == std::errc::result_out_of_range || !std::isfinite(value)) {
      fail(start, "number " + shown(text_.substr(start, position_ - start)) +
                      " is out of the range of a double (magnitudes from 2.2e-308 to 1.8e308, or 0)");
    }
    return value;
  }

  void enter(std::size_t column) {
    if (++depth_ > kMaxDepth) fail(column, "nested deeper than " + std::to_string(kMaxDepth) + " parentheses");
  }
  void leave() { --depth_; }

  // ---- values ----------------------------------------------------------------------------
  static void drop_zeros(Polynomial& p) {
    p.erase(std::remove_if(p.begin(), p.end(), [](const PowerTerm& t) { return t.coefficient == 0.0; }), p.end());
  }

  // Sorted by decreasing exponent, exponents tidied, like powers merged, zeros dropped;
  // then the limits: finite coefficients, bounded exponents and term counts.
  void normalise(Polynomial& p, std::size_t column) const {
    for (PowerTerm& t : p) {
      if (std::fabs(t.exponent) <= kMaxWorkingExponent) t.exponent = tidy(t.exponent);
    }
    std::stable_sort(p.begin(), p.end(), [](const PowerTerm& a, const PowerTerm& b) { return a.exponent > b.exponent; });
    Polynomial merged;
    for (const PowerTerm& t : p) {
      if (!merged.empty() && near(merged.back().exponent, t.exponent)) {
        merged.back().coefficient += t.coefficient;
      } else {
        merged.push_back(t);
      }
    }
    drop_zeros(merged);
    for (const PowerTerm& t : merged) {
      if (!std::isfinite(t.coefficient)) fail(column, "a coefficient overflows (is not a finite double)");
      if (std::fabs(t.exponent) > kMaxWorkingExponent) {
        fail(column, "a power of s beyond +-" + format_double(kMaxWorkingExponent));
      }
    }
    if (merged.size() > kMaxTerms) {
      fail(column, "more than " + std::to_string(kMaxTerms) + " terms in one polynomial");
    }
    p = std::move(merged);
  }

  Polynomial sum(const Polynomial& a, const Polynomial& b, std::size_t column) const {
    Polynomial out = a;
    out.insert(out.end(), b.begin(), b.end());
    normalise(out, column);
    return out;
  }

  Polynomial times(const Polynomial& a, const Polynomial& b, std::size_t column) const {
    if (a.size() * b.size() > kMaxTerms * kMaxTerms) {
      fail(column, "more than " + std::to_string(kMaxTerms) + " terms in one polynomial");
    }
    Polynomial out;
    out.reserve(a.size() * b.size());
    for (const PowerTerm& x : a) {
      for (const PowerTerm& y : b) out.push_back({x.coefficient * y.coefficient, x.exponent + y.exponent});
    }
    normalise(out, column);
    return out;
  }

  static void negate(Ratio& r) {
    for (PowerTerm& t : r.numerator) t.coefficient = -t.coefficient;
  }

  Ratio add(Ratio a, Ratio b, std::size_t column) const {
    if (a.has_delay || b.has_delay) {
      fail(column, "exp(-L*s) must multiply the whole transfer function, not one term of a sum");
    }
    Ratio out;
    if (a.denominator == b.denominator) {
      out.numerator = sum(a.numerator, b.numerator, column);
      out.denominator = std::move(a.denominator);
    } else {
      out.numerator = sum(times(a.numerator, b.denominator, column), times(b.numerator, a.denominator, column), column);
      out.denominator = times(a.denominator, b.denominator, column);
    }
    return out;
  }

  Ratio multiply(Ratio a, Ratio b, std::size_t column) const {
    Ratio out;
    out.numerator = times(a.numerator, b.numerator, column);
    out.denominator = times(a.denominator, b.denominator, column);
    out.has_delay = a.has_delay || b.has_delay;
    out.delay_s = a.delay_s + b.delay_s;  // one of them is 0
    return out;
  }

  Ratio divide(Ratio a, Ratio b, std::size_t column) const {
    if (b.has_delay) fail(column, "exp(-L*s) cannot divide (1/exp(-L*s) would be a prediction, not a dead time)");
    if (b.numerator.empty()) fail(column, "division by zero");
    Ratio out;
    out.numerator = times(a.numerator, b.denominator, column);
    out.denominator = times(a.denominator, b.numerator, column);
    out.has_delay = a.has_delay;
    out.delay_s = a.delay_s;
    return out;
  }

  Ratio raise(Ratio base, double exponent, std::size_t column) const {
    if (base.has_delay) fail(column, "exp(-L*s) cannot be raised to a power (give the whole dead time in one exp)");
    if (base.numerator.empty()) {
      if (exponent <= 0) fail(column, "division by zero (0 to a power <= 0)");
      return base;
    }
    const bool whole = exponent == std::floor(exponent) && std::fabs(exponent) <= kMaxWholePower;
    if (base.numerator.size() == 1 && base.denominator.size() == 1) {
      // A single term (c1 s^p1)/(c2 s^p2) takes any real power.
      const double c = base.numerator[0].coefficient / base.denominator[0].coefficient;
      const double p = base.numerator[0].exponent - base.denominator[0].exponent;
      if (c < 0 && !whole) fail(column, "a negative number to a non-integer power");
      Ratio out;
      out.numerator = {{std::pow(c, exponent), p * exponent}};
      normalise(out.numerator, column);
      if (out.numerator.empty()) fail(column, "a power underflows to 0");
      return out;
    }
    if (!whole) {
      fail(column, "only a single term (s, c*s^p, a number) may have a non-integer or large power; a sum takes whole "
                   "powers with |power| <= " + format_double(kMaxWholePower));
    }
    auto n = static_cast<int>(std::fabs(exponent));
    Ratio out;
    out.numerator = {{1.0, 0.0}};
    Polynomial numerator_power = base.numerator, denominator_power = base.denominator;
    for (; n > 0; n >>= 1) {  // binary powers: at most 2 log2(64) products
      if (n & 1) {
        out.numerator = times(out.numerator, numerator_power, column);
        out.denominator = times(out.denominator, denominator_power, column);
      }
      if (n > 1) {
        numerator_power = times(numerator_power, numerator_power, column);
        denominator_power = times(denominator_power, denominator_power, column);
      }
    }
    if (exponent < 0) std::swap(out.numerator, out.denominator);
    return out;
  }

  // The value as a number, if it has no s and no delay.
  static std::optional<double> constant_of(const Ratio& r) {
    if (r.has_delay || r.denominator.size() != 1 || r.denominator[0].exponent != 0.0) return std::nullopt;
    if (r.numerator.empty()) return 0.0;
    if (r.numerator.size() != 1 || r.numerator[0].exponent != 0.0) return std::nullopt;
    return r.numerator[0].coefficient / r.denominator[0].coefficient;
  }

  // L of an argument −L s (L >= 0), or 0 for a zero argument.
  double dead_time_of(const Ratio& argument, std::size_t column) const {
    if (argument.has_delay) fail(column, "exp() inside exp()");
    if (argument.numerator.empty()) return 0.0;
    const bool monomial = argument.numerator.size() == 1 && argument.denominator.size() == 1;
    if (!monomial || argument.numerator[0].exponent - argument.denominator[0].exponent != 1.0) {
      fail(column, "the argument of exp() must be -L*s (a number times s), for a dead time L");
    }
    const double factor = argument.numerator[0].coefficient / argument.denominator[0].coefficient;
    if (!(factor <= 0) || !std::isfinite(factor)) {
      fail(column, "exp(" + format_double(factor) + "*s): the dead time L of exp(-L*s) must be >= 0 (a positive "
                   "argument would be a prediction)");
    }
    return -factor;
  }

  TransferFunction finish(Ratio value) const {
    if (value.numerator.empty()) {
      throw InputError(prefix() + ": the transfer function is 0 (its numerator has no term)");
    }
    // Cancel the common power of s: the lowest exponent of both sides becomes 0.
    double lowest = value.numerator.back().exponent;
    lowest = std::min(lowest, value.denominator.back().exponent);
    const auto shifted = [lowest](const Polynomial& p) {
      Polynomial out;
      for (const PowerTerm& t : p) {
        const double exponent = t.exponent - lowest;
        out.push_back({t.coefficient, tidy(exponent)});
      }
      return out;
    };
    TransferFunction g;
    g.numerator = shifted(value.numerator);
    g.denominator = shifted(value.denominator);
    g.delay_s = value.delay_s;
    g.validate(prefix());
    return g;
  }

  std::string_view text_;
  const std::string& where_;
  std::size_t position_ = 0;
  int depth_ = 0;
  bool exp_seen_ = false;
};

}  // namespace

TransferFunction parse_transfer_function(std::string_view text, const std::string& where) {
  return Parser(text, where).parse();
}

}  // namespace fopid
