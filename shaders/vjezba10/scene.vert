#version 330 core
// Pass 2 of lab 10 (formula 10.1): gl_Position = V'2 = pKamera * vKamera * mObjekt * V, and for
// every spotlight V'1 = pIzvor * vIzvor * mObjekt * V as an extra output.
layout (location = 0) in vec3 a_position;
layout (location = 1) in vec3 a_normal;
layout (location = 2) in vec2 a_uv;

uniform mat4 u_model;
uniform mat4 u_view;
uniform mat4 u_projection;
uniform mat3 u_normal_matrix;
uniform mat4 u_light_view[3];
uniform mat4 u_light_projection[3];

out vec3 v_world;
out vec3 v_normal;
out vec2 v_uv;
out vec4 v_light_clip[3];

void main()
{
    vec4 world = u_model * vec4(a_position, 1.0);
    v_world = world.xyz;
    v_normal = u_normal_matrix * a_normal;
    v_uv = a_uv;
    for (int i = 0; i < 3; i++) {
        // BEGIN SOLUTION
        // task: pass 2 also hands on V'1 = pIzvor * vIzvor * mObjekt * V of every spotlight, for the shadow test (10.2, formula 10.1)
        // starter: v_light_clip[i] = vec4(0.0, 0.0, 0.0, 1.0);
        v_light_clip[i] = u_light_projection[i] * u_light_view[i] * world;
        // END SOLUTION
    }
    gl_Position = u_projection * u_view * world;
}
