penumbra_library(radiosity
  PUBLIC_DEPS penumbra::engine penumbra::raytrace penumbra::cuda
  PRIVATE_DEPS TBB::tbb spdlog::spdlog fmt::fmt)
