#version 330 core
// Phong shading per fragment (vjezba8c) with the UVs and the import's tangents (w: handedness) as
// attributes.
layout (location = 0) in vec3 a_position;
layout (location = 1) in vec3 a_normal;
layout (location = 2) in vec2 a_uv;
layout (location = 3) in vec4 a_tangent;

uniform mat4 u_model;
uniform mat4 u_view;
uniform mat4 u_projection;
uniform mat3 u_normal_matrix;

out vec3 v_world;
out vec3 v_normal;
out vec3 v_tangent;
out float v_handedness;
out vec2 v_uv;

void main()
{
    vec4 world = u_model * vec4(a_position, 1.0);
    v_world = world.xyz;
    v_normal = u_normal_matrix * a_normal;
    // Tangents lie in the surface: they follow the model matrix itself, not its inverse transpose.
    v_tangent = mat3(u_model) * a_tangent.xyz;
    // -1 where the texture is mirrored: the bitangent is then -(N x T).
    v_handedness = a_tangent.w;
    // BEGIN SOLUTION
    // task: the UV coordinates of the vertex (attribute 2) on to the fragment shader, interpolated over the triangle (9.1)
    // starter: v_uv = vec2(0.0);
    v_uv = a_uv;
    // END SOLUTION
    gl_Position = u_projection * u_view * world;
}
