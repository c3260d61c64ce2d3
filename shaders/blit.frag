#version 330 core
// The renderer's RGBA framebuffer, sampled GL_NEAREST so every rendered pixel stays a crisp block.
in vec2 uv;
uniform sampler2D frame;
out vec4 colour;
void main() {
  colour = vec4(texture(frame, uv).rgb, 1.0);
}
