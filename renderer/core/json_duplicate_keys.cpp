#include "core/json_duplicate_keys.h"

#include <algorithm>

#include "core/json_errors.h"
#include "core/log.h"

namespace prism {

void DuplicateKeys::warn(const std::filesystem::path& file) const {
    if (found.empty()) return;
    std::string keys;
    for (const std::string& k : found) keys += (keys.empty() ? "" : ", ") + k;
    PRISM_WARN("%s: keys given twice, the last value used: %s", file.c_str(), keys.c_str());
}

void DuplicateKeys::start(bool object) {
    element();
    stack_.push_back({object, {}, {}, -1});
}

void DuplicateKeys::end() {
    if (!stack_.empty()) stack_.pop_back();
}

void DuplicateKeys::key(const std::string& name) {
    if (stack_.empty()) return;
    Frame& f = stack_.back();
    f.key = name;
    if (std::find(f.keys.begin(), f.keys.end(), f.key) != f.keys.end()) found.push_back(pointer());
    else f.keys.push_back(f.key);
}

void DuplicateKeys::value() { element(); }

void DuplicateKeys::element() {
    if (!stack_.empty() && !stack_.back().object) ++stack_.back().index;
}

std::string DuplicateKeys::pointer() const {
    std::string p;
    for (const Frame& f : stack_) p += "/" + (f.object ? jsonPointerKey(f.key) : std::to_string(f.index));
    return p;
}

}  // namespace prism
