# mesopart_sanitizers(target): address + undefined-behaviour sanitizers when MESOPART_SANITIZE is on.
function(mesopart_sanitizers target)
  if(MESOPART_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
endfunction()
