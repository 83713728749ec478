penumbra_library(engine
  PUBLIC_DEPS glm::glm
  PRIVATE_DEPS nlohmann_json::nlohmann_json spdlog::spdlog fmt::fmt OpenImageIO::OpenImageIO assimp::assimp TBB::tbb)
target_compile_definitions(penumbra_engine PUBLIC PENUMBRA_VERSION="${PROJECT_VERSION}")
