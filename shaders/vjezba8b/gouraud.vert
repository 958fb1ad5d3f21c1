#version 330 core
// Gouraud shading (lab 8.2.2): the vertex normal comes in as an attribute (formula 8.1 when the
// file has none), the whole Phong model is evaluated here, per vertex, with the vector from the
// vertex to the eye; the rasteriser interpolates the colours.
layout (location = 0) in vec3 a_position;
layout (location = 1) in vec3 a_normal;
uniform mat4 u_model;
uniform mat4 u_view;
uniform mat4 u_projection;
// mat3(transpose(inverse(u_model))): normals stay perpendicular under non-uniform scaling.
uniform mat3 u_normal_matrix;
out vec3 v_color;

vec3 shade(vec3 point, vec3 normal);

void main()
{
    vec4 world = u_model * vec4(a_position, 1.0);
    // BEGIN SOLUTION
    // task: Gouraud shading: the whole Phong model per vertex, with the vertex normal taken to world space by the normal matrix; the rasteriser interpolates the colours (8.2.2)
    // starter: v_color = shade(world.xyz, vec3(0.0));
    v_color = shade(world.xyz, u_normal_matrix * a_normal);
    // END SOLUTION
    gl_Position = u_projection * u_view * world;
}
