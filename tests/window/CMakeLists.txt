# prism-render --window under Xvfb (Debian's xvfb) with lavapipe and the validation layer on: scripted
# input against headless renders, hot reload, drag and drop, and the no-display error. Not registered without
# Xvfb (tools/setup.sh installs it).
find_program(XVFB Xvfb)
if(NOT XVFB)
  message(STATUS "Window tests: skipped (no Xvfb)")
  return()
endif()
set(cases scripted hot-reload reload-checks scene-reload panel cameras drop no-display script-outputs reload-camera
          dynamic-resolution moving-edges)
find_program(TWM twm)  # a window manager for the minimise case (tools/packages.txt)
if(TWM)
  list(APPEND cases minimize)
else()
  message(STATUS "Window tests: minimise case skipped (no twm)")
endif()
foreach(case ${cases})
  add_test(NAME prism_window_${case}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/window_test.sh ${case} $<TARGET_FILE:prism-render>
                   $<TARGET_FILE:prism-image> ${CMAKE_CURRENT_BINARY_DIR}/${case})
  set_tests_properties(prism_window_${case} PROPERTIES LABELS "window;gpu" TIMEOUT 300
                       ENVIRONMENT "PRISM_VALIDATION=1;PRISM_CACHE_DIR=${CMAKE_CURRENT_BINARY_DIR}/cache")
endforeach()
