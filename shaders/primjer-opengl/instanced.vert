#version 330 core
// Panel 4b: the matrix is a per-instance attribute. A mat4 attribute takes four locations (2..5),
// one column each; glVertexAttribDivisor(loc, 1) advances it once per instance, not per vertex.
layout (location = 0) in vec3 aPos;
layout (location = 1) in vec3 aColor;
layout (location = 2) in mat4 aModel;
out vec3 color;

void main()
{
    color = aColor;
    gl_Position = aModel * vec4(aPos, 1.0);
}
