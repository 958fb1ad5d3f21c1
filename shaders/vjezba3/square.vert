#version 330 core
// The unit square (0..1)^2, placed at u_rect = (x0, y0, x1, y1) in NDC: the CPU computes the
// rectangle from pixels, so the square keeps its size in pixels whatever the window size.
layout (location = 0) in vec2 aPos;
uniform vec4 u_rect;

void main()
{
    gl_Position = vec4(mix(u_rect.xy, u_rect.zw, aPos), 0.0, 1.0);
}
