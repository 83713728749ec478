# The Python module `penumbra` (python/bindings.cpp), built beside the
# package into python/ of the build tree (PYTHONPATH=BUILD/python imports it)
# and installed into the prefix's site-packages. Debian's interpreter is the
# one its numpy and pytest are for, so it is preferred over any on the PATH.
if(EXISTS /usr/bin/python3 AND NOT Python3_EXECUTABLE)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the module is built for")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
if(Python3_FOUND)
  set(PYBIND11_FINDPYTHON ON)
  set(Python_EXECUTABLE ${Python3_EXECUTABLE})
  find_package(pybind11 CONFIG QUIET)
endif()
if(NOT pybind11_FOUND)
  message(STATUS "Penumbra: no pybind11 or Python development files; the Python module is not built")
  return()
endif()
# NO_EXTRAS: no link-time optimisation over the engine's libraries, which were not compiled for it.
pybind11_add_module(penumbra_python NO_EXTRAS bindings.cpp)
set_target_properties(penumbra_python PROPERTIES OUTPUT_NAME penumbra
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(penumbra_python PRIVATE Penumbra::penumbra)
set(PENUMBRA_PYTHON_DIR ${CMAKE_CURRENT_BINARY_DIR} PARENT_SCOPE)
set(PENUMBRA_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} PARENT_SCOPE)
# PREFIX/lib/python3.X/site-packages, as pip --prefix puts it (Debian's own scheme would add local/).
execute_process(COMMAND ${Python3_EXECUTABLE} -c
  "import sysconfig; print(sysconfig.get_path('platlib', 'posix_prefix', vars={'platbase': '', 'base': ''}).lstrip('/'))"
  OUTPUT_VARIABLE penumbra_site OUTPUT_STRIP_TRAILING_WHITESPACE)
# The installed module finds libpenumbra.so in the prefix's library folder.
file(RELATIVE_PATH penumbra_rpath /${penumbra_site} /${CMAKE_INSTALL_LIBDIR})
set_target_properties(penumbra_python PROPERTIES INSTALL_RPATH "$ORIGIN/${penumbra_rpath}")
install(TARGETS penumbra_python LIBRARY DESTINATION ${penumbra_site})
