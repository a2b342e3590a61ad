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

# This build tree's token (fieldray/util/plugin_module.h): made once, kept in the cache, so a
# module from another build or install is refused instead of sharing types it lays out otherwise.
if(NOT FIELDRAY_BUILD_TOKEN)
  string(RANDOM LENGTH 16 token)
  string(TIMESTAMP now "%Y%m%dT%H%M%SZ" UTC)
  set(FIELDRAY_BUILD_TOKEN "${PROJECT_VERSION}-${now}-${token}" CACHE INTERNAL "")
endif()
configure_file(cmake/build_token.h.in ${CMAKE_BINARY_DIR}/generated/fieldray/build_token.h)
# Only the loader and the modules' entry points read it.
set_source_files_properties(src/util/plugin_module.cpp src/io/image/image_codec_oiio.cpp
  src/io/vdb/vdb_module.cpp src/io/readers/readers_module.cpp src/viewer/http_module.cpp PROPERTIES INCLUDE_DIRECTORIES ${CMAKE_BINARY_DIR}/generated)

# The library: everything but the command line, so tests link it directly.
add_library(fieldray_core STATIC
  src/color/auto_look.cpp
  src/color/color_desc.cpp
  src/color/color_map.cpp
  src/color/colorize.cpp
  src/color/named_maps.cpp
  src/field/leaf_samples.cpp
  src/field/dense_samples.cpp
  src/field/grid_field.cpp
  src/field/tet_mesh.cpp
  src/field/tet_mesh_field.cpp
  src/io/formats.cpp
  src/io/image/exr_file.cpp
  src/io/image/image_io.cpp
  src/io/image/image_module.cpp
  src/io/image/png_file.cpp
  src/io/mesh/mesh_gmsh.cpp
  src/io/mesh/mesh_io.cpp
  src/io/mesh/mesh_ply.cpp
  src/io/mesh/tet_mesh_files.cpp
  src/io/readers/readers_client.cpp
  src/io/vdb/vdb_client.cpp
  src/io/volume/field_values.cpp
  src/io/volume/load_grid.cpp
  src/io/volume/memory_field.cpp
  src/io/volume/mhd_field.cpp
  src/io/volume/raw_field.cpp
  src/io/vtk/mesh_vtk_legacy.cpp
  src/io/vtk/mesh_vtu.cpp
  src/io/vtk/vti_field.cpp
  src/io/vtk/vtk_field.cpp
  src/io/vtk/vtk_xml.cpp
  src/math/geometry.cpp
  src/math/normalization.cpp
  src/model/model_desc.cpp
  src/scene/animation.cpp
  src/scene/decomposition.cpp
  src/scene/json_reader.cpp
  src/scene/parse_view.cpp
  src/scene/scene_data.cpp
  src/scene/scene_check.cpp
  src/scene/scene_parse.cpp
  src/scene/view.cpp
  src/session/animation_look.cpp
  src/session/recolor.cpp
  src/session/session.cpp
  src/trace/boundary_scene.cpp
  src/trace/camera.cpp
  src/trace/emitter_integrator.cpp
  src/trace/film.cpp
  src/trace/render.cpp
  src/trace/slice_integrator.cpp
  src/trace/threshold_integrator.cpp
  src/util/error.cpp
  src/util/memory_budget.cpp
  src/util/module_status.cpp
  src/util/plugin_module.cpp
  src/util/temp_files.cpp
)
target_include_directories(fieldray_core PUBLIC include PRIVATE src)
# OpenVDB's header-only math (Vec3d, Ray, BBox, Mat) without libopenvdb: the library is the VDB
# module's (below), and the binaries drop the few inline map functions that name it
# (--gc-sections in fieldray_target_options, cmake/Warnings.cmake).
add_library(fieldray_openvdb_headers INTERFACE)
target_include_directories(fieldray_openvdb_headers SYSTEM INTERFACE
  $<TARGET_PROPERTY:OpenVDB::openvdb,INTERFACE_INCLUDE_DIRECTORIES>)
