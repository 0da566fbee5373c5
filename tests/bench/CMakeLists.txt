# Benchmarks: programs that print figures (not timed tests). See the README's performance table.
add_executable(prism_startup_bench startup_bench.cpp)
target_link_libraries(prism_startup_bench PRIVATE prism_vk prism_shaders prism_warnings)
target_include_directories(prism_startup_bench PRIVATE ${PROJECT_SOURCE_DIR}/shaders)

add_executable(prism_bake_bench bake_bench.cpp)
target_link_libraries(prism_bake_bench PRIVATE prism_ibl prism_warnings)

# The instructions-per-frame counter (frame_instructions.sh): its command line, not a count (minutes under valgrind).
add_test(NAME frame_instructions_usage
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/frame_instructions_test.sh ${CMAKE_CURRENT_SOURCE_DIR}/frame_instructions.sh
                 $<TARGET_FILE:prism-render>)
set_tests_properties(frame_instructions_usage PROPERTIES LABELS cli)
