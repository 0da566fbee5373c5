# prism_passes: the frame (shadow, forward or visibility + shade, composite/tone map) and the per-frame data.
add_library(prism_passes STATIC frame_data.cpp renderer.cpp visibility.cpp debug_views.cpp lod.cpp
            surface_features.cpp)
target_link_libraries(prism_passes PUBLIC prism_gpu prism_scene prism_vk prism_image prism_shaders PRIVATE prism_warnings)
target_include_directories(prism_passes PUBLIC ${PROJECT_SOURCE_DIR}/shaders)
