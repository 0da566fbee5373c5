// Keys a JSON object gives twice, found while a document parses: nlohmann's parser keeps the last value of each
// without a word (`"intensity": 1, "intensity": -5` had rendered with -5), so the readers of hand-editable files
// warn once with the keys' JSON pointers. Scene files, input scripts and ibl.json manifests pass this as the
// parse callback; the glTF reader, whose JSON can be megabytes, feeds it the same events from a SAX handler
// (scene/gltf_load.cpp), since a callback makes nlohmann build the document ~3x slower. The callback is a
// template over nlohmann's types (json or ordered_json), so core itself needs no JSON library.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace prism {

class DuplicateKeys {
public:
    // nlohmann's parser_callback_t: bool(int depth, parse_event_t event, BasicJsonType& parsed).
    template <class Event, class Json>
    bool operator()(int /*depth*/, Event event, Json& parsed) {
        switch (event) {
            case Event::object_start: start(true); break;
            case Event::array_start: start(false); break;
            case Event::object_end:
            case Event::array_end: end(); break;
            case Event::key: key(parsed.template get_ref<const std::string&>()); break;
            case Event::value: value(); break;
        }
        return true;  // keep everything: the reader sees the document as before
    }

    // The events themselves, in document order (what a SAX handler calls).
    void start(bool object);             // an object (true) or an array starts
    void end();                          // the innermost one ends
    void key(const std::string& name);   // an object's member
    void value();                        // a number, string, boolean or null

    // One warning naming every repeated key of `file`, if any:
    // "FILE: keys given twice, the last value used: /a, /b/c".
    void warn(const std::filesystem::path& file) const;

    std::vector<std::string> found;  // JSON pointers, in document order

private:
    struct Frame {
        bool object = true;
        std::vector<std::string> keys;  // met so far (objects are small: a linear search)
        std::string key;                // the member being read
        int64_t index = -1;             // the element being read (arrays)
    };
    void element();  // a value starts: in an array, the next index
    std::string pointer() const;
    std::vector<Frame> stack_;
};

}  // namespace prism
