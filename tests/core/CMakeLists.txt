prism_add_test(prism_core_tests SOURCES files_test.cpp temp_paths_test.cpp result_test.cpp huge_pages_test.cpp log_test.cpp
               LIBS prism_core)
