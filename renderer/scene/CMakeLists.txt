# prism_scene: the CPU scene (no Vulkan): the model (model.h), glTF 2.0 import, scene files, camera maths,
# procedural shapes and environment.
add_library(prism_scene STATIC model.cpp)
target_link_libraries(prism_scene PUBLIC prism_core prism_image glm::glm PRIVATE nlohmann_json::nlohmann_json prism_warnings)
target_include_directories(prism_scene PUBLIC ${PROJECT_SOURCE_DIR}/renderer)
# Scene files (reader and writer), camera maths, procedural shapes and environment:
target_sources(prism_scene PRIVATE scene.cpp scene_file.cpp scene_writer.cpp camera.cpp procedural.cpp)
# glTF import and tangent generation:
target_sources(prism_scene PRIVATE gltf.cpp gltf_load.cpp gltf_materials.cpp gltf_mesh.cpp gltf_accessors.cpp gltf_images.cpp gltf_validate.cpp gltf_tinygltf.cpp tangents.cpp)
target_link_libraries(prism_scene PRIVATE prism::tinygltf prism::stb)
