# ctest: the C++ package from a real install. Installs BUILD into PREFIX, then configures,
# builds and runs tests/package/consumer (the README's C++ program) against PREFIX alone
# (find_package(fieldray CONFIG) with CMAKE_PREFIX_PATH=PREFIX; no fieldray source or build
# folder on its paths), on a raw field the script writes: z = 1 is a face of the maximum, which
# every ray of the camera below crosses, so the largest peak density M is exactly 1.
file(REMOVE_RECURSE ${PREFIX} ${PREFIX}-consumer)
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD} --prefix ${PREFIX}
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install failed: ${rc}")
endif()
foreach(f include/fieldray/fieldray.h lib/libfieldray.so lib/cmake/fieldray/fieldrayConfig.cmake
          lib/cmake/fieldray/fieldrayConfigVersion.cmake lib/cmake/fieldray/fieldrayTargets.cmake)
  if(NOT EXISTS ${PREFIX}/${f})
    message(FATAL_ERROR "not installed: ${f}")
  endif()
endforeach()
string(REPLACE "|" ";" consumer_args "${CONSUMER_ARGS}")
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE}/tests/package/consumer -B ${PREFIX}-consumer
                        -DCMAKE_PREFIX_PATH=${PREFIX} -DCMAKE_BUILD_TYPE=Release ${consumer_args}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the consumer does not configure against the install: ${out}${err}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${PREFIX}-consumer
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the consumer does not build against the install: ${out}${err}")
endif()
file(WRITE ${PREFIX}-consumer/face.raw "aaaahhhh")  # uint8, x fastest: z = 0 is 97, z = 1 is 104
file(WRITE ${PREFIX}-consumer/scene.json [=[
{"field": {"type": "raw", "file": "face.raw", "dims": [2, 2, 2], "dtype": "uint8"},
 "camera": {"projection": "orthographic", "eye": [0, 0, 3], "target": [0, 0, 0], "up": [0, 1, 0],
            "height": 1.5}}
]=])
execute_process(COMMAND ${PREFIX}-consumer/consumer ${PREFIX}-consumer/scene.json
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT out MATCHES "^fieldray [0-9.]+: M max 1\n$")
  message(FATAL_ERROR "the consumer's run: ${rc}: ${out}${err}")
endif()
message("${out}")
