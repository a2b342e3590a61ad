find_package(GTest REQUIRED)
include(GoogleTest)
add_executable(fieldray_tests
  cli/test_cli.cpp
  cli/test_first_hour.cpp
  cli/test_first_picture.cpp
  cli/test_hostile.cpp
  color/test_auto_look.cpp
  color/test_color.cpp
  field/test_charges_field.cpp
  field/test_memory_field.cpp
  field/test_mesh.cpp
  io/test_convert.cpp
  io/test_exr_file.cpp
  io/test_formats.cpp
  io/test_ply.cpp
  io/test_sparse_vdb.cpp
  io/test_vdb_check.cpp
  io/test_vdb_grid_read.cpp
  io/test_vdb_spans.cpp
  io/test_vector_arrays.cpp
  # The VDB module's span walk, compiled in: its dilated leaf set is tested against OpenVDB's.
  ../src/io/vdb/vdb_active_spans.cpp
  model/test_integrator.cpp
  model/test_partial.cpp
  model/test_transfer.cpp
  scene/test_animation_look.cpp
  scene/test_scene_data.cpp
  scene/test_scene_parse.cpp
  trace/test_boundary.cpp
  trace/test_bounds.cpp
  trace/test_modes.cpp
  trace/test_render.cpp
  trace/test_slabs.cpp
  trace/test_attributes.cpp
  viewer/test_view_session.cpp
)
find_package(ZLIB REQUIRED)
target_include_directories(fieldray_tests PRIVATE support)
# OpenVDB, OpenImageIO and OpenEXR directly: the tests write VDB and EXR files of their own.
target_link_libraries(fieldray_tests PRIVATE fieldray_viewer fieldray_core OpenVDB::openvdb OpenImageIO::OpenImageIO OpenEXR::OpenEXR ZLIB::ZLIB GTest::gtest_main)
target_compile_definitions(fieldray_tests PRIVATE
  FIELDRAY_BINARY="$<TARGET_FILE:fieldray>"
  FIELDRAY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
fieldray_target_options(fieldray_tests)
add_dependencies(fieldray_tests fieldray)
gtest_discover_tests(fieldray_tests DISCOVERY_TIMEOUT 60)

# The benchmark (not a test): build/tests/fieldray_bench; see README "Performance".
add_executable(fieldray_bench bench/bench_render.cpp bench/bench_sparse.cpp)
target_link_libraries(fieldray_bench PRIVATE fieldray_core OpenVDB::openvdb OpenImageIO::OpenImageIO)
fieldray_needs_modules(fieldray_bench)
target_compile_definitions(fieldray_bench PRIVATE FIELDRAY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
fieldray_target_options(fieldray_bench)

# Under clang's AddressSanitizer the interpreter is not instrumented: the Python module's
# sanitizer runtime is preloaded into it (only into it: the CLI links its own), and the
# interpreter's lifetime allocations are not leaks of ours.
set(FIELDRAY_PYTHON_PRELOAD "")
if(FIELDRAY_PYTHON AND FIELDRAY_SANITIZE MATCHES "address" AND CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libclang_rt.asan-x86_64.so
                  OUTPUT_VARIABLE FIELDRAY_PYTHON_PRELOAD OUTPUT_STRIP_TRAILING_WHITESPACE)
endif()

# The install tree works on its own: install into the build folder, render an installed scene.
add_test(NAME Install.InstalledBinaryRendersAnInstalledScene
  COMMAND ${CMAKE_COMMAND} -DBUILD=${CMAKE_BINARY_DIR} -DPREFIX=${CMAKE_BINARY_DIR}/install-test
          "-DPYTHON=$<$<BOOL:${FIELDRAY_PYTHON}>:${Python_EXECUTABLE}>" "-DPYDIR=${FIELDRAY_PYTHON_DIR}"
          "-DPRELOAD=${FIELDRAY_PYTHON_PRELOAD}" -P ${CMAKE_CURRENT_SOURCE_DIR}/install_check.cmake)

# The C++ package: a program outside the tree builds and runs against a real install.
# (Under the sanitizers the consumer is built with the same compiler and runtime.)
set(consumer_args "-DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}")
if(FIELDRAY_SANITIZE)
  list(APPEND consumer_args "-DCMAKE_CXX_FLAGS=-fsanitize=${FIELDRAY_SANITIZE}"
       "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=${FIELDRAY_SANITIZE}")
endif()
string(REPLACE ";" "|" consumer_args "${consumer_args}")
add_test(NAME Install.ACppProgramBuildsAgainstTheInstalledPackage
  COMMAND ${CMAKE_COMMAND} -DBUILD=${CMAKE_BINARY_DIR} -DPREFIX=${CMAKE_BINARY_DIR}/install-package
          -DSOURCE=${PROJECT_SOURCE_DIR} "-DCONSUMER_ARGS=${consumer_args}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/package/package_check.cmake)
set_tests_properties(Install.ACppProgramBuildsAgainstTheInstalledPackage PROPERTIES TIMEOUT 300)

# The Python module, imported from the build tree by Debian's interpreter and pytest.
if(FIELDRAY_PYTHON)
  add_test(NAME Python.Module
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set(python_env "PYTHONPATH=${CMAKE_BINARY_DIR}/python;FIELDRAY_BINARY=$<TARGET_FILE:fieldray>;FIELDRAY_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  if(TARGET fieldray-mpi)
    string(APPEND python_env ";FIELDRAY_MPI=$<TARGET_FILE:fieldray-mpi>")
  endif()
  if(FIELDRAY_PYTHON_PRELOAD)
    string(APPEND python_env ";LD_PRELOAD=${FIELDRAY_PYTHON_PRELOAD};ASAN_OPTIONS=detect_leaks=0")
  endif()
  set_tests_properties(Python.Module PROPERTIES ENVIRONMENT "${python_env}" TIMEOUT 600)
endif()

# The viewer's server under attack (tests/viewer/hostile_viewer.py): raw requests from a
# second process, each attack with the refusal it must get.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME Viewer.HostileRequests
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/viewer/hostile_viewer.py
            $<TARGET_FILE:fieldray> ${PROJECT_SOURCE_DIR})
  set_tests_properties(Viewer.HostileRequests PROPERTIES TIMEOUT 300)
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

# fieldray-mpi under mpirun (2 and 3 ranks) against the single process, on real data with a
# clip plane, a bounding mesh and lights; and its errors (exit 2, one line, no hang).
if(TARGET fieldray-mpi)
  add_executable(compare_images mpi/compare_images.cpp)
  target_link_libraries(compare_images PRIVATE OpenImageIO::OpenImageIO)
  set(data ${PROJECT_SOURCE_DIR}/../shared/data)
  set(spot "{\"mesh\":\"${data}/meshes/spot.obj\",\"space\":\"fitted\",\"transform\":{\"scale\":0.6}}")
  set(MPI_SCENES
    "smoke|${PROJECT_SOURCE_DIR}/scenes/smoke.json|image.width=160|image.height=160|clip=[{\"point\":[5,0,0],\"normal\":[1,0,0.3]}]|bounds=[${spot}]"
    "headsq|${PROJECT_SOURCE_DIR}/scenes/headsq.json|image.width=160|image.height=160|clip=[{\"point\":[0,0,0],\"normal\":[0,0.2,1],\"space\":\"fitted\"}]|bounds=[${spot}]|lights=[{\"direction\":[0.4,0.6,0.7]}]"
    "seismic|${PROJECT_SOURCE_DIR}/scenes/seismic-f3.json|image.width=160|image.height=120|clip=[{\"point\":[0,0,0.1],\"normal\":[1,0.3,0],\"space\":\"fitted\"}]"
    "threshold|${PROJECT_SOURCE_DIR}/scenes/smoke-threshold.json|image.width=160|image.height=160|clip=[{\"point\":[5,0,0],\"normal\":[1,0,0.3]}]"
    "slices|${PROJECT_SOURCE_DIR}/scenes/seismic-f3-diverging.json|image.width=160|image.height=120"
    "bracket|${PROJECT_SOURCE_DIR}/scenes/fem-bracket.json|image.width=160|image.height=120|clip=[{\"point\":[0,0,0],\"normal\":[0.2,1,0.1],\"space\":\"fitted\"}]"
    "smoke-attributes|${PROJECT_SOURCE_DIR}/scenes/smoke.json|image.width=160|image.height=160|lights=[{\"direction\":[0.4,0.6,0.7]}]|field.attributes={\"a\":{\"grid\":\"density\"}}|color.hue=\"a.mean\""
    "seismic-attributes|${PROJECT_SOURCE_DIR}/scenes/seismic-f3-polarity.json|image.width=160|image.height=120"
    # An animation whose τ is keyed: the framing box and the automatic look's ranges are held
    # over the frames (resolved over the frames split across the ranks), as the CLI holds them.
    "animation|${PROJECT_SOURCE_DIR}/scenes/two-charges.json|image.width=96|image.height=72|camera={\"view\":\"auto\"}|color=\"auto\"|animation={\"frames\":3,\"keys\":{\"model.tau\":[[0,0.5],[2,4]]}}")
  # Under AddressSanitizer: Open MPI keeps its own allocations to the end, in plugins it has
  # unloaded by then (not symbolisable, not ours), so leak checking is off for fieldray-mpi.
  set(mpi_asan "")
  if(FIELDRAY_SANITIZE MATCHES "address")
    set(mpi_asan ";ASAN_OPTIONS=detect_leaks=0")
  endif()
  foreach(entry ${MPI_SCENES})
    string(REPLACE "|" ";" parts "${entry}")
    list(POP_FRONT parts name scene)
    foreach(np 2 3)
      add_test(NAME MPI.${name}.np${np}
        COMMAND ${CMAKE_COMMAND} -DFIELDRAY=$<TARGET_FILE:fieldray> -DFIELDRAY_MPI=$<TARGET_FILE:fieldray-mpi>
                -DMPIEXEC=${MPIEXEC_EXECUTABLE} -DCOMPARE=$<TARGET_FILE:compare_images> -DNP=${np}
                -DSCENE=${scene} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/mpi/${name}.np${np} "-DSETS=${parts}" -DDATA=${data}
                -DFRAMES=$<IF:$<STREQUAL:${name},animation>,3,0>
                -P ${CMAKE_CURRENT_SOURCE_DIR}/mpi/mpi_render_check.cmake)
      set_tests_properties(MPI.${name}.np${np} PROPERTIES TIMEOUT 600 SKIP_REGULAR_EXPRESSION "skipped: "
        ENVIRONMENT "OMPI_MCA_btl_vader_single_copy_mechanism=none;OMPI_MCA_rmaps_base_oversubscribe=1${mpi_asan}")
    endforeach()
  endforeach()
  # Fields written by the test: the ranks agree on the substitutes for NaN and ±inf and on
  # field.value auto (mpi/whole_field.h), where each slab alone would choose differently.
  if(Python3_Interpreter_FOUND)
    foreach(case inf nan-half minus-inf signed surface)
      foreach(np 2 3)
        add_test(NAME MPI.written-${case}.np${np}
          COMMAND ${CMAKE_COMMAND} -DFIELDRAY=$<TARGET_FILE:fieldray> -DFIELDRAY_MPI=$<TARGET_FILE:fieldray-mpi>
                  -DMPIEXEC=${MPIEXEC_EXECUTABLE} -DCOMPARE=$<TARGET_FILE:compare_images> -DNP=${np}
                  -DPYTHON=${Python3_EXECUTABLE} -DWRITER=${CMAKE_CURRENT_SOURCE_DIR}/mpi/write_nonfinite.py
                  -DCASE=${case} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/mpi/written-${case}.np${np}
                  -P ${CMAKE_CURRENT_SOURCE_DIR}/mpi/mpi_written_check.cmake)
        set_tests_properties(MPI.written-${case}.np${np} PROPERTIES TIMEOUT 300
          ENVIRONMENT "OMPI_MCA_btl_vader_single_copy_mechanism=none;OMPI_MCA_rmaps_base_oversubscribe=1${mpi_asan}")
      endforeach()
    endforeach()
  endif()
  # The command line's shorthands, taken by both doors from one table (cli/render_options.h).
  add_test(NAME MPI.shorthands.np2
    COMMAND ${CMAKE_COMMAND} -DFIELDRAY=$<TARGET_FILE:fieldray> -DFIELDRAY_MPI=$<TARGET_FILE:fieldray-mpi>
            -DMPIEXEC=${MPIEXEC_EXECUTABLE} -DCOMPARE=$<TARGET_FILE:compare_images> -DNP=2
            -DSCENE=${PROJECT_SOURCE_DIR}/scenes/two-charges.json -DOUT=${CMAKE_CURRENT_BINARY_DIR}/mpi/shorthands
            "-DARGS=--size;40x30;--view;iso;--zoom;1.5" -DDATA=${PROJECT_SOURCE_DIR}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/mpi/mpi_render_check.cmake)
  set_tests_properties(MPI.shorthands.np2 PROPERTIES TIMEOUT 300
    ENVIRONMENT "OMPI_MCA_btl_vader_single_copy_mechanism=none;OMPI_MCA_rmaps_base_oversubscribe=1${mpi_asan}")
  add_test(NAME MPI.ErrorsStopEveryRank
    COMMAND ${CMAKE_COMMAND} -DFIELDRAY_MPI=$<TARGET_FILE:fieldray-mpi> -DMPIEXEC=${MPIEXEC_EXECUTABLE}
            -DSCENE=${PROJECT_SOURCE_DIR}/scenes/two-charges.json -DOUT=${CMAKE_CURRENT_BINARY_DIR}/mpi
            -P ${CMAKE_CURRENT_SOURCE_DIR}/mpi/mpi_errors.cmake)
  set_tests_properties(MPI.ErrorsStopEveryRank PROPERTIES TIMEOUT 120
    ENVIRONMENT "OMPI_MCA_btl_vader_single_copy_mechanism=none${mpi_asan}")
endif()

if(FIELDRAY_FUZZ)
  add_subdirectory(fuzz)
endif()
