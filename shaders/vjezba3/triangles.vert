#version 330 core
// One vertex per click; its colour is interpolated across every triangle that uses it.
layout (location = 0) in vec2 aPos;
layout (location = 1) in vec3 aColor;
uniform float u_time;
uniform bool u_animate;
out vec3 color;

void main()
{
    // BEGIN SOLUTION
    // task: extra (0.5 points): vertex colours that change with the elapsed time u_time while u_animate is on (lab 3, extra tasks)
    // starter: color = aColor;
    // Extra task: colours change with the elapsed time. The vertex's own colour sets the phase, so
    // neighbouring vertices keep differing while they cycle.
    color = u_animate ? 0.5 + 0.5 * cos(u_time * vec3(1.0, 1.3, 1.7) + 6.2831853 * aColor) : aColor;
    // END SOLUTION
    gl_Position = vec4(aPos, 0.0, 1.0);
}
