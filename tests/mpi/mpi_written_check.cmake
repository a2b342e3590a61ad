# ctest: mpi_render_check.cmake on a field this test writes itself (write_nonfinite.py: NaN,
# ±inf, a signed amplitude), so that it runs without ../shared. Arguments: those of
# mpi_render_check.cmake but SCENE and DATA, plus PYTHON, WRITER and CASE.
execute_process(COMMAND ${PYTHON} ${WRITER} ${OUT} ${CASE} RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "write_nonfinite.py failed: ${err}")
endif()
set(SCENE ${OUT}/${CASE}.json)
set(DATA ${OUT})
include(${CMAKE_CURRENT_LIST_DIR}/mpi_render_check.cmake)
