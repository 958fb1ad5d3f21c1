#version 330 core
// Lab 6, algorithm 1 (scene space, before projecting): the triangle is a front face when the eye
// lies above its plane, a*eye_x + b*eye_y + c*eye_z + d > 0. With the normal n = (b-a) x (c-a)
// of the counter-clockwise vertices (formula 4.2) and d = -n.a (formula 4.3) that is
// n . (eye - a) > 0, which is also algorithm 2's n . (eye - centroid) > 0. Front faces are
// emitted as a closed line_strip; back faces emit nothing.
layout (triangles) in;
layout (line_strip, max_vertices = 4) out;
in vec3 v_world[];
uniform mat4 u_view;
uniform mat4 u_projection;
uniform vec3 u_eye;
uniform bool u_cull;

void main()
{
    // BEGIN SOLUTION
    // task: lab 6 (6.3), algorithm 1 or 2 in scene space: when u_cull is on, return without emitting anything for a back face (the eye below the triangle's plane)
    vec3 n = cross(v_world[1] - v_world[0], v_world[2] - v_world[0]);
    if (u_cull && dot(n, u_eye - v_world[0]) <= 0.0) {
        return;
    }
    // END SOLUTION
    mat4 pv = u_projection * u_view;
    for (int i = 0; i < 4; i++) {
        gl_Position = pv * vec4(v_world[i % 3], 1.0);
        EmitVertex();
    }
    EndPrimitive();
}
