# prism_window: prism-render --window, the interactive viewer: GLFW window and Vulkan swapchain, the Dear ImGui
# panel, input (interact::CameraController, input scripts), hot reload of shaders / scene / environment.
add_library(prism_window STATIC viewer.cpp viewer_frame.cpp viewer_input.cpp viewer_reload.cpp swapchain.cpp ui.cpp
            panel.cpp file_watcher.cpp)
target_link_libraries(prism_window PUBLIC prism_passes prism_interact prism_cli
                      PRIVATE glfw prism::imgui nlohmann_json::nlohmann_json prism_warnings)
