# Device code behind plain C++ headers: nothing outside this folder includes a
# CUDA header, so the rest of the engine builds the same with or without it.
if(PENUMBRA_HAVE_CUDA)
  file(GLOB cuda_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cu ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  file(GLOB cuda_headers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
  add_library(penumbra_cuda ${cuda_sources} ${cuda_headers})
  target_link_libraries(penumbra_cuda PUBLIC penumbra::engine PRIVATE CUDA::cudart)
  target_compile_definitions(penumbra_cuda PUBLIC PENUMBRA_HAVE_CUDA=1)
  # GLM's defaulted constructors carry __host__ __device__, which nvcc reports (20012) and ignores.
  target_compile_options(penumbra_cuda PRIVATE $<$<COMPILE_LANGUAGE:CUDA>:--expt-relaxed-constexpr -diag-suppress=20012>)
else()
  add_library(penumbra_cuda ${CMAKE_CURRENT_SOURCE_DIR}/no_cuda.cpp)
  target_link_libraries(penumbra_cuda PUBLIC penumbra::engine)
endif()
add_library(penumbra::cuda ALIAS penumbra_cuda)
set_target_properties(penumbra_cuda PROPERTIES EXPORT_NAME cuda)
target_include_directories(penumbra_cuda PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/penumbra>)
penumbra_warnings(penumbra_cuda)
install(TARGETS penumbra_cuda EXPORT penumbraTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
