// Input scripts: every event kind read back, and every malformed event named by its JSON pointer.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "core/log.h"
#include "interact/input_script.h"

namespace prism::interact {
namespace {

template <class T>
const T& as(const InputEvent& e) {
    EXPECT_TRUE(std::holds_alternative<T>(e.action)) << "event at frame " << e.frame << " has action " << e.action.index();
    static const T empty{};
    return std::holds_alternative<T>(e.action) ? std::get<T>(e.action) : empty;
}

constexpr const char* kEveryEvent = R"({"events": [
  {"frame": 0, "resize": [800, 600]},
  {"frame": 1, "orbit": [12.5, -3]},
  {"frame": 1, "arcball": [[100, 200], [150, 210]]},
  {"frame": 2, "pan": [-4, 8]},
  {"frame": 3, "zoom": 2},
  {"frame": 3, "zoom": -1.5, "cursor": [320, 240]},
  {"frame": 4, "debug": "normal"},
  {"frame": 4, "key": "F"},
  {"frame": 5, "exposure": -1.25},
  {"frame": 5, "tonemap": "agx"},
  {"frame": 6, "screenshot": "shots/a.png"},
  {"frame": 6, "screenshot": "/abs/b.png"},
  {"frame": 7, "save": "out/scene.json"},
  {"frame": 8, "drop": ["m.glb", "/abs/sky.hdr"]},
  {"frame": 8, "waitReload": 30},
  {"frame": 8, "minimize": 0.5},
  {"frame": 8, "capture": "cap.png"},
  {"frame": 8, "click": "vsync"},
  {"frame": 9, "drag": {"widget": "light 0/intensity", "delta": [40, -2]}},
  {"frame": 9, "drag": {"widget": "exposure", "delta": [-5, 0], "at": [0.25, 1]}},
  {"frame": 10, "fly": {"move": [0, 0.5, 1], "look": [30, -4], "seconds": 0.25}},
  {"frame": 10, "quit": true}
]})";

