# prism_cli: what every Prism command-line binary shares: the --device/--list-devices options (and
# PRISM_DEVICE), a progress bar for TTYs, and the one-line "TOOL: message" error exit.
add_library(prism_cli STATIC devices.cpp progress.cpp errors.cpp measure.cpp)
target_link_libraries(prism_cli PUBLIC prism_vk CLI11::CLI11 PRIVATE nlohmann_json::nlohmann_json prism_warnings)

# prism-render: the forward renderer's command line (a thin main over prism_passes).
add_executable(prism-render render_main.cpp)
target_link_libraries(prism-render PRIVATE prism_passes prism_window prism_cli CLI11::CLI11
                      nlohmann_json::nlohmann_json prism_warnings)
# Hot reload in the window compiles the GLSL of this source tree unless --shader-dir says otherwise.
target_compile_definitions(prism-render PRIVATE PRISM_SOURCE_SHADER_DIR="${PROJECT_SOURCE_DIR}/shaders"
                           PRISM_VERSION="${PROJECT_VERSION}")
