prism_add_test(prism_ibl_tests GPU SOURCES bake_test.cpp sheen_test.cpp LIBS prism_ibl prism_reference)
if(PRISM_HAVE_SHARED)  # extended accuracy cases on ../shared/assets/env
  target_compile_definitions(prism_ibl_tests PRIVATE PRISM_SHARED_DIR="${PRISM_SHARED_DIR}")
endif()
