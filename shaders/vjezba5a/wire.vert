#version 330 core
// V' = P * V * M * v with the three matrices as separate uniforms (lab 5, "Naputci").
// With u_drop_z the projection is left out and z is set to 0 after the view matrix: the
// orthographic picture of figure 5.2b (lab 5.2.2, first step).
layout (location = 0) in vec3 a_position;
uniform mat4 u_model;
uniform mat4 u_view;
uniform mat4 u_projection;
uniform bool u_drop_z;

void main()
{
    vec4 eye = u_view * u_model * vec4(a_position, 1.0);
    if (u_drop_z) {
        eye.z = 0.0;
        gl_Position = eye;
    } else {
        gl_Position = u_projection * eye;
    }
}