TEST(InputScript, ReadsEveryEventKind) {
    const Result<InputScript> r = parseInputScript(kEveryEvent, "/scripts/run.json");
    ASSERT_TRUE(r.ok()) << r.error();
    const std::vector<InputEvent>& e = r->events;
    ASSERT_EQ(e.size(), 22u);
    EXPECT_EQ(r->file, "/scripts/run.json");
    const uint64_t frames[] = {0, 1, 1, 2, 3, 3, 4, 4, 5, 5, 6, 6, 7, 8, 8, 8, 8, 8, 9, 9, 10, 10};
    for (size_t i = 0; i < e.size(); ++i) EXPECT_EQ(e[i].frame, frames[i]) << i;

    EXPECT_EQ(as<action::Resize>(e[0]).width, 800u);
    EXPECT_EQ(as<action::Resize>(e[0]).height, 600u);
    EXPECT_EQ(as<action::Orbit>(e[1]).delta, glm::vec2(12.5f, -3));
    EXPECT_EQ(as<action::Arcball>(e[2]).from, glm::vec2(100, 200));
    EXPECT_EQ(as<action::Arcball>(e[2]).to, glm::vec2(150, 210));
    EXPECT_EQ(as<action::Pan>(e[3]).delta, glm::vec2(-4, 8));
    EXPECT_EQ(as<action::Zoom>(e[4]).steps, 2.0f);
    EXPECT_FALSE(as<action::Zoom>(e[4]).cursor.has_value());
    EXPECT_EQ(as<action::Zoom>(e[5]).steps, -1.5f);
    ASSERT_TRUE(as<action::Zoom>(e[5]).cursor.has_value());
    EXPECT_EQ(*as<action::Zoom>(e[5]).cursor, glm::vec2(320, 240));
    EXPECT_EQ(as<action::Debug>(e[6]).view, "normal");
    EXPECT_EQ(as<action::Key>(e[7]).name, "F");
    EXPECT_EQ(as<action::Exposure>(e[8]).ev, -1.25f);
    EXPECT_EQ(as<action::Tonemap>(e[9]).tonemap, scene::ToneMapper::Agx);
    // Relative paths resolve against the script's directory; absolute ones are kept.
    EXPECT_EQ(as<action::Screenshot>(e[10]).file, fs::path("/scripts/shots/a.png"));
    EXPECT_EQ(as<action::Screenshot>(e[11]).file, fs::path("/abs/b.png"));
    EXPECT_EQ(as<action::Save>(e[12]).file, fs::path("/scripts/out/scene.json"));
    ASSERT_EQ(as<action::Drop>(e[13]).files.size(), 2u);
    EXPECT_EQ(as<action::Drop>(e[13]).files[0], fs::path("/scripts/m.glb"));
    EXPECT_EQ(as<action::Drop>(e[13]).files[1], fs::path("/abs/sky.hdr"));
    EXPECT_EQ(as<action::WaitReload>(e[14]).seconds, 30.0f);
    EXPECT_EQ(as<action::Minimize>(e[15]).seconds, 0.5f);
    EXPECT_EQ(as<action::Capture>(e[16]).file, fs::path("/scripts/cap.png"));
    EXPECT_EQ(as<action::Click>(e[17]).widget, "vsync");
    EXPECT_EQ(as<action::Drag>(e[18]).widget, "light 0/intensity");
    EXPECT_EQ(as<action::Drag>(e[18]).delta, glm::vec2(40, -2));
    EXPECT_EQ(as<action::Drag>(e[18]).at, glm::vec2(0.5f));  // default: the widget's centre
    EXPECT_EQ(as<action::Drag>(e[19]).at, glm::vec2(0.25f, 1));
    EXPECT_EQ(as<action::Fly>(e[20]).move, glm::vec3(0, 0.5f, 1));
    EXPECT_EQ(as<action::Fly>(e[20]).look, glm::vec2(30, -4));
    EXPECT_EQ(as<action::Fly>(e[20]).seconds, 0.25f);
    EXPECT_TRUE(std::holds_alternative<action::Quit>(e[21].action));
}

TEST(InputScript, ABareArrayAndAnEmptyScript) {
    const Result<InputScript> r = parseInputScript(R"([{"frame": 3, "screenshot": "x.png"}])", "run.json");
    ASSERT_TRUE(r.ok()) << r.error();
    ASSERT_EQ(r->events.size(), 1u);
    EXPECT_EQ(as<action::Screenshot>(r->events[0]).file, fs::path("x.png"));  // no directory: as written
    EXPECT_TRUE(parseInputScript("[]", "run.json").ok());
    EXPECT_TRUE(parseInputScript(R"({"events": []})", "run.json").ok());
    // A bare array's pointers have no "/events".
    const Result<InputScript> bad = parseInputScript(R"([{"frame": 0, "pan": 3}])", "run.json");
    ASSERT_FALSE(bad.ok());
    EXPECT_EQ(bad.error(), "run.json: /0/pan: expected [dx, dy]");
}

struct Malformed {
    const char* events;    // the inside of {"events": [...]}
    const char* expected;  // the whole message after "run.json: "
};

