# The viewer: the exporter's poses and inputs (unit) and the page in a real headless browser
# (integration, Debian chromium driven by playwright-core from viewer/web/node_modules).
if(NOT TARGET stride::viewer_export)
  return()
endif()

stride_add_test(NAME test_viewer_export SOURCES test_viewer_export.cpp
                LIBS stride::viewer_export stride::plant stride::model
                KIND unit AREA viewer TIMEOUT 60)
add_dependencies(test_viewer_export stride-view-export)

find_program(STRIDE_NODE node)
add_test(NAME test_viewer_browser
         COMMAND ${STRIDE_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser_test.mjs
                 ${STRIDE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
stride_label_test(test_viewer_browser integration viewer)
set_tests_properties(test_viewer_browser PROPERTIES TIMEOUT 90)

add_test(NAME test_stride_plot
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_stride_plot.py
                 ${STRIDE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
stride_label_test(test_stride_plot integration viewer)
set_tests_properties(test_stride_plot PROPERTIES TIMEOUT 60)
