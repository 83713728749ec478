# What checks the GPU back end against the host and against exact arithmetic:
# generated scenes and rays, hit comparison with a double-precision arbiter,
# the double Jacobi reference and form-factor agreement. Tests and
# tools/gpu_bench link it; no shipped library does, and it is not installed.
# Static, so that the programs that link it need nothing of it at run time.
set(validation_sources
  ${CMAKE_CURRENT_SOURCE_DIR}/exact_reference.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/form_factor_agreement.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/hit_compare.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/jacobi_reference.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/ray_sets.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/test_scenes.cpp)
set(validation_headers
  ${CMAKE_CURRENT_SOURCE_DIR}/exact_reference.h
  ${CMAKE_CURRENT_SOURCE_DIR}/form_factor_agreement.h
  ${CMAKE_CURRENT_SOURCE_DIR}/hit_compare.h
  ${CMAKE_CURRENT_SOURCE_DIR}/jacobi_reference.h
  ${CMAKE_CURRENT_SOURCE_DIR}/ray_sets.h
  ${CMAKE_CURRENT_SOURCE_DIR}/test_scenes.h)
add_library(penumbra_validation STATIC ${validation_sources} ${validation_headers})
add_library(penumbra::validation ALIAS penumbra_validation)
target_include_directories(penumbra_validation PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(penumbra_validation PUBLIC penumbra::engine penumbra::cuda penumbra::radiosity)
penumbra_warnings(penumbra_validation)