TEST(InputScript, MalformedEventsNameTheirPointer) {
    const Malformed cases[] = {
        {R"({"frame": 0, "key": "F"}, {"frame": 1, "orbit": [1]})", "/events/1/orbit: expected [dx, dy]"},
        {R"({"frame": 0, "orbit": [1, "2"]})", "/events/0/orbit: expected [dx, dy]"},
        {R"({"frame": 0, "orbit": {"dx": 1}})", "/events/0/orbit: expected [dx, dy]"},
        {R"({"frame": 0, "pan": [1, 2, 3]})", "/events/0/pan: expected [dx, dy]"},
        {R"({"frame": 0, "arcball": [1, 2]})", "/events/0/arcball/0: expected [x0, y0]"},
        {R"({"frame": 0, "arcball": [[1, 2]]})", "/events/0/arcball: expected [[x0, y0], [x1, y1]]"},
        {R"({"frame": 0, "arcball": [[1, 2], [3]]})", "/events/0/arcball/1: expected [x1, y1]"},
        {R"({"frame": 0, "zoom": "in"})", "/events/0/zoom: expected number"},
        {R"({"frame": 0, "zoom": 1, "cursor": [1]})", "/events/0/cursor: expected [x, y]"},
        {R"({"frame": 0, "pan": [1, 2], "cursor": [1, 2]})", "/events/0/cursor: only a zoom has a cursor"},
        {R"({"frame": 0, "resize": [0, 600]})", "/events/0/resize/0: must be in 1..16384, got 0"},
        {R"({"frame": 0, "resize": [800, 600.5]})", "/events/0/resize/1: expected integer"},
        {R"({"frame": 0, "resize": 800})", "/events/0/resize: expected [width, height]"},
        {R"({"frame": 0, "debug": 3})", "/events/0/debug: expected non-empty string"},
        {R"({"frame": 0, "key": ""})", "/events/0/key: expected non-empty string"},
        {R"({"frame": 0, "screenshot": null})", "/events/0/screenshot: expected non-empty string"},
        {R"({"frame": 0, "save": ["a.json"]})", "/events/0/save: expected non-empty string"},
        {R"({"frame": 0, "key": "f"})", "/events/0/key: 'f' is no key of the window (keys: F, R, C, P, T, H, L, "
                                        "F5, F12, Ctrl+S, Escape)"},
        {R"({"frame": 0, "key": "NoSuchKey"})", "/events/0/key: 'NoSuchKey' is no key of the window (keys: F, R, "
                                                "C, P, T, H, L, F5, F12, Ctrl+S, Escape)"},
        {R"({"frame": 0, "screenshot": "shots/a.exr"})", "/events/0/screenshot: 'a.exr' must be a .png file"},
        {R"({"frame": 0, "capture": "a.jpg"})", "/events/0/capture: 'a.jpg' must be a .png file"},
        {R"({"frame": 0, "save": "scene.png"})", "/events/0/save: 'scene.png' must be a .json file"},
        {R"({"frame": 0, "exposure": "1"})", "/events/0/exposure: expected number"},
        {R"({"frame": 0, "exposure": -65})", "/events/0/exposure: expected EV in [-64, 64]"},
        {R"({"frame": 0, "tonemap": "filmic"})",
         "/events/0/tonemap: unknown value 'filmic' (allowed: aces, khronos-neutral, agx, reinhard, none)"},
        {R"({"frame": 0, "tonemap": 1})", "/events/0/tonemap: expected string"},
        {R"({"frame": 0, "quit": false})", "/events/0/quit: expected true"},
        {R"({"frame": 0, "quit": 1})", "/events/0/quit: expected true"},
        {R"({"orbit": [1, 2]})", "/events/0/frame: missing"},
        {R"({"frame": -1, "orbit": [1, 2]})", "/events/0/frame: must be >= 0, got -1"},
        {R"({"frame": 1.5, "orbit": [1, 2]})", "/events/0/frame: expected integer"},
        {R"({"frame": 1e20, "quit": true})", "/events/0/frame: must be in 0..1000000000, got 1e+20"},
        {R"({"frame": 0, "fly": {"move": [100, 0, 0], "look": [0, 0], "seconds": 0.2}})",
         "/events/0/fly/move/0: expected -1..1 (as the keys)"},
        {R"({"frame": 0})", "/events/0: no action (one of: orbit, arcball, pan, zoom, resize, debug, key, "
                            "screenshot, save, exposure, tonemap, quit, drop, waitReload, minimize, capture, click, drag, fly)"},
        {R"({"frame": 0, "orbit": [1, 2], "pan": [1, 2]})",
         "/events/0: more than one action (orbit, pan); give each its own event"},
        {R"(3)", "/events/0: expected object"},
        {R"({"frame": 0, "orbt": [1, 2]})",
         "/events/0/orbt: unknown key (an event has \"frame\" and one of: orbit, arcball, pan, zoom, resize, "
         "debug, key, screenshot, save, exposure, tonemap, quit, drop, waitReload, minimize, capture, click, drag, fly)"},
        {R"({"frame": 0, "a/b": 1})", "/events/0/a~1b: unknown key (an event has \"frame\" and one of: orbit, "
                                      "arcball, pan, zoom, resize, debug, key, screenshot, save, exposure, "
                                      "tonemap, quit, drop, waitReload, minimize, capture, click, drag, fly)"},
        {R"({"frame": 0, "exposure": 1e300})", "/events/0/exposure: number 1e+300 is beyond single precision's range (about 3.4e38)"},
        {R"({"frame": 0, "drop": []})", "/events/0/drop: expected [\"file\", ...]"},
        {R"({"frame": 0, "drop": ["a.glb", 3]})", "/events/0/drop/1: expected non-empty string"},
        {R"({"frame": 0, "waitReload": 0})", "/events/0/waitReload: expected seconds in (0, 3600]"},
        {R"({"frame": 0, "waitReload": "1"})", "/events/0/waitReload: expected number"},
        {R"({"frame": 0, "minimize": 61})", "/events/0/minimize: expected seconds in (0, 60]"},
        {R"({"frame": 0, "drag": "exposure"})", "/events/0/drag: expected {\"widget\", \"delta\"[, \"at\"]}"},
        {R"({"frame": 0, "drag": {"delta": [1, 2]}})", "/events/0/drag: missing \"widget\""},
        {R"({"frame": 0, "drag": {"widget": "x"}})", "/events/0/drag: missing \"delta\""},
        {R"({"frame": 0, "drag": {"widget": "x", "delta": [1]}})", "/events/0/drag/delta: expected [dx, dy]"},
        {R"({"frame": 0, "drag": {"widget": "x", "delta": [1, 2], "at": [0.5, 2]}})",
         "/events/0/drag/at: fractions must be in 0..1"},
        {R"({"frame": 0, "drag": {"widget": "x", "delta": [1, 2], "from": [0, 0]}})",
         "/events/0/drag/from: unknown key (allowed: widget, delta, at)"},
        {R"({"frame": 0, "fly": {"move": [0, 0], "look": [0, 0], "seconds": 1}})",
         "/events/0/fly/move: expected [right, up, forward]"},
        {R"({"frame": 0, "fly": {"move": [0, 0, 1], "seconds": 1}})", "/events/0/fly: missing \"look\""},
        {R"({"frame": 0, "fly": {"move": [0, 0, 1], "look": [0, 0], "seconds": 0}})",
         "/events/0/fly/seconds: expected seconds in (0, 60]"},
        {R"({"frame": 0, "fly": {"move": [0, 0, "1"], "look": [0, 0], "seconds": 1}})",
         "/events/0/fly/move/2: expected number"},
    };
    for (const Malformed& m : cases) {
        const std::string text = std::string(R"({"events": [)") + m.events + "]}";
        const Result<InputScript> r = parseInputScript(text, "run.json");
        ASSERT_FALSE(r.ok()) << text;
        EXPECT_EQ(r.error(), std::string("run.json: ") + m.expected) << text;
    }
}

