#version 330 core
// Phong shading: the Phong model per fragment with the interpolated normal (shade normalises it:
// interpolating unit vectors shortens them).
in vec3 v_world;
in vec3 v_normal;
out vec4 frag_color;
uniform bool u_random_colors;

vec3 shade(vec3 point, vec3 normal);
vec3 face_color(int id);

void main()
{
    vec3 color = u_random_colors ? face_color(gl_PrimitiveID) : shade(v_world, v_normal);
    frag_color = vec4(color, 1.0);
}
