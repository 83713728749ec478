file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/penumbra/*.cpp)
add_executable(penumbra ${cli_sources})
target_link_libraries(penumbra PRIVATE penumbra::engine penumbra::raytrace penumbra::cuda penumbra::radiosity CLI11::CLI11 fmt::fmt)
penumbra_warnings(penumbra)
install(TARGETS penumbra RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

if(PENUMBRA_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
  foreach(src ${bench_sources})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE penumbra::engine penumbra::csg penumbra::raytrace embree TBB::tbb benchmark::benchmark)
    penumbra_warnings(${name})
  endforeach()
endif()

# The GPU validation and benchmark program (tools/gpu_validate.sh runs it on
# the device machine); built only with the CUDA back end.
if(PENUMBRA_HAVE_CUDA)
  add_executable(gpu_validate ${CMAKE_CURRENT_SOURCE_DIR}/gpu_bench/gpu_validate.cpp
                              ${CMAKE_CURRENT_SOURCE_DIR}/gpu_bench/radiosity_bench.cpp
                              ${CMAKE_CURRENT_SOURCE_DIR}/gpu_bench/device_baselines.cu)
  target_link_libraries(gpu_validate PRIVATE penumbra::engine penumbra::raytrace penumbra::cuda penumbra::radiosity penumbra::validation TBB::tbb CUDA::cudart_static)
  if(TARGET CUDA::cublas)
    target_link_libraries(gpu_validate PRIVATE CUDA::cublas)
    target_compile_definitions(gpu_validate PRIVATE PENUMBRA_HAVE_CUBLAS=1)
  endif()
  target_compile_definitions(gpu_validate PRIVATE PENUMBRA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # The GPU renderer against the CPU's on the shipped scenes (cuda/wavefront.h).
  add_executable(wavefront_bench ${CMAKE_CURRENT_SOURCE_DIR}/gpu_bench/wavefront_bench.cpp)
  target_link_libraries(wavefront_bench PRIVATE penumbra::engine penumbra::raytrace penumbra::cuda)
  target_compile_definitions(wavefront_bench PRIVATE PENUMBRA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  penumbra_warnings(wavefront_bench)
  target_compile_options(gpu_validate PRIVATE $<$<COMPILE_LANGUAGE:CUDA>:--expt-relaxed-constexpr -diag-suppress=20012>)
  penumbra_warnings(gpu_validate)
endif()
