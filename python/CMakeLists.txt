# The `mesopart` Python package: the extension module _mesopart (pybind11, the library's own
# classes) and the pure-Python part beside it, assembled in <build>/python/mesopart so that
#   PYTHONPATH=<build>/python /usr/bin/python3 -c "import mesopart"
# works from the build tree (docs/python.md).
find_package(pybind11 CONFIG REQUIRED)
pybind11_add_module(_mesopart MODULE
  src/module.cpp src/bind_simulation.cpp src/bind_event_driven.cpp src/bind_analysis.cpp)
target_link_libraries(_mesopart PRIVATE mesopart_pic)
mesopart_warnings(_mesopart)
set(package_dir ${CMAKE_BINARY_DIR}/python/mesopart)
set_target_properties(_mesopart PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${package_dir})
file(GLOB package_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mesopart/*.py)
set(copied)
foreach(source ${package_sources})
  get_filename_component(name ${source} NAME)
  add_custom_command(OUTPUT ${package_dir}/${name}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${source} ${package_dir}/${name}
    DEPENDS ${source} VERBATIM)
  list(APPEND copied ${package_dir}/${name})
endforeach()
add_custom_target(mesopart_python ALL DEPENDS ${copied} _mesopart)
