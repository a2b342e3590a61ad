cmake_minimum_required(VERSION 3.20)
project(fieldray VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

include(cmake/Dependencies.cmake)
include(cmake/Warnings.cmake)

# The library: everything but the command line, so tests link it directly.
add_library(fieldray_core STATIC
  src/color/color_map.cpp
  src/color/colorize.cpp
  src/field/active_spans.cpp
  src/field/brick_samples.cpp
  src/field/dense_samples.cpp
  src/field/grid_field.cpp
  src/field/tet_mesh.cpp
  src/field/tet_mesh_field.cpp
  src/io/formats.cpp
  src/io/image/image_io.cpp
  src/io/mesh/mesh_gmsh.cpp
  src/io/mesh/mesh_io.cpp
  src/io/vdb/grid_to_vdb.cpp
  src/io/vdb/mesh_to_vdb.cpp
  src/io/vdb/vdb_check.cpp
  src/io/vdb/vdb_field.cpp
  src/io/volume/field_values.cpp
  src/io/volume/load_grid.cpp
  src/io/volume/mhd_field.cpp
  src/io/volume/nrrd_field.cpp
  src/io/volume/raw_field.cpp
  src/io/volume/segy_field.cpp
  src/io/vtk/mesh_vtk_legacy.cpp
  src/io/vtk/mesh_vtu.cpp
  src/io/vtk/vti_field.cpp
  src/io/vtk/vtk_field.cpp
  src/io/vtk/vtk_xml.cpp
  src/math/geometry.cpp
  src/scene/animation.cpp
  src/scene/json_reader.cpp
  src/scene/parse_view.cpp
  src/scene/scene_data.cpp
  src/scene/scene_parse.cpp
  src/scene/view.cpp
  src/trace/boundary_scene.cpp
  src/trace/camera.cpp
  src/trace/emitter_integrator.cpp
  src/trace/film.cpp
  src/trace/render.cpp
  src/trace/slice_integrator.cpp
  src/trace/threshold_integrator.cpp
  src/util/error.cpp
)
target_include_directories(fieldray_core PUBLIC include PRIVATE src)
target_link_libraries(fieldray_core
  PUBLIC OpenVDB::openvdb embree TBB::tbb nlohmann_json::nlohmann_json
  PRIVATE OpenImageIO::OpenImageIO assimp::assimp pugixml::pugixml ZLIB::ZLIB ${TEEM_LIBRARY} ${SEGYIO_LIBRARY} ${FFTW3_LIBRARY})
fieldray_target_options(fieldray_core)

add_executable(fieldray
  src/cli/main.cpp
  src/cli/cmd_render.cpp
  src/cli/cmd_color.cpp
  src/cli/cmd_convert.cpp
  src/cli/cmd_info.cpp
  src/cli/cmd_sweep.cpp
  src/cli/color_output.cpp
)
target_link_libraries(fieldray PRIVATE fieldray_core CLI11::CLI11 OpenImageIO::OpenImageIO)
set_target_properties(fieldray PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
fieldray_target_options(fieldray)

option(FIELDRAY_TESTS "Build the tests" ON)
if(FIELDRAY_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# `cmake --install build [--prefix P]`: the binary, the bundled scenes and the docs.
include(GNUInstallDirs)
install(TARGETS fieldray RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY scenes/ DESTINATION ${CMAKE_INSTALL_DATADIR}/fieldray/scenes)
install(FILES README.md docs/design.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY docs/images DESTINATION ${CMAKE_INSTALL_DOCDIR})
