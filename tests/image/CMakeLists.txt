# prism_image's tests: packers, readers/writers, KTX2, bad input (fuzzed a little), comparison, and the prism-image CLI.
# Every file they read is generated at run time; none is committed.
prism_add_test(prism_image_tests
  SOURCES pack_test.cpp image_io_test.cpp ktx2_test.cpp bad_input_test.cpp compare_test.cpp
  LIBS prism_image OpenEXR::OpenEXR prism::stb ZLIB::ZLIB)

# The CLI's contract: exit codes, one stderr line naming the file, no output left behind on error.
add_test(NAME prism_image_cli
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:prism-image> ${CMAKE_CURRENT_BINARY_DIR}/cli)
set_tests_properties(prism_image_cli PROPERTIES LABELS cli)

# KTX2 files checked by an independent parser (npm ktx-parse under Node); lives in tests/interop.
add_subdirectory(${PROJECT_SOURCE_DIR}/tests/interop ${CMAKE_BINARY_DIR}/tests/interop)
