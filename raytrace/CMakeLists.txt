penumbra_library(raytrace
  PUBLIC_DEPS penumbra::engine penumbra::csg penumbra::shading
  PRIVATE_DEPS embree TBB::tbb spdlog::spdlog fmt::fmt)
