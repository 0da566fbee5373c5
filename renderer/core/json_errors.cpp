#include "core/json_errors.h"

#include <algorithm>
#include <cstdio>

namespace prism {

std::string jsonErrorMessage(const std::string& exceptionWhat) {
    std::string what = exceptionWhat;
    unsigned long line = 0, column = 0;
    int consumed = 0;
    const size_t at = what.find("parse error at line ");
    const std::string overflow = "number overflow parsing '";
    if (at != std::string::npos &&
        std::sscanf(what.c_str() + at, "parse error at line %lu, column %lu: %n", &line, &column, &consumed) == 2 &&
        consumed > 0) {
        what = "line " + std::to_string(line) + " column " + std::to_string(column) + ": " + what.substr(at + size_t(consumed));
    } else if (const size_t o = what.find(overflow); o != std::string::npos && what.back() == '\'') {
        what = "number " + what.substr(o + overflow.size(), what.size() - 1 - o - overflow.size()) + " is out of range";
    } else if (auto close = what.find("] "); what.rfind("[json.exception", 0) == 0 && close != std::string::npos) {
        what = what.substr(close + 2);
    }
    std::replace(what.begin(), what.end(), '\n', ' ');
    return what;
}

std::string floatRangeMessage(const std::string& written) {
    return "number " + written + " is beyond single precision's range (about 3.4e38)";
}

std::string jsonPointerKey(const std::string& key) {
    std::string out;
    for (char c : key) {
        if (c == '~') out += "~0";
        else if (c == '/') out += "~1";
        else out += c;
    }
    return out;
}

}  // namespace prism
