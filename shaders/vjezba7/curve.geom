#version 330 core
// Lab 7 extra: the Bezier curve built in the geometry shader from its control points.
//
// The largest input primitive OpenGL 3.3 offers is lines_adjacency with 4 vertices (triangles_adjacency
// has 6 but no natural order for a curve), so one primitive carries one cubic: at most 4 control
// points per curve. max_vertices = 64 bounds the samples: 64 outputs x 7 components stays well under
// GL_MAX_GEOMETRY_TOTAL_OUTPUT_COMPONENTS (at least 1024).
layout (lines_adjacency) in;
layout (line_strip, max_vertices = 64) out;
uniform mat4 u_view;
uniform mat4 u_projection;
uniform vec3 u_color;
// Number of samples, clamped to [2, 64].
uniform int u_samples;
// true: the four vertices are points the curve passes through at t = 0, 1/3, 2/3, 1 and the
// control polygon is solved here; false: they are the control polygon itself.
uniform bool u_interpolate;
out vec3 v_color;

void main()
{
    // BEGIN SOLUTION
    // task: the cubic Bezier curve of the primitive's four points, u_samples points at uniform t as a line_strip; with u_interpolate the four are points the curve passes through, its control polygon solved here by R = B^-1 P (7.2, extra task 3, 1.0 point)
    vec3 p0 = gl_in[0].gl_Position.xyz;
    vec3 p1 = gl_in[1].gl_Position.xyz;
    vec3 p2 = gl_in[2].gl_Position.xyz;
    vec3 p3 = gl_in[3].gl_Position.xyz;
    vec3 r1 = p1;
    vec3 r2 = p2;
    if (u_interpolate) {
        // R = B^-1 P (book 7.3.2, formula 7.17): the end points stay, the inner two are these rows
        // of the inverse Bernstein matrix.
        r1 = (-5.0 * p0 + 18.0 * p1 - 9.0 * p2 + 2.0 * p3) / 6.0;
        r2 = (2.0 * p0 - 9.0 * p1 + 18.0 * p2 - 5.0 * p3) / 6.0;
    }
    mat4 pv = u_projection * u_view;
    int n = clamp(u_samples, 2, 64);
    for (int i = 0; i < n; i++) {
        // Bernstein polynomials of degree 3 (formula 7.8).
        float t = float(i) / float(n - 1);
        float s = 1.0 - t;
        vec3 p = s * s * s * p0 + 3.0 * s * s * t * r1 + 3.0 * s * t * t * r2 + t * t * t * p3;
        gl_Position = pv * vec4(p, 1.0);
        v_color = u_color;
        EmitVertex();
    }
    EndPrimitive();
    // END SOLUTION
}
