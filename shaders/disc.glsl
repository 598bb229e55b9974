#version 330
// The background outside the disc. The renderer clears to the disc's colour and then draws
// only the region outside the circle, in window pixels (tiler.render.background): a thin ring
// about the circle, whose edge is anti-aliased by each pixel's distance from the centre, and,
// compiled with OUTSIDE defined, flat rectangles further out in the background colour (no
// arithmetic per pixel: on llvmpipe the distance costs ~3.5x a constant colour). A projection
// model's outside is drawn flat too.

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
#if defined OUTSIDE
    f_color = u_background;
#else
    float r = length(gl_FragCoord.xy - u_center);
    float inside = clamp(u_radius - r + 0.5, 0.0, 1.0);
    f_color = mix(u_background, u_disc, inside);
#endif
}

#endif
