#version 330
// Thick anti-aliased closed polylines, instanced over tiles, in one pass.
// A strip is quads, each over a run of up to 3 consecutive segments of the curve
// (tiler.render.layers.line_arrays: runs that turn by at most 1 radian in all, and a segment at
// a sharper joint alone; one segment a quad in the projection models, whose maps are not
// conformal). A quad's four
// vertices are its first and last points pushed out along their miters (the bisector of the
// curve's neighbouring segments' normals), so consecutive quads meet on the miter line at their
// joint: no gap and no overlap (an overlap would blend the anti-aliased rim twice and darken
// it); the corners are pushed out by the half width and ramp plus the run's points' deviation
// from its chord, so the quad holds its segments' whole band. Everything is done in screen
// space after mapping: the tile map [[a, b], [conj b, conj a]] (a = in_ab.xy, b = in_ab.zw),
// applied to z (or conj z for a reflected copy), then the view u_view. Every vertex carries the
// run's points, which reach the fragment shader as flat varyings: it measures the exact distance
// to the nearest of the run's segments and turns it into coverage, so no glLineWidth and no MSAA
// are needed for smooth edges. (One quad per segment drew the same pixels with three times the
// triangles; on llvmpipe each small triangle's set-up costs about half a microsecond.) Compiled
// with RIM defined, it also draws the fill's 1 px
// anti-aliasing rim in the tile's palette colour under the outline, composited in one pass:
// premultiplied output, blended with (ONE, ONE_MINUS_SRC_ALPHA), the same as the rim blended
// first and the outline over it (the renderer uses it for copies whose thin outline does not
// hide the fill's aliased edge).

uniform vec4 u_view;         // view map: a (xy), b (zw)
uniform vec2 u_center;       // disc centre, window pixels
uniform float u_radius;      // disc radius, pixels
uniform vec2 u_viewport;     // framebuffer size, pixels
uniform float u_flip;        // -1: first image row = top (read-back); +1: window orientation
uniform float u_width;       // line width at the disc centre, pixels
uniform int u_hyperbolic;    // 1: width scaled by (1 - |z|^2), the conformal factor relative to 0
uniform int u_color_mode;    // 0: u_color; 1: the palette colour of the colour index
uniform vec4 u_color;

#if defined VERTEX_SHADER

in vec4 in_prev_cur;  // the corner's previous point (xy) and the corner (zw), central-tile coordinates
in vec2 in_next;      // the corner's next point
in vec4 in_quad01;    // the quad's points 0 and 1 (of 4, the last repeated where it has fewer segments)
in vec4 in_quad23;    // its points 2 and 3
in float in_side;     // -1 or +1: which side of the line this vertex lies on
in vec4 in_ab;        // per instance: tile map a (xy), b (zw)
in vec2 in_flags;     // per instance: x = 1 for a reflected copy, y = colour index

flat out vec4 v_quad01;  // the quad's points in window pixels: 0 and 1
flat out vec4 v_quad23;  // 2 and 3
// x: half the drawn width, pixels; y: fade of sub-pixel widths. One vec2, not two floats: llvmpipe
// sets up every varying slot of every triangle
out vec2 v_width;
flat out vec4 v_color;

#include "complex.glsl"
#include "palette.glsl"
#if defined MODELS  // a projection model: the program variant compiled with MODELS defined
out float v_front;    // < 0: hidden by the model (the hemisphere's far side)
#include "models.glsl"
#endif

vec2 unit(vec2 v, vec2 fallback) {
    float len = length(v);
    return len > 1e-6 ? v / len : fallback;
}

