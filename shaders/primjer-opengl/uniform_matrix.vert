#version 330 core
// Panel 4a: one draw call per copy, the copy's matrix set as a uniform before each call.
layout (location = 0) in vec3 aPos;
layout (location = 1) in vec3 aColor;
uniform mat4 u_model;
out vec3 color;

void main()
{
    color = aColor;
    gl_Position = u_model * vec4(aPos, 1.0);
}
