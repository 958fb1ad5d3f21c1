#version 330 core
// Phong shading (lab 8.2.3), step 1: the point and its normal in world space, to be interpolated.
layout (location = 0) in vec3 a_position;
layout (location = 1) in vec3 a_normal;
uniform mat4 u_model;
uniform mat4 u_view;
uniform mat4 u_projection;
// mat3(transpose(inverse(u_model))): normals stay perpendicular under non-uniform scaling.
uniform mat3 u_normal_matrix;
out vec3 v_world;
out vec3 v_normal;

void main()
{
    vec4 world = u_model * vec4(a_position, 1.0);
    v_world = world.xyz;
    // BEGIN SOLUTION
    // task: Phong shading: the vertex normal to world space by the normal matrix, for the rasteriser to interpolate; the fragment shader evaluates the Phong model with it (8.2.3, Naputci)
    // starter: v_normal = vec3(0.0);
    v_normal = u_normal_matrix * a_normal;
    // END SOLUTION
    gl_Position = u_projection * u_view * world;
}
