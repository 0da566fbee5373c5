# glTF import tests (CPU only). Every input is written by the tests themselves (tests/gltf/gltf_builder.h),
# except the corpus test, which reads Debian's assimp-testmodels (good files must import, broken ones must fail
# with a one-line error), and the sample-model tests, which read the Khronos models in ../shared.
prism_add_test(prism_gltf_tests
  SOURCES gltf_builder.cpp accessor_test.cpp mesh_test.cpp tangent_test.cpp scene_test.cpp material_test.cpp
          file_test.cpp corpus_test.cpp
  LIBS prism_scene prism_image nlohmann_json::nlohmann_json)

# Khronos sample models: counts checked against the models' own JSON, read independently with nlohmann; the
# DamagedHelmet import time is printed. Registered only when ../shared exists.
if(PRISM_HAVE_SHARED)
  prism_add_test(prism_gltf_sample_tests
    SOURCES gltf_builder.cpp samples_test.cpp
    LIBS prism_scene nlohmann_json::nlohmann_json)
  target_compile_definitions(prism_gltf_sample_tests PRIVATE PRISM_SHARED_DIR="${PRISM_SHARED_DIR}")
  # Import time of a model, best of N runs (default DamagedHelmet, 5 runs): prism_gltf_bench [FILE] [RUNS]
  add_executable(prism_gltf_bench bench.cpp)
  target_link_libraries(prism_gltf_bench PRIVATE prism_scene prism_warnings)
  target_compile_definitions(prism_gltf_bench PRIVATE PRISM_SHARED_DIR="${PRISM_SHARED_DIR}")
endif()
