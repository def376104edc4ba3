# The viewer: the exporter's poses and inputs (unit) and the page in a real headless browser
# (integration, Debian chromium driven by playwright-core from viewer/web/node_modules). The
# timeouts guard against a hang: the wall time is CPU contention on a shared machine (browser test
# 37 s at load 7, 70 s at load 16; stride-plot test 11 s of CPU, 27 s at load 11, 3 min at load 16).
if(NOT TARGET stride::viewer_export)
  return()
endif()

stride_add_test(NAME test_viewer_export SOURCES test_viewer_export.cpp
                LIBS stride::viewer_export stride::plant stride::model
                KIND unit AREA viewer TIMEOUT 30)
add_dependencies(test_viewer_export stride-view-export)

find_program(STRIDE_NODE node)
add_test(NAME test_viewer_browser
         COMMAND ${STRIDE_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser_test.mjs
                 ${STRIDE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
stride_label_test(test_viewer_browser integration viewer)
set_tests_properties(test_viewer_browser PROPERTIES TIMEOUT 150)

add_test(NAME test_stride_plot
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_stride_plot.py
                 ${STRIDE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
stride_label_test(test_stride_plot integration viewer)
set_tests_properties(test_stride_plot PROPERTIES TIMEOUT 180)
