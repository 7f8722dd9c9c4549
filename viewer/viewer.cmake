# The assets of the HTML viewer (`lidarclust view`), embedded into lidarclust_viz.
# three.js: bundled from viewer/node_modules at build time when `npm ci` was run in viewer/ (and
# node is found); otherwise the committed viewer/vendor/three.bundle.min.js (MIT, see
# viewer/vendor/LICENSE) is embedded, so a machine without npm builds the same viewer.
set(viewer_dir "${PROJECT_SOURCE_DIR}/viewer")
set(viewer_out "${PROJECT_BINARY_DIR}/viewer")
set(three_js "${viewer_dir}/vendor/three.bundle.min.js")
find_program(LIDARCLUST_NODE node)
if(LIDARCLUST_NODE AND EXISTS "${viewer_dir}/node_modules/three/package.json"
   AND EXISTS "${viewer_dir}/node_modules/esbuild/package.json")
  set(three_js "${viewer_out}/three.bundle.min.js")
  add_custom_command(
    OUTPUT "${three_js}"
    COMMAND "${LIDARCLUST_NODE}" "${viewer_dir}/build.mjs" --out "${three_js}"
    DEPENDS "${viewer_dir}/build.mjs" "${viewer_dir}/src/three_entry.js"
            "${viewer_dir}/node_modules/three/package.json"
    COMMENT "Bundling three.js for the HTML viewer (viewer/build.mjs)" VERBATIM)
  message(STATUS "lidarclust viewer: three.js bundled from viewer/node_modules")
else()
  message(STATUS "lidarclust viewer: three.js from viewer/vendor (no viewer/node_modules)")
endif()
add_custom_command(
  OUTPUT "${viewer_out}/viewer_assets.cpp"
  COMMAND "${CMAKE_COMMAND}" -DOUT=${viewer_out}/viewer_assets.cpp -DTHREE=${three_js}
          -DVIEWER=${viewer_dir}/src/viewer.js -DSTYLE=${viewer_dir}/src/viewer.css
          -DPAGE=${viewer_dir}/src/viewer.html -P "${viewer_dir}/embed.cmake"
  DEPENDS "${viewer_dir}/embed.cmake" "${three_js}" "${viewer_dir}/src/viewer.js"
          "${viewer_dir}/src/viewer.css" "${viewer_dir}/src/viewer.html"
  COMMENT "Embedding the HTML viewer's assets" VERBATIM)
target_sources(lidarclust_viz PRIVATE "${viewer_out}/viewer_assets.cpp")
