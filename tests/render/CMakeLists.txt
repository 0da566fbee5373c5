# The forward renderer's tests: analytic cases (white furnace, Lambert, inverse square, camera markers, the
# diffuse IBL against the CPU references) and
# golden images on the device, and the prism-render CLI's contract.
prism_add_test(prism_render_tests GPU SOURCES analytic_test.cpp lighting_test.cpp tonemap_test.cpp debug_view_test.cpp
               renderer_api_test.cpp visibility_test.cpp shader_variant_test.cpp irradiance_test.cpp msaa_test.cpp
               pass_helpers_test.cpp lod_test.cpp frame_extent_test.cpp
               LIBS prism_passes prism_reference)
prism_add_test(prism_render_golden_tests GPU SOURCES golden_test.cpp LIBS prism_passes)
if(PRISM_HAVE_SHARED)  # extended goldens on ../shared/assets/models
  target_compile_definitions(prism_render_golden_tests PRIVATE PRISM_SHARED_DIR="${PRISM_SHARED_DIR}")
  # Normal-mapped tiles against geometry tiles on NormalTangentTest / NormalTangentMirrorTest.
  prism_add_test(prism_normal_map_tests GPU SOURCES normal_map_test.cpp LIBS prism_passes)
  target_compile_definitions(prism_normal_map_tests PRIVATE PRISM_SHARED_DIR="${PRISM_SHARED_DIR}")
endif()

# The CLI on the device with the validation layer on: outputs, --json/--bench, overrides, bad input, no device.
add_test(NAME prism_render_cli
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh all $<TARGET_FILE:prism-render> ${CMAKE_CURRENT_BINARY_DIR}/cli)
set_tests_properties(prism_render_cli PROPERTIES LABELS "cli;gpu" TIMEOUT 600
                     ENVIRONMENT "PRISM_VALIDATION=1;PRISM_CACHE_DIR=${CMAKE_CURRENT_BINARY_DIR}/cli-cache")
add_test(NAME prism_render_cli_usage
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh usage $<TARGET_FILE:prism-render> ${CMAKE_CURRENT_BINARY_DIR}/cli-usage)
set_tests_properties(prism_render_cli_usage PROPERTIES LABELS cli)
