// Input scripts: the mouse and keyboard of an automated window run (prism-render SCENE --window --script FILE),
// so that interactive features can be tested and demonstrated without a person at the window.
//
// A script is a JSON array of events, or an object {"events": [...]}. Each event is an object with "frame"
// (an integer >= 0: the frame before whose rendering it applies; frames may repeat but never decrease) and
// exactly one action:
//   "orbit": [dx, dy]                 turntable drag, pixels (CameraController::orbit)
//   "arcball": [[x0, y0], [x1, y1]]   arcball drag from one cursor position to another, pixels
//   "pan": [dx, dy]                   pan drag, pixels
//   "zoom": steps                     wheel steps (positive zooms in), with an optional "cursor": [x, y]
//                                     beside it (default: the viewport centre)
//   "resize": [width, height]         window size, integers in 1..16384
//   "debug": "normal"                 a debug view by name (the window mode owns the list and checks it)
//   "key": "F"                        a key press by name (likewise)
//   "screenshot": "file.png"          writes the frame
//   "capture": "file.png"             writes the window as presented, the panel included (the screenshot is
//                                     the renderer's image alone)
//   "click": "wireframe overlay (L)"  a left click on the panel widget with that label (the window mode's
//                                     panel names them; widgets of light N are "light N/colour", ...)
//   "drag": {"widget": "light 0/azimuth, elevation", "delta": [dx, dy], "at": [fx, fy]}
//                                     a left-button drag by delta pixels starting on the widget, at fractions
//                                     of its rectangle ("at", default the centre), over a few frames
//   "fly": {"move": [right, up, forward], "look": [dx, dy], "seconds": s}
//                                     fly mode (what holding the right button with WASD/QE and moving the
//                                     mouse does): the camera moves for s seconds at the viewer's fly speed
//   "save": "scene.json"              writes the scene as it stands (camera included)
//   "exposure": ev                    exposure in EV
//   "tonemap": "agx"                  one of scene::toneMapperName's names
//   "quit": true                      ends the run after this frame (its screenshots are written)
//   "drop": ["model.glb", ...]        files dropped on the window (.gltf/.glb replace the models, .hdr/.exr
//                                     the environment), resolved like screenshot paths
//   "waitReload": seconds             holds the script (the window keeps rendering) until the next hot reload
//                                     (shaders, scene file or environment) has been tried, successfully or
//                                     not; the run fails after `seconds` without one (a test edits a file
//                                     while the window runs).
//                                     The script's frame count stands still meanwhile: the events after it
//                                     keep their distance in frames from it.
//   "minimize": seconds               iconifies the window for that long (nothing is drawn meanwhile), then
//                                     restores it; the script's clock stands still too
// Relative screenshot / save paths resolve against the script file's directory.
//
// Unknown keys are errors, not warnings: a misspelt action silently skipped would leave an automated run
// passing without doing what it was written to test. Every error is one line in the scene file's style,
// "FILE: /json/pointer: problem" (or "FILE: line L column C: problem" for a syntax error).
#pragma once
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <glm/glm.hpp>

#include "core/result.h"
#include "scene/scene.h"

namespace prism::interact {

namespace fs = std::filesystem;

// The keys a script may press (the window's key bindings, by the names its README table gives them).
inline constexpr const char* kScriptKeys[] = {"F", "R", "C", "P", "T", "H", "L", "F5", "F12", "Ctrl+S", "Escape"};

namespace action {
struct Orbit { glm::vec2 delta{0}; };
struct Arcball { glm::vec2 from{0}, to{0}; };
struct Pan { glm::vec2 delta{0}; };
struct Zoom {
    float steps = 0;
    std::optional<glm::vec2> cursor;  // none: the viewport centre
};
struct Resize { uint32_t width = 0, height = 0; };
struct Debug { std::string view; };
struct Key { std::string name; };  // one of kScriptKeys
struct Screenshot { fs::path file; };  // resolved
struct Capture { fs::path file; };     // resolved
struct Click { std::string widget; };  // a panel widget's label
struct Drag {                          // a left-button drag that starts on a panel widget
    std::string widget;
    glm::vec2 delta{0};                // pixels
    glm::vec2 at{0.5f};                // where in the widget's rectangle it starts, fractions
};
struct Fly {                           // CameraController::fly for `seconds`, at the viewer's fly speed
    glm::vec3 move{0};                 // (right, up, forward), each -1..1 like the keys
    glm::vec2 look{0};                 // mouse-look pixels
    float seconds = 0;
};
struct Save { fs::path file; };        // resolved
struct Exposure { float ev = 0; };
struct Tonemap { scene::ToneMapper tonemap = scene::ToneMapper::KhronosNeutral; };
struct Quit {};
struct Drop { std::vector<fs::path> files; };  // resolved
struct WaitReload { float seconds = 0; };
struct Minimize { float seconds = 0; };
}  // namespace action

using Action = std::variant<action::Orbit, action::Arcball, action::Pan, action::Zoom, action::Resize, action::Debug,
                            action::Key, action::Screenshot, action::Save, action::Exposure, action::Tonemap,
                            action::Quit, action::Drop, action::WaitReload, action::Minimize, action::Capture,
                            action::Click, action::Drag, action::Fly>;

// The largest frame an event may name (at 60 frames a second, 19 months).
inline constexpr int64_t kMaxFrame = 1'000'000'000;

struct InputEvent {
    uint64_t frame = 0;
    Action action;
    std::string pointer;  // the event's JSON pointer in the file ("/3", "/events/3"), for messages at run time
};

struct InputScript {
    fs::path file;  // as given, for messages
    std::vector<InputEvent> events;  // in file order, frames non-decreasing
};

Result<InputScript> loadInputScript(const fs::path& path);
// The same from a document in memory; `path` names it in messages and gives the directory relative paths
// resolve against.
Result<InputScript> parseInputScript(const std::string& text, const fs::path& path);

}  // namespace prism::interact
