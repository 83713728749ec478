penumbra_library(engine
  PUBLIC_DEPS glm::glm
  PRIVATE_DEPS nlohmann_json::nlohmann_json spdlog::spdlog fmt::fmt assimp::assimp TBB::tbb)
target_compile_definitions(penumbra_engine PUBLIC PENUMBRA_VERSION="${PROJECT_VERSION}")
if(PENUMBRA_OPENIMAGEIO)
  target_link_libraries(penumbra_engine PRIVATE OpenImageIO::OpenImageIO)
  target_compile_definitions(penumbra_engine PUBLIC PENUMBRA_HAS_OPENIMAGEIO=1)
else()
  target_compile_definitions(penumbra_engine PUBLIC PENUMBRA_HAS_OPENIMAGEIO=0)
endif()
