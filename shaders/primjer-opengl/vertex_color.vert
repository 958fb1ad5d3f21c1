#version 330 core
// Panels 2 and 3: a colour per vertex, interpolated across the triangle.
layout (location = 0) in vec3 aPos;
layout (location = 1) in vec3 aColor;
out vec3 color;

void main()
{
    color = aColor;
    gl_Position = vec4(aPos, 1.0);
}
