# Drivers of the validation studies (validation/<case>/run.sh) that need the C++ API rather
# than the CLI. Built in the normal build, into build/bin next to mesopart.
add_executable(chung_ooi_sweep chung_ooi/chung_ooi_sweep.cpp)
# The impact runner and its references are shared with tests/validation/test_chung_ooi.cpp.
target_include_directories(chung_ooi_sweep PRIVATE ${PROJECT_SOURCE_DIR}/tests/validation)
target_link_libraries(chung_ooi_sweep PRIVATE mesopart)
set_target_properties(chung_ooi_sweep PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
mesopart_warnings(chung_ooi_sweep)
mesopart_sanitizers(chung_ooi_sweep)
