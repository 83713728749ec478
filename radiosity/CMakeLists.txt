penumbra_library(radiosity
  PUBLIC_DEPS penumbra::engine penumbra::raytrace penumbra::cuda
  PRIVATE_DEPS penumbra::csg TBB::tbb spdlog::spdlog fmt::fmt)

# The gather kernels must round every product and sum as the scalar definition
# does (gather_kernels.h). The AVX-512 functions are compiled for a target with
# fused multiply-adds, into which GCC would otherwise contract a multiply and
# an add (as would any build for a CPU with FMA, e.g. aarch64).
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(gather_kernels.cpp gather_avx2.cpp gather_avx512.cpp
    PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
endif()
