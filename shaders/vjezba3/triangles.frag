#version 330 core
in vec3 color;
uniform bool u_frag_coord;
uniform vec2 u_viewport;
out vec4 FragColor;

void main()
{
    vec3 c = color;
    // BEGIN SOLUTION
    // task: extra (0.5 points): while u_frag_coord is on, mix in a colour from the fragment's window position gl_FragCoord (lab 3, extra tasks)
    if (u_frag_coord) {
        // Extra task: gl_FragCoord.xy is the fragment's window position in pixels (origin
        // bottom-left), the rasterised result of gl_Position; half of the colour follows it.
        vec2 p = gl_FragCoord.xy / u_viewport;
        c = mix(c, vec3(p.x, p.y, 1.0 - p.x), 0.5);
    }
    // END SOLUTION
    FragColor = vec4(c, 1.0);
}
