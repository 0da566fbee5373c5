// Keys a JSON object gives twice, found while a document parses: nlohmann's parser keeps the last value of each
// without a word (`"intensity": 1, "intensity": -5` had rendered with -5), so the readers of hand-written files
// (scene files, input scripts) pass this as the parse callback and warn once with the keys' JSON pointers.
#pragma once
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/log.h"
#include "scene/scene_file.h"

namespace prism::scene {

class DuplicateKeys {
public:
    using Json = nlohmann::ordered_json;

    bool operator()(int /*depth*/, Json::parse_event_t event, Json& parsed) {
        using E = Json::parse_event_t;
        switch (event) {
            case E::object_start:
            case E::array_start:
                element();
                stack_.push_back({event == E::object_start, {}, {}, -1});
                break;
            case E::object_end:
            case E::array_end:
                if (!stack_.empty()) stack_.pop_back();
                break;
            case E::key: {
                Frame& f = stack_.back();
                f.key = parsed.get<std::string>();
                if (std::find(f.keys.begin(), f.keys.end(), f.key) != f.keys.end()) found.push_back(pointer());
                else f.keys.push_back(f.key);
                break;
            }
            case E::value: element(); break;
        }
        return true;  // keep everything: the reader sees the document as before
    }

    // One warning naming every repeated key of `file`, if any.
    void warn(const std::filesystem::path& file) const {
        if (found.empty()) return;
        std::string keys;
        for (const std::string& k : found) keys += (keys.empty() ? "" : ", ") + k;
        PRISM_WARN("%s: keys given twice, the last value used: %s", file.c_str(), keys.c_str());
    }

    std::vector<std::string> found;  // JSON pointers, in document order

private:
    struct Frame {
        bool object = true;
        std::vector<std::string> keys;  // met so far (objects are small: a linear search)
        std::string key;                // the member being read
        int64_t index = -1;             // the element being read (arrays)
    };
    void element() {  // a value starts in an array: the next index
        if (!stack_.empty() && !stack_.back().object) ++stack_.back().index;
    }
    std::string pointer() const {
        std::string p;
        for (const Frame& f : stack_) p += "/" + (f.object ? jsonPointerKey(f.key) : std::to_string(f.index));
        return p;
    }
    std::vector<Frame> stack_;
};

}  // namespace prism::scene
