# Prism's test suite: GoogleTest executables registered with CTest. Each folder owns the tests of one module.
# GPU tests link prism_test_gpu, whose main turns on the Khronos validation layer and fails any test during
# which a validation message arrives.
include(GoogleTest)

# prism_add_test(NAME [GPU] SOURCES ... LIBS ... [LABELS ...]): one gtest executable, its tests discovered by
# CTest. GPU tests get the validation-net main (tests/support); the others get gtest_main. All of them get the
# scratch folders of tests/support/scratch.h.
function(prism_add_test name)
  cmake_parse_arguments(T "GPU" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  if(T_GPU)
    target_link_libraries(${name} PRIVATE prism_test_gpu)
    list(APPEND T_LABELS gpu)
  else()
    target_link_libraries(${name} PRIVATE GTest::gtest_main)
  endif()
  target_link_libraries(${name} PRIVATE ${T_LIBS} prism_test_scratch GTest::gtest prism_warnings)
  target_compile_definitions(${name} PRIVATE PRISM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             PRISM_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
                       PROPERTIES LABELS "${T_LABELS}" DISCOVERY_TIMEOUT 60)
endfunction()

# ../shared (real data) sits beside the checkout in CI; tests that need it are registered only when it exists.
get_filename_component(PRISM_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" ABSOLUTE)
if(EXISTS "${PRISM_SHARED_DIR}/assets")
  set(PRISM_HAVE_SHARED ON)
  message(STATUS "Extended tests: using ${PRISM_SHARED_DIR}")
else()
  set(PRISM_HAVE_SHARED OFF)
  message(STATUS "Extended tests: skipped (no ../shared beside the checkout)")
endif()

add_subdirectory(support)
add_subdirectory(core)
add_subdirectory(vk)
add_subdirectory(shader)
add_subdirectory(reference)
add_subdirectory(image)
add_subdirectory(ibl)
add_subdirectory(scene)
add_subdirectory(interact)
add_subdirectory(gltf)
add_subdirectory(gpu)
add_subdirectory(render)
add_subdirectory(window)
if(PRISM_BENCHMARKS)
  add_subdirectory(bench)
endif()
add_subdirectory(bake)
