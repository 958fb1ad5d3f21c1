#version 330 core
// Gouraud shading: only passes on the interpolated colour (or a colour per face, figure 8.1).
in vec3 v_color;
out vec4 frag_color;
uniform bool u_random_colors;

void main()
{
    if (u_random_colors) {
        uint h = uint(gl_PrimitiveID + 1) * 2654435761u;
        frag_color = vec4(float((h >> 8) & 255u), float((h >> 16) & 255u), float((h >> 24) & 255u), 255.0) / 255.0;
    } else {
        frag_color = vec4(v_color, 1.0);
    }
}
