#version 330 core
// A triangle covering the viewport from gl_VertexID alone (no vertex buffer; its corners are the
// viewport's bottom-left and two points twice its width and height away). uvRect maps the viewport
// onto the texture: xy is the texture coordinate at its bottom-left corner, zw the extent across it
// (negative to flip).
uniform vec4 uvRect;
out vec2 uv;
void main() {
  vec2 corner = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
  uv = uvRect.xy + corner * uvRect.zw;
  gl_Position = vec4(corner * 2.0 - 1.0, 0.0, 1.0);
}
