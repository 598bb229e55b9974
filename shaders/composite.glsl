#version 330
// Lays the line layers over the picture in one full-screen pass. The coverage texture holds,
// per pixel, the MAX-blended coverage of the tiling edges (g), the motif outlines (r) and the
// boundary circle (b); they are stacked in that order (edges lowest), each in its colour, and
// the result is written premultiplied for blending with (ONE, ONE_MINUS_SRC_ALPHA).

uniform sampler2D u_coverage_tex;
uniform vec4 u_line_color;
uniform vec4 u_edge_color;
uniform vec4 u_ring_color;

#if defined VERTEX_SHADER

void main() {
    vec2 corner = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
    gl_Position = vec4(corner * 2.0 - 1.0, 0.0, 1.0);
}

#elif defined FRAGMENT_SHADER

out vec4 f_color;

void main() {
    vec4 c = texelFetch(u_coverage_tex, ivec2(gl_FragCoord.xy), 0);
    float ae = c.g * u_edge_color.a, al = c.r * u_line_color.a, ar = c.b * u_ring_color.a;
    vec3 rgb = u_edge_color.rgb * ae;
    rgb = u_line_color.rgb * al + (1.0 - al) * rgb;
    rgb = u_ring_color.rgb * ar + (1.0 - ar) * rgb;
    float alpha = 1.0 - (1.0 - ae) * (1.0 - al) * (1.0 - ar);
    f_color = vec4(rgb, alpha);
}

#endif
