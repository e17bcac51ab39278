// UTF-8 text (src/support/utf8.cpp): RFC 3629's valid sequences kept, every other byte escaped.
#include <gtest/gtest.h>

#include <string>

#include "fopid/support/utf8.hpp"

namespace fopid {
namespace {

TEST(Utf8, ValidSequencesOfEveryLengthAreKept) {
  // ASCII, é (2 bytes), € (3), U+1D11E (4), and the edges U+007F, U+0080, U+FFFF, U+10FFFF.
  for (const std::string text : {"plain", "caf\xc3\xa9", "\xe2\x82\xac", "\xf0\x9d\x84\x9e", "\x7f",
                                 "\xc2\x80", "\xef\xbf\xbf", "\xf4\x8f\xbf\xbf", ""}) {
    EXPECT_TRUE(is_valid_utf8(text)) << text;
    EXPECT_EQ(escape_invalid_utf8(text), text);
  }
}

TEST(Utf8, EveryByteOutsideAValidSequenceIsEscaped) {
  const struct {
    std::string text, escaped;
  } cases[] = {
      {"r\xff.json", "r\\xff.json"},                 // never a UTF-8 byte
      {"\xfe", "\\xfe"},
      {"\x80x", "\\x80x"},                            // a continuation byte alone
      {"\xc0\x80", "\\xc0\\x80"},                     // overlong NUL
      {"\xe0\x80\xaf", "\\xe0\\x80\\xaf"},            // overlong three-byte form
      {"\xed\xa0\x80", "\\xed\\xa0\\x80"},            // a UTF-16 surrogate
      {"\xf4\x90\x80\x80", "\\xf4\\x90\\x80\\x80"},   // above U+10FFFF
      {"\xe2\x82", "\\xe2\\x82"},                     // cut short
      {"\xc3\xa9\xff\xc3\xa9", "\xc3\xa9\\xff\xc3\xa9"},  // valid around an invalid byte
  };
  for (const auto& c : cases) {
    EXPECT_FALSE(is_valid_utf8(c.text)) << c.escaped;
    EXPECT_EQ(escape_invalid_utf8(c.text), c.escaped);
    EXPECT_TRUE(is_valid_utf8(escape_invalid_utf8(c.text)));
  }
}

}  // namespace
}  // namespace fopid
