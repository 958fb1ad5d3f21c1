#version 330 core
// Figure 10.2b: the depth map, linearised so that near is bright. The stored window depth d is
// not linear in the distance; inverting the perspective projection gives the view distance z.
in vec2 v_uv;
uniform sampler2D u_depth;
uniform float u_near;
uniform float u_far;
// Distance shown as black: the scene lies well inside [near, far], so a tighter range shows it.
uniform float u_shown_far;
out vec4 frag_color;

void main()
{
    float d = texture(u_depth, v_uv).r;
    float ndc = 2.0 * d - 1.0;
    float z = 2.0 * u_near * u_far / (u_far + u_near - ndc * (u_far - u_near));
    float bright = clamp(1.0 - (z - u_near) / (u_shown_far - u_near), 0.0, 1.0);
    frag_color = vec4(vec3(bright), 1.0);
}
