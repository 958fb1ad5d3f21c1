#version 330 core
// The clicked points for the line strip; thick_line.geom widens each segment.
layout (location = 0) in vec2 aPos;

void main()
{
    gl_Position = vec4(aPos, 0.0, 1.0);
}
