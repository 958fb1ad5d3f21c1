#version 330 core
// All edges are drawn (no depth test), so nearer edges are brighter to keep front and back apart.
in float v_depth;
uniform vec3 u_near_color;
uniform vec3 u_far_color;
out vec4 frag_color;

void main()
{
    float t = clamp(0.5 - 0.5 * v_depth, 0.0, 1.0);
    frag_color = vec4(mix(u_far_color, u_near_color, t), 1.0);
}
