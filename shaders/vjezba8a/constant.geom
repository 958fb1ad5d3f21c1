#version 330 core
// Constant shading (lab 8.2.1): the normal of the triangle's plane from its three vertices
// (formula 4.2, counter-clockwise seen from outside) and the intensity at its centre (the mean of
// the vertices), with the vectors to the light and to the eye from that centre. All three vertices
// get that one colour. The geometry shader is used only because it sees the whole triangle.
layout (triangles) in;
layout (triangle_strip, max_vertices = 3) out;
in vec3 v_world[];
flat out vec3 g_color;
uniform bool u_random_colors;

vec3 shade(vec3 point, vec3 normal);
vec3 face_color(int id);

void main()
{
    vec3 a = v_world[0];
    vec3 b = v_world[1];
    vec3 c = v_world[2];
    // BEGIN SOLUTION
    // task: constant shading: the normal of the triangle's plane from its three vertices (counter-clockwise seen from outside) and its centre, the mean of the vertices, where the Phong model is evaluated once for the whole triangle (8.2.1)
    // starter: vec3 normal = vec3(0.0);
    // starter: vec3 centre = a;
    vec3 normal = cross(b - a, c - a);
    vec3 centre = (a + b + c) / 3.0;
    // END SOLUTION
    vec3 color = u_random_colors ? face_color(gl_PrimitiveIDIn) : shade(centre, normal);
    for (int i = 0; i < 3; ++i) {
        gl_Position = gl_in[i].gl_Position;
        g_color = color;
        EmitVertex();
    }
    EndPrimitive();
}
