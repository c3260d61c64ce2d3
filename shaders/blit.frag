#version 330 core
// The renderer's RGBA framebuffer. The base frame is opaque; the progressive still's tile sheet is
// drawn over it with its own alpha (0 where a tile has not finished yet, 1 where it has); the cached
// panel texture with its premultiplied colour and coverage.
in vec2 uv;
uniform sampler2D frame;
uniform bool keepAlpha;
uniform bool glRows;  // the texture was drawn by GL (row 0 at the bottom): the cached panel
out vec4 colour;
void main() {
  vec4 texel = texture(frame, glRows ? vec2(uv.x, 1.0 - uv.y) : uv);
  colour = vec4(texel.rgb, keepAlpha ? texel.a : 1.0);
}
