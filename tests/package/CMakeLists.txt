# A program outside the source tree that uses the installed package, as a
# user's would: tests/package/run.sh configures it against a fresh prefix.
cmake_minimum_required(VERSION 3.25)
project(penumbra_consumer LANGUAGES CXX)

find_package(Penumbra 0.2 CONFIG REQUIRED)

add_executable(package_check package_check.cpp)
target_link_libraries(package_check PRIVATE Penumbra::penumbra)
# docs/embedding.md shows these files as they are.
foreach(example render_file build_scene solve_radiosity)
  add_executable(${example} examples/${example}.cpp)
  target_link_libraries(${example} PRIVATE Penumbra::penumbra)
endforeach()
