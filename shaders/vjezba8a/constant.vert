#version 330 core
// Constant shading, step 1: only the transformation; the geometry shader lights whole triangles.
layout (location = 0) in vec3 a_position;
uniform mat4 u_model;
uniform mat4 u_view;
uniform mat4 u_projection;
out vec3 v_world;

void main()
{
    vec4 world = u_model * vec4(a_position, 1.0);
    v_world = world.xyz;
    gl_Position = u_projection * u_view * world;
}
