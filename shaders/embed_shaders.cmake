# Writes the blit shaders as raw string literals (kBlitVert, kBlitFrag) into OUTPUT.
set(text "#pragma once\n// Generated from shaders/blit.vert and blit.frag by shaders/embed_shaders.cmake; do not edit.\nnamespace corridor::shaders {\n")
file(READ ${VERTEX_SHADER} vertex)
file(READ ${FRAGMENT_SHADER} fragment)
string(APPEND text "inline constexpr const char* kBlitVert = R\"glsl(${vertex})glsl\";\n")
string(APPEND text "inline constexpr const char* kBlitFrag = R\"glsl(${fragment})glsl\";\n")
string(APPEND text "}  // namespace corridor::shaders\n")
file(WRITE ${OUTPUT} "${text}")
