penumbra_library(engine
  PUBLIC_DEPS glm::glm nlohmann_json::nlohmann_json
  PRIVATE_DEPS spdlog::spdlog fmt::fmt assimp::assimp TBB::tbb PNG::PNG ${CMAKE_DL_LIBS})
target_compile_definitions(penumbra_engine PUBLIC PENUMBRA_VERSION="${PROJECT_VERSION}")

# OpenImageIO lives in a plugin that the engine loads on first use
# (engine/oiio_plugin.h says why); the engine itself does not link it.
if(PENUMBRA_OPENIMAGEIO)
  add_library(penumbra_oiio MODULE ${CMAKE_CURRENT_SOURCE_DIR}/oiio/plugin.cpp)
  target_include_directories(penumbra_oiio PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(penumbra_oiio PRIVATE glm::glm OpenImageIO::OpenImageIO fmt::fmt)
  target_compile_definitions(penumbra_oiio PRIVATE PENUMBRA_VERSION="${PROJECT_VERSION}")
  # Where an install puts it, relative to the build tree as to the prefix
  # (oiio_plugin_loader.cpp finds it from the binary that loads it).
  set_target_properties(penumbra_oiio PROPERTIES CXX_VISIBILITY_PRESET hidden
    LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}/penumbra)
  penumbra_warnings(penumbra_oiio)
  add_dependencies(penumbra_engine penumbra_oiio)
  target_compile_definitions(penumbra_engine PUBLIC PENUMBRA_HAS_OPENIMAGEIO=1)
  target_compile_definitions(penumbra_engine PRIVATE
    PENUMBRA_OIIO_PLUGIN_LIBDIR="${CMAKE_INSTALL_LIBDIR}"
    PENUMBRA_OIIO_PLUGIN_NAME="$<TARGET_FILE_NAME:penumbra_oiio>")
  install(TARGETS penumbra_oiio LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/penumbra)
else()
  target_compile_definitions(penumbra_engine PUBLIC PENUMBRA_HAS_OPENIMAGEIO=0)
endif()
