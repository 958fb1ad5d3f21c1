#version 330 core
// Per-fragment Phong lighting (chapter 8) by up to three spotlights, each with a shadow map.
// A fragment outside a light's cone, or farther from it than the depth its map stored, gets
// nothing from that light: the ambient term alone remains.
struct Material {
    vec3 ambient;
    vec3 diffuse;
    vec3 specular;
    float shininess;
};
struct Spot {
    vec3 position;
    vec3 direction;   // normalised axis of the cone
    float cos_cutoff; // cos of the half opening angle
    vec3 diffuse;
    vec3 specular;
};

in vec3 v_world;
in vec3 v_normal;
in vec2 v_uv;
in vec4 v_light_clip[3];

uniform Material u_material;
uniform Spot u_spots[3];
uniform int u_spot_count;
uniform vec3 u_ambient;
uniform vec3 u_eye;
uniform bool u_textured;
uniform sampler2D u_diffuse_map;
// GLSL 3.30 indexes sampler arrays with constants only, so three samplers, passed to a function.
uniform sampler2D u_shadow_map0;
uniform sampler2D u_shadow_map1;
uniform sampler2D u_shadow_map2;
uniform bool u_shadows;
uniform bool u_pcf;
uniform float u_bias;

out vec4 frag_color;

// 1 when the depth `current` (the fragment seen from the light) is not behind the depth the map
// stored at uv, else 0.
float lit_at(sampler2D map, vec2 uv, float current)
{
    // BEGIN SOLUTION
    // task: the shadow test: in shadow (0) when the fragment is farther from the light than the depth the map stored at uv, else lit (1) (10.1, 10.2)
    // starter: return 1.0;
    return current > texture(map, uv).r ? 0.0 : 1.0;
    // END SOLUTION
}

// 1 when the light reaches the fragment, 0 in shadow, in between at a PCF-softened edge.
float lit_fraction(sampler2D map, vec4 light_clip)
{
    if (!u_shadows) {
        return 1.0;
    }
    // BEGIN SOLUTION
    // task: V'1 to the depth map: divide by w, NDC [-1, 1] to texture coordinates and window depth in [0, 1]; beyond the light's far plane counts as lit (10.2)
    // starter: vec3 p = vec3(0.5);
    // Clip space -> NDC [-1, 1] -> texture coordinates and window depth in [0, 1].
    vec3 p = light_clip.xyz / light_clip.w * 0.5 + 0.5;
    if (p.z > 1.0) {
        return 1.0; // beyond the light's far plane: no information, count it lit
    }
    // END SOLUTION
    // BEGIN SOLUTION
    // task: shadow acne: the fragment's depth minus the constant bias u_bias before the comparison (10.2, extra task: the artefacts, 1.0 point)
    // starter: float current = p.z;
    float current = p.z - u_bias;
    // END SOLUTION
    if (!u_pcf) {
        return lit_at(map, p.xy, current);
    }
    // BEGIN SOLUTION
    // task: percentage-closer filtering: the mean of the 3x3 comparisons around the texel, softening the staircase of the map's texels (10.2, extra task: the artefacts, 1.0 point)
    // starter: return lit_at(map, p.xy, current);
    vec2 texel = 1.0 / vec2(textureSize(map, 0));
    float lit = 0.0;
    for (int x = -1; x <= 1; x++) {
        for (int y = -1; y <= 1; y++) {
            lit += lit_at(map, p.xy + vec2(x, y) * texel, current);
        }
    }
    return lit / 9.0;
    // END SOLUTION
}

// Diffuse + specular of spotlight i: Id*kd*max(0, n.l) + Is*ks*max(0, r.v)^n, times `lit`.
vec3 spot_light(int i, float lit, vec3 n, vec3 v, vec3 kd)
{
    // BEGIN SOLUTION
    // task: spotlight i: nothing outside its cone (cos_cutoff) or in full shadow, else the Phong model's diffuse and specular terms times the lit fraction, so a shadowed fragment keeps the ambient term only (10.2)
    // starter: return u_spots[i].diffuse * kd;
    vec3 l = normalize(u_spots[i].position - v_world);
    if (dot(-l, u_spots[i].direction) < u_spots[i].cos_cutoff || lit <= 0.0) {
        return vec3(0.0);
    }
    float nl = max(dot(n, l), 0.0);
    vec3 diffuse = u_spots[i].diffuse * kd * nl;
    vec3 specular = vec3(0.0);
    if (nl > 0.0) {
        vec3 r = reflect(-l, n);
        specular = u_spots[i].specular * u_material.specular * pow(max(dot(r, v), 0.0), u_material.shininess);
    }
    return lit * (diffuse + specular);
    // END SOLUTION
}

void main()
{
    // The texture replaces Kd, as in lab 9 (9.1), and only Kd: the ambient term is Ia * ka (8.2),
    // all that a shadowed fragment keeps (10.2).
    // BEGIN SOLUTION
    // task: the diffuse colour kd from the body's diffuse texture at its UVs instead of Kd, as in lab 9 (9.1)
    // starter: vec3 kd = u_material.diffuse;
    vec3 kd = u_textured ? texture(u_diffuse_map, v_uv).rgb : u_material.diffuse;
    // END SOLUTION
    vec3 n = normalize(v_normal);
    vec3 v = normalize(u_eye - v_world);
    vec3 result = u_ambient * u_material.ambient;
    if (u_spot_count > 0) result += spot_light(0, lit_fraction(u_shadow_map0, v_light_clip[0]), n, v, kd);
    // BEGIN SOLUTION
    // task: three spotlights in the primary colours whose light overlaps, each tested against its own shadow map, their terms added (10.2, extra task: 3 reflectors, 1.0 point)
    if (u_spot_count > 1) result += spot_light(1, lit_fraction(u_shadow_map1, v_light_clip[1]), n, v, kd);
    if (u_spot_count > 2) result += spot_light(2, lit_fraction(u_shadow_map2, v_light_clip[2]), n, v, kd);
    // END SOLUTION
    frag_color = vec4(result, 1.0);
}
