#version 330 core
// Panel 1: position only; the colour comes from a uniform.
layout (location = 0) in vec3 aPos;

void main()
{
    gl_Position = vec4(aPos, 1.0);
}
