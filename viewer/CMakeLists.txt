# viewer/: see every run (docs/viewer.md). stride-view-export turns a run folder into the replay
# page's data with common/model's forward kinematics; the page (web/, three.js and uPlot from npm,
# bundled by esbuild) is built into <build>/viewer/web; stride-view and stride-plot are scripts,
# installed into <build>/bin as wrappers that know this build.
if(NOT TARGET stride::model OR NOT TARGET stride::plant)
  message(STATUS "viewer: stride::model or stride::plant not in this build; skipping the viewer")
  return()
endif()

add_library(stride_viewer_export STATIC export/src/run_log.cpp export/src/scene_export.cpp)
add_library(stride::viewer_export ALIAS stride_viewer_export)
target_include_directories(stride_viewer_export PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/export/include)
target_link_libraries(stride_viewer_export PUBLIC stride::model stride::plant stride::math
                                                  nlohmann_json::nlohmann_json Eigen3::Eigen)
add_executable(stride-view-export export/src/main.cpp)
target_link_libraries(stride-view-export PRIVATE stride::viewer_export)

# the page: bundled when the npm packages are installed (deploy/install-deps.sh runs npm ci)
set(STRIDE_VIEWER_WEB_DIR ${CMAKE_BINARY_DIR}/viewer/web CACHE INTERNAL "")
find_program(STRIDE_NODE node)
set(web_src ${CMAKE_CURRENT_SOURCE_DIR}/web)
if(STRIDE_NODE AND EXISTS ${web_src}/node_modules/esbuild)
  file(GLOB web_sources CONFIGURE_DEPENDS ${web_src}/src/*)
  add_custom_command(
    OUTPUT ${STRIDE_VIEWER_WEB_DIR}/viewer.js ${STRIDE_VIEWER_WEB_DIR}/index.html
    COMMAND ${STRIDE_NODE} ${web_src}/build.mjs --outdir ${STRIDE_VIEWER_WEB_DIR}
    DEPENDS ${web_sources} ${web_src}/build.mjs ${web_src}/package-lock.json
    COMMENT "Bundling the stride-view page (esbuild)"
    VERBATIM)
  add_custom_target(stride_viewer_web ALL DEPENDS ${STRIDE_VIEWER_WEB_DIR}/viewer.js)
else()
  message(WARNING "viewer: node or viewer/web/node_modules missing (run deploy/install-deps.sh); "
                  "the replay page is not bundled and its browser test will fail")
endif()

# wrappers in bin/ that point the scripts at this build
foreach(tool stride-view stride-plot)
  file(WRITE ${CMAKE_BINARY_DIR}/wrappers/${tool}
       "#!/bin/sh\nSTRIDE_BUILD_DIR='${CMAKE_BINARY_DIR}' exec '${CMAKE_CURRENT_SOURCE_DIR}/tools/${tool}' \"$@\"\n")
  file(COPY ${CMAKE_BINARY_DIR}/wrappers/${tool} DESTINATION ${CMAKE_BINARY_DIR}/bin
       FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE
                        WORLD_READ WORLD_EXECUTE)
endforeach()