void main() {
    // compose view * tile once: A = Va a + Vb conj(b), B = Va b + Vb conj(a)
    vec2 a = in_ab.xy, b = in_ab.zw;
    vec2 A = cmul(u_view.xy, a) + cmul(u_view.zw, cconj(b));
    vec2 B = cmul(u_view.xy, b) + cmul(u_view.zw, cconj(a));
    vec2 z0 = in_prev_cur.xy, z1 = in_prev_cur.zw, z2 = in_next;
    vec2 y0 = in_quad01.xy, y1 = in_quad01.zw, y2 = in_quad23.xy, y3 = in_quad23.zw;
    if (in_flags.x > 0.5) {
        z0 = cconj(z0); z1 = cconj(z1); z2 = cconj(z2);
        y0 = cconj(y0); y1 = cconj(y1); y2 = cconj(y2); y3 = cconj(y3);
    }
    vec2 w1 = mobius(A, B, z1);

    float width = u_width;
    if (u_hyperbolic == 1) {
        float r = length(w1);
        width *= (1.0 - r) * (1.0 + r);
    }
    vec2 flip = vec2(1.0, u_flip);
#if defined MODELS
    // the model's local scale across the line goes on the width (models.glsl)
    vec2 w0 = mobius(A, B, z0), w2 = mobius(A, B, z2);
    vec2 s0 = model_screen(w0), s1 = model_screen(w1), s2 = model_screen(w2);
    if (u_hyperbolic == 1) width *= model_width_scale(w1, s1, w0, w2, s0, s2);
    v_front = model_front(w1);
    vec2 p0 = u_center + u_radius * s0 * flip;
    vec2 p1 = u_center + u_radius * s1 * flip;
    vec2 p2 = u_center + u_radius * s2 * flip;
    vec2 q0 = u_center + u_radius * model_screen(mobius(A, B, y0)) * flip;
    vec2 q1 = u_center + u_radius * model_screen(mobius(A, B, y1)) * flip;
    vec2 q2 = u_center + u_radius * model_screen(mobius(A, B, y2)) * flip;
    vec2 q3 = u_center + u_radius * model_screen(mobius(A, B, y3)) * flip;
#else
    vec2 p0 = u_center + u_radius * mobius(A, B, z0) * flip;
    vec2 p1 = u_center + u_radius * w1 * flip;
    vec2 p2 = u_center + u_radius * mobius(A, B, z2) * flip;
    vec2 q0 = u_center + u_radius * mobius(A, B, y0) * flip;
    vec2 q1 = u_center + u_radius * mobius(A, B, y1) * flip;
    vec2 q2 = u_center + u_radius * mobius(A, B, y2) * flip;
    vec2 q3 = u_center + u_radius * mobius(A, B, y3) * flip;
#endif
    // sub-pixel lines: drawn 1 px wide with their coverage as alpha, gone below ~1/4 px
    float half_width = 0.5 * max(width, 1.0);
    v_width = vec2(half_width, min(width, 1.0) * smoothstep(0.25, 0.5, width));
    float ext = half_width + 1.0;  // half width + the anti-aliasing ramp

    vec2 t1 = unit(p2 - p1, vec2(1.0, 0.0));
    vec2 t0 = unit(p1 - p0, t1);
    vec2 n0 = vec2(-t0.y, t0.x), n1 = vec2(-t1.y, t1.x);
    vec2 miter = unit(n0 + n1, n1);
    // the quad's chord, and how far its points stray from it on this vertex's side
    float chord = length(q3 - q0);
    vec2 tc = unit(q3 - q0, t1);
    vec2 nc = vec2(-tc.y, tc.x);
    float dev = max(max(dot(q1 - q0, nc) * in_side, dot(q2 - q0, nc) * in_side), 0.0);
    // the miter's length keeps the quad ext + dev wide of its chord; limited at sharp turns, and
    // so that the inner corner does not pass the quad's other end (a fold: each quad has corners
    // of its own, so its own length is the limit)
    float reach = ext + dev;
    float scale = reach / max(dot(miter, nc), 0.35);
    float along = abs(dot(miter, tc));
    if (scale * along > chord) scale = max(chord / max(along, 1e-6), reach);
    vec2 pos = p1 + miter * (in_side * scale);
    v_quad01 = vec4(q0, q1);
    v_quad23 = vec4(q2, q3);

    vec4 color = u_color;
#if defined RIM
    color = palette_color(in_flags.y);  // the rim's; the outline's is u_color
#else
    if (u_color_mode == 1) color = palette_color(in_flags.y);
#endif
    v_color = color;
    gl_Position = vec4(pos / u_viewport * 2.0 - 1.0, 0.0, 1.0);
}

#elif defined FRAGMENT_SHADER

flat in vec4 v_quad01;
flat in vec4 v_quad23;
in vec2 v_width;  // half width, sub-pixel fade
flat in vec4 v_color;
#if defined MODELS
in float v_front;
#endif
out vec4 f_color;

// squared distance from p to the segment a -> b
float segment2(vec2 p, vec2 a, vec2 b) {
    vec2 d = b - a, e = p - a;
    float h = clamp(dot(e, d) / max(dot(d, d), 1e-12), 0.0, 1.0);
    vec2 f = e - d * h;
    return dot(f, f);
}

void main() {
#if defined MODELS
    if (v_front < 0.0) discard;
#endif
    vec2 p = gl_FragCoord.xy;
    float dist = sqrt(min(min(segment2(p, v_quad01.xy, v_quad01.zw), segment2(p, v_quad01.zw, v_quad23.xy)),
                          segment2(p, v_quad23.xy, v_quad23.zw)));
    float coverage = clamp(v_width.x + 0.5 - dist, 0.0, 1.0);
#if defined RIM
    float rim = v_color.a * clamp(1.0 - dist, 0.0, 1.0);  // a 1 px line's coverage
    float line = u_color.a * v_width.y * coverage;
    f_color = vec4(line * u_color.rgb + (1.0 - line) * rim * v_color.rgb, line + (1.0 - line) * rim);
#else
    f_color = vec4(v_color.rgb, v_color.a * v_width.y * coverage);
#endif
}

#endif
