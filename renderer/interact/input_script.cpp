#include "interact/input_script.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string_view>

#include "config.h"
#include "core/files.h"
#include "core/json_duplicate_keys.h"
#include "core/json_errors.h"
#include "scene/scene_file.h"

namespace prism::interact {

namespace {

using Json = nlohmann::ordered_json;  // document order: the first unknown key reported is the first in the file

const std::vector<std::string_view> kActions = {"orbit", "arcball", "pan",      "zoom",     "resize",  "debug",
                                                "key",   "screenshot", "save", "exposure", "tonemap", "quit",
                                                "drop",  "waitReload", "minimize", "capture", "click",
                                                "drag",  "fly"};
constexpr int64_t kMaxWindowSide = 16384;  // a sanity bound: desktop GPUs' usual maxImageDimension2D

// Thrown by the readers below and caught in parseInputScript only, as in scene/scene_file.cpp: one line per
// check reads better than a Result per field. Nothing escapes.
struct FieldError {
    std::string pointer, what;
};
[[noreturn]] void bad(const std::string& pointer, std::string what) { throw FieldError{pointer, std::move(what)}; }

std::string joined(const std::vector<std::string_view>& names) {
    std::string s;
    for (std::string_view n : names) s += (s.empty() ? "" : ", ") + std::string(n);
    return s;
}


float number(const Json& j, const std::string& pointer) {
    if (!j.is_number()) bad(pointer, "expected number");
    const double d = j.get<double>();
    if (!std::isfinite(float(d))) bad(pointer, floatRangeMessage(j.dump()));
    return float(d);
}

// An integer, which may also be written 160.0 or 16e1 (as in scene files); out of lo..hi it is said so.
int64_t integer(const Json& j, const std::string& pointer, int64_t lo, int64_t hi) {
    if (j.is_number_float()) {
        const double d = j.get<double>();
        if (!(std::floor(d) == d)) bad(pointer, "expected integer");
        if (d < double(lo) || d > double(hi)) {
            char got[32];
            std::snprintf(got, sizeof got, "%.17g", d);
            bad(pointer, "must be in " + std::to_string(lo) + ".." + std::to_string(hi) + ", got " + got);
        }
        return int64_t(d);
    }
    if (!j.is_number_integer()) bad(pointer, "expected integer");
    const int64_t v = j.is_number_unsigned() && j.get<uint64_t>() > uint64_t(INT64_MAX) ? INT64_MAX : j.get<int64_t>();
    if (v < lo || v > hi)
        bad(pointer, "must be in " + std::to_string(lo) + ".." + std::to_string(hi) + ", got " + std::to_string(v));
    return v;
}

// Two numbers, e.g. [dx, dy]; `shape` names them in the error.
glm::vec2 pair(const Json& j, const std::string& pointer, const char* shape) {
    if (!j.is_array() || j.size() != 2 || !j[0].is_number() || !j[1].is_number())
        bad(pointer, std::string("expected ") + shape);
    return {number(j[0], pointer + "/0"), number(j[1], pointer + "/1")};
}

std::string name(const Json& j, const std::string& pointer) {
    if (!j.is_string() || j.get<std::string>().empty()) bad(pointer, "expected non-empty string");
    return j.get<std::string>();
}

fs::path file(const Json& j, const std::string& pointer, const fs::path& dir) {
    const fs::path p = name(j, pointer);
    return p.is_relative() ? dir / p : p;
}

// An output file of the script, which must have the extension its writer writes (a screenshot named .exr would
// hold PNG bytes).
fs::path output(const Json& j, const std::string& pointer, const fs::path& dir, const char* extension) {
    const fs::path p = file(j, pointer, dir);
    std::string e = p.extension().string();
    std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    if (e != extension) bad(pointer, "'" + p.filename().string() + "' must be a " + extension + " file");
    return p;
}

// The action `key` of the event at `event` (its JSON pointer `eventPointer`).
Action parseAction(const std::string& key, const Json& event, const std::string& eventPointer, const fs::path& dir) {
    const Json& j = event.at(key);
    const std::string pointer = eventPointer + "/" + key;
    if (key == "orbit") return action::Orbit{pair(j, pointer, "[dx, dy]")};
    if (key == "pan") return action::Pan{pair(j, pointer, "[dx, dy]")};
    if (key == "arcball") {
        if (!j.is_array() || j.size() != 2) bad(pointer, "expected [[x0, y0], [x1, y1]]");
        return action::Arcball{pair(j[0], pointer + "/0", "[x0, y0]"), pair(j[1], pointer + "/1", "[x1, y1]")};
    }
    if (key == "zoom") {
        action::Zoom z{number(j, pointer), std::nullopt};
        if (auto cursor = event.find("cursor"); cursor != event.end())
            z.cursor = pair(*cursor, eventPointer + "/cursor", "[x, y]");
        return z;
    }
    if (key == "resize") {
        if (!j.is_array() || j.size() != 2) bad(pointer, "expected [width, height]");
        return action::Resize{uint32_t(integer(j[0], pointer + "/0", 1, kMaxWindowSide)),
                              uint32_t(integer(j[1], pointer + "/1", 1, kMaxWindowSide))};
    }
    if (key == "debug") return action::Debug{name(j, pointer)};
    if (key == "key") {
        const std::string k = name(j, pointer);
        std::vector<std::string_view> keys(std::begin(kScriptKeys), std::end(kScriptKeys));
        if (std::find(keys.begin(), keys.end(), k) == keys.end())
            bad(pointer, "'" + k + "' is no key of the window (keys: " + joined(keys) + ")");
        return action::Key{k};
    }
    if (key == "screenshot") return action::Screenshot{output(j, pointer, dir, ".png")};
    if (key == "capture") return action::Capture{output(j, pointer, dir, ".png")};
    if (key == "click") return action::Click{name(j, pointer)};
    if (key == "drag" || key == "fly") {
        if (!j.is_object()) bad(pointer, key == "drag" ? "expected {\"widget\", \"delta\"[, \"at\"]}"
                                                         : "expected {\"move\", \"look\", \"seconds\"}");
        // Only the members named here: a misspelt one must not be silently skipped.
        const std::vector<std::string_view> members = key == "drag" ? std::vector<std::string_view>{"widget", "delta", "at"}
                                                                    : std::vector<std::string_view>{"move", "look", "seconds"};
        for (const auto& [k, v] : j.items())
            if (std::find(members.begin(), members.end(), k) == members.end())
                bad(pointer + "/" + jsonPointerKey(k), "unknown key (allowed: " + joined(members) + ")");
        auto member = [&](const char* m) -> const Json& {
            if (!j.contains(m)) bad(pointer, std::string("missing \"") + m + "\"");
            return j.at(m);
        };
        if (key == "drag") {
            action::Drag d{name(member("widget"), pointer + "/widget"), pair(member("delta"), pointer + "/delta", "[dx, dy]"),
                           glm::vec2(0.5f)};
            if (j.contains("at")) {
                d.at = pair(j.at("at"), pointer + "/at", "[fx, fy]");
                if (d.at.x < 0 || d.at.x > 1 || d.at.y < 0 || d.at.y > 1) bad(pointer + "/at", "fractions must be in 0..1");
            }
            return d;
        }
        const Json& move = member("move");
        if (!move.is_array() || move.size() != 3) bad(pointer + "/move", "expected [right, up, forward]");
        action::Fly f;
        for (int i = 0; i < 3; ++i) {
            f.move[i] = number(move[size_t(i)], pointer + "/move/" + std::to_string(i));
            if (std::abs(f.move[i]) > 1) bad(pointer + "/move/" + std::to_string(i), "expected -1..1 (as the keys)");
        }
        f.look = pair(member("look"), pointer + "/look", "[dx, dy]");
        f.seconds = number(member("seconds"), pointer + "/seconds");
        if (f.seconds <= 0 || f.seconds > 60) bad(pointer + "/seconds", "expected seconds in (0, 60]");
        return f;
    }
    if (key == "save") return action::Save{output(j, pointer, dir, ".json")};
    if (key == "exposure") {
        const float ev = number(j, pointer);
        if (std::abs(ev) > config::kMaxExposureEv) {
            char rule[64];
            std::snprintf(rule, sizeof rule, "expected EV in [-%g, %g]", double(config::kMaxExposureEv),
                          double(config::kMaxExposureEv));
            bad(pointer, rule);
        }
        return action::Exposure{ev};
    }
    if (key == "tonemap") {
        if (!j.is_string()) bad(pointer, "expected string");
        action::Tonemap t;
        if (!scene::parseToneMapper(j.get<std::string>(), t.tonemap)) {
            std::vector<std::string_view> names;
            for (uint32_t i = 0; i <= uint32_t(scene::ToneMapper::None); ++i)
                names.push_back(scene::toneMapperName(scene::ToneMapper(i)));
            bad(pointer, "unknown value '" + j.get<std::string>() + "' (allowed: " + joined(names) + ")");
        }
        return t;
    }
    if (key == "drop") {
        if (!j.is_array() || j.empty()) bad(pointer, "expected [\"file\", ...]");
        action::Drop d;
        for (size_t i = 0; i < j.size(); ++i) d.files.push_back(file(j[i], pointer + "/" + std::to_string(i), dir));
        return d;
    }
    if (key == "minimize") {
        const float seconds = number(j, pointer);
        if (seconds <= 0 || seconds > 60) bad(pointer, "expected seconds in (0, 60]");
        return action::Minimize{seconds};
    }
    if (key == "waitReload") {
        const float seconds = number(j, pointer);
        if (seconds <= 0 || seconds > 3600) bad(pointer, "expected seconds in (0, 3600]");
        return action::WaitReload{seconds};
    }
    // "quit": false would be an event that does nothing, most likely a mistake.
    if (!j.is_boolean() || !j.get<bool>()) bad(pointer, "expected true");
    return action::Quit{};
}

InputEvent parseEvent(const Json& e, const std::string& pointer, const fs::path& dir) {
    if (!e.is_object()) bad(pointer, "expected object");
    std::vector<std::string> actions;
    for (auto it = e.begin(); it != e.end(); ++it) {
        const std::string& key = it.key();
        if (key == "frame" || key == "cursor") continue;
        if (std::find(kActions.begin(), kActions.end(), key) == kActions.end())
            bad(pointer + "/" + jsonPointerKey(key), "unknown key (an event has \"frame\" and one of: " + joined(kActions) + ")");
        actions.push_back(key);
    }
    auto frame = e.find("frame");
    if (frame == e.end()) bad(pointer + "/frame", "missing");
    InputEvent out;
    out.pointer = pointer;
    if (frame->is_number_integer() && !frame->is_number_unsigned())
        bad(pointer + "/frame", "must be >= 0, got " + std::to_string(frame->get<int64_t>()));
    out.frame = uint64_t(integer(*frame, pointer + "/frame", 0, kMaxFrame));
    if (actions.empty()) bad(pointer, "no action (one of: " + joined(kActions) + ")");
    if (actions.size() > 1) {
        std::string names;
        for (const std::string& a : actions) names += (names.empty() ? "" : ", ") + a;
        bad(pointer, "more than one action (" + names + "); give each its own event");
    }
    if (e.contains("cursor") && actions[0] != "zoom") bad(pointer + "/cursor", "only a zoom has a cursor");
    out.action = parseAction(actions[0], e, pointer, dir);
    return out;
}

InputScript parseDocument(const Json& doc, const fs::path& path) {
    InputScript script;
    script.file = path;
    const Json* events = &doc;
    std::string base;
    if (doc.is_object()) {
        for (auto it = doc.begin(); it != doc.end(); ++it)
            if (it.key() != "events") bad("/" + jsonPointerKey(it.key()), "unknown key (expected \"events\")");
        auto it = doc.find("events");
        if (it == doc.end()) bad("/events", "missing");
        events = &*it;
        base = "/events";
        if (!events->is_array()) bad(base, "expected array");
    } else if (!doc.is_array()) {
        bad("", "expected an array of events or {\"events\": [...]}");
    }
    const fs::path dir = path.parent_path();
    for (size_t i = 0; i < events->size(); ++i) {
        const std::string pointer = base + "/" + std::to_string(i);
        InputEvent e = parseEvent((*events)[i], pointer, dir);
        if (!script.events.empty() && e.frame < script.events.back().frame)
            bad(pointer + "/frame", "frame " + std::to_string(e.frame) + " comes after frame " +
                                        std::to_string(script.events.back().frame) + " (frames must not decrease)");
        script.events.push_back(std::move(e));
    }
    return script;
}


}  // namespace

Result<InputScript> parseInputScript(const std::string& text, const fs::path& path) {
    Json doc;
    DuplicateKeys duplicates;
    try {
        doc = Json::parse(text, std::ref(duplicates));
    } catch (const Json::exception& e) {  // a syntax error, or a number beyond a double
        return fail("%s: %s", path.c_str(), jsonErrorMessage(e.what()).c_str());
    }
    duplicates.warn(path);
    try {
        return parseDocument(doc, path);
    } catch (const FieldError& e) {
        return fail("%s: %s: %s", path.c_str(), e.pointer.empty() ? "/" : e.pointer.c_str(), e.what.c_str());
    } catch (const Json::exception& e) {  // not expected: every access is type-checked first
        return fail("%s: %s", path.c_str(), e.what());
    }
}

Result<InputScript> loadInputScript(const fs::path& path) {
    auto bytes = readFile(path);
    if (!bytes) return std::move(bytes).takeError();
    return parseInputScript(std::string(bytes->begin(), bytes->end()), path);
}

}  // namespace prism::interact
