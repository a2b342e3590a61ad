find_package(GTest REQUIRED)
include(GoogleTest)
add_executable(fieldray_tests
  test_boundary.cpp
  test_bounds.cpp
  test_cli.cpp
  test_formats.cpp
  test_integrator.cpp
  test_mesh.cpp
  test_modes.cpp
  test_render.cpp
  test_scene_parse.cpp
)
find_package(ZLIB REQUIRED)
target_link_libraries(fieldray_tests PRIVATE fieldray_core OpenImageIO::OpenImageIO ZLIB::ZLIB GTest::gtest_main)
target_compile_definitions(fieldray_tests PRIVATE
  FIELDRAY_BINARY="$<TARGET_FILE:fieldray>"
  FIELDRAY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
fieldray_target_options(fieldray_tests)
add_dependencies(fieldray_tests fieldray)
gtest_discover_tests(fieldray_tests DISCOVERY_TIMEOUT 60)

# The benchmark (not a test): build/tests/fieldray_bench; see README "Performance".
add_executable(fieldray_bench bench/bench_render.cpp)
target_link_libraries(fieldray_bench PRIVATE fieldray_core)
target_compile_definitions(fieldray_bench PRIVATE FIELDRAY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
fieldray_target_options(fieldray_bench)
