#version 330 core
// One texture lookup and nothing else (no uniform branches: llvmpipe runs both sides of one for every
// fragment). What is drawn depends only on the blend state: the renderer's frame is opaque (its alpha is always 255), the
// progressive still's tile sheet is blended with its own alpha (0 where a tile has not finished yet),
// the cached panel with its premultiplied colour and coverage.
in vec2 uv;
uniform sampler2D frame;
out vec4 colour;
void main() {
  colour = texture(frame, uv);
}
