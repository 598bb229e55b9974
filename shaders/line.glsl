#version 330
// Thick anti-aliased polylines, instanced over tiles.
// Each segment p0 -> p1 of a curve (central-tile coordinates) is one quad of four vertices,
// expanded here in screen space to a capsule: half width + 1 px beyond both ends and sides.
// The fragment shader measures the distance to the segment, so consecutive segments overlap
// in round joins (no gaps) and the edge is anti-aliased by coverage, without glLineWidth.
// Overlaps must not darken the anti-aliased rims, so the renderer first reduces a layer to its
// coverage, the MAX (or MIN of 1 - coverage) over its capsules, and lays that over the picture
// in the layer's colour afterwards (see u_coverage).
// Per instance: the tile map [[a, b], [conj b, conj a]] (a = in_ab.xy, b = in_ab.zw), applied
// to z (or to conj z for a reflected copy), then the view map u_view.

uniform vec4 u_view;         // view map: a (xy), b (zw)
uniform vec2 u_center;       // disc centre, window pixels
uniform float u_radius;      // disc radius, pixels
uniform vec2 u_viewport;     // framebuffer size, pixels
uniform float u_flip;        // -1: first image row = top (read-back); +1: window orientation
uniform float u_width;       // line width at the disc centre, pixels
uniform int u_hyperbolic;    // 1: width scaled by (1 - |z|^2), the conformal factor relative to 0
uniform int u_color_mode;    // 0: u_color; 1: u_palette[colour index]
uniform vec4 u_color;
uniform vec4 u_palette[16];
uniform int u_palette_size;
uniform int u_coverage;      // output: 0 colour with coverage as alpha; 1 coverage into u_channel
                             // (MAX-blended texture); 2 alpha = 1 - coverage (MIN-blended alpha
                             // scratch); 3 flat colour, alpha 1 (applied through dst alpha)
uniform vec4 u_channel;

#if defined VERTEX_SHADER

in vec4 in_seg;      // p0 (xy), p1 (zw)
in vec2 in_corner;   // x: 0 at p0, 1 at p1; y: side, -1 or +1
in vec4 in_ab;       // per instance: tile map a (xy), b (zw)
in vec2 in_flags;    // per instance: x = 1 for a reflected copy, y = colour index

out vec2 v_local;        // position in the segment frame, pixels: along from p0, across
flat out float v_len;    // segment length, pixels
flat out vec2 v_half;    // half the drawn width at p0 and p1, pixels
flat out vec2 v_alpha;   // fade of sub-pixel widths at p0 and p1
flat out vec4 v_color;

vec2 cmul(vec2 a, vec2 b) { return vec2(a.x * b.x - a.y * b.y, a.x * b.y + a.y * b.x); }
vec2 cconj(vec2 a) { return vec2(a.x, -a.y); }
vec2 cdiv(vec2 a, vec2 b) { return vec2(a.x * b.x + a.y * b.y, a.y * b.x - a.x * b.y) / dot(b, b); }
vec2 mobius(vec2 a, vec2 b, vec2 z) { return cdiv(cmul(a, z) + b, cmul(cconj(b), z) + cconj(a)); }

void main() {
    // compose view * tile once: A = Va a + Vb conj(b), B = Va b + Vb conj(a)
    vec2 a = in_ab.xy, b = in_ab.zw;
    vec2 A = cmul(u_view.xy, a) + cmul(u_view.zw, cconj(b));
    vec2 B = cmul(u_view.xy, b) + cmul(u_view.zw, cconj(a));
    vec2 z0 = in_seg.xy, z1 = in_seg.zw;
    if (in_flags.x > 0.5) { z0 = cconj(z0); z1 = cconj(z1); }
    vec2 w0 = mobius(A, B, z0), w1 = mobius(A, B, z1);

    // width at each end (so long segments taper like the metric), interpolated per fragment
    vec2 width = vec2(u_width);
    if (u_hyperbolic == 1) {
        vec2 r = vec2(length(w0), length(w1));
        width *= (1.0 - r) * (1.0 + r);
    }
    // sub-pixel lines: drawn 1 px wide with their coverage as alpha, gone below ~1/4 px
    v_alpha = min(width, 1.0) * smoothstep(0.25, 0.5, width);
    v_half = 0.5 * max(width, 1.0);
    float ext = max(v_half.x, v_half.y) + 1.0;

    vec2 flip = vec2(1.0, u_flip);
    vec2 p0 = u_center + u_radius * w0 * flip;
    vec2 p1 = u_center + u_radius * w1 * flip;
    vec2 d = p1 - p0;
    float len = length(d);
    vec2 t = len > 1e-6 ? d / len : vec2(1.0, 0.0);
    vec2 n = vec2(-t.y, t.x);
    vec2 pos = (in_corner.x < 0.5 ? p0 - t * ext : p1 + t * ext) + n * (in_corner.y * ext);
    v_local = vec2(dot(pos - p0, t), in_corner.y * ext);
    v_len = len;

    vec4 color = u_color;
    if (u_color_mode == 1) color = u_palette[int(in_flags.y + 0.5) % u_palette_size];
    v_color = color;
    gl_Position = vec4(pos / u_viewport * 2.0 - 1.0, 0.0, 1.0);
}

#elif defined FRAGMENT_SHADER

in vec2 v_local;
flat in float v_len;
flat in vec2 v_half;
flat in vec2 v_alpha;
flat in vec4 v_color;
out vec4 f_color;

void main() {
    float dx = max(max(-v_local.x, v_local.x - v_len), 0.0);
    float dist = length(vec2(dx, v_local.y));
    float s = v_len > 0.0 ? clamp(v_local.x / v_len, 0.0, 1.0) : 0.0;
    float coverage = clamp(mix(v_half.x, v_half.y, s) + 0.5 - dist, 0.0, 1.0);
    float a = v_color.a * mix(v_alpha.x, v_alpha.y, s) * coverage;
    if (u_coverage == 0) f_color = vec4(v_color.rgb, a);
    else if (u_coverage == 1) f_color = u_channel * a;
    else if (u_coverage == 2) f_color = vec4(0.0, 0.0, 0.0, 1.0 - a);
    else f_color = vec4(v_color.rgb, 1.0);
}

#endif
