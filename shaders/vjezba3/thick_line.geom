#version 330 core
// glLineWidth above 1 is optional in the core profile (many drivers clamp it to 1), so each segment
// of the GL_LINE_STRIP becomes a quad u_width pixels wide. Both ends are extended by half the
// width (square caps) so that the joints between segments show no gaps.
layout (lines) in;
layout (triangle_strip, max_vertices = 4) out;
uniform vec2 u_viewport;
uniform float u_width;

void main()
{
    // BEGIN SOLUTION
    // task: extra (0.3 points): thick lines: turn each segment into a quad u_width pixels wide, with square caps (lab 3, extra tasks; glLineWidth above 1 is optional in the core profile)
    vec2 a = gl_in[0].gl_Position.xy;
    vec2 b = gl_in[1].gl_Position.xy;
    // Directions are measured in pixels: NDC units differ along x and y in a non-square window.
    vec2 pixels_per_ndc = 0.5 * u_viewport;
    vec2 d = (b - a) * pixels_per_ndc;
    float len = length(d);
    vec2 dir = len > 0.0 ? d / len : vec2(1.0, 0.0);
    vec2 half_ndc = 0.5 * u_width / pixels_per_ndc;
    vec2 along = dir * half_ndc;
    vec2 across = vec2(-dir.y, dir.x) * half_ndc;
    gl_Position = vec4(a - along + across, 0.0, 1.0);
    EmitVertex();
    gl_Position = vec4(a - along - across, 0.0, 1.0);
    EmitVertex();
    gl_Position = vec4(b + along + across, 0.0, 1.0);
    EmitVertex();
    gl_Position = vec4(b + along - across, 0.0, 1.0);
    EmitVertex();
    EndPrimitive();
    // END SOLUTION
}
