# Installs BUILD into PREFIX, then renders the installed Figure 6 scene with the installed
# binary and checks the image exists; with PYTHON and PYDIR (the package's folder under the
# prefix), imports the installed module and renders with it (run by ctest; see
# tests/CMakeLists.txt).
file(REMOVE_RECURSE ${PREFIX})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD} --prefix ${PREFIX}
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install failed: ${rc}")
endif()
foreach(f bin/fieldray lib/fieldray/libfieldray_image.so lib/fieldray/libfieldray_vdb.so lib/fieldray/libfieldray_readers.so lib/fieldray/libfieldray_http.so share/fieldray/scenes/two-charges.json share/doc/fieldray/README.md
          share/doc/fieldray/design.md)
  if(NOT EXISTS ${PREFIX}/${f})
    message(FATAL_ERROR "not installed: ${f}")
  endif()
endforeach()
execute_process(COMMAND ${PREFIX}/bin/fieldray render ${PREFIX}/share/fieldray/scenes/two-charges.json
                        -q --set image.width=32 --set image.height=32 -o ${PREFIX}/two-charges.png
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0 OR NOT EXISTS ${PREFIX}/two-charges.png)
  message(FATAL_ERROR "the installed binary did not render the installed scene: ${rc}")
endif()
# The VDB module from the install tree (not the build tree's): convert a raw field the test
# writes, then read the VDB back.
file(WRITE ${PREFIX}/cube.json "{\"field\": {\"type\": \"raw\", \"file\": \"cube.raw\", \"dims\": [2, 2, 2], \"dtype\": \"uint8\"}}")
file(WRITE ${PREFIX}/cube.raw "abcdefgh")
execute_process(COMMAND ${PREFIX}/bin/fieldray convert ${PREFIX}/cube.json ${PREFIX}/cube.vdb
                RESULT_VARIABLE rc OUTPUT_QUIET)
execute_process(COMMAND ${PREFIX}/bin/fieldray info ${PREFIX}/cube.vdb RESULT_VARIABLE rc2 OUTPUT_VARIABLE info)
if(NOT rc EQUAL 0 OR NOT rc2 EQUAL 0 OR NOT info MATCHES "active voxels 8")
  message(FATAL_ERROR "the installed binary did not convert and read a VDB: ${rc} ${rc2} ${info}")
endif()
if(PYTHON)
  foreach(f __init__.py _core.pyi py.typed libfieldray_image.so libfieldray_vdb.so libfieldray_readers.so)
    if(NOT EXISTS ${PREFIX}/${PYDIR}/fieldray/${f})
      message(FATAL_ERROR "not installed: ${PYDIR}/fieldray/${f}")
    endif()
  endforeach()
  set(preload "")
  if(PRELOAD)  # the sanitizer build (tests/CMakeLists.txt)
    set(preload LD_PRELOAD=${PRELOAD} ASAN_OPTIONS=detect_leaks=0)
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${PREFIX}/${PYDIR} ${preload} ${PYTHON} -c
    "import fieldray; p = fieldray.Scene('${PREFIX}/share/fieldray/scenes/two-charges.json').render(image={'width': 16, 'height': 16}); assert fieldray.__file__.startswith('${PREFIX}') and p.A.max() > 0"
    RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "the installed Python module did not render: ${rc}")
  endif()
endif()
file(REMOVE_RECURSE ${PREFIX})
