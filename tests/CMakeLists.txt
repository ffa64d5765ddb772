find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per layer folder of tests/unit (and one for tests/validation), so a new
# test file needs no edit here.
file(GLOB MESOPART_UNIT_LAYERS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/unit/*)
foreach(layer_dir ${MESOPART_UNIT_LAYERS})
  if(IS_DIRECTORY ${layer_dir})
    get_filename_component(layer ${layer_dir} NAME)
    file(GLOB layer_sources CONFIGURE_DEPENDS ${layer_dir}/*.cpp)
    if(layer_sources)
      add_executable(unit_${layer} ${layer_sources})
      target_link_libraries(unit_${layer} PRIVATE mesopart GTest::gtest_main)
      target_compile_definitions(unit_${layer} PRIVATE
        MESOPART_SOURCE_DIR="${PROJECT_SOURCE_DIR}" MESOPART_BINARY_DIR="${PROJECT_BINARY_DIR}")
      mesopart_warnings(unit_${layer})
      mesopart_sanitizers(unit_${layer})
      gtest_discover_tests(unit_${layer} PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
    endif()
  endif()
endforeach()
# tests/unit/io/test_h5md_file.cpp reads what io/h5md_file writes with the HDF5 C API itself.
target_link_libraries(unit_io PRIVATE HDF5::HDF5)

file(GLOB MESOPART_VALIDATION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/validation/*.cpp)
if(MESOPART_VALIDATION_SOURCES)
  add_executable(validation_tests ${MESOPART_VALIDATION_SOURCES})
  target_link_libraries(validation_tests PRIVATE mesopart GTest::gtest_main)
  target_compile_definitions(validation_tests PRIVATE
    MESOPART_SOURCE_DIR="${PROJECT_SOURCE_DIR}" MESOPART_BINARY_DIR="${PROJECT_BINARY_DIR}")
  mesopart_warnings(validation_tests)
  mesopart_sanitizers(validation_tests)
  gtest_discover_tests(validation_tests PROPERTIES LABELS validation DISCOVERY_TIMEOUT 60)
endif()

file(GLOB MESOPART_REGRESSION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/regression/*.cpp)
if(MESOPART_REGRESSION_SOURCES)
  add_executable(regression_tests ${MESOPART_REGRESSION_SOURCES})
  target_link_libraries(regression_tests PRIVATE mesopart GTest::gtest_main)
  target_compile_definitions(regression_tests PRIVATE
    MESOPART_SOURCE_DIR="${PROJECT_SOURCE_DIR}" MESOPART_BINARY_DIR="${PROJECT_BINARY_DIR}")
  mesopart_warnings(regression_tests)
  mesopart_sanitizers(regression_tests)
  gtest_discover_tests(regression_tests PROPERTIES LABELS regression DISCOVERY_TIMEOUT 60)
endif()

# Command-line tests (examples, CLI errors, resume) are shell scripts run against the binary.
file(GLOB MESOPART_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh)
foreach(script ${MESOPART_CLI_TESTS})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME cli.${name} COMMAND bash ${script} $<TARGET_FILE:mesopart_cli> ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli.${name} PROPERTIES LABELS cli)
endforeach()

# The Python package's tests (pytest, Debian's python3-pytest), one ctest per file, run against
# the package assembled in the build tree.
if(MESOPART_PYTHON)
  file(GLOB MESOPART_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
  foreach(file ${MESOPART_PYTHON_TESTS})
    get_filename_component(name ${file} NAME_WE)
    add_test(NAME python.${name}
      COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${file})
    set_tests_properties(python.${name} PROPERTIES LABELS python
      ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;MESOPART_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  endforeach()
endif()
