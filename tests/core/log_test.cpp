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
