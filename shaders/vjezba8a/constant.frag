#version 330 core
// The triangle's one colour (flat: nothing to interpolate).
flat in vec3 g_color;
out vec4 frag_color;

void main()
{
    frag_color = vec4(g_color, 1.0);
}
