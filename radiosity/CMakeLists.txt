penumbra_library(radiosity
  PUBLIC_DEPS penumbra::engine penumbra::raytrace
  PRIVATE_DEPS TBB::tbb spdlog::spdlog fmt::fmt)
