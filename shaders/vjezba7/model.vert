#version 330 core
// The reference model: its position, also in eye space, where the fragment shader finds the face
// it lies on (this lab needs no vertex normals; those are lab 8's).
layout (location = 0) in vec3 a_position;
uniform mat4 u_model;
uniform mat4 u_view;
uniform mat4 u_projection;
out vec3 v_eye;

void main()
{
    vec4 eye = u_view * u_model * vec4(a_position, 1.0);
    v_eye = eye.xyz;
    gl_Position = u_projection * eye;
}
