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
