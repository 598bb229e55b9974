#version 330
// Filled motif interiors, instanced over tiles: the motif's triangles (central-tile
// coordinates) mapped by each tile's map [[a, b], [conj b, conj a]] (of conj z for a reflected
// copy) and then the view map; each tile takes its colour index's palette colour (lib/palette.glsl).

uniform vec4 u_view;
uniform vec2 u_center;
uniform float u_radius;
uniform vec2 u_viewport;
uniform float u_flip;

#if defined VERTEX_SHADER

in vec2 in_pos;      // motif vertex
in vec4 in_ab;       // per instance: tile map a (xy), b (zw)
in vec2 in_flags;    // per instance: x = 1 for a reflected copy, y = colour index

flat out vec4 v_color;

#include "complex.glsl"
#include "palette.glsl"
#if defined MODELS  // a projection model: the program variant compiled with MODELS defined
out float v_front;    // < 0: hidden by the model (the hemisphere's far side)
#include "models.glsl"
#endif

void main() {
    vec2 a = in_ab.xy, b = in_ab.zw;
    vec2 A = cmul(u_view.xy, a) + cmul(u_view.zw, cconj(b));
    vec2 B = cmul(u_view.xy, b) + cmul(u_view.zw, cconj(a));
    vec2 z = in_flags.x > 0.5 ? cconj(in_pos) : in_pos;
    vec2 w = mobius(A, B, z);
#if defined MODELS
    v_front = model_front(w);
    w = model_screen(w);
#endif
    vec2 p = u_center + u_radius * w * vec2(1.0, u_flip);
    v_color = palette_color(in_flags.y);
    gl_Position = vec4(p / u_viewport * 2.0 - 1.0, 0.0, 1.0);
}

#elif defined FRAGMENT_SHADER

flat in vec4 v_color;
#if defined MODELS
in float v_front;
#endif
out vec4 f_color;

void main() {
#if defined MODELS
    if (v_front < 0.0) discard;
#endif
    f_color = v_color;
}

#endif
