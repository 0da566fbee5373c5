# prism_interact: the CPU side of the interactive window mode (no Vulkan, no GLFW): the camera controller that
# turns mouse and keyboard input into scene cameras, the input scripts that drive automated window runs, and the
# dynamic-resolution controller that sizes a moving view's frames.
add_library(prism_interact STATIC camera_controller.cpp input_script.cpp dynamic_resolution.cpp)
target_link_libraries(prism_interact PUBLIC prism_scene glm::glm PRIVATE nlohmann_json::nlohmann_json prism_warnings)
target_include_directories(prism_interact PUBLIC ${PROJECT_SOURCE_DIR}/renderer)
