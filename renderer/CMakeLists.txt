# The ray-casting library: plain types only in its headers (no VTK, GL or ImGui).
add_library(corridor_renderer STATIC
  volume.cpp transfer_function.cpp cell_grid.cpp camera.cpp footprint.cpp
  render_settings.cpp renderer.cpp image_metrics.cpp gradient_volume.cpp
  text_file.cpp ray_packets.cpp ray_setup.cpp gradient_bricks.cpp corridor.cpp
  sample_bricks.cpp clear_walk.cpp refined_frame.cpp reprojection.cpp)
# The ray packets are compiled once per instruction set and dispatched at run time, so their file is
# built for plain x86-64 whatever CORRIDOR_X86_64_V2 says (the last -march wins). SSSE3 is left out:
# every CPU it would serve runs the EMU128 fallback. Sanitizer builds (ASan, TSan) instead take SSE4
# with AES and CLMul (Highway's SSE4 baseline) as their baseline, so Highway leaves out EMU128 and
# builds SSE4, AVX2 and AVX-512 only: under ASan the EMU128 copy took three quarters of the file's
# compile time (343 of 451 s). The Release build and its tests keep every target.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND NOT CORRIDOR_NATIVE)
  if(CORRIDOR_SANITIZE OR CORRIDOR_TSAN)
    set(packet_baseline "-march=x86-64-v2;-maes;-mpclmul")
  else()
    set(packet_baseline "-march=x86-64")
  endif()
  set_source_files_properties(ray_packets.cpp ray_setup.cpp clear_walk.cpp PROPERTIES COMPILE_OPTIONS
    "${packet_baseline}")
endif()
set_source_files_properties(ray_packets.cpp ray_setup.cpp clear_walk.cpp PROPERTIES COMPILE_DEFINITIONS
  "HWY_DISABLED_TARGETS=HWY_SSSE3")
# Private (renderer and its tests only): the kernels and packets, the corridor, footprints, gradients.
# SELF_INCLUDING: the per-instruction-set sources and the per-target header they share.
corridor_headers(corridor_renderer PUBLIC renderer/camera.h renderer/cell_grid.h renderer/frame_stats.h
  renderer/image.h renderer/image_metrics.h renderer/packet_target.h renderer/render_settings.h renderer/renderer.h
  renderer/text_file.h renderer/transfer_function.h renderer/volume.h renderer/refined_frame.h renderer/reprojection.h SELF_INCLUDING renderer/ray_packets.cpp
  renderer/ray_setup.cpp renderer/clear_walk.cpp renderer/packet_ops-inl.h)
target_link_libraries(corridor_renderer PUBLIC glm::glm PRIVATE TBB::tbb hwy::hwy corridor_warnings)
