# ctest: fieldray-mpi's failures end the whole job with status 2 and one error line from
# rank 0, never a hang: a bad scene value (every rank fails), an unwritable output (rank 0
# alone fails) and what it does not split (slices over the emitter).
file(MAKE_DIRECTORY ${OUT})
function(expect_failure what)
  execute_process(COMMAND ${MPIEXEC} --oversubscribe --allow-run-as-root -np 3 ${FIELDRAY_MPI}
                          render ${ARGN} RESULT_VARIABLE rc ERROR_VARIABLE err TIMEOUT 60)
  string(REGEX MATCHALL "fieldray: error: [^\n]*" lines "${err}")
  list(LENGTH lines count)
  if(rc EQUAL 0 OR rc MATCHES "timeout" OR NOT count EQUAL 1 OR NOT err MATCHES "${what}")
    message(FATAL_ERROR "expected one error line matching '${what}', status non-zero; got ${rc}: ${err}")
  endif()
  message("${rc}: ${lines}")
endfunction()
expect_failure("model.tau" ${SCENE} --set model.tau=-1 -o ${OUT}/x.exr)
expect_failure("output folder" ${SCENE} -o ${OUT}/no/such/folder/x.exr)
expect_failure("slices.emitter" ${SCENE} --set mode=\"slice\" --set "slices={\"planes\":[{\"axis\":\"z\",\"at\":0.5}],\"emitter\":true}" -o ${OUT}/x.exr)

# Ranks started with different command lines (an MPMD launch: contexts separated by ":"), or
# reading scene files that differ: every rank reaches the first agreement, none waits forever,
# and no composite of different views is written.
function(expect_mpmd_failure what)
  execute_process(COMMAND ${MPIEXEC} --oversubscribe --allow-run-as-root ${ARGN}
                  RESULT_VARIABLE rc ERROR_VARIABLE err TIMEOUT 60)
  string(REGEX MATCHALL "fieldray: error: [^\n]*" lines "${err}")
  list(LENGTH lines count)
  if(rc EQUAL 0 OR rc MATCHES "timeout" OR NOT count EQUAL 1 OR NOT err MATCHES "${what}")
    message(FATAL_ERROR "expected one error line matching '${what}', status non-zero; got ${rc}: ${err}")
  endif()
  if(EXISTS ${OUT}/mpmd.exr)
    message(FATAL_ERROR "an image was written from ranks that disagree")
  endif()
  message("${rc}: ${lines}")
endfunction()
set(ok -np 1 ${FIELDRAY_MPI} render ${SCENE} -q -o ${OUT}/mpmd.exr)
file(REMOVE ${OUT}/mpmd.exr)
expect_mpmd_failure("rank 1: .*--nope" ${ok} : -np 1 ${FIELDRAY_MPI} render ${SCENE} --nope -o ${OUT}/mpmd.exr)
expect_mpmd_failure("--help on some ranks" ${ok} : -np 1 ${FIELDRAY_MPI} --help)
expect_mpmd_failure("different scenes" ${ok} : -np 1 ${FIELDRAY_MPI} render ${SCENE} -q --set image.width=37 -o ${OUT}/mpmd.exr)
expect_mpmd_failure("different scenes" ${ok} : -np 1 ${FIELDRAY_MPI} render ${SCENE} -q --set mode=\"xray\" -o ${OUT}/mpmd.exr)
expect_mpmd_failure("different scenes|animation" ${ok} : -np 1 ${FIELDRAY_MPI} render ${SCENE} -q --set animation={\"frames\":2} -o ${OUT}/mpmd.exr)
# Rank 0's gather buffer beyond the memory budget: one line, on every rank's behalf.
execute_process(COMMAND ${CMAKE_COMMAND} -E env FIELDRAY_MEMORY_LIMIT=64M
                        ${MPIEXEC} --oversubscribe --allow-run-as-root -np 2 ${FIELDRAY_MPI} render ${SCENE}
                        -q --set image.width=8192 --set image.height=4096 -o ${OUT}/big.exr
                RESULT_VARIABLE rc ERROR_VARIABLE err TIMEOUT 60)
if(NOT rc EQUAL 2 OR NOT err MATCHES "gather buffer" OR err MATCHES "bad_alloc")
  message(FATAL_ERROR "expected the gather buffer refused with status 2; got ${rc}: ${err}")
endif()
message("${rc}: ${err}")
