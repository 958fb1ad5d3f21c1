#version 330 core
// A quad over the whole viewport from gl_VertexID alone (triangle strip of 4), no vertex buffer.
out vec2 v_uv;

void main()
{
    vec2 corner = vec2(gl_VertexID & 1, gl_VertexID >> 1);
    v_uv = corner;
    gl_Position = vec4(corner * 2.0 - 1.0, 0.0, 1.0);
}
