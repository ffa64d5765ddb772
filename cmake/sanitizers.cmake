# mesopart_sanitizers(target): address + undefined-behaviour sanitizers when MESOPART_SANITIZE is on.
# Every target that links the library must call it too: an ASan-instrumented static library
# needs the ASan runtime in the final link. -fno-sanitize-recover makes any UBSan report fatal,
# so a test that triggers one fails instead of printing a line nobody reads.
# MESOPART_FUZZ (clang) adds libFuzzer's coverage instrumentation; the fuzz targets themselves
# link libFuzzer's main (tests/fuzz).
function(mesopart_sanitizers target)
  if(MESOPART_SANITIZE OR MESOPART_FUZZ)
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined
      -fno-sanitize-recover=all -fno-omit-frame-pointer)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
  if(MESOPART_FUZZ)
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link)
  endif()
endfunction()
