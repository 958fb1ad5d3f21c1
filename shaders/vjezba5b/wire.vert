#version 330 core
// Lab 5b's wire program: V' = P * V * M * v as in lab 5a, and with u_drop_z the first step of
// 5.2.2: the projection is left out and z is set to 0 after the view matrix, the orthographic
// picture of figure 5.2b.
layout (location = 0) in vec3 a_position;
uniform mat4 u_model;
uniform mat4 u_view;
uniform mat4 u_projection;
uniform bool u_drop_z;

void main()
{
    vec4 eye = u_view * u_model * vec4(a_position, 1.0);
    // BEGIN SOLUTION
    // task: lab 5b (5.2.2, first step, figure 5.2b): with u_drop_z leave the projection out and set z to 0 after the view matrix
    // starter: gl_Position = u_projection * eye;
    if (u_drop_z) {
        eye.z = 0.0;
        gl_Position = eye;
    } else {
        gl_Position = u_projection * eye;
    }
    // END SOLUTION
}
