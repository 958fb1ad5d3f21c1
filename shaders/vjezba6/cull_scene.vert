#version 330 core
// Algorithm 1 of lab 6 works in the scene: the vertex shader only moves the vertex into world
// space; projecting it is left to the geometry shader, after the decision ("Naputci").
layout (location = 0) in vec3 a_position;
uniform mat4 u_model;
out vec3 v_world;

void main()
{
    v_world = (u_model * vec4(a_position, 1.0)).xyz;
    gl_Position = vec4(v_world, 1.0);
}
