# prism_test_scratch: the scratch folders of every test binary (one root per process, removed at exit when its
# tests passed).
add_library(prism_test_scratch STATIC scratch.cpp)
target_include_directories(prism_test_scratch PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(prism_test_scratch PUBLIC GTest::gtest PRIVATE prism_warnings)

# prism_test_gpu: main() for GPU tests. One Vulkan context (validation on) shared by the tests of a binary, and a
# listener that fails any test during which the validation layer reported a warning or an error.
add_library(prism_test_gpu STATIC gpu_main.cpp gpu_test.cpp)
target_include_directories(prism_test_gpu PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(prism_test_gpu PUBLIC prism_vk prism_test_scratch GTest::gtest PRIVATE ${CMAKE_DL_LIBS} prism_warnings)

# The scratch root's own check: removed after a passing run, kept (and named) after a failing one.
add_test(NAME scratch_root_removed_unless_a_test_failed
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scratch_test.sh $<TARGET_FILE:prism_core_tests>
                 $<TARGET_FILE:prism_vk_tests> ${CMAKE_CURRENT_BINARY_DIR}/scratch-check)
set_tests_properties(scratch_root_removed_unless_a_test_failed PROPERTIES LABELS gpu)
