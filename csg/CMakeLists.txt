penumbra_library(csg
  PUBLIC_DEPS penumbra::engine
  PRIVATE_DEPS TBB::tbb spdlog::spdlog fmt::fmt)
