#version 330 core
// A mesh in one colour, V' = P * V * M * v with the three matrices as separate uniforms (lab 5).
layout (location = 0) in vec3 a_position;
uniform mat4 u_model;
uniform mat4 u_view;
uniform mat4 u_projection;

void main()
{
    gl_Position = u_projection * u_view * u_model * vec4(a_position, 1.0);
}
