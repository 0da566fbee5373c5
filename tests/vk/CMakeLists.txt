prism_add_test(prism_vk_cpu_tests SOURCES range_allocator_test.cpp LIBS prism_vk)
prism_add_test(prism_vk_tests GPU SOURCES context_test.cpp pipeline_test.cpp LIBS prism_vk prism_shaders)

# The validation net's own check: an invalid call outside an expectation scope must fail its test.
add_test(NAME validation_net_fails_a_test
         COMMAND prism_vk_tests --gtest_also_run_disabled_tests --gtest_filter=ValidationNet.DISABLED_InvalidCallFailsTheTest)
# A failed run keeps its scratch root (tests/support/scratch.h); this one fails by design and keeps nothing.
set_tests_properties(validation_net_fails_a_test PROPERTIES LABELS gpu
                     PASS_REGULAR_EXPRESSION "validation net: [0-9]+ Vulkan validation message.*FAILED"
                     ENVIRONMENT PRISM_KEEP_SCRATCH=0)
target_include_directories(prism_vk_tests PRIVATE ${PROJECT_SOURCE_DIR}/shaders)  # shared/*.h GPU structs
