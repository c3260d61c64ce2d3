#version 330 core
// Full-screen triangle from gl_VertexID alone (no vertex buffer): three vertices cover the viewport.
// Texture row 0 is the image's top row, so v runs downwards.
out vec2 uv;
void main() {
  vec2 corner = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
  uv = vec2(corner.x, 1.0 - corner.y);
  gl_Position = vec4(corner * 2.0 - 1.0, 0.0, 1.0);
}
