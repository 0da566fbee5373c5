# The interactive window mode's CPU side: camera controller maths and input script parsing. One executable, as
# the scene tests: the build machine is small.
prism_add_test(prism_interact_tests
  SOURCES camera_controller_test.cpp input_script_test.cpp
  LIBS prism_interact)
