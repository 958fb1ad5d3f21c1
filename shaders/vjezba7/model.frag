#version 330 core
// A light from the eye: faces turned to the camera are brightest, so the flat model keeps its
// shape (this lab is about curves; lighting proper is lab 8). The face's normal comes from how the
// eye-space position changes across the pixel, so every face is flat and no vertex normal is used
// (a model's vertex normals are lab 8's, formula 8.1).
in vec3 v_eye;
uniform vec3 u_color;
out vec4 frag_color;

void main()
{
    // On the wireframe's lines both derivatives run along the line: no face, full brightness.
    vec3 n = cross(dFdx(v_eye), dFdy(v_eye));
    float len = length(n);
    float facing = len > 1e-12 ? abs(n.z) / len : 1.0;
    frag_color = vec4(u_color * (0.55 + 0.45 * facing), 1.0);
}
