// The viewer's Dear ImGui panel: environment, exposure and tone mapper, lights, MSAA, debug views, camera,
// per-pass GPU timings with a frame-time graph, scene statistics, hot-reload status. It edits ViewerState
// directly for what a frame picks up by itself, and files ViewerRequests for what needs the frame loop.
#pragma once

namespace prism::window {

struct ViewerState;

// Between Ui::newFrame() and Ui::render().
void drawPanel(ViewerState& state);

}  // namespace prism::window
