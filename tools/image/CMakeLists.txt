# prism-image: inspect and convert images and KTX2 textures (a thin CLI over prism_image).
add_executable(prism-image main.cpp)
target_link_libraries(prism-image PRIVATE prism_image prism_cli CLI11::CLI11 nlohmann_json::nlohmann_json prism_warnings)
target_compile_definitions(prism-image PRIVATE PRISM_VERSION="${PROJECT_VERSION}")
