# mesopart_warnings(target): strict warnings, as errors, on our own code only.
function(mesopart_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Werror -Wshadow=local -Wno-error=maybe-uninitialized)
endfunction()