TEST(InputScript, ANumberBeyondADoubleIsAnError) {
    const Result<InputScript> r = parseInputScript(R"([{"frame": 0, "orbit": [1e999, 0]}])", "run.json");
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error(), "run.json: number 1e999 is out of range");
}

TEST(InputScript, IntegersMayBeWrittenAsScenesAllowAndEventsKnowTheirPointer) {
    // 16e1 and 3.0 are integers, as in scene files; each event keeps its pointer for the window's messages.
    const Result<InputScript> r =
        parseInputScript(R"({"events": [{"frame": 3.0, "pan": [1, 1]}, {"frame": 16e1, "resize": [64.0, 48]}]})", "run.json");
    ASSERT_TRUE(r.ok()) << r.error();
    EXPECT_EQ(r->events[0].frame, 3u);
    EXPECT_EQ(r->events[1].frame, 160u);
    EXPECT_EQ(as<action::Resize>(r->events[1]).width, 64u);
    EXPECT_EQ(r->events[1].pointer, "/events/1");
}

TEST(InputScript, FramesMustNotDecrease) {
    const Result<InputScript> r = parseInputScript(
        R"({"events": [{"frame": 5, "pan": [1, 1]}, {"frame": 5, "pan": [1, 1]}, {"frame": 2, "quit": true}]})",
        "run.json");
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error(), "run.json: /events/2/frame: frame 2 comes after frame 5 (frames must not decrease)");
}

