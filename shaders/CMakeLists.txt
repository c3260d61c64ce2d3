# The blit shaders, embedded at build time as string constants in a generated header.
set(CORRIDOR_SHADER_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/shaders/embedded_shaders.h)
add_custom_command(
  OUTPUT ${CORRIDOR_SHADER_HEADER}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${CORRIDOR_SHADER_HEADER}
          -DVERTEX_SHADER=${CMAKE_CURRENT_SOURCE_DIR}/blit.vert
          -DFRAGMENT_SHADER=${CMAKE_CURRENT_SOURCE_DIR}/blit.frag
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_shaders.cmake
  DEPENDS blit.vert blit.frag embed_shaders.cmake
  COMMENT "Embedding shaders")
add_custom_target(corridor_shaders_generated DEPENDS ${CORRIDOR_SHADER_HEADER})
add_library(corridor_shaders INTERFACE)
target_include_directories(corridor_shaders INTERFACE ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_dependencies(corridor_shaders corridor_shaders_generated)
