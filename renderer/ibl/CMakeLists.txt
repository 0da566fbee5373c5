# prism_ibl: the IBL bake (compute passes) and its on-disk form (ibl.json + KTX2). Uses vk and image; knows
# nothing of scenes or render passes.
add_library(prism_ibl STATIC bake.cpp manifest.cpp preview.cpp sheen.cpp)
target_link_libraries(prism_ibl PUBLIC prism_vk prism_image prism_shaders PRIVATE nlohmann_json::nlohmann_json prism_warnings)
target_include_directories(prism_ibl PRIVATE ${PROJECT_SOURCE_DIR}/shaders)
