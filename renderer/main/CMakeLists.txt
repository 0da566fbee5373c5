# prism-render: the forward renderer's command line (a thin main over prism_passes and, for --window,
# prism_window), above every library it uses.
add_executable(prism-render render_main.cpp)
target_link_libraries(prism-render PRIVATE prism_passes prism_window prism_cli CLI11::CLI11
                      nlohmann_json::nlohmann_json prism_warnings)
# Hot reload in the window compiles the GLSL of this source tree unless --shader-dir says otherwise.
target_compile_definitions(prism-render PRIVATE PRISM_SOURCE_SHADER_DIR="${PROJECT_SOURCE_DIR}/shaders"
                           PRISM_VERSION="${PROJECT_VERSION}")
