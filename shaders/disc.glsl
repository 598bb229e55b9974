#version 330
// The background outside the disc. The renderer clears to the disc's colour and then draws
// only the region outside the circle (a strip from just inside the circle out to the image's
// border, in window pixels), so the cost is ~1/5 of a full-screen pass; the circle's edge is
// anti-aliased by each pixel's distance from the centre.

uniform vec2 u_center;       // disc centre, window pixels
uniform float u_radius;      // disc radius, pixels
uniform vec2 u_viewport;     // framebuffer size, pixels
uniform vec4 u_background;   // outside the disc
uniform vec4 u_disc;         // inside the disc

#if defined VERTEX_SHADER

in vec2 in_pos;  // window pixels

void main() {
    gl_Position = vec4(in_pos / u_viewport * 2.0 - 1.0, 0.0, 1.0);
}

#elif defined FRAGMENT_SHADER

out vec4 f_color;

void main() {
    float r = length(gl_FragCoord.xy - u_center);
    float inside = clamp(u_radius - r + 0.5, 0.0, 1.0);
    f_color = mix(u_background, u_disc, inside);
}

#endif
