#version 330 core
// The renderer's RGBA framebuffer. The base frame is opaque; the progressive still's tile sheet is
// drawn over it with its own alpha (0 where a tile has not finished yet, 1 where it has).
in vec2 uv;
uniform sampler2D frame;
uniform bool keepAlpha;
out vec4 colour;
void main() {
  vec4 texel = texture(frame, uv);
  colour = vec4(texel.rgb, keepAlpha ? texel.a : 1.0);
}
