# libFuzzer targets (MESOPART_FUZZ, clang): the TOML config path, the extxyz reader and the
# checkpoint reader. scripts/fuzz builds them, makes their seed corpora from the examples and
# short runs, and runs them; docs/testing.md says how to run them longer.
foreach(reader config extxyz checkpoint)
  add_executable(fuzz_${reader} fuzz_${reader}.cpp)
  target_link_libraries(fuzz_${reader} PRIVATE mesopart)
  target_compile_definitions(fuzz_${reader} PRIVATE
    MESOPART_FUZZ_INPUTS="${CMAKE_CURRENT_SOURCE_DIR}/inputs")
  mesopart_warnings(fuzz_${reader})
  mesopart_sanitizers(fuzz_${reader})
  target_compile_options(fuzz_${reader} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${reader} PRIVATE -fsanitize=fuzzer)
  set_target_properties(fuzz_${reader} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
endforeach()
