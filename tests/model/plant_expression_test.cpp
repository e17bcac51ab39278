// The --plant expression parser: the issue's examples as exact term lists, rational results
// combined exactly, C's numbers, and every mistake refused in one line with its column.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "fopid/model/plant_expression.hpp"
#include "fopid/support/errors.hpp"
#include "support/test_support.hpp"
#include "support/term_lists.hpp"

namespace fopid {
namespace {

using testing_support::transfer;

TransferFunction parse(const std::string& text) { return parse_transfer_function(text, "--plant"); }

TEST(PlantExpression, TheIssuesExamples) {
  EXPECT_EQ(parse("1/(s+1)^3"), (transfer({1, 0}, {1, 3, 3, 2, 3, 1, 1, 0}, 0.0)));
  EXPECT_EQ(parse("66.16*exp(-1.93*s)/(12.72*s^0.5+1)"), (transfer({66.16, 0}, {12.72, 0.5, 1, 0}, 1.93)));
  EXPECT_EQ(parse("1/(0.8*s^2.2+0.5*s^0.9+1)"), (transfer({1, 0}, {0.8, 2.2, 0.5, 0.9, 1, 0}, 0.0)));
  EXPECT_EQ(parse("exp(-0.4286*s)/(s+1)"), (transfer({1, 0}, {1, 1, 1, 0}, 0.4286)));
  EXPECT_EQ(parse("1.0263/(s*(0.71*s+1))"), (transfer({1.0263, 0}, {0.71, 2, 1, 1}, 0.0)));
}

TEST(PlantExpression, EquivalentSpellingsGiveTheSameTransferFunction) {
  // Each side over s^4 + 1, so that the numerators alone may be improper.
  const auto same = [](const std::string& a, const std::string& b) {
    EXPECT_EQ(parse("(" + a + ")/(s^4+1)"), parse("(" + b + ")/(s^4+1)")) << a << " vs " << b;
  };
  same("1/(s+1)^3", "(s+1)^-3");
  same("1/(s+1)^3", "1 / ((s + 1) * (s + 1)^2)");
  same("1/(s+1)^3", "(s^3+3*s^2+3*s+1)^(-1)");
  same("1.0263/(s*(0.71*s+1))", "1.0263/(0.71*s^2+s)");
  same("1.0263/(s*(0.71*s+1))", "1.0263*s^-1/(0.71*s+1)");       // the common power of s cancelled
  same("s^0.5", "s^(1/2)");
  same("s^0.5", "(s^0.25)^2");
  same("2*s", "(4*s^2)^0.5");
  same("exp(-2*s)/(s+1)", "exp(-s*2)/(s+1)");
  same("exp(-2*s)/(s+1)", "exp(-(4*s)/2)*1/(1+s)");
  same("exp(-2*s)/(s+1)", "1/(s+1)*exp(-2*s)");
  same("-s+1", "1-s");
  same("2*-s", "-(2*s)");
  same("- -s", "s");
  same("s-s+1", "1");                                          // like powers merged, zeros dropped
  same("s^0.1*s^0.2+s^0.3", "2*s^0.3");                         // 0.1 + 0.2 is taken as 0.3
  same("0x10*s+0X1p-1", "16*s+0.5");                            // C's hexadecimal numbers
  same("1e-1*s+.5", "0.1*s+5e-1");
  same("5.*s+1.", "5*s+1");
  same("1/s+1/(s+1)", "(2*s+1)/(s^2+s)");                       // combined over the common denominator
  same("1/(s+1)+2/(s+1)", "3/(s+1)");                           // a shared denominator is kept
  same("exp(0)/(s+1)", "1/(s+1)");
}

struct Refusal {
  std::string text;
  std::string message;
};

TEST(PlantExpression, MistakesAreRefusedWithTheirColumn) {
  const std::vector<Refusal> cases = {
      {"", "--plant = \"\": column 1: expected a transfer function in s, got the end"},
      {"1/(s+", "--plant = \"1/(s+\": column 6: expected a number, s, exp( or '(', got the end"},
      {"1/(s+1", "--plant = \"1/(s+1\": column 7: expected an operator or ')' closing the '(' of column 3, got the end"},
      {"2s+1", "--plant = \"2s+1\": column 2: expected an operator (+ - * / ^) or the end, got 's'"},
      {"1/(x+1)", "--plant = \"1/(x+1)\": column 4: unknown name 'x' (the variable is s, the one function exp)"},
      {"s^2^3", "--plant = \"s^2^3\": column 4: expected an operator (+ - * / ^) or the end, got a second '^' (write a "
                "power of a power with parentheses)"},
      {"s^", "--plant = \"s^\": column 3: expected a number after '^', got the end"},
      {"s^(s)", "--plant = \"s^(s)\": column 3: expected a constant exponent (a number, without s or exp)"},
      {"(s+1)^0.5", "--plant = \"(s+1)^0.5\": column 6: only a single term (s, c*s^p, a number) may have a non-integer "
                    "or large power; a sum takes whole powers with |power| <= 64"},
      {"(-2)^0.5", "--plant = \"(-2)^0.5\": column 5: a negative number to a non-integer power"},
      {"1+exp(-s)", "--plant = \"1+exp(-s)\": column 2: exp(-L*s) must multiply the whole transfer function, not one "
                    "term of a sum"},
      {"1/exp(-s)", "--plant = \"1/exp(-s)\": column 2: exp(-L*s) cannot divide (1/exp(-L*s) would be a prediction, "
                    "not a dead time)"},
      {"exp(-s)^2", "--plant = \"exp(-s)^2\": column 8: exp(-L*s) cannot be raised to a power (give the whole dead "
                    "time in one exp)"},
      {"exp(-s)*exp(-s)", "--plant = \"exp(-s)*exp(-s)\": column 9: a second exp(): one exp(-L*s) factor is allowed (the "
                          "whole dead time)"},
      {"exp(s)/(s+1)", "--plant = \"exp(s)/(s+1)\": column 5: exp(1*s): the dead time L of exp(-L*s) must be >= 0 (a "
                       "positive argument would be a prediction)"},
      {"exp(-s^2)", "--plant = \"exp(-s^2)\": column 5: the argument of exp() must be -L*s (a number times s), for a "
                    "dead time L"},
      {"exp -s", "--plant = \"exp -s\": column 5: expected '(' after exp, got '-'"},
      {"1/(s-s)", "--plant = \"1/(s-s)\": column 2: division by zero"},
      {"s-s", "--plant = \"s-s\": the transfer function is 0 (its numerator has no term)"},
      {"1e999/s", "--plant = \"1e999/s\": column 1: number 1e999 is out of the range of a double (magnitudes from "
                  "2.2e-308 to 1.8e308, or 0)"},
      {"0x/s", "--plant = \"0x/s\": column 3: expected hexadecimal digits after 0x, got '/'"},
      {"1/(s+1)\xff", "--plant = \"1/(s+1)\\xFF\": column 8: expected an operator (+ - * / ^) or the end, got byte 0xFF"},
      {"1/(1e300*s+1)^2/1e-300", "--plant = \"1/(1e300*s+1)^2/1e-300\": column 14: a coefficient overflows (is not a "
                                 "finite double)"},
      // The plant's own rules, after the expression is read.
      {"s^2/(s+1)", "--plant = \"s^2/(s+1)\": numerator exponent 2 > highest denominator exponent 1: the plant must be "
                    "proper (|G| bounded at high frequency)"},
      {"1/(s+1)^11", "--plant = \"1/(s+1)^11\": denominator[0] exponent = 11: must be in [0, 10]"},
      {"1/(s^4.5+1)", "--plant = \"1/(s^4.5+1)\": denominator[0] exponent = 4.5: must be <= 4 in a polynomial with a "
                      "non-integer exponent (simulated as one fractional difference equation, whose rounding grows with "
                      "its order)"},
  };
  for (const Refusal& c : cases) {
    try {
      parse(c.text);
      ADD_FAILURE() << "accepted: " << c.text;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), c.message);
    }
  }
}

