// Projection models (needs complex.glsl; included only by the MODELS variant of a program): disc points w (|w| < 1) to the screen, in disc radii
// about the image centre, y up. The float64 twin with the formulas' table is tiler/render/models.py;
// ids are its MODEL_NAMES order. A transition blends two models: mix(A(w), B(w), u_model_mix),
// each through its own window (m - pan) * zoom.

uniform int u_model_a;       // model ids
uniform int u_model_b;
uniform float u_model_mix;   // 0: model a only
uniform vec4 u_window_a;     // pan (xy), zoom (z)
uniform vec4 u_window_b;
uniform vec4 u_camera_a;     // hyperboloid: camera y, t, sin tilt, cos tilt; hemisphere: cos, sin, y shift
uniform vec4 u_camera_b;
uniform vec4 u_fit_a;        // hyperboloid: scale, horizon centre (yz)
uniform vec4 u_fit_b;

vec2 catanh(vec2 z) {
    vec2 q = cdiv(vec2(1.0, 0.0) + z, vec2(1.0, 0.0) - z);
    return vec2(0.5 * log(length(q)), 0.5 * atan(q.y, q.x));
}

vec2 model_plane(int id, vec2 w, vec4 cam, vec4 fit) {
    float r2 = dot(w, w);
    if (id == 1) {  // half-plane: z / 2 - i, z = i (1 + w) / (1 - w)
        vec2 q = cdiv(vec2(1.0, 0.0) + w, vec2(1.0, 0.0) - w);
        return 0.5 * vec2(-q.y, q.x) - vec2(0.0, 1.0);
    }
    if (id == 2) return 2.0 * w / (1.0 + r2);                // klein
    if (id == 3) return 1.2732395447351628 * catanh(w);      // band: (4 / pi) artanh w
    if (id == 4) {                                           // hyperboloid, perspective
        vec3 p = vec3(2.0 * w, 1.0 + r2) / (1.0 - r2) - vec3(0.0, cam.x, cam.y);
        float depth = p.y * cam.z + p.z * cam.w;
        vec2 img = vec2(p.x, p.y * cam.w - p.z * cam.z) / depth;
        return fit.x * (img - fit.yz);
    }
    if (id == 5) {                                           // hemisphere, orthographic
        vec3 s = vec3(2.0 * w, 1.0 - r2) / (1.0 + r2);
        return vec2(s.x, s.y * cam.x + s.z * cam.y - cam.z);
    }
    if (id == 6) return w / (1.0 - r2);                      // gans
    if (id == 7) {                                           // azimuthal equidistant
        float t = sqrt(r2);
        return t > 1e-4 ? w * (0.5 * log((1.0 + t) / (1.0 - t)) / t) : w * (1.0 + r2 / 3.0);
    }
    return w;                                                // disc
}

vec2 model_screen(vec2 w) {
    vec2 s = (model_plane(u_model_a, w, u_camera_a, u_fit_a) - u_window_a.xy) * u_window_a.z;
    if (u_model_mix > 0.0) {
        vec2 t = (model_plane(u_model_b, w, u_camera_b, u_fit_b) - u_window_b.xy) * u_window_b.z;
        s = mix(s, t, u_model_mix);
    }
    return s;
}

// |det J| of model id's plane map at w (the area factor), in closed form; < 0 where there is none
// (the hyperboloid's perspective), so the caller differentiates instead.
float model_area(int id, vec2 w, vec4 cam) {
    float r2 = dot(w, w);
    if (id == 0) return 1.0;
    if (id == 1) { vec2 d = vec2(1.0, 0.0) - w; float q = dot(d, d); return 1.0 / (q * q); }
    if (id == 2) { float u = 1.0 + r2; return 4.0 * (1.0 - r2) / (u * u * u); }
    if (id == 3) { vec2 d = vec2(1.0, 0.0) - cmul(w, w); return 1.6211389382774044 / dot(d, d); }
    if (id == 5) {
        float u = 1.0 + r2;
        return 4.0 / (u * u) * abs(-2.0 * w.y * cam.y + (1.0 - r2) * cam.x) / u;
    }
    if (id == 6) { float u = 1.0 - r2; return (1.0 + r2) / (u * u * u); }
    if (id == 7) {
        float t = sqrt(r2);
        float f = t > 1e-4 ? 0.5 * log((1.0 + t) / (1.0 - t)) / t : 1.0 + r2 / 3.0;
        return f / (1.0 - r2);
    }
    return -1.0;
}

// How much wider than in the plain disc a line of constant hyperbolic width through w along the
// disc direction t (unit) is drawn: |det J| / |J t|, J the screen map's Jacobian. |J t| is the
// chord |s2 - s0| / |w2 - w0| of the neighbouring points; det J is in closed form for a plain
// model, else from forward differences at s = model_screen(w) (relative error ~1e-3, invisible).
float model_width_scale(vec2 w, vec2 s, vec2 w0, vec2 w2, vec2 s0, vec2 s2) {
    vec2 dw = w2 - w0;
    float lw = length(dw);
    vec2 t = lw > 1e-12 ? dw / lw : vec2(1.0, 0.0);
    float area = u_model_mix > 0.0 ? -1.0 : model_area(u_model_a, w, u_camera_a);
    if (area >= 0.0 && lw > 1e-12) {
        float zoom = u_window_a.z;
        return area * zoom * zoom / max(length(s2 - s0) / lw, 1e-12);
    }
    float h = 1e-3 * max(1.0 - length(w), 1e-4);
    vec2 dx = (model_screen(w + vec2(h, 0.0)) - s) / h;
    vec2 dy = (model_screen(w + vec2(0.0, h)) - s) / h;
    float det = abs(dx.x * dy.y - dx.y * dy.x);
    return det / max(length(dx * t.x + dy * t.y), 1e-12);
}

// > 0 where the point is seen (< 0: the far side of the hemisphere's dome, hidden behind it)
float model_front(vec2 w) {
    int id = u_model_mix < 0.5 ? u_model_a : u_model_b;
    float m = u_model_mix < 0.5 ? u_model_mix : 1.0 - u_model_mix;
    if (id != 5 || m > 0.0) return 1.0;
    vec4 cam = u_model_mix < 0.5 ? u_camera_a : u_camera_b;
    float r2 = dot(w, w);
    return (-2.0 * w.y * cam.y + (1.0 - r2) * cam.x) / (1.0 + r2);
}
