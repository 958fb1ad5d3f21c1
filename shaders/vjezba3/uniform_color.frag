#version 330 core
// The colour comes from a uniform, as in panel 1 of primjer-opengl.
uniform vec3 u_color;
out vec4 FragColor;

void main()
{
    // BEGIN SOLUTION
    // task: colour the fragment with the current colour from the uniform u_color (lab 3, 3.2, as in example 1 of primjer-opengl)
    // starter: FragColor = vec4(1.0);
    FragColor = vec4(u_color, 1.0);
    // END SOLUTION
}
