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
    // Extra task: colours change with the elapsed time. Each channel swings between 0 and 1 from
    // its own value (the phase acos(2c - 1) gives c at u_time = 0), so a pure red and a pure green
    // vertex stay different while they cycle; a phase of 2 pi c would make every 0 and 1 the same.
    vec3 phase = acos(clamp(2.0 * aColor - 1.0, -1.0, 1.0));
    color = u_animate ? 0.5 + 0.5 * cos(u_time * vec3(1.0, 1.3, 1.7) + phase) : aColor;
    // END SOLUTION
    gl_Position = vec4(aPos, 0.0, 1.0);
}
