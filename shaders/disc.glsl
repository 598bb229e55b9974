#version 330
// The background and the disc's interior in one full-screen triangle (no vertex buffer):
// the disc's edge is anti-aliased by its distance in pixels from the centre.

uniform vec2 u_center;       // disc centre, window pixels
uniform float u_radius;      // disc radius, pixels
uniform vec4 u_background;   // outside the disc
uniform vec4 u_disc;         // inside the disc

#if defined VERTEX_SHADER

void main() {
    vec2 corner = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
    gl_Position = vec4(corner * 2.0 - 1.0, 0.0, 1.0);
}

#elif defined FRAGMENT_SHADER

out vec4 f_color;

void main() {
    float r = length(gl_FragCoord.xy - u_center);
    float inside = clamp(u_radius - r + 0.5, 0.0, 1.0);
    f_color = mix(u_background, u_disc, inside);
}

#endif
