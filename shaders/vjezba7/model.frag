#version 330 core
// A light from the eye: faces turned to the camera are brightest, so the flat model keeps its
// shape (this lab is about curves; lighting proper is lab 8).
in vec3 v_normal;
uniform vec3 u_color;
out vec4 frag_color;

void main()
{
    vec3 n = normalize(v_normal);
    float facing = abs(n.z);
    frag_color = vec4(u_color * (0.55 + 0.45 * facing), 1.0);
}