TEST(PlantExpression, BoundsKeepAnyInputCheap) {
  EXPECT_THROW(parse(std::string(101, '(') + "s" + std::string(101, ')')), InputError);
  EXPECT_NO_THROW(parse(std::string(99, '(') + "1/(s+1)" + std::string(99, ')')));  // 100 deep
  EXPECT_THROW(parse("1/(s+1)" + std::string(10000, ' ')), InputError);
  EXPECT_THROW(parse("1/(s+1)^65"), InputError);
  std::string many = "1/(1";
  for (int i = 1; i <= 300; ++i) many += "+s^" + std::to_string(i * 0.001);
  EXPECT_THROW(parse(many + ")"), InputError);  // 301 terms in one polynomial
}

// Random strings of the grammar's pieces and of bytes: each is a transfer function or an
// InputError, never a crash, a hang or another exception (the fuzzer does this at length).
TEST(PlantExpression, RandomInputsAreReadOrRefusedAsInputErrors) {
  const std::vector<std::string> pieces = {"s", "1", "0.5", "2.2", "1e3", "0x1p2", "+", "-", "*", "/", "^", "(",
                                           ")", "exp(", "exp(-", "*s)", " ", "s^0.5", "(s+1)", "^3", "^-2", ".", "e"};
  std::mt19937_64 random(23);
  const int count = testing_support::sized_for_build(20000, 2000);
  int accepted = 0;
  for (int i = 0; i < count; ++i) {
    std::string text;
    const std::size_t length = 1 + random() % 14;
    for (std::size_t k = 0; k < length; ++k) {
      if (random() % 10 == 0) {
        text += static_cast<char>(random() % 256);
      } else {
        text += pieces[random() % pieces.size()];
      }
    }
    try {
      const TransferFunction g = parse(text);
      ++accepted;
      EXPECT_NO_THROW(g.validate("again")) << text;
    } catch (const InputError&) {
    }
  }
  EXPECT_GT(accepted, count / 100);  // the generator does reach valid plants
}

}  // namespace
}  // namespace fopid
