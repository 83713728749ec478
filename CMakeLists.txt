cmake_minimum_required(VERSION 3.25)
project(penumbra VERSION 0.2.0 LANGUAGES CXX)

# Options a user or CI sets; everything else follows from them.
option(PENUMBRA_WERROR "Treat compiler warnings as errors (CI turns this on)" OFF)
# ON: AddressSanitizer + UndefinedBehaviorSanitizer; thread: ThreadSanitizer
# (tools/NOTES.md, "Sanitizers").
set(PENUMBRA_SANITIZE OFF CACHE STRING "Build with sanitizers: OFF, ON (AddressSanitizer + UndefinedBehaviorSanitizer) or thread (ThreadSanitizer)")
set_property(CACHE PENUMBRA_SANITIZE PROPERTY STRINGS OFF ON thread)
option(PENUMBRA_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only; tools/fuzz.sh)" OFF)
# The public API (api/, Penumbra::penumbra) as a shared library that exports
# only its own symbols; OFF makes it a static library like the others.
option(PENUMBRA_SHARED "Build the public API library (Penumbra::penumbra) as a shared library" ON)
option(PENUMBRA_PYTHON "Build the Python module penumbra (python/) when pybind11 is found" ON)
option(PENUMBRA_BUILD_TESTS "Build the GoogleTest suites" ON)
option(PENUMBRA_BUILD_BENCHMARKS "Build the benchmarks in tools/" ON)
# Off: images are read and written as .pfm only (engine/image_codecs.h says why).
option(PENUMBRA_OPENIMAGEIO "Read and write EXR, HDR, PNG and JPEG through OpenImageIO" ON)
set(PENUMBRA_CUDA "AUTO" CACHE STRING "Build the CUDA back end: AUTO (when nvcc is found), ON or OFF")
set_property(CACHE PENUMBRA_CUDA PROPERTY STRINGS AUTO ON OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(cmake/PenumbraCuda.cmake)
include(cmake/PenumbraTarget.cmake)
include(GNUInstallDirs)

find_package(glm REQUIRED)
find_package(TBB REQUIRED)
find_package(embree 3 REQUIRED)
if(PENUMBRA_OPENIMAGEIO)
  find_package(OpenImageIO REQUIRED)
  # Debian's OpenImageIO config names /usr/include/opencv4 even when OpenCV's
  # headers are not installed; we use no OpenCV, so drop include paths that do
  # not exist rather than pull in OpenCV for nothing.
  get_target_property(_oiio_includes OpenImageIO::OpenImageIO INTERFACE_INCLUDE_DIRECTORIES)
  list(FILTER _oiio_includes EXCLUDE REGEX "opencv")
  set_target_properties(OpenImageIO::OpenImageIO PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_oiio_includes}")
endif()
find_package(PNG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(fmt REQUIRED)
find_package(assimp REQUIRED)

add_subdirectory(engine)
add_subdirectory(csg)
add_subdirectory(shading)
add_subdirectory(raytrace)
add_subdirectory(radiosity)
add_subdirectory(cuda)
add_subdirectory(api)
if(PENUMBRA_PYTHON)
  add_subdirectory(python)
endif()
# Built only for the tests and tools that link it.
add_subdirectory(validation EXCLUDE_FROM_ALL)
add_subdirectory(tools)

if(PENUMBRA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PENUMBRA_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

include(cmake/PenumbraPackage.cmake)
