// What reaches stderr: one printable line, whatever bytes a file name or a JSON key brought in.
#include <gtest/gtest.h>

#include <string>

#include "core/json_errors.h"
#include "core/log.h"

namespace prism {
namespace {

TEST(Log, PrintableIsOneLineWithControlBytesSpelledOut) {
    EXPECT_EQ(log::printable("a\nb\r\tc"), "a b  c");
    EXPECT_EQ(log::printable(std::string("key\x1b[31mred\x7f", 12)), "key\\x1b[31mred\\x7f");
    EXPECT_EQ(log::printable(std::string("nul\0end", 7)), "nul\\x00end");
    EXPECT_EQ(log::printable("caf\xc3\xa9 \xe2\x9c\x93"), "caf\xc3\xa9 \xe2\x9c\x93");  // UTF-8 stays
    EXPECT_EQ(log::printable("\xf0\x9f\x98\x80!"), "\xf0\x9f\x98\x80!");                      // 4 bytes too
    // Bytes that are not UTF-8 are spelled out: a Latin-1 name, a stray continuation byte, a sequence cut short,
    // an overlong form, a surrogate, a code point past U+10FFFF.
    EXPECT_EQ(log::printable("k\xc6.json"), "k\\xc6.json");
    EXPECT_EQ(log::printable("a\x80" "b"), "a\\x80b");
    EXPECT_EQ(log::printable("cut \xe2\x9c"), "cut \\xe2\\x9c");
    EXPECT_EQ(log::printable("\xc0\xaf"), "\\xc0\\xaf");
    EXPECT_EQ(log::printable("\xed\xa0\x80"), "\\xed\\xa0\\x80");
    EXPECT_EQ(log::printable("\xf4\x90\x80\x80"), "\\xf4\\x90\\x80\\x80");
}

TEST(JsonErrors, SyntaxOverflowAndOtherTexts) {
    EXPECT_EQ(jsonErrorMessage("[json.exception.parse_error.101] parse error at line 3, column 1: syntax error "
                               "while parsing value - unexpected '}'"),
              "line 3 column 1: syntax error while parsing value - unexpected '}'");
    EXPECT_EQ(jsonErrorMessage("[json.exception.out_of_range.406] number overflow parsing '-1e999'"),
              "number -1e999 is out of range");
    EXPECT_EQ(jsonErrorMessage("[json.exception.type_error.302] type must be number, but is string"),
              "type must be number, but is string");
}

}  // namespace
}  // namespace prism
