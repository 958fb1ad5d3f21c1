#version 330 core
// Lab 6, algorithm 3 (projection space): a front face runs counter-clockwise on the screen. As
// the hints warn, the clip coordinates are divided by w first: deciding on x, y before the
// division would be an orthographic decision in a perspective picture, wrong for faces nearly
// edge-on. A vertex at or behind the eye (w <= 0) would be mirrored by the division; then the
// sign of det(x y w) decides, which is the orientation of the part that survives clipping (the
// same rule as vjezba6's culling::is_front_facing_clip).
layout (triangles) in;
layout (line_strip, max_vertices = 4) out;
uniform bool u_cull;

bool front_facing(vec4 a, vec4 b, vec4 c)
{
    // BEGIN SOLUTION
    // task: lab 6 (6.3), algorithm 3 in projection space: whether the triangle runs counter-clockwise on the screen, after dividing by w
    // starter: return true;
    if (a.w > 0.0 && b.w > 0.0 && c.w > 0.0) {
        vec2 p = a.xy / a.w;
        vec2 q = b.xy / b.w;
        vec2 r = c.xy / c.w;
        vec2 e1 = q - p;
        vec2 e2 = r - p;
        return e1.x * e2.y - e1.y * e2.x > 0.0;
    }
    return determinant(mat3(a.xyw, b.xyw, c.xyw)) > 0.0;
    // END SOLUTION
}

void main()
{
    if (u_cull && !front_facing(gl_in[0].gl_Position, gl_in[1].gl_Position, gl_in[2].gl_Position)) {
        return;
    }
    for (int i = 0; i < 4; i++) {
        gl_Position = gl_in[i % 3].gl_Position;
        EmitVertex();
    }
    EndPrimitive();
}
