#pragma once
// The text form of a transfer function, as a control engineer writes it (`--plant EXPR`):
//
//   "1/(s+1)^3"   "66.16*exp(-1.93*s)/(12.72*s^0.5+1)"   "1/(0.8*s^2.2+0.5*s^0.9+1)"
//   "exp(-0.4286*s)/(s+1)"   "1.0263/(s*(0.71*s+1))"
//
// Grammar (spaces and tabs ignored anywhere between tokens):
//   expression := ['+'|'-'] product (('+'|'-') product)*
//   product    := factor (('*'|'/') factor)*
//   factor     := ('+'|'-')* power
//   power      := primary ['^' exponent]
//   primary    := number | 's' | '(' expression ')' | 'exp' '(' expression ')'
//   exponent   := ['+'|'-'] number | '(' ['+'|'-'] number ')'
// Numbers are C's: decimal ("2", ".5", "1e-3", "5.") or hexadecimal ("0x10", "0x1.8p1"), finite.
// Values are ratios of sums of c s^p, combined exactly (a sum over a common denominator, products
// and quotients of both sides), with like powers merged (an exponent within 1e-12 of a whole
// number is that number, one within a few ulps of a 12-place decimal that decimal, and exponents
// within 1e-12 of each other are one) and zero terms dropped; a final common power of s is
// cancelled so that the lowest exponent is 0. A real power is allowed on a single term (s^0.5,
// (2*s)^1.5, 10^-3); a sum takes whole powers only ((s+1)^3, (s+1)^-2), |power| <= 64. One
// exp(-L*s) factor is allowed, multiplying the whole transfer function (not a term of a sum, not
// in a divisor, not under a power), its argument a multiple −L s with L >= 0.
//
// Anything else is an InputError, one line naming the column (1-based, in bytes) and what was
// expected: `--plant = "1/(s+": column 6: expected a number, s, exp( or '(', got the end`. Any
// bytes are safe: bounded nesting (100), length (10 000 bytes), term counts (256 a polynomial)
// and exponents, so no input crashes or hangs the parser (tests/fuzz/plant_expression_fuzzer.cpp).
// The result is validated (TransferFunction::validate) with the same prefix.
#include <string>
#include <string_view>

#include "fopid/model/transfer_function.hpp"

namespace fopid {

// `where` names the text's source in messages ("--plant", a file's field).
TransferFunction parse_transfer_function(std::string_view text, const std::string& where);

}  // namespace fopid
