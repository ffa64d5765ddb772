# mesopart_warnings(target): strict warnings, as errors, on our own code only.
# GCC 12 at -O3 emits known false positives from inlined standard-library code
# (-Wstringop-overflow, -Wrestrict, -Warray-bounds, -Wmaybe-uninitialized in std::vector
# and std::string copies); those stay visible as warnings but do not fail the build.
# Clang (used only for the libFuzzer targets, MESOPART_FUZZ) knows neither those flags nor
# -Wshadow=local, so it gets the portable set.
function(mesopart_warnings target)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    target_compile_options(${target} PRIVATE -Wall -Wextra -Werror)
  else()
    target_compile_options(${target} PRIVATE -Wall -Wextra -Werror -Wshadow=local
      -Wno-error=maybe-uninitialized -Wno-error=stringop-overflow -Wno-error=restrict
      -Wno-error=array-bounds)
  endif()
  if(NOT MESOPART_OPENMP)
    # Without OpenMP the `#pragma omp` lines are simply ignored; that is intended.
    target_compile_options(${target} PRIVATE -Wno-unknown-pragmas)
  endif()
endfunction()
