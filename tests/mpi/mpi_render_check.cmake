# ctest: `mpirun -np NP fieldray-mpi render SCENE` equals `fieldray render SCENE` on every
# channel to 1e-6 relative (compare_images says whether bit-identical). Arguments: FIELDRAY,
# FIELDRAY_MPI, MPIEXEC, COMPARE, NP, SCENE, OUT (a folder of this test's own: entries may share
# a scene, and ctest -j runs them side by side), SETS (a ;-list of --set values), FRAMES (an
# animation's frame count, or none), ARGS (further arguments for both commands, e.g. the
# shorthands --size, --view, --zoom).
# Skips (ctest's SKIP_REGULAR_EXPRESSION "skipped: ") when a data file the scene names is
# absent: DATA is ../shared/data, which a clone of the repository alone does not have.
set(sets "")
foreach(s ${SETS})
  list(APPEND sets --set "${s}")
endforeach()
file(MAKE_DIRECTORY ${OUT})
get_filename_component(name ${SCENE} NAME_WE)
set(single ${OUT}/${name}-single.exr)
set(split ${OUT}/${name}-np${NP}.exr)
execute_process(COMMAND ${FIELDRAY} render ${SCENE} ${sets} ${ARGS} -q -o ${single}
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0 AND (err MATCHES "No such file|does not exist|cannot open|cannot read" OR
                       NOT EXISTS "${DATA}"))
  message("skipped: ${err}")
  return()
endif()
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "fieldray render failed (${rc}): ${err}")
endif()
execute_process(COMMAND ${MPIEXEC} --oversubscribe --allow-run-as-root -np ${NP}
                        ${FIELDRAY_MPI} render ${SCENE} ${sets} ${ARGS} -q -o ${split} --threads 1
                RESULT_VARIABLE rc ERROR_VARIABLE err TIMEOUT 600)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "fieldray-mpi failed (${rc}): ${err}")
endif()
# An animation (FRAMES > 0) writes NAME_0000.exr …: every frame must match, with the look (the
# framing box, the colour ranges) held over the animation as `fieldray render` holds it.
set(pairs "${single}|${split}")
if(FRAMES)
  set(pairs "")
  math(EXPR last "${FRAMES} - 1")
  foreach(k RANGE ${last})
    string(LENGTH "${k}" digits)
    math(EXPR zeros "4 - ${digits}")
    string(REPEAT "0" ${zeros} pad)
    list(APPEND pairs "${OUT}/${name}-single_${pad}${k}.exr|${OUT}/${name}-np${NP}_${pad}${k}.exr")
  endforeach()
endif()
foreach(pair ${pairs})
  string(REPLACE "|" ";" files "${pair}")
  list(GET files 0 a)
  list(GET files 1 b)
  execute_process(COMMAND ${COMPARE} ${a} ${b} 1e-6 RESULT_VARIABLE rc OUTPUT_VARIABLE out)
  message("${name}, ${NP} ranks, ${b}: ${out}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "the MPI render differs from the single-process render")
  endif()
endforeach()
