# libFuzzer targets, one per reader and one for the scene parser (README "Hostile input"). Built
# only with FIELDRAY_FUZZ=ON and clang (Debian's clang-14 with libclang-rt-14-dev), which also
# instruments fieldray_core for coverage (cmake/Warnings.cmake). Each target is a ctest entry
# that fuzzes for FIELDRAY_FUZZ_SECONDS from seeds made by make_corpus.py; any finding (a crash,
# an uncaught exception other than InputError, a sanitizer report, a 10 s hang, more than
# 2 GB) fails the test and leaves the input in build*/tests/fuzz/artifacts.
set(FIELDRAY_FUZZ_SECONDS 20 CACHE STRING "Seconds each fuzz target runs under ctest")
# Targets with a known open finding in a library fieldray cannot yet shield (README "Hostile
# input"): built and runnable, their ctest entry disabled until it is fixed.
set(FIELDRAY_FUZZ_KNOWN_OPEN "" CACHE STRING "Fuzz targets whose ctest entry is disabled")

# name|extension|harness: the field readers, then the bounding-mesh formats (assimp).
set(FUZZ_READERS
  "vdb|.vdb|field" "nrrd|.nrrd|field" "mha|.mha|field" "vtk_grid|.vtk|field"
  "vtk_mesh|.vtk|field" "vti|.vti|field" "vtu|.vtu|field" "msh|.msh|field" "sgy|.sgy|field"
  "obj|.obj|mesh" "ply|.ply|mesh" "stl|.stl|mesh")
set(FUZZ_TARGETS)
function(fieldray_fuzz_target name source)
  add_executable(fuzz_${name} ${source})
  target_link_libraries(fuzz_${name} PRIVATE fieldray_core)
  fieldray_target_options(fuzz_${name})
  fieldray_needs_modules(fuzz_${name})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  set(FUZZ_TARGETS ${FUZZ_TARGETS} ${name} PARENT_SCOPE)
endfunction()
foreach(entry ${FUZZ_READERS})
  string(REPLACE "|" ";" parts "${entry}")
  list(GET parts 0 name)
  list(GET parts 1 ext)
  list(GET parts 2 harness)
  fieldray_fuzz_target(${name} fuzz_${harness}.cpp)
  target_compile_definitions(fuzz_${name} PRIVATE FIELDRAY_FUZZ_EXTENSION="${ext}")
endforeach()
fieldray_fuzz_target(exr fuzz_exr.cpp)
fieldray_fuzz_target(scene fuzz_scene.cpp)
fieldray_fuzz_target(desc fuzz_desc.cpp)
fieldray_fuzz_target(viewer fuzz_viewer.cpp)
target_link_libraries(fuzz_viewer PRIVATE fieldray_viewer)

set(FUZZ_DIR ${CMAKE_CURRENT_BINARY_DIR})
find_program(FUZZ_PYTHON NAMES python3 REQUIRED)
add_test(NAME Fuzz.Corpus
  COMMAND ${FUZZ_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/make_corpus.py $<TARGET_FILE:fieldray>
          ${PROJECT_SOURCE_DIR}/../shared/data ${PROJECT_SOURCE_DIR}/scenes ${FUZZ_DIR}/seeds)
set_tests_properties(Fuzz.Corpus PROPERTIES FIXTURES_SETUP fuzz_seeds TIMEOUT 120)
foreach(name ${FUZZ_TARGETS})
  # The working corpus (first folder) grows across runs; the seeds stay as made.
  add_test(NAME Fuzz.${name}
    COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1
            LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/cmake/lsan-suppressions.txt
            $<TARGET_FILE:fuzz_${name}> -seed=1 -max_total_time=${FIELDRAY_FUZZ_SECONDS} -timeout=10
            -rss_limit_mb=2048 -max_len=400000 -print_final_stats=1
            -artifact_prefix=${FUZZ_DIR}/artifacts/${name}- ${FUZZ_DIR}/corpus/${name}
            ${FUZZ_DIR}/seeds/${name})
  set_tests_properties(Fuzz.${name} PROPERTIES FIXTURES_REQUIRED fuzz_seeds
    TIMEOUT 600 RUN_SERIAL ON)
  if(name IN_LIST FIELDRAY_FUZZ_KNOWN_OPEN)
    set_tests_properties(Fuzz.${name} PROPERTIES DISABLED ON)
  endif()
  file(MAKE_DIRECTORY ${FUZZ_DIR}/corpus/${name} ${FUZZ_DIR}/artifacts)
endforeach()
