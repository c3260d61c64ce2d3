# libFuzzer targets: the parsers the project writes itself (transfer function, path file, volume
# headers), the whole volume loader on in-memory files of each format, the command-line parser and the
# reading-session reader.
# Built with clang and -DCORRIDOR_FUZZ=ON; scripts/ci-fuzz.sh runs each for a bounded time.
set(CORRIDOR_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined,float-cast-overflow -fno-omit-frame-pointer
  -fno-sanitize-recover=undefined,float-cast-overflow)
function(corridor_fuzz_target name)
  add_executable(${name} ${ARGN})
  target_compile_options(${name} PRIVATE -g -O1 ${CORRIDOR_FUZZ_FLAGS})
  target_link_options(${name} PRIVATE ${CORRIDOR_FUZZ_FLAGS})
  target_link_libraries(${name} PRIVATE glm::glm)
endfunction()
# Each target compiles library sources itself, so it sees those libraries' private headers through
# their <library>_internals targets (include directories only, no code).
# The parser sources are compiled straight into each target so that only they are instrumented.
corridor_fuzz_target(fuzz_transfer_function fuzz_transfer_function.cpp ${PROJECT_SOURCE_DIR}/renderer/transfer_function.cpp
  ${PROJECT_SOURCE_DIR}/io/transfer_function_file.cpp ${PROJECT_SOURCE_DIR}/io/text_file.cpp)
target_link_libraries(fuzz_transfer_function PRIVATE corridor_io_internals corridor_renderer_internals TBB::tbb)  # the segment table builds in parallel
corridor_fuzz_target(fuzz_path_file fuzz_path_file.cpp ${PROJECT_SOURCE_DIR}/io/path_file.cpp
  ${PROJECT_SOURCE_DIR}/io/text_file.cpp ${PROJECT_SOURCE_DIR}/io/durable_file.cpp)  # savePath writes through it
target_link_libraries(fuzz_path_file PRIVATE corridor_io_internals corridor_renderer_internals)
corridor_fuzz_target(fuzz_volume_header fuzz_volume_header.cpp ${PROJECT_SOURCE_DIR}/io/volume_header.cpp)
target_link_libraries(fuzz_volume_header PRIVATE corridor_volume_header_internals)

# The loader: our io sources instrumented, VTK and GDCM (not instrumented) linked as usual.
find_package(VTK 9.1 REQUIRED COMPONENTS CommonCore CommonDataModel IOImage IOXML)
find_package(ZLIB REQUIRED)
set(CORRIDOR_FUZZ_GDCM ${gdcmMSFF_LIBRARY} ${gdcmDSED_LIBRARY} ${gdcmCommon_LIBRARY})
set(CORRIDOR_IO_DIR ${PROJECT_SOURCE_DIR}/io)
corridor_fuzz_target(fuzz_load_volume fuzz_load_volume.cpp ${CORRIDOR_VOLUME_LOADER_SOURCES}
  ${CORRIDOR_IO_DIR}/volume_header.cpp)
target_include_directories(fuzz_load_volume SYSTEM PRIVATE ${GDCM_INCLUDE_DIR})
target_link_libraries(fuzz_load_volume PRIVATE corridor_io_internals corridor_volume_header_internals corridor_renderer ${VTK_LIBRARIES} ${CORRIDOR_FUZZ_GDCM} ZLIB::ZLIB
  PkgConfig::LIBDEFLATE TBB::tbb)
vtk_module_autoinit(TARGETS fuzz_load_volume MODULES ${VTK_LIBRARIES})

# The command line: our validators and error path instrumented, the commands' code as built.
corridor_fuzz_target(fuzz_command_line fuzz_command_line.cpp ${PROJECT_SOURCE_DIR}/app/cli_validators.cpp
  ${PROJECT_SOURCE_DIR}/app/command_line.cpp)
target_link_libraries(fuzz_command_line PRIVATE corridor_app_core_internals corridor_app_core)

# Reading sessions (JSON): the session reader and the small text reader and writer it uses instrumented.
corridor_fuzz_target(fuzz_session_file fuzz_session_file.cpp ${PROJECT_SOURCE_DIR}/ui/reading/session_file.cpp
  ${PROJECT_SOURCE_DIR}/ui/reading/reading_session.cpp ${PROJECT_SOURCE_DIR}/io/lumen/colon_segments.cpp
  ${PROJECT_SOURCE_DIR}/io/text_file.cpp ${PROJECT_SOURCE_DIR}/io/durable_file.cpp
  ${PROJECT_SOURCE_DIR}/renderer/transfer_function.cpp)
target_link_libraries(fuzz_session_file PRIVATE corridor_reading_internals corridor_io_internals
  corridor_lumen_internals corridor_renderer_internals nlohmann_json::nlohmann_json TBB::tbb)
