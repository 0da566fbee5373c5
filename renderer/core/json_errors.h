// nlohmann::json's exception texts and JSON pointers in the wording of Prism's messages, shared by every JSON
// reader (scene files, input scripts, ibl.json manifests, the glTF pre-check). Strings in, a string out: core has
// no JSON library.
#pragma once
#include <string>

namespace prism {

// "[json.exception.parse_error.101] parse error at line 3, column 1: syntax error ..." becomes
// "line 3 column 1: syntax error ...", and "[json.exception.out_of_range.406] number overflow parsing '1e999'"
// (a number beyond a double, which the parser reports without a position) "number 1e999 is out of range".
// Other texts lose their bracketed id. Always one line.
std::string jsonErrorMessage(const std::string& exceptionWhat);

// A number the file writes as `written` (its JSON text) that a float cannot hold: "number 1e39 is beyond single
// precision's range (about 3.4e38)", the same in every reader that takes floats.
std::string floatRangeMessage(const std::string& written);

// A key as a JSON pointer token (RFC 6901: "~" is written "~0" and "/" "~1").
std::string jsonPointerKey(const std::string& key);

}  // namespace prism
