find_package(GTest REQUIRED)
include(GoogleTest)
add_executable(fieldray_tests
  cli/test_cli.cpp
  cli/test_first_hour.cpp
  color/test_color.cpp
  field/test_memory_field.cpp
  field/test_mesh.cpp
  io/test_convert.cpp
  io/test_formats.cpp
  io/test_sparse_vdb.cpp
  model/test_integrator.cpp
  model/test_partial.cpp
  model/test_transfer.cpp
  scene/test_scene_data.cpp
  scene/test_scene_parse.cpp
  trace/test_boundary.cpp
  trace/test_bounds.cpp
  trace/test_modes.cpp
  trace/test_render.cpp
  trace/test_slabs.cpp
  viewer/test_view_session.cpp
)
find_package(ZLIB REQUIRED)
target_include_directories(fieldray_tests PRIVATE support)
target_link_libraries(fieldray_tests PRIVATE fieldray_viewer fieldray_core OpenImageIO::OpenImageIO ZLIB::ZLIB GTest::gtest_main)
target_compile_definitions(fieldray_tests PRIVATE
  FIELDRAY_BINARY="$<TARGET_FILE:fieldray>"
  FIELDRAY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
fieldray_target_options(fieldray_tests)
add_dependencies(fieldray_tests fieldray)
gtest_discover_tests(fieldray_tests DISCOVERY_TIMEOUT 60)

# The benchmark (not a test): build/tests/fieldray_bench; see README "Performance".
add_executable(fieldray_bench bench/bench_render.cpp bench/bench_sparse.cpp)
target_link_libraries(fieldray_bench PRIVATE fieldray_core OpenImageIO::OpenImageIO)
target_compile_definitions(fieldray_bench PRIVATE FIELDRAY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
fieldray_target_options(fieldray_bench)

# The install tree works on its own: install into the build folder, render an installed scene.
add_test(NAME Install.InstalledBinaryRendersAnInstalledScene
  COMMAND ${CMAKE_COMMAND} -DBUILD=${CMAKE_BINARY_DIR} -DPREFIX=${CMAKE_BINARY_DIR}/install-test
          "-DPYTHON=$<$<BOOL:${FIELDRAY_PYTHON}>:${Python_EXECUTABLE}>" "-DPYDIR=${FIELDRAY_PYTHON_DIR}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/install_check.cmake)

# The Python module, imported from the build tree by Debian's interpreter and pytest.
if(FIELDRAY_PYTHON)
  add_test(NAME Python.Module
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(Python.Module PROPERTIES ENVIRONMENT
    "PYTHONPATH=${CMAKE_BINARY_DIR}/python;FIELDRAY_BINARY=$<TARGET_FILE:fieldray>;FIELDRAY_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    TIMEOUT 600)
endif()

# The viewer in a real browser: Debian's Chromium, headless, driven by playwright-core from
# tests/browser/node_modules (`cmake/bootstrap.sh --tests` runs `npm ci` there). Its figures
# (round trips, colour re-map time) land in build/tests/browser/figures.json.
find_program(NODE_EXECUTABLE node)
if(NODE_EXECUTABLE AND EXISTS /usr/bin/chromium AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/browser/node_modules/playwright-core)
  add_test(NAME Browser.Viewer
    COMMAND ${NODE_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/browser/viewer_test.mjs
            $<TARGET_FILE:fieldray> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/browser)
  set_tests_properties(Browser.Viewer PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77)
else()
  message(WARNING "Browser.Viewer not registered: needs node, /usr/bin/chromium and "
                  "tests/browser/node_modules (run cmake/bootstrap.sh --tests)")
endif()
