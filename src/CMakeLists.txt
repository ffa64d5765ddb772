# The engine library. Sources are globbed per layer so that adding a file needs no edit here.
file(GLOB_RECURSE MESOPART_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mesopart/*.cpp)
# mesopart_library(target): the library's settings, for the static library the command line and
# the tests link, and for its position-independent twin the Python extension links.
function(mesopart_library target)
  target_include_directories(${target} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${RANDOM123_INCLUDE_DIR})
  target_link_libraries(${target} PUBLIC fmt::fmt tomlplusplus::tomlplusplus)
  # Eigen (header-only) is used inside .cpp files only: the sparse solve of fibres/fibre_conductance.
  target_link_libraries(${target} PRIVATE Eigen3::Eigen)
  # The HDF5 C library is called from io/h5md_file.cpp only; its header keeps hdf5.h out.
  target_link_libraries(${target} PRIVATE HDF5::HDF5)
  if(MESOPART_OPENMP)
    target_link_libraries(${target} PUBLIC OpenMP::OpenMP_CXX)
    target_compile_definitions(${target} PUBLIC MESOPART_HAVE_OPENMP=1)
  endif()
  if(MESOPART_NATIVE)
    target_compile_options(${target} PUBLIC -march=native)
  endif()
  target_compile_definitions(${target} PUBLIC MESOPART_VERSION="${PROJECT_VERSION}")
  mesopart_warnings(${target})
  mesopart_sanitizers(${target})
endfunction()

add_library(mesopart STATIC ${MESOPART_SOURCES})
mesopart_library(mesopart)
if(MESOPART_PYTHON)
  # The Python extension is a shared object, so the library it links must be
  # position-independent; the command line keeps its own copy without -fPIC, whose code is
  # what the benchmarks measure. -fno-semantic-interposition keeps the PIC copy's own calls
  # direct and inlinable.
  add_library(mesopart_pic STATIC ${MESOPART_SOURCES})
  mesopart_library(mesopart_pic)
  set_target_properties(mesopart_pic PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_compile_options(mesopart_pic PRIVATE -fno-semantic-interposition)
endif()
# Clang (the sanitizer and fuzz build) ignores "#pragma GCC target": the AVX2 kernel gets the
# flag for its whole file instead. Only that build uses clang, on machines that have AVX2.
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  set_source_files_properties(mesopart/interactions/granular/contact_batch_avx2.cpp
    PROPERTIES COMPILE_OPTIONS "-mavx2;-Wno-unknown-pragmas")
endif()
