# prism_core: results, logging, JSON error wording and the duplicate-key check (a parse callback templated over nlohmann's types), files (atomic writes, temporaries removed on exit or SIGINT/SIGTERM/SIGHUP), hashing, config, huge-page hints. No Vulkan, no third-party code.
add_library(prism_core STATIC result.cpp log.cpp files.cpp temp_paths.cpp huge_pages.cpp json_errors.cpp json_duplicate_keys.cpp)
target_include_directories(prism_core PUBLIC ${PROJECT_SOURCE_DIR}/renderer)
target_link_libraries(prism_core PUBLIC Threads::Threads PRIVATE prism_warnings)