target_compile_definitions(fieldray_openvdb_headers INTERFACE
  $<TARGET_PROPERTY:OpenVDB::openvdb,INTERFACE_COMPILE_DEFINITIONS>)
target_link_libraries(fieldray_core
  PUBLIC fieldray_openvdb_headers embree TBB::tbb nlohmann_json::nlohmann_json
  PRIVATE pugixml::pugixml ZLIB::ZLIB PNG::PNG OpenEXR::OpenEXR
          ${CMAKE_DL_LIBS})
fieldray_target_options(fieldray_core)
# Linked into the Python module too, which is a shared object.
set_target_properties(fieldray_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The image module (include/fieldray/io/image/image_codec.h): OpenImageIO and its ~250 shared
# libraries, opened by the core on first use instead of at every process start. Built beside
# the binaries; the core looks beside itself, in ../lib/fieldray, then in this build tree.
add_library(fieldray_image MODULE src/io/image/image_codec_oiio.cpp)
target_include_directories(fieldray_image PRIVATE include)
target_link_libraries(fieldray_image PRIVATE OpenImageIO::OpenImageIO)
set_target_properties(fieldray_image PROPERTIES OUTPUT_NAME fieldray_image PREFIX lib
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
fieldray_target_options(fieldray_image)
target_compile_definitions(fieldray_core PRIVATE FIELDRAY_MODULE_BUILD_DIR="${CMAKE_BINARY_DIR}")
# Whatever links the core can load the modules: fieldray_needs_modules(TARGET) orders their
# build before it (the VDB module links the core, so the core itself cannot depend on it).
function(fieldray_needs_modules target)
  add_dependencies(${target} fieldray_image fieldray_vdb fieldray_readers fieldray_http)
endfunction()

# fieldray_hidden_module(TARGET MAP): the settings every module built on the core shares. It
# links its own copy of the core code it uses, hidden, and exports only what the version script
# MAP names (its entry point), so OpenVDB's templates and the core's code instantiated in it
# stay local (docs/design.md §6); it is built beside the binaries, where the loader looks.
function(fieldray_hidden_module target map)
  target_link_options(${target} PRIVATE -Wl,--as-needed
                      -Wl,--version-script=${PROJECT_SOURCE_DIR}/${map})
  set_target_properties(${target} PROPERTIES OUTPUT_NAME ${target} PREFIX lib
                        CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
                        LINK_DEPENDS ${PROJECT_SOURCE_DIR}/${map}
                        LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
  fieldray_target_options(${target})
endfunction()

# The VDB module (include/fieldray/io/vdb/vdb_module.h): everything that calls into libopenvdb,
# whose ~69k symbol relocations are bound at load, opened like the image module.
add_library(fieldray_vdb MODULE
  src/io/vdb/grid_to_vdb.cpp
  src/io/vdb/mesh_to_vdb.cpp
  src/io/vdb/vdb_active_spans.cpp
  src/io/vdb/vdb_check.cpp
  src/io/vdb/vdb_convert.cpp
  src/io/vdb/vdb_field.cpp
  src/io/vdb/vdb_grid_read.cpp
  src/io/vdb/vdb_info.cpp
  src/io/vdb/vdb_module.cpp)
target_include_directories(fieldray_vdb PRIVATE include src)
target_link_libraries(fieldray_vdb PRIVATE fieldray_core OpenVDB::openvdb TBB::tbb)
fieldray_hidden_module(fieldray_vdb src/io/vdb/vdb_module.map)

# The readers module (include/fieldray/io/readers_module.h): assimp, teem, niftilib, GDCM and
# segyio with FFTW,
# whose loading cost every process ~17 ms before main, opened like the VDB module when a mesh
# other than PLY, a NRRD or a SEG-Y file is read.
add_library(fieldray_readers MODULE
  src/io/readers/dicom_field.cpp
  src/io/readers/mesh_assimp.cpp
  src/io/readers/nifti_field.cpp
  src/io/readers/nrrd_field.cpp
  src/io/readers/readers_module.cpp
  src/io/readers/segy_field.cpp)
target_include_directories(fieldray_readers PRIVATE include src)
target_link_libraries(fieldray_readers PRIVATE fieldray_core assimp::assimp ${TEEM_LIBRARY}
                      ${SEGYIO_LIBRARY} ${FFTW3_LIBRARY} ${NIFTI2_LIBRARY} ${ZNZ_LIBRARY}
                      ${GDCM_LIBRARIES})
target_include_directories(fieldray_readers SYSTEM PRIVATE ${GDCM_INCLUDE_DIR} ${NIFTI_INCLUDE_DIR})
fieldray_hidden_module(fieldray_readers src/io/readers/readers_module.map)

# The viewer (docs/design.md §11): the session over loaded data, the HTTP server (Debian's
# libmicrohttpd) and the page's assets, compiled in from src/viewer/web.
set(FIELDRAY_WEB_FILES
  ${PROJECT_SOURCE_DIR}/src/viewer/web/index.html
  ${PROJECT_SOURCE_DIR}/src/viewer/web/viewer.css
  ${PROJECT_SOURCE_DIR}/src/viewer/web/viewer.js
  ${PROJECT_SOURCE_DIR}/src/viewer/web/colour.js
  ${PROJECT_SOURCE_DIR}/src/viewer/web/density_editor.js)
set(FIELDRAY_ASSETS_CPP ${CMAKE_BINARY_DIR}/generated/viewer_assets.cpp)
add_custom_command(OUTPUT ${FIELDRAY_ASSETS_CPP}
  COMMAND ${CMAKE_COMMAND} -DWEB_DIR=${PROJECT_SOURCE_DIR}/src/viewer/web -DOUTPUT=${FIELDRAY_ASSETS_CPP}
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_assets.cmake
  DEPENDS ${FIELDRAY_WEB_FILES} ${PROJECT_SOURCE_DIR}/cmake/embed_assets.cmake
  COMMENT "Embedding the viewer's page")
add_library(fieldray_viewer STATIC
  src/viewer/http_client.cpp
  src/viewer/stop_signals.cpp
  src/viewer/view_session.cpp
  src/viewer/request_policy.cpp
  src/viewer/value_histogram.cpp
  ${FIELDRAY_ASSETS_CPP})
target_include_directories(fieldray_viewer PUBLIC src PRIVATE src/viewer)
target_link_libraries(fieldray_viewer PUBLIC fieldray_core)
fieldray_target_options(fieldray_viewer)
set_target_properties(fieldray_viewer PROPERTIES POSITION_INDEPENDENT_CODE ON)  # in the module

# The HTTP module (src/viewer/http_module.h): the server and libmicrohttpd, which brings gnutls,
# opened when `fieldray view` starts serving.
add_library(fieldray_http MODULE src/viewer/viewer_server.cpp src/viewer/http_module.cpp)
target_include_directories(fieldray_http PRIVATE include src src/viewer ${MICROHTTPD_INCLUDE_DIRS})
target_link_libraries(fieldray_http PRIVATE fieldray_viewer fieldray_core
                      ${MICROHTTPD_LINK_LIBRARIES})
fieldray_hidden_module(fieldray_http src/viewer/http_module.map)

add_executable(fieldray
  src/cli/main.cpp
  src/cli/cmd_view.cpp
  src/cli/cmd_render.cpp
  src/cli/cmd_color.cpp
  src/cli/cmd_convert.cpp
  src/cli/cmd_info.cpp
  src/cli/cmd_sweep.cpp
)
target_link_libraries(fieldray PRIVATE fieldray_viewer fieldray_core CLI11::CLI11)
target_compile_definitions(fieldray PRIVATE FIELDRAY_VERSION="${PROJECT_VERSION}")
set_target_properties(fieldray PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
fieldray_target_options(fieldray)
fieldray_needs_modules(fieldray)

# The Python module (docs/design.md §10): `fieldray._core` and the pure-Python package, built
# into build/python/fieldray, so `PYTHONPATH=build/python python3 -c "import fieldray"`.
# Debian's interpreter by default, whose numpy and pytest come from Debian packages.
option(FIELDRAY_PYTHON "Build the Python module" ON)
if(FIELDRAY_PYTHON)
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  set(PYBIND11_FINDPYTHON ON)
  find_package(Python 3 COMPONENTS Interpreter Development.Module REQUIRED)
  find_package(pybind11 2.6 CONFIG REQUIRED)
  # NO_EXTRAS: no link-time optimisation of the whole core (minutes on 2 cores).
  pybind11_add_module(fieldray_python MODULE NO_EXTRAS src/python/module.cpp src/python/rendered.cpp)
  set(FIELDRAY_PYTHON_PACKAGE ${CMAKE_BINARY_DIR}/python/fieldray)
  set_target_properties(fieldray_python PROPERTIES OUTPUT_NAME _core
                        LIBRARY_OUTPUT_DIRECTORY ${FIELDRAY_PYTHON_PACKAGE})
  target_link_libraries(fieldray_python PRIVATE fieldray_core)
  # Only PyInit__core is exported (src/python/module.map says why).
  target_link_options(fieldray_python PRIVATE
                      -Wl,--version-script=${PROJECT_SOURCE_DIR}/src/python/module.map)
  set_target_properties(fieldray_python PROPERTIES
                        LINK_DEPENDS ${PROJECT_SOURCE_DIR}/src/python/module.map)
  target_compile_definitions(fieldray_python PRIVATE FIELDRAY_VERSION="${PROJECT_VERSION}")
  target_include_directories(fieldray_python PRIVATE src)
  fieldray_target_options(fieldray_python)
  fieldray_needs_modules(fieldray_python)
  set(FIELDRAY_PYTHON_FILES __init__.py _core.pyi py.typed)
  # Copied whenever they change (a POST_BUILD step would run only when the module relinks).
  set(copied)
  foreach(f ${FIELDRAY_PYTHON_FILES})
    add_custom_command(OUTPUT ${FIELDRAY_PYTHON_PACKAGE}/${f}
      COMMAND ${CMAKE_COMMAND} -E copy ${PROJECT_SOURCE_DIR}/src/python/fieldray/${f}
              ${FIELDRAY_PYTHON_PACKAGE}/${f}
      DEPENDS ${PROJECT_SOURCE_DIR}/src/python/fieldray/${f})
    list(APPEND copied ${FIELDRAY_PYTHON_PACKAGE}/${f})
  endforeach()
  add_custom_target(fieldray_python_package ALL DEPENDS ${copied})
  add_dependencies(fieldray_python fieldray_python_package)
  # Into the interpreter's own search path under the prefix (Debian: PREFIX/lib/python3.X/
  # dist-packages, which /usr/bin/python3 reads for PREFIX=/usr/local).
  execute_process(COMMAND ${Python_EXECUTABLE} -c
    "import sys; print('dist-packages' if any(p.endswith('dist-packages') for p in sys.path) else 'site-packages')"
    OUTPUT_VARIABLE FIELDRAY_PYTHON_SITE OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(FIELDRAY_PYTHON_DIR
      "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/${FIELDRAY_PYTHON_SITE}"
      CACHE STRING "Where `cmake --install` puts the fieldray package, relative to the prefix")
endif()

# fieldray-mpi (docs/design.md §12): one frame split across MPI ranks (Debian's Open MPI).
# A separate executable: the ordinary binary never starts MPI.
set(MPI_CXX_SKIP_MPICXX ON)  # the C API from C++; not the deprecated C++ bindings
find_package(MPI COMPONENTS CXX)
if(MPI_CXX_FOUND)
  add_executable(fieldray-mpi src/mpi/main_mpi.cpp src/mpi/whole_field.cpp)
  target_link_libraries(fieldray-mpi PRIVATE fieldray_core MPI::MPI_CXX CLI11::CLI11)
  set_target_properties(fieldray-mpi PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
  fieldray_target_options(fieldray-mpi)
  fieldray_needs_modules(fieldray-mpi)
else()
  message(WARNING "fieldray-mpi not built: no MPI (cmake/bootstrap.sh installs Open MPI)")
endif()

option(FIELDRAY_TESTS "Build the tests" ON)
if(FIELDRAY_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# `cmake --install build [--prefix P]`: the binary, the bundled scenes and the docs.
include(GNUInstallDirs)
# The C++ package (README "C++"): libfieldray.so (the whole core, its private dependencies
# linked in), the public headers with the umbrella <fieldray/fieldray.h>, and a CMake config,
# so that find_package(fieldray CONFIG) gives the imported target fieldray::fieldray.
add_library(fieldray_shared SHARED src/session/version.cpp)
set_target_properties(fieldray_shared PROPERTIES OUTPUT_NAME fieldray EXPORT_NAME fieldray
                      VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_compile_definitions(fieldray_shared PRIVATE FIELDRAY_VERSION="${PROJECT_VERSION}")
target_link_libraries(fieldray_shared PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,fieldray_core>"
                      PUBLIC embree TBB::tbb nlohmann_json::nlohmann_json)
target_include_directories(fieldray_shared PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                                  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# The public headers use OpenVDB's header-only math: its definitions, not its library. Its
# Ray.h brings Maps.h, whose unused inline map functions name libopenvdb: a consumer drops
# them as fieldray's binaries do (--gc-sections), so it needs no libopenvdb either.
get_target_property(FIELDRAY_OPENVDB_DEFINITIONS OpenVDB::openvdb INTERFACE_COMPILE_DEFINITIONS)
target_compile_definitions(fieldray_shared INTERFACE ${FIELDRAY_OPENVDB_DEFINITIONS})
target_link_options(fieldray_shared INTERFACE -Wl,--gc-sections)
fieldray_target_options(fieldray_shared)
fieldray_needs_modules(fieldray_shared)
target_link_options(fieldray_shared PRIVATE
                    -Wl,--version-script=${PROJECT_SOURCE_DIR}/src/session/libfieldray.map)
set_target_properties(fieldray_shared PROPERTIES
                      LINK_DEPENDS ${PROJECT_SOURCE_DIR}/src/session/libfieldray.map)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/fieldrayConfig.cmake.in
  ${CMAKE_BINARY_DIR}/generated/fieldrayConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fieldray)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/generated/fieldrayConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(TARGETS fieldray_shared EXPORT fieldrayTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/fieldray DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT fieldrayTargets NAMESPACE fieldray:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fieldray)
install(FILES ${CMAKE_BINARY_DIR}/generated/fieldrayConfig.cmake
              ${CMAKE_BINARY_DIR}/generated/fieldrayConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fieldray)

install(TARGETS fieldray RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS fieldray_image fieldray_vdb fieldray_readers fieldray_http
        LIBRARY DESTINATION lib/fieldray)  # the loader's ../lib/fieldray
if(TARGET fieldray-mpi)
  install(TARGETS fieldray-mpi RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
if(FIELDRAY_PYTHON)
  install(TARGETS fieldray_python LIBRARY DESTINATION ${FIELDRAY_PYTHON_DIR}/fieldray)
  install(TARGETS fieldray_image fieldray_vdb fieldray_readers LIBRARY DESTINATION ${FIELDRAY_PYTHON_DIR}/fieldray)
  list(TRANSFORM FIELDRAY_PYTHON_FILES PREPEND src/python/fieldray/ OUTPUT_VARIABLE files)
  install(FILES ${files} DESTINATION ${FIELDRAY_PYTHON_DIR}/fieldray)
endif()
install(DIRECTORY scenes/ DESTINATION ${CMAKE_INSTALL_DATADIR}/fieldray/scenes)
install(FILES README.md docs/design.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY docs/images DESTINATION ${CMAKE_INSTALL_DOCDIR})

