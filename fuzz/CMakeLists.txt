# libFuzzer targets for the parsers the project writes itself (transfer function, path file, volume
# headers). Built with clang and -DCORRIDOR_FUZZ=ON; scripts/ci-fuzz.sh runs each for a bounded time.
set(CORRIDOR_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
function(corridor_fuzz_target name)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE -g -O1 ${CORRIDOR_FUZZ_FLAGS})
  target_link_options(${name} PRIVATE ${CORRIDOR_FUZZ_FLAGS})
  target_link_libraries(${name} PRIVATE glm::glm)
endfunction()
# The parser sources are compiled straight into each target so that only they are instrumented.
corridor_fuzz_target(fuzz_transfer_function fuzz_transfer_function.cpp ${PROJECT_SOURCE_DIR}/renderer/transfer_function.cpp
  ${PROJECT_SOURCE_DIR}/renderer/text_file.cpp)
corridor_fuzz_target(fuzz_path_file fuzz_path_file.cpp ${PROJECT_SOURCE_DIR}/io/path_file.cpp
  ${PROJECT_SOURCE_DIR}/renderer/text_file.cpp)
corridor_fuzz_target(fuzz_volume_header fuzz_volume_header.cpp ${PROJECT_SOURCE_DIR}/io/volume_header.cpp)
