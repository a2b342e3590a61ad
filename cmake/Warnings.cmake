# Warnings on for the project's own targets; FIELDRAY_SANITIZE=address,undefined adds sanitizers.
set(FIELDRAY_SANITIZE "" CACHE STRING "Comma-separated sanitizers, e.g. address,undefined")

function(fieldray_target_options target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  if(FIELDRAY_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=${FIELDRAY_SANITIZE} -fno-omit-frame-pointer)
    target_link_options(${target} PRIVATE -fsanitize=${FIELDRAY_SANITIZE})
  endif()
endfunction()
