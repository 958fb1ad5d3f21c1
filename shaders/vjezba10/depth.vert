#version 330 core
// Pass 1 of lab 10: the scene seen from the light, V'1 = pIzvor * vIzvor * mObjekt * V (formula 10.1).
layout (location = 0) in vec3 a_position;
uniform mat4 u_model;
uniform mat4 u_light_view;
uniform mat4 u_light_projection;

void main()
{
    // BEGIN SOLUTION
    // task: pass 1 sees the scene from the light: gl_Position = V'1 = pIzvor * vIzvor * mObjekt * V (10.2, formula 10.1)
    // starter: gl_Position = vec4(0.0, 0.0, 2.0, 1.0); // outside the clip volume: the map stays cleared, all lit
    gl_Position = u_light_projection * u_light_view * u_model * vec4(a_position, 1.0);
    // END SOLUTION
}
