# libFuzzer targets for the parsers that read users' files, in their own
# build (tools/fuzz.sh: clang-14, -DPENUMBRA_FUZZ=ON). Every library is then
# compiled with -fsanitize=fuzzer-no-link,address,undefined; the targets
# link libFuzzer's main.
function(penumbra_fuzz_target name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE penumbra::engine spdlog::spdlog -fsanitize=fuzzer)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE PENUMBRA_FUZZ_SEED_FILES="${CMAKE_CURRENT_SOURCE_DIR}/seed_files")
  penumbra_warnings(${name})
endfunction()

penumbra_fuzz_target(fuzz_scene)
penumbra_fuzz_target(fuzz_mesh)
penumbra_fuzz_target(fuzz_pfm)
