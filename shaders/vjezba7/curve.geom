#version 330 core
// Lab 7 extra: the Bezier curves built in the geometry shader from their control points.
//
// The input primitive bounds the control points a curve can have (the manual: "ograničeni ste
// brojem točaka ... ovisno o ulaznoj primitivi"). The largest of OpenGL 3.3 is triangles_adjacency,
// six vertices, so one primitive carries up to six points: the approximating curve of 2 to 6
// points (degree up to 5), and the interpolating cubic of the last four of them. The CPU sends the
// last six points (fewer repeat the last one to fill the primitive) and their number in u_count.
// max_vertices = 64 bounds the samples: 64 outputs x 7 components stays well under
// GL_MAX_GEOMETRY_TOTAL_OUTPUT_COMPONENTS (at least 1024).
layout (triangles_adjacency) in;
layout (line_strip, max_vertices = 64) out;
uniform mat4 u_view;
uniform mat4 u_projection;
uniform vec3 u_color;
// Number of samples, clamped to [2, 64].
uniform int u_samples;
// How many of the six vertices are control points, 2 to 6.
uniform int u_count;
// true: the cubic through the last four points, met at t = 0, 1/3, 2/3, 1, its control polygon
// solved here; false: the approximating curve whose control polygon the points are.
uniform bool u_interpolate;
out vec3 v_color;

// x^k for a small k >= 0 (pow(0, 0) is undefined in GLSL).
float power(float x, int k)
{
    float p = 1.0;
    for (int i = 0; i < 5; i++) {
        if (i < k) {
            p *= x;
        }
    }
    return p;
}

void main()
{
    // BEGIN SOLUTION
    // task: the Bezier curve of the primitive's points, u_samples points at uniform t as a line_strip: the approximating curve of the u_count points by Bernstein polynomials, or with u_interpolate the cubic through the last four, its control polygon solved here by R = B^-1 P (7.2, extra task 3, 1.0 point)
    vec3 r[6];
    for (int i = 0; i < 6; i++) {
        r[i] = gl_in[i].gl_Position.xyz;
    }
    int count = clamp(u_count, 2, 6);
    if (u_interpolate) {
        // The last four points p0..p3 become the cubic's control polygon R = B^-1 P (book 7.3.2,
        // formula 7.17): the end points stay, the inner two are these rows of the inverse
        // Bernstein matrix.
        int first = max(count - 4, 0);
        vec3 p0 = r[first];
        vec3 p1 = r[first + 1];
        vec3 p2 = r[first + 2];
        vec3 p3 = r[first + 3];
        r[0] = p0;
        r[1] = (-5.0 * p0 + 18.0 * p1 - 9.0 * p2 + 2.0 * p3) / 6.0;
        r[2] = (2.0 * p0 - 9.0 * p1 + 18.0 * p2 - 5.0 * p3) / 6.0;
        r[3] = p3;
        count = 4;
    }
    int degree = count - 1;
    mat4 pv = u_projection * u_view;
    int n = clamp(u_samples, 2, 64);
    for (int s = 0; s < n; s++) {
        // Bernstein polynomials b_{i,degree}(t) (formula 7.8), the binomial built up as i grows.
        float t = float(s) / float(n - 1);
        vec3 p = vec3(0.0);
        float binomial = 1.0;
        for (int i = 0; i < 6; i++) {
            if (i <= degree) {
                p += binomial * power(t, i) * power(1.0 - t, degree - i) * r[i];
                binomial = binomial * float(degree - i) / float(i + 1);
            }
        }
        gl_Position = pv * vec4(p, 1.0);
        v_color = u_color;
        EmitVertex();
    }
    EndPrimitive();
    // END SOLUTION
}
