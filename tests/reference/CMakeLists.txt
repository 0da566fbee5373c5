# prism_reference: independent CPU ground truth for the IBL baker (prefiltered specular, irradiance, SH9, BRDF LUT)
# plus its own tests. No Vulkan. Built -O2 even in Debug: the brute-force integrals are the point of it, and the
# suite must stay fast (the code has no tricks worth stepping through at -O0).
add_library(prism_reference STATIC equirect.cpp cube.cpp brdf.cpp sphere_quadrature.cpp specular.cpp diffuse.cpp
            helpers.cpp sheen.cpp)
target_include_directories(prism_reference PUBLIC ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(prism_reference PUBLIC prism_core glm::glm PRIVATE Threads::Threads prism_warnings)
target_compile_options(prism_reference PRIVATE $<$<CONFIG:Debug>:-O2>)

prism_add_test(prism_reference_tests
  SOURCES geometry_test.cpp diffuse_test.cpp specular_test.cpp brdf_lut_test.cpp sheen_test.cpp
  LIBS prism_reference)
target_compile_options(prism_reference_tests PRIVATE $<$<CONFIG:Debug>:-O2>)
