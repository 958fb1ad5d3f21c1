#version 330 core
// A quad over the whole viewport without a vertex buffer: gl_VertexID 0..3 as a triangle strip
// gives the corners (0,0), (1,0), (0,1), (1,1), used both as texture coordinates and, scaled to
// [-1, 1], as positions. Texture row 0 is the raster's bottom row, so v = 0 at the bottom.
out vec2 uv;

void main() {
    uv = vec2(float(gl_VertexID & 1), float(gl_VertexID >> 1));
    gl_Position = vec4(uv * 2.0 - 1.0, 0.0, 1.0);
}
