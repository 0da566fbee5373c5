# The interactive window mode's CPU side: camera controller maths, input script parsing and the hot-reload file
# watcher, the dynamic-resolution controller. One executable, as the scene tests: the build machine is small.
prism_add_test(prism_interact_tests
  SOURCES camera_controller_test.cpp input_script_test.cpp file_watcher_test.cpp dynamic_resolution_test.cpp
  LIBS prism_interact prism_window)
