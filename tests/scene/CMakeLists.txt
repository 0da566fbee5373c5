# Scene files (loading and saving), camera maths, procedural shapes and environment, schema consistency (CPU
# only). One executable: the build machine is small, and the suites share the scratch-directory and log-capture
# helpers.
prism_add_test(prism_scene_tests
  SOURCES scene_file_test.cpp scene_errors_test.cpp scene_writer_test.cpp camera_test.cpp procedural_test.cpp schema_test.cpp
  LIBS prism_scene nlohmann_json::nlohmann_json)
