#version 330 core
// The Phong model of lab 8 with the exercise's switches, for all three of its programs. GLSL 330
// has no #include, so this one file is linked as its own shader object into the stage that lights,
// which each program names: the geometry stage in vjezba8a (constant shading), the vertex stage
// in vjezba8b (Gouraud) and the fragment stage in vjezba8c (Phong), e.g.
// ShaderStage::Fragment.file("vjezba8c/lighting.glsl"). It uses nothing that only one stage has.
// vjezba8c::LightingOptions::shade is the CPU reference the tests compare with.
struct Light {
    vec3 position;
    vec3 ambient;
    vec3 diffuse;
    vec3 specular;
};
struct Material {
    vec3 ambient;
    vec3 diffuse;
    vec3 specular;
    float shininess;
};
const int MAX_LIGHTS = 3;
uniform Light u_lights[MAX_LIGHTS];
uniform int u_light_count;
uniform Material u_material;
uniform vec3 u_eye;
// 1 or 0 for the ambient, diffuse and specular terms (figure 8.4).
uniform vec3 u_components;
uniform bool u_toon;
uniform float u_roughness;
// 0 clamp, 1 scale by the largest channel, 2 Reinhard.
uniform int u_tone_map;

const float TOON_BANDS = 4.0;
const float TOON_NORMAL_MIX = 0.25;

vec3 safe_normalize(vec3 v)
{
    float len = length(v);
    return len > 0.0 ? v / len : vec3(0.0);
}

// Extra task 2: a rougher surface spreads the highlight, the exponent n (1 - roughness)^2 but never
// below 1 (a flat glow), nor raised for a material whose n is below 1.
float rough_shininess(float shininess, float rough)
{
    // BEGIN SOLUTION
    // task: roughness spreads the highlight: the exponent n (1 - roughness)^2, at least min(n, 1) (8.2, extra task 2: a material parameter such as roughness, 0.5 points)
    // starter: return shininess;
    if (rough > 0.0)
        return max(shininess * (1.0 - rough) * (1.0 - rough), min(shininess, 1.0));
    return shininess;
    // END SOLUTION
}

// Oren-Nayar's factor on Lambert's n.l for roughness sigma (radians); 1 for sigma = 0.
float oren_nayar(float sigma, vec3 n, vec3 l, vec3 v)
{
    // BEGIN SOLUTION
    // task: Oren-Nayar's factor A + B max(0, cos(phi_i - phi_r)) sin(alpha) tan(beta) on Lambert's n.l for roughness sigma (8.2, extra task 2: roughness, 0.5 points)
    // starter: return 1.0;
    float s2 = sigma * sigma;
    float a = 1.0 - 0.5 * s2 / (s2 + 0.33);
    float b = 0.45 * s2 / (s2 + 0.09);
    float nl = clamp(dot(n, l), -1.0, 1.0);
    float nv = clamp(dot(n, v), -1.0, 1.0);
    float cos_phi = max(dot(safe_normalize(l - n * nl), safe_normalize(v - n * nv)), 0.0);
    float ti = acos(nl);
    float tr = acos(max(nv, 0.0));
    return a + b * cos_phi * sin(max(ti, tr)) * tan(min(ti, tr));
    // END SOLUTION
}

// Extra task 1 (figure 8.7): toon shading re-quantises the factors, not the colours, so the
// material's hue stays. d is the diffuse factor (n.l, or Oren-Nayar's), s the specular one.
void toon_factors(float nl, inout float d, inout float s)
{
    // BEGIN SOLUTION
    // task: toon shading: the diffuse factor in TOON_BANDS steps of n.l, the specular factor only 0 or 1 (8.2, extra task 1: another shading method, 0.5 points)
    d *= (ceil(nl * TOON_BANDS) / TOON_BANDS) / nl;
    s = s > 0.5 ? 1.0 : 0.0;
    // END SOLUTION
}

// Extra task 1 (figure 8.7): the world-space normal mixed into the toon colour.
vec3 toon_colour(vec3 c, vec3 n)
{
    // BEGIN SOLUTION
    // task: toon shading: the world-space normal, as a colour n * 0.5 + 0.5, mixed into the colour by TOON_NORMAL_MIX (8.2, extra task 1, 0.5 points)
    // starter: return c;
    return mix(c, n * 0.5 + 0.5, TOON_NORMAL_MIX);
    // END SOLUTION
}

// Extra task 3: the sum of several lights may exceed 1 in a channel (u_tone_map: 0 clamp, 1 scale
// by the largest channel, keeping the hue, 2 Reinhard's c / (1 + c)).
vec3 tone_map(vec3 sum)
{
    // BEGIN SOLUTION
    // task: sums of several lights above 1: u_tone_map 0 clamps each channel, 1 divides by the largest channel when above 1, 2 is Reinhard's c / (1 + c) (8.2, extra task 3: more lights, 1.0 point)
    // starter: return clamp(sum, 0.0, 1.0);
    if (u_tone_map == 1)
        return sum / max(max(max(sum.r, sum.g), sum.b), 1.0);
    else if (u_tone_map == 2)
        return sum / (vec3(1.0) + sum);
    return clamp(sum, 0.0, 1.0);
    // END SOLUTION
}

// The colour at a point in world space with its (not necessarily unit) normal.
vec3 shade(vec3 point, vec3 normal)
{
    // BEGIN SOLUTION
    // task: the Phong model per light and colour channel, Ia ka + Id kd max(0, n.l) + Is ks max(0, r.v)^n with r = 2 (n.l) n - l, nothing but ambient from a light behind the surface, u_components selecting the terms (figure 8.4), the lights summed (chapter 8, 8.2)
    // starter: return u_material.diffuse;
    vec3 n = safe_normalize(normal);
    vec3 v = safe_normalize(u_eye - point);
    float rough = clamp(u_roughness, 0.0, 1.0);
    float shininess = rough_shininess(u_material.shininess, rough);
    vec3 sum = vec3(0.0);
    for (int i = 0; i < MAX_LIGHTS && i < u_light_count; ++i) {
        vec3 l = safe_normalize(u_lights[i].position - point);
        // Ambient: Ia * ka, always.
        vec3 ambient = u_lights[i].ambient * u_material.ambient;
        vec3 diffuse = vec3(0.0);
        vec3 specular = vec3(0.0);
        float nl = dot(n, l);
        // A light behind the surface gives neither diffuse nor specular light.
        if (nl > 0.0) {
            // r = 2 (n.l) n - l points away from the surface; more than 90 deg from v: no highlight.
            float rv = max(dot(2.0 * nl * n - l, v), 0.0);
            float d = nl;
            float s = rv > 0.0 ? pow(rv, shininess) : 0.0;
            if (rough > 0.0)
                d *= oren_nayar(rough, n, l, v);
            if (u_toon)
                toon_factors(nl, d, s);
            diffuse = u_lights[i].diffuse * u_material.diffuse * d;
            specular = u_lights[i].specular * u_material.specular * s;
        }
        sum += ambient * u_components.x + diffuse * u_components.y + specular * u_components.z;
    }
    vec3 c = tone_map(sum);
    if (u_toon)
        c = toon_colour(c, n);
    return c;
    // END SOLUTION
}

// A colour per triangle for figure 8.1: Knuth's multiplicative hash of the primitive's number.
vec3 face_color(int id)
{
    uint h = uint(id + 1) * 2654435761u;
    return vec3(float((h >> 8) & 255u), float((h >> 16) & 255u), float((h >> 24) & 255u)) / 255.0;
}
