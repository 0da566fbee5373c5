# prism_gpu: scene -> GPU resources (meshes, materials, textures with GPU mips) and IBL assets on the GPU.
add_library(prism_gpu STATIC gpu_scene.cpp texture_packing.cpp environment.cpp)
target_link_libraries(prism_gpu PUBLIC prism_vk prism_scene prism_ibl prism_shaders PRIVATE prism_warnings)
target_include_directories(prism_gpu PUBLIC ${PROJECT_SOURCE_DIR}/shaders)
