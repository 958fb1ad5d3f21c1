#version 330 core
// The Phong model of chapter 8, evaluated per fragment:
//   ambient  = Ia * ka             (times the AO map when on)
//   diffuse  = Id * kd * max(0, n.l)   with kd from the diffuse texture instead of Kd (lab 9)
//   specular = Is * ks * max(0, r.v)^n (n from the glossiness map when on)
struct Material {
    vec3 ambient;
    vec3 diffuse;
    vec3 specular;
    float shininess;
};
struct Light {
    vec3 position;
    vec3 ambient;
    vec3 diffuse;
    vec3 specular;
};

in vec3 v_world;
in vec3 v_normal;
in vec3 v_tangent;
in float v_handedness;
in vec2 v_uv;

uniform Material u_material;
uniform Light u_light;
uniform vec3 u_eye;
uniform sampler2D u_diffuse_map;
uniform sampler2D u_ao_map;
uniform sampler2D u_gloss_map;
uniform sampler2D u_normal_map;
uniform sampler2D u_height_map;
uniform bool u_use_diffuse_map;
uniform bool u_use_ao;
uniform bool u_use_gloss;
uniform bool u_use_normal_map;
uniform bool u_use_parallax;
uniform float u_parallax_scale;

out vec4 frag_color;

void main()
{
    vec3 n = normalize(v_normal);
    vec3 v = normalize(u_eye - v_world);
    // BEGIN SOLUTION
    // task: the tangent frame of the normal and parallax maps: T made orthogonal to N (Gram-Schmidt), B = N x T flipped by the handedness; no frame (has_frame false) where the model has no tangents (9, extra tasks _Normal.png and _Height.png)
    // starter: bool has_frame = false;
    // starter: mat3 tbn = mat3(1.0);
    // The tangent frame: T made orthogonal to N (Gram-Schmidt), B completes it with the
    // handedness the import found (mirrored UVs flip it). A model without tangents (no uvs) has
    // none, and the tangent-space maps are skipped.
    vec3 t = v_tangent - dot(v_tangent, n) * n;
    bool has_frame = dot(t, t) > 1e-8;
    mat3 tbn = mat3(1.0);
    if (has_frame) {
        t = normalize(t);
        tbn = mat3(t, cross(n, t) * (v_handedness < 0.0 ? -1.0 : 1.0), n);
    }
    // END SOLUTION

    vec2 uv = v_uv;
    // BEGIN SOLUTION
    // task: parallax mapping while u_use_parallax: the UVs shifted toward the viewer by the view direction's tangent-plane part times the height map's (h - 0.5) and u_parallax_scale (9, extra task _Height.png, 0.7 points)
    if (u_use_parallax && has_frame) {
        // Parallax mapping with offset limiting (Welsh): a high texel is seen shifted toward the
        // viewer, by the view direction's tangent-plane part times the height (centred on 0.5).
        vec3 v_tangent_space = transpose(tbn) * v;
        float h = texture(u_height_map, uv).r;
        uv += v_tangent_space.xy * (h - 0.5) * u_parallax_scale;
    }
    // END SOLUTION
    // BEGIN SOLUTION
    // task: normal mapping while u_use_normal_map: the normal from the normal map (rgb * 2 - 1) in the tangent frame (9, extra task _Normal.png, 0.5 points)
    if (u_use_normal_map && has_frame) {
        vec3 mapped = texture(u_normal_map, uv).rgb * 2.0 - 1.0;
        n = normalize(tbn * mapped);
    }
    // END SOLUTION

    // BEGIN SOLUTION
    // task: the diffuse colour from the texture (sampler2D, texture()) at the interpolated UVs instead of the material's Kd, while u_use_diffuse_map (9.1)
    // starter: vec3 kd = u_material.diffuse;
    vec3 kd = u_use_diffuse_map ? texture(u_diffuse_map, uv).rgb : u_material.diffuse;
    // END SOLUTION
    // BEGIN SOLUTION
    // task: ambient occlusion while u_use_ao: the ambient term times the AO map's value (9, extra task _Ao.png, 0.3 points)
    // starter: float ao = 1.0;
    float ao = u_use_ao ? texture(u_ao_map, uv).r : 1.0;
    // END SOLUTION
    // BEGIN SOLUTION
    // task: glossiness while u_use_gloss: the specular exponent from the glossiness map, 0..1 to 2..256 on a log scale, exp2(1 + 7 g) (9, extra task _Glossiness.png, 0.3 points)
    // starter: float shininess = u_material.shininess;
    // Glossiness 0..1 to an exponent 2..256 on a log scale, as glossiness maps are authored.
    float shininess = u_use_gloss ? exp2(1.0 + 7.0 * texture(u_gloss_map, uv).r) : u_material.shininess;
    // END SOLUTION

    // BEGIN SOLUTION
    // task: the Phong model per fragment as in lab 8 (8.2.3), with kd, the ambient term times ao and the exponent shininess from above (9.1: "nastavno na ... Phongovo sjenčanje")
    // starter: frag_color = vec4(kd, 1.0);
    vec3 l = normalize(u_light.position - v_world);
    float nl = max(dot(n, l), 0.0);
    vec3 ambient = u_light.ambient * u_material.ambient * ao;
    vec3 diffuse = u_light.diffuse * kd * nl;
    vec3 specular = vec3(0.0);
    if (nl > 0.0) {
        vec3 r = reflect(-l, n);
        specular = u_light.specular * u_material.specular * pow(max(dot(r, v), 0.0), shininess);
    }
    frag_color = vec4(ambient + diffuse + specular, 1.0);
    // END SOLUTION
}
