find_package(GTest REQUIRED)
include(GoogleTest)

# Every test of an ASan build reads the one leak suppression file
# (tests/sanitizers/lsan.supp; tools/NOTES.md, "Sanitizers", says what it
# suppresses and why). One variable only: gtest_discover_tests flattens a
# property's list.
string(TOUPPER "${PENUMBRA_SANITIZE}" penumbra_sanitize)
set(penumbra_sanitizer_env "")
if(PENUMBRA_SANITIZE AND NOT penumbra_sanitize STREQUAL "THREAD")
  set(penumbra_sanitizer_env ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/sanitizers/lsan.supp")
endif()
# Programs that were not built with ASan (the Python interpreter, and CMake,
# the compiler and the consumer programs of the package test) load our
# instrumented libraries only with its run time preloaded. Their own memory
# lives until they exit, so leaks are not checked in them: the C++ suites and
# the CLI check ours.
set(penumbra_preload_env "")
if(PENUMBRA_SANITIZE AND NOT penumbra_sanitize STREQUAL "THREAD")
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
    OUTPUT_VARIABLE asan_runtime OUTPUT_STRIP_TRAILING_WHITESPACE)
  file(REAL_PATH "${asan_runtime}" asan_runtime)
  set(penumbra_preload_env "LD_PRELOAD=${asan_runtime}" "ASAN_OPTIONS=detect_leaks=0")
endif()

# One test program per library folder; tests/<folder>/<unit>_test.cpp mirrors <folder>/<unit>.cpp.
function(penumbra_test_suite folder)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(${folder}_tests ${sources})
  target_link_libraries(${folder}_tests PRIVATE ${ARGN} GTest::gtest_main)
  target_include_directories(${folder}_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${folder}_tests PRIVATE
    PENUMBRA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    PENUMBRA_MODELS_DIR="${PROJECT_SOURCE_DIR}/scenes/models"
    PENUMBRA_CLI="$<TARGET_FILE:penumbra>")
  penumbra_warnings(${folder}_tests)
  gtest_discover_tests(${folder}_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${folder} ${penumbra_sanitizer_env})
endfunction()

# A build without OpenImageIO (PENUMBRA_OPENIMAGEIO=OFF, the GPU machine's) builds only the
# CUDA tests: the other suites write and read PNG and EXR files.
if(PENUMBRA_OPENIMAGEIO)
  # The engine loads OpenImageIO as a plugin; tests that read files with it
  # as an independent reference link it themselves.
  penumbra_test_suite(engine penumbra::engine nlohmann_json::nlohmann_json OpenImageIO::OpenImageIO)
  penumbra_test_suite(csg penumbra::engine penumbra::csg)
  penumbra_test_suite(shading penumbra::shading)
  penumbra_test_suite(raytrace penumbra::engine penumbra::shading penumbra::raytrace embree OpenImageIO::OpenImageIO)
  penumbra_test_suite(radiosity penumbra::engine penumbra::raytrace penumbra::radiosity)
  penumbra_test_suite(cli penumbra::engine nlohmann_json::nlohmann_json OpenImageIO::OpenImageIO)
endif()
penumbra_test_suite(cuda penumbra::engine penumbra::raytrace penumbra::cuda penumbra::radiosity penumbra::validation)
# The public API as a program linking Penumbra::penumbra sees it.
penumbra_test_suite(api Penumbra::penumbra)
if(TARGET cli_tests)
  add_dependencies(cli_tests penumbra)
endif()

# The layers (engine <- csg, shading <- raytrace, cuda <- radiosity <- validation <- tools):
# no folder includes a header of a target it does not link, and each links
# what it includes. The graph is written once, in tools/check_layers.sh.
add_test(NAME layers COMMAND ${PROJECT_SOURCE_DIR}/tools/check_layers.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(layers PROPERTIES LABELS layers)

# The installed package as a consumer sees it (tests/package/run.sh); it
# installs what the build made, so it needs no build of its own beyond the
# small consumer project.
add_test(NAME package COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/package/run.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(package PROPERTIES LABELS package TIMEOUT 600)
if(penumbra_preload_env)
  set_tests_properties(package PROPERTIES ENVIRONMENT "${penumbra_preload_env}")
endif()

# The Python module against the CLI (tests/python/, pytest with the
# interpreter the module was built for).
if(TARGET penumbra_python)
  add_test(NAME python COMMAND ${PENUMBRA_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set(python_env "PYTHONPATH=${PENUMBRA_PYTHON_DIR}" "PENUMBRA_CLI=$<TARGET_FILE:penumbra>"
    "PENUMBRA_SOURCE_DIR=${PROJECT_SOURCE_DIR}" ${penumbra_preload_env})
  set_tests_properties(python PROPERTIES LABELS python TIMEOUT 600 ENVIRONMENT "${python_env}")
endif()
