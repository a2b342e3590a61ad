# Warnings (and the floating-point flags) on for the project's own targets; FIELDRAY_SANITIZE=address,undefined adds sanitizers
# (every finding stops the process: -fno-sanitize-recover), and FIELDRAY_FUZZ=ON (clang only)
# adds libFuzzer's coverage instrumentation for the fuzz targets of tests/fuzz.
set(FIELDRAY_SANITIZE "" CACHE STRING "Comma-separated sanitizers, e.g. address,undefined")
option(FIELDRAY_FUZZ "Build the libFuzzer targets (clang; see README \"Fuzzing\")" OFF)
if(FIELDRAY_FUZZ AND NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "FIELDRAY_FUZZ needs clang: -DCMAKE_CXX_COMPILER=clang++")
endif()

function(fieldray_target_options target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  # No code reads errno after a math call; without this every std::sqrt in the samplers carries
  # a test and a branch to the library for errno, and loops of them do not vectorise.
  target_compile_options(${target} PRIVATE -fno-math-errno)
  # No fused multiply-add unless written: GCC in ISO mode never contracts, clang does within an
  # expression, and batched samplers (ChargesField::RaySampler::values) promise the bits of the
  # one-at-a-time path, which OpenVDB's operators cannot fuse.
  target_compile_options(${target} PRIVATE -ffp-contract=off)
  # OpenVDB's Ray.h brings Maps.h, whose inline map functions (unused, but emitted with their
  # vtables) call libopenvdb's math::simplify: dropped here, so only the VDB module needs it.
  target_link_options(${target} PRIVATE -Wl,--gc-sections)
  if(FIELDRAY_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=${FIELDRAY_SANITIZE}
                           -fno-sanitize-recover=all -fno-omit-frame-pointer)
    target_link_options(${target} PRIVATE -fsanitize=${FIELDRAY_SANITIZE})
    if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
      target_compile_options(${target} PRIVATE
        -fsanitize-ignorelist=${PROJECT_SOURCE_DIR}/cmake/sanitizer-ignorelist.txt)
    endif()
  endif()
  if(FIELDRAY_FUZZ)
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link)
  endif()
endfunction()
