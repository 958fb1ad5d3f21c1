#version 330 core
// V' = P * V * M * v with the three matrices as separate uniforms (lab 5, "Naputci"): every
// instance has its own model matrix, the camera gives the view and projection matrices.
layout (location = 0) in vec3 a_position;
uniform mat4 u_model;
uniform mat4 u_view;
uniform mat4 u_projection;

void main()
{
    // BEGIN SOLUTION
    // task: lab 5a (5.2.1): bring in the model, view and projection matrices, V' = P * V * M * v, in that order
    // starter: gl_Position = vec4(a_position, 1.0);
    vec4 eye = u_view * u_model * vec4(a_position, 1.0);
    gl_Position = u_projection * eye;
    // END SOLUTION
}
