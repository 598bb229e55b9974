#version 330
// Small filled copies of the motif (tiles under a few pixels), anti-aliased by coverage: each
// copy is one point sprite, a screen-aligned square over the image of the smallest circle that
// holds the motif (u_circle; plus a pixel), and each fragment looks up how much of it the motif
// covers in a mipmapped texture of the motif's even-odd interior (u_coverage, the square
// |Re z|, |Im z| <= u_box of the central tile's coordinates), at the point that the inverse of
// the tile's map w -> (conj(A) w - B) / (A - conj(B) w) sends the pixel's centre to: the exact
// preimage, however a Möbius map bends the copy. The level is the pixel's own: the inverse's
// derivative is 1 / (A - conj(B) w)^2, so a pixel spans 1 / (u_radius |A - conj(B) w|^2) of the
// motif's units (a copy near the rim is squeezed several times more on its outer side than on
// its inner one). The mipmaps are box averages, so the coverage summed over a copy is its area
// (no fattening). Points are clipped by their centre: the
// renderer widens the viewport by u_margin pixels all round, so that a copy whose centre lies
// just outside the framebuffer (a window of a larger image) still draws its part inside.
// Disc only (the projection models' maps have no such inverse here). Compiled with LOOP defined
// (a ripple's loop of motifs, tiler.render.loop_layer): each sprite also carries its tile's lag
// in steps, and samples layer (u_step - lag) mod u_frames of a texture array, its frame's coverage;
// its square is over its frame's own smallest circle (texel k of u_circles is frame k's).

uniform vec4 u_view;
uniform vec2 u_center;
uniform float u_radius;
uniform vec2 u_viewport;
uniform float u_flip;
uniform float u_box;          // the texture spans [-u_box, u_box]^2
uniform float u_bias;         // mipmap level bias (< 0: texels smaller than the pixel)
uniform float u_margin;       // the viewport reaches this many pixels beyond the framebuffer
#if defined LOOP
uniform sampler2DArray u_coverage;
uniform sampler2D u_circles;  // K x 1: frame k's smallest enclosing circle, centre (xy) and radius (z)
uniform int u_step;           // the loop's step drawn
uniform int u_frames;         // frames in the loop (layers of u_coverage)
#else
uniform sampler2D u_coverage;
uniform vec3 u_circle;        // the motif's smallest enclosing circle: centre (xy), radius (z)
#endif

#if defined VERTEX_SHADER

in vec4 in_ab;       // tile map a (xy), b (zw)
in vec2 in_flags;    // x = 1 for a reflected copy, y = colour index

flat out vec4 v_map;     // view * tile: A (xy), B (zw)
flat out float v_reflected;
flat out vec4 v_color;
#if defined LOOP
in float in_lag;         // the tile's lag, steps (0 .. u_frames - 1)
flat out float v_layer;  // the frame it shows now
#endif

#include "complex.glsl"
#include "palette.glsl"

void main() {
    vec2 a = in_ab.xy, b = in_ab.zw;
    vec2 A = cmul(u_view.xy, a) + cmul(u_view.zw, cconj(b));
    vec2 B = cmul(u_view.xy, b) + cmul(u_view.zw, cconj(a));
#if defined LOOP
    int frame = (u_step - int(in_lag + 0.5) % u_frames + u_frames) % u_frames;
    v_layer = float(frame);
    vec3 circle = texelFetch(u_circles, ivec2(frame, 0), 0).xyz;
#else
    vec3 circle = u_circle;
#endif
    vec2 c0 = in_flags.x > 0.5 ? cconj(circle.xy) : circle.xy;  // (a reflected copy maps conj z)
    float r = circle.z;
    // the image of |z - c0| = r: the map is (A w + b) / (g w + d) of w = z - c0, with b = A c0 + B,
    // g = conj(B), d = conj(B) c0 + conj(A) and A d - b g = 1, which sends |w| = r to the circle of
    // centre (b conj(d) - A conj(g) r^2) / den and radius r / den, den = |d|^2 - |g|^2 r^2 > 0
    vec2 g = cconj(B);
    vec2 bb = cmul(A, c0) + B, d = cmul(g, c0) + cconj(A);
    float den = dot(d, d) - dot(g, g) * r * r;
    vec2 c = (cmul(bb, cconj(d)) - cmul(A, B) * (r * r)) / den;
    vec2 p = u_center + u_radius * c * vec2(1.0, u_flip);
    gl_PointSize = 2.0 * (u_radius * r / den + 1.0);
    v_map = vec4(A, B);
    v_reflected = in_flags.x;
    v_color = palette_color(in_flags.y);
    gl_Position = vec4((p + u_margin) / (u_viewport + 2.0 * u_margin) * 2.0 - 1.0, 0.0, 1.0);
}

#elif defined FRAGMENT_SHADER

flat in vec4 v_map;
flat in float v_reflected;
flat in vec4 v_color;
#if defined LOOP
flat in float v_layer;
#endif
out vec4 f_color;

#include "complex.glsl"

void main() {
    vec2 w = (gl_FragCoord.xy - u_center) / u_radius * vec2(1.0, u_flip);
    vec2 A = v_map.xy, B = v_map.zw;
    vec2 d = A - cmul(cconj(B), w);
    vec2 z = cdiv(cmul(cconj(A), w) - B, d);
    if (v_reflected > 0.5) z = cconj(z);  // a reflected copy is the map of conj(z)
    // texels per pixel here: the texture's texels per unit over the pixels per unit
    float texels = float(textureSize(u_coverage, 0).x) / (2.0 * u_box * u_radius * dot(d, d));
#if defined LOOP
    float coverage = textureLod(u_coverage, vec3(z * (0.5 / u_box) + 0.5, v_layer), log2(texels) + u_bias).r;
#else
    float coverage = textureLod(u_coverage, z * (0.5 / u_box) + 0.5, log2(texels) + u_bias).r;
#endif
    f_color = vec4(v_color.rgb, v_color.a * coverage);
}

#endif
