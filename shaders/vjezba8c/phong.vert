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
    v_normal = u_normal_matrix * a_normal;
    gl_Position = u_projection * u_view * world;
}
