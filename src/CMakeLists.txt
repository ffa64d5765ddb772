# The engine library. Sources are globbed per layer so that adding a file needs no edit here.
file(GLOB_RECURSE MESOPART_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mesopart/*.cpp)
add_library(mesopart STATIC ${MESOPART_SOURCES})
target_include_directories(mesopart PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${RANDOM123_INCLUDE_DIR})
target_link_libraries(mesopart PUBLIC fmt::fmt tomlplusplus::tomlplusplus)
# Eigen (header-only) is used inside .cpp files only: the sparse solve of fibres/fibre_conductance.
target_link_libraries(mesopart PRIVATE Eigen3::Eigen)
# The HDF5 C library is called from io/h5md_file.cpp only; its header keeps hdf5.h out.
target_link_libraries(mesopart PRIVATE HDF5::HDF5)
if(MESOPART_OPENMP)
  target_link_libraries(mesopart PUBLIC OpenMP::OpenMP_CXX)
  target_compile_definitions(mesopart PUBLIC MESOPART_HAVE_OPENMP=1)
endif()
if(MESOPART_NATIVE)
  target_compile_options(mesopart PUBLIC -march=native)
endif()
target_compile_definitions(mesopart PUBLIC MESOPART_VERSION="${PROJECT_VERSION}")
mesopart_warnings(mesopart)
mesopart_sanitizers(mesopart)
# Clang (the sanitizer and fuzz build) ignores "#pragma GCC target": the AVX2 kernel gets the
# flag for its whole file instead. Only that build uses clang, on machines that have AVX2.
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  set_source_files_properties(mesopart/interactions/granular/contact_batch_avx2.cpp
    PROPERTIES COMPILE_OPTIONS "-mavx2;-Wno-unknown-pragmas")
endif()