TEST(InputScript, TheDocumentItself) {
    auto error = [](const char* text) {
        const Result<InputScript> r = parseInputScript(text, "run.json");
        return r.ok() ? std::string("(parsed)") : r.error();
    };
    EXPECT_EQ(error(R"({"events": [], "comment": "x"})"), "run.json: /comment: unknown key (expected \"events\")");
    EXPECT_EQ(error(R"({"event": []})"), "run.json: /event: unknown key (expected \"events\")");
    EXPECT_EQ(error(R"({})"), "run.json: /events: missing");
    EXPECT_EQ(error(R"({"events": {}})"), "run.json: /events: expected array");
    EXPECT_EQ(error(R"("events")"), "run.json: /: expected an array of events or {\"events\": [...]}");
    // Syntax errors as the scene file words them.
    const std::string syntax = error("[\n{\"frame\": 0,,}]");
    EXPECT_EQ(syntax.rfind("run.json: line 2 column ", 0), 0u) << syntax;
}

TEST(InputScript, LoadsAFile) {
    const fs::path dir = fs::path(PRISM_BINARY_DIR) / "scratch" / "interact" / ("input-" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    const fs::path file = dir / "run.json";
    std::ofstream(file) << R"([{"frame": 2, "save": "saved.json"}, {"frame": 9, "quit": true}])";
    const Result<InputScript> r = loadInputScript(file);
    ASSERT_TRUE(r.ok()) << r.error();
    ASSERT_EQ(r->events.size(), 2u);
    EXPECT_EQ(as<action::Save>(r->events[0]).file, dir / "saved.json");
    EXPECT_EQ(r->events[1].frame, 9u);

    const Result<InputScript> missing = loadInputScript(dir / "absent.json");
    ASSERT_FALSE(missing.ok());
    EXPECT_NE(missing.error().find("absent.json"), std::string::npos) << missing.error();
    fs::remove_all(dir);
}

// A key an event gives twice is one warning naming it by its JSON pointer (the last value is used).
TEST(InputScript, KeysGivenTwiceAreOneWarning) {
    std::vector<std::string> warnings;
    const log::Sink previous = log::setSink([&](log::Level level, std::string_view text) {
        if (level >= log::Level::Warn) warnings.emplace_back(text);
    });
    const Result<InputScript> r =
        parseInputScript(R"([{"frame": 1, "orbit": [1, 2]}, {"frame": 2, "frame": 3, "key": "F"}])", "run.json");
    log::setSink(previous);
    ASSERT_TRUE(r.ok()) << r.error();
    EXPECT_EQ(r->events[1].frame, 3u);
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_EQ(warnings[0], "run.json: keys given twice, the last value used: /1/frame");
}

}  // namespace
}  // namespace prism::interact
