#version 330 core
// Lab 6, algorithm 3 (projection space): a front face runs counter-clockwise on the screen. As
// the hints warn, the clip coordinates are divided by w first: deciding on x, y before the
// division would be an orthographic decision in a perspective picture, wrong for faces nearly
// edge-on. A vertex at or behind the eye (w <= 0) would be mirrored by the division; then the
// sign of det(x y w) decides, which is the orientation of the part that survives clipping (the
// same rule as irg-core's is_front_facing_clip).
layout (triangles) in;
layout (line_strip, max_vertices = 4) out;
uniform bool u_cull;
uniform bool u_face_ids;
uniform vec2 u_target_size;

bool front_facing(vec4 a, vec4 b, vec4 c)
{
    if (a.w > 0.0 && b.w > 0.0 && c.w > 0.0) {
        vec2 p = a.xy / a.w;
        vec2 q = b.xy / b.w;
        vec2 r = c.xy / c.w;
        vec2 e1 = q - p;
        vec2 e2 = r - p;
        return e1.x * e2.y - e1.y * e2.x > 0.0;
    }
    return determinant(mat3(a.xyw, b.xyw, c.xyw)) > 0.0;
}

void main()
{
    if (u_cull && !front_facing(gl_in[0].gl_Position, gl_in[1].gl_Position, gl_in[2].gl_Position)) {
        return;
    }
    if (u_face_ids) {
        // Test read-out: instead of its outline, a kept face marks the pixel of column
        // gl_PrimitiveIDIn in the bottom row, so a test reads the GPU's front-face set exactly,
        // even for faces so nearly edge-on that their outline covers no pixel of its own.
        float x = -1.0 + 2.0 * float(gl_PrimitiveIDIn) / u_target_size.x;
        float y = -1.0 + 1.0 / u_target_size.y;
        gl_Position = vec4(x, y, 0.0, 1.0);
        EmitVertex();
        gl_Position = vec4(x + 2.0 / u_target_size.x, y, 0.0, 1.0);
        EmitVertex();
        EndPrimitive();
        return;
    }
    for (int i = 0; i < 4; i++) {
        gl_Position = gl_in[i % 3].gl_Position;
        EmitVertex();
    }
    EndPrimitive();
}
