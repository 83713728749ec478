# Device code behind plain C++ headers: nothing outside this folder includes a
# CUDA header, so the rest of the engine builds the same with or without it.
# The BVH builder, its host traversal and the renderer's host backend are
# plain C++ and are built either way, so that CPU-only builds test them.
set(cuda_host_sources
  ${CMAKE_CURRENT_SOURCE_DIR}/bvh_build.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/jacobi_host.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/host_trace.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/wavefront_host.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/wavefront_scene.cpp)
# Built only with the back end; no_cuda.cpp stands in for their entry points without it.
set(cuda_device_sources
  ${CMAKE_CURRENT_SOURCE_DIR}/check.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/device.cu
  ${CMAKE_CURRENT_SOURCE_DIR}/jacobi.cu
  ${CMAKE_CURRENT_SOURCE_DIR}/nccl_loader.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/smoke.cu
  ${CMAKE_CURRENT_SOURCE_DIR}/traverse.cu
  ${CMAKE_CURRENT_SOURCE_DIR}/wavefront.cu)
# The plain C++ headers, installed: what other folders include.
set(cuda_headers
  ${CMAKE_CURRENT_SOURCE_DIR}/bvh_build.h
  ${CMAKE_CURRENT_SOURCE_DIR}/bvh_traverse.h
  ${CMAKE_CURRENT_SOURCE_DIR}/device.h
  ${CMAKE_CURRENT_SOURCE_DIR}/jacobi.h
  ${CMAKE_CURRENT_SOURCE_DIR}/smoke.h
  ${CMAKE_CURRENT_SOURCE_DIR}/traverse.h
  ${CMAKE_CURRENT_SOURCE_DIR}/wavefront.h
  ${CMAKE_CURRENT_SOURCE_DIR}/wavefront_driver.h
  ${CMAKE_CURRENT_SOURCE_DIR}/wavefront_run.h
  ${CMAKE_CURRENT_SOURCE_DIR}/wavefront_scene.h
  ${CMAKE_CURRENT_SOURCE_DIR}/wavefront_stages.h
  ${CMAKE_CURRENT_SOURCE_DIR}/wavefront_view.h)
# The headers that bring in the CUDA runtime, for the device sources only: not installed.
set(cuda_device_headers
  ${CMAKE_CURRENT_SOURCE_DIR}/check.h
  ${CMAKE_CURRENT_SOURCE_DIR}/device_buffer.h
  ${CMAKE_CURRENT_SOURCE_DIR}/nccl_loader.h
  ${CMAKE_CURRENT_SOURCE_DIR}/trace_batch.cuh
  ${CMAKE_CURRENT_SOURCE_DIR}/trace_kernels.cuh)
if(PENUMBRA_HAVE_CUDA)
  add_library(penumbra_cuda ${cuda_host_sources} ${cuda_device_sources} ${cuda_headers} ${cuda_device_headers})
  # The static runtime loads the driver at run time, so programs start (and
  # report 0 devices) on machines without a driver or a CUDA toolkit.
  target_link_libraries(penumbra_cuda PUBLIC penumbra::engine penumbra::shading PRIVATE CUDA::cudart_static spdlog::spdlog fmt::fmt ${CMAKE_DL_LIBS})
  # These kernels run the same PN_HOST_DEVICE code as the host (traversal,
  # wavefront stages) and are compared with it bit for bit; the host never
  # contracts a*b+c into one rounding, so neither may the kernels: with
  # contraction on, some hard rays hit another triangle than the same
  # traversal on the host (bench/gpu.md, the first run).
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/smoke.cu ${CMAKE_CURRENT_SOURCE_DIR}/traverse.cu
                              ${CMAKE_CURRENT_SOURCE_DIR}/wavefront.cu PROPERTIES COMPILE_OPTIONS "--fmad=false")
  target_compile_definitions(penumbra_cuda PUBLIC PENUMBRA_HAVE_CUDA=1)
  # GLM's defaulted constructors carry __host__ __device__, which nvcc reports (20012) and ignores.
  target_compile_options(penumbra_cuda PRIVATE $<$<COMPILE_LANGUAGE:CUDA>:--expt-relaxed-constexpr -diag-suppress=20012>)
else()
  add_library(penumbra_cuda ${CMAKE_CURRENT_SOURCE_DIR}/no_cuda.cpp ${cuda_host_sources} ${cuda_headers})
  target_link_libraries(penumbra_cuda PUBLIC penumbra::engine penumbra::shading)
endif()
add_library(penumbra::cuda ALIAS penumbra_cuda)
set_target_properties(penumbra_cuda PROPERTIES EXPORT_NAME cuda)
target_include_directories(penumbra_cuda PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/penumbra>)
penumbra_warnings(penumbra_cuda)
install(TARGETS penumbra_cuda EXPORT PenumbraTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
# Its headers under include/penumbra/cuda/, as every library's (radiosity/'s include them).
install(FILES ${cuda_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/penumbra/cuda)
