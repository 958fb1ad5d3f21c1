#version 330 core
// Lab 4's wireframe: V' = P * V * M * v; the depth goes on to the fragment shader as a cue.
layout (location = 0) in vec3 a_position;
uniform mat4 u_model;
uniform mat4 u_view;
uniform mat4 u_projection;
out float v_depth;

void main()
{
    gl_Position = u_projection * u_view * u_model * vec4(a_position, 1.0);
    // Orthographic projection: w = 1, so z is already the NDC depth in [-1, 1] (-1 nearest).
    v_depth = gl_Position.z / gl_Position.w;
}
