#version 330 core
// The colour comes from a uniform, as in panel 1 of primjer-opengl.
uniform vec3 u_color;
out vec4 FragColor;

void main()
{
    FragColor = vec4(u_color, 1.0);
}
