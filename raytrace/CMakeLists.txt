penumbra_library(raytrace
  PUBLIC_DEPS penumbra::engine penumbra::csg penumbra::shading embree
  PRIVATE_DEPS TBB::tbb spdlog::spdlog fmt::fmt)
