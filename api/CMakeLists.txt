# The public API, exported as Penumbra::penumbra: one shared library (or a
# static one with PENUMBRA_SHARED=OFF) holding the engine's static libraries,
# of which only the PENUMBRA_API symbols are visible.
if(PENUMBRA_SHARED)
  add_library(penumbra_api SHARED)
  # The static libraries linked in stay private to the shared library.
  target_link_options(penumbra_api PRIVATE "LINKER:--exclude-libs,ALL")
  target_compile_definitions(penumbra_api PRIVATE PENUMBRA_API_BUILDING=1)
else()
  add_library(penumbra_api STATIC)
  target_compile_definitions(penumbra_api PUBLIC PENUMBRA_API_STATIC=1)
endif()
target_sources(penumbra_api PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/scene.cpp ${CMAKE_CURRENT_SOURCE_DIR}/scene_builder.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/render.cpp ${CMAKE_CURRENT_SOURCE_DIR}/radiosity.cpp)
add_library(Penumbra::penumbra ALIAS penumbra_api)
set_target_properties(penumbra_api PROPERTIES
  EXPORT_NAME penumbra OUTPUT_NAME penumbra
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
# Users include <penumbra/penumbra.h>, from the build tree as from an install.
set(api_include ${CMAKE_CURRENT_BINARY_DIR}/include)
configure_file(penumbra.h ${api_include}/penumbra/penumbra.h COPYONLY)
target_include_directories(penumbra_api
  PUBLIC $<BUILD_INTERFACE:${api_include}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_features(penumbra_api PUBLIC cxx_std_20)
target_link_libraries(penumbra_api PRIVATE penumbra::engine penumbra::raytrace penumbra::cuda penumbra::radiosity nlohmann_json::nlohmann_json)
penumbra_warnings(penumbra_api)
install(TARGETS penumbra_api EXPORT PenumbraTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES penumbra.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/penumbra)
