#version 330 core
// Control points pass through in world space: the geometry shader builds the curve from them and
// only then projects.
layout (location = 0) in vec3 a_position;

void main()
{
    gl_Position = vec4(a_position, 1.0);
}
