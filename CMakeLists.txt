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
  src/active_spans.cpp
  src/animation.cpp
  src/boundary_scene.cpp
  src/camera.cpp
  src/colorize.cpp
  src/color_map.cpp
  src/dense_samples.cpp
  src/emitter_integrator.cpp
  src/error.cpp
  src/field_values.cpp
  src/film.cpp
  src/geometry.cpp
  src/grid_field.cpp
  src/grid_to_vdb.cpp
  src/image_io.cpp
  src/json_reader.cpp
  src/load_grid.cpp
  src/mesh_gmsh.cpp
  src/mesh_io.cpp
  src/mesh_to_vdb.cpp
  src/mesh_vtk_legacy.cpp
  src/mesh_vtu.cpp
  src/mhd_field.cpp
  src/nrrd_field.cpp
  src/raw_field.cpp
  src/render.cpp
  src/scene_data.cpp
  src/scene_parse.cpp
  src/segy_field.cpp
  src/slice_integrator.cpp
  src/tet_mesh.cpp
  src/tet_mesh_field.cpp
  src/threshold_integrator.cpp
  src/vdb_field.cpp
  src/view.cpp
  src/vti_field.cpp
  src/vtk_field.cpp
  src/vtk_xml.cpp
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
