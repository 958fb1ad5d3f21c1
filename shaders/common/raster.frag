#version 330 core
// One texel per raster fragment; the texture uses NEAREST filtering, so each fragment is a
// sharp square on screen.
in vec2 uv;
out vec4 color;

uniform sampler2D raster;

void main() {
    color = vec4(texture(raster, uv).rgb, 1.0);
}
