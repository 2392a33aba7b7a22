#version 450
// A panel picture (ui/viewer/picture_layer.cpp): one quad, two triangles from the vertex index,
// over `rect` in normalized device coordinates (x0, y0, x1, y1), drawn inside Dear ImGui's
// frame so that what ImGui draws later (a combo's popup, a tooltip) covers it.
layout(push_constant) uniform Quad {
    vec4 rect;
} quad;

layout(location = 0) out vec2 uv;

void main() {
    const vec2 corners[6] = vec2[](vec2(0, 0), vec2(1, 0), vec2(0, 1), vec2(1, 0), vec2(1, 1), vec2(0, 1));
    uv = corners[gl_VertexIndex];
    gl_Position = vec4(mix(quad.rect.xy, quad.rect.zw, uv), 0, 1);
}
