# One function makes every library target the same way: sources globbed from
# its folder, headers included as "folder/name.h" from the repository root,
# the project's warning set, and an install rule that keeps that include form.
# HEADER_ONLY makes an INTERFACE library of a folder without .cpp files: its
# PUBLIC_DEPS become INTERFACE ones, and it has no PRIVATE_DEPS and no
# warnings of its own (its headers are compiled, with the warnings, by the
# targets that include them).
function(penumbra_library name)
  cmake_parse_arguments(ARG "HEADER_ONLY" "" "PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  file(GLOB headers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
  if(ARG_HEADER_ONLY)
    if(sources OR ARG_PRIVATE_DEPS)
      message(FATAL_ERROR "penumbra_library(${name} HEADER_ONLY): a header-only library has no .cpp files and no PRIVATE_DEPS")
    endif()
    add_library(penumbra_${name} INTERFACE ${headers})
    set(usage INTERFACE)
  else()
    add_library(penumbra_${name} ${sources} ${headers})
    set_target_properties(penumbra_${name} PROPERTIES OUTPUT_NAME penumbra_${name})
    set(usage PUBLIC)
  endif()
  add_library(penumbra::${name} ALIAS penumbra_${name})
  set_target_properties(penumbra_${name} PROPERTIES EXPORT_NAME ${name})
  target_include_directories(penumbra_${name} ${usage}
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/penumbra>)
  if(ARG_HEADER_ONLY)
    target_link_libraries(penumbra_${name} INTERFACE ${ARG_PUBLIC_DEPS})
  else()
    target_link_libraries(penumbra_${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
    penumbra_warnings(penumbra_${name})
  endif()
  install(TARGETS penumbra_${name} EXPORT PenumbraTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(FILES ${headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/penumbra/${name})
endfunction()

function(penumbra_warnings target)
  target_compile_options(${target} PRIVATE
    $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor>
    $<$<AND:$<COMPILE_LANGUAGE:CXX>,$<BOOL:${PENUMBRA_WERROR}>>:-Werror>
    $<$<AND:$<COMPILE_LANGUAGE:CUDA>,$<BOOL:${PENUMBRA_WERROR}>>:-Werror=all-warnings>)
endfunction()

# __FILE__ names a file as the repository does ("cuda/smoke.cu"): messages
# point a reader at the source, and the installed binaries carry no path of
# the machine that built them (tests/package/run.sh checks).
add_compile_options(
  "$<$<COMPILE_LANGUAGE:CXX>:-fmacro-prefix-map=${PROJECT_SOURCE_DIR}/=>"
  "$<$<COMPILE_LANGUAGE:CUDA>:-Xcompiler=-fmacro-prefix-map=${PROJECT_SOURCE_DIR}/=>")

if(PENUMBRA_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "PENUMBRA_FUZZ needs clang (libFuzzer); tools/fuzz.sh configures clang-14")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
# Host code only: nvcc knows no -fsanitize, and device code cannot be
# instrumented, so the .cu files are built without it (their host code too).
string(TOUPPER "${PENUMBRA_SANITIZE}" penumbra_sanitize)
if(penumbra_sanitize STREQUAL "THREAD")
  add_compile_options("$<$<COMPILE_LANGUAGE:CXX>:-fsanitize=thread;-fno-omit-frame-pointer>")
  add_link_options(-fsanitize=thread)
elseif(NOT penumbra_sanitize MATCHES "^(ON|1|TRUE|YES|Y|OFF|0|FALSE|NO|N|)$")
  message(FATAL_ERROR "PENUMBRA_SANITIZE=${PENUMBRA_SANITIZE}: use OFF, ON (AddressSanitizer + UndefinedBehaviorSanitizer) or thread (ThreadSanitizer)")
elseif(PENUMBRA_SANITIZE)
  # GCC's -Wmaybe-uninitialized reasons over the sanitizers' added code paths
  # and then flags members that every path sets (MediaStack::media_ behind
  # count_); the normal build keeps the warning, as errors in CI.
  add_compile_options(
    "$<$<COMPILE_LANGUAGE:CXX>:-fsanitize=address,undefined;-fno-omit-frame-pointer;-fno-sanitize-recover=undefined>"
    "$<$<AND:$<COMPILE_LANGUAGE:CXX>,$<CXX_COMPILER_ID:GNU>>:-Wno-maybe-uninitialized>")
  add_link_options(-fsanitize=address,undefined)
endif()
