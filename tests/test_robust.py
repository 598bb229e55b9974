"""Robustness of the blend on the inputs users bring (issues #10 and #15): curves at the rim,
tiny curves, opposite orientations, hairpins, isometry equivariance, the fallback solver.

Every expectation here is computed independently of the code under test: 50-digit decimal
arithmetic for the geodesic point, a Euclidean SLSQP for tiny curves (near 0 the disc is
Euclidean), the polygon without its spikes for the hairpin rule, the moved blend for
equivariance.
"""

from __future__ import annotations

import math
from decimal import Decimal, getcontext

import mpmath
import numpy as np
import pytest
from scipy.optimize import minimize

import core
from core import closure, disc, examples, polygon, shapes, shooting, to_infinity
from core.blend import Blend, BlendError, Blender, _Pair

METHODS = ("angle", "curvature")


# --- eq. 17 near the boundary ------------------------------------------------------------------

getcontext().prec = 60


class _C:
    """Complex numbers in 60-digit decimals: just what a Möbius map needs."""

    def __init__(self, re, im=Decimal(0)):
        self.re, self.im = Decimal(re), Decimal(im)

    def __add__(self, o):
        return _C(self.re + o.re, self.im + o.im)

    def __sub__(self, o):
        return _C(self.re - o.re, self.im - o.im)

    def __mul__(self, o):
        return _C(self.re * o.re - self.im * o.im, self.re * o.im + self.im * o.re)

    def __truediv__(self, o):
        q = o.re * o.re + o.im * o.im
        return _C((self.re * o.re + self.im * o.im) / q, (self.im * o.re - self.re * o.im) / q)

    def conj(self):
        return _C(self.re, -self.im)

    def abs(self):
        return (self.re * self.re + self.im * self.im).sqrt()


def _geodesic_point_decimal(a: complex, b: complex, t: float) -> complex:
    """Eq. 17 from a in 60 digits: b moved to w (a at 0), then tanh(t d / 2) w/|w| moved back."""
    A = _C(repr(a.real), repr(a.imag))
    B = _C(repr(b.real), repr(b.imag))
    one = _C(1)
    w = (B - A) / (one - A.conj() * B)
    r = w.abs()
    d = ((1 + r) / (1 - r)).ln()  # 2 artanh r, exact in this precision
    x = Decimal(repr(t)) * d  # tanh(x / 2) = (e^x − 1)/(e^x + 1)
    th = (x.exp() - 1) / (x.exp() + 1)
    v = _C(th * w.re / r, th * w.im / r)
    p = (v + A) / (one + A.conj() * v)
    return complex(float(p.re), float(p.im))


def test_start_vertex_on_the_geodesic_for_curves_at_the_rim():
    """Curves moved to |z| = 1 − 1e−9 on opposite sides (hyperbolic distance ≈ 42 apart):
    the start vertex within 1e−7 (hyperbolic) of the true geodesic point for t ∈ [0.9, 1)."""
    c = shapes.get("circle", 48, radius=1.0)
    z0 = to_infinity(c, 0.3, reach=1 - 1e-9)
    z1 = to_infinity(shapes.get("ellipse", 48, radius=1.0), 0.3 + math.pi, reach=1 - 1e-9)
    assert disc.dist(z0[0], z1[0]) > 40
    for method in METHODS:
        for t in (0.9, 0.93, 0.95, 0.99, 0.999, 1 - 1e-6):
            b = core.blend(z0, z1, t, method=method)
            expect = _geodesic_point_decimal(complex(z0[0]), complex(z1[0]), t)
            assert disc.dist(b.vertices[0], expect) < 1e-7, (method, t)
    # and from the other side (t small): the source end is the nearer one
    b = core.blend(z0, z1, 0.05, method="angle")
    assert disc.dist(b.vertices[0], _geodesic_point_decimal(complex(z0[0]), complex(z1[0]), 0.05)) < 1e-7


def test_rim_blend_tolerates_a_tiny_perturbation():
    """Perturbing the input by 1e−16 used to give 'could not be placed in the disc' for t ≥ 0.94."""
    z0 = to_infinity(shapes.get("circle", 48, radius=1.0), 0.3, reach=1 - 1e-9)
    z1 = to_infinity(shapes.get("circle", 48, radius=1.0), 0.3 + math.pi, reach=1 - 1e-9)
    z1p = z1 * (1 - 1e-16)
    for t in (0.94, 0.97, 0.999):
        a = core.blend(z0, z1, t).vertices
        b = core.blend(z0, z1p, t).vertices
        assert np.all(np.abs(b) < 1)
        assert np.max(disc.dist(a, b) / disc.conformal_factor(a)) < 1e-12


# --- tiny curves ---------------------------------------------------------------------------------


def _euclidean_correction(d, delta, turning=1):
    """Eqs. 21–22 in the Euclidean plane (the disc's limit near 0), by SLSQP.

    Edge k leaves in direction ``φ_k = Σ_{j≤k} θ_j``; closed when ``Σ d_k e^{iφ_k} = 0`` and the
    angles add up to ``2π · turning``.
    """
    w = 4.0 / (np.roll(d, 1) + d) ** 2
    scale = d.sum()

    def cons(e):
        th = delta + e
        z = np.sum(d * np.exp(1j * np.cumsum(th))) / scale
        return np.array([z.real, z.imag, th.sum() - 2 * math.pi * turning])

    res = minimize(lambda e: (float(np.sum(w * e * e)) / w.mean(), 2 * w * e / w.mean()), np.zeros(d.size),
                   jac=True, method="SLSQP", constraints=[{"type": "eq", "fun": cons}],
                   options={"ftol": 1e-15, "maxiter": 500})
    assert np.max(np.abs(cons(res.x))) < 1e-10
    return res.x


@pytest.mark.parametrize("r", [1e-9, 1e-12, 1e-300])
@pytest.mark.parametrize("method", METHODS)
def test_tiny_curves_blend_like_the_euclidean_problem(r, method):
    n = 24
    s0 = examples.blob(n, radius=0.5, wobble=0.3)
    s1 = examples.star(n, outer=0.5, inner=0.3)
    z0, z1 = 2 * r * s0, 2 * r * s1
    t = 0.4
    b = core.blend(z0, z1, t, method=method)
    # the expected correction from the scale-free Euclidean problem (any common scale will do)
    e0 = _Pair(z0, z1, method)
    d, delta, _ = closure.interpolate(e0.d0, e0.d1, e0.x0, e0.x1, e0.code, t)
    expect = _euclidean_correction(d / d.sum(), delta)
    np.testing.assert_allclose(b.correction, expect, atol=1e-6)
    assert np.max(np.abs(b.correction)) > 1e-3  # a real correction, not the uncorrected walk
    # the output closes relative to its size and has the interpolated lengths (relative)
    out = polygon.invariants(b.vertices)
    want = (1 - t) * polygon.invariants(z0).lengths + t * polygon.invariants(z1).lengths
    np.testing.assert_allclose(out.lengths, want, rtol=1e-8)
    np.testing.assert_allclose(out.angles, delta + b.correction, atol=1e-8)
    assert b.closure_error <= 1e-12 * want.sum()
    assert not math.isnan(b.objective)


# --- orientation ---------------------------------------------------------------------------------


@pytest.mark.parametrize("name", ["circle", "heart", "flower", "star"])
def test_opposite_orientations_are_refused_naming_correspond(name):
    z = shapes.get(name, 64)
    with pytest.raises(ValueError, match=r"core\.correspond") as info:
        core.blend(z, z[::-1], 0.5)
    assert "clockwise" in str(info.value) and not isinstance(info.value, BlendError)
    with pytest.raises(ValueError, match="opposite"):
        Blender(z[::-1], z)


def test_same_sign_turning_numbers_and_figure_eights_are_allowed():
    s = np.linspace(0, 2 * np.pi, 96, endpoint=False)
    circle = 0.4 * np.exp(1j * s)
    double = 0.3 * np.exp(2j * s) * (1 + 0.2 * np.cos(s))  # winds twice
    eight = 0.5 * np.sin(s) + 0.3j * np.sin(2 * s) + 0.05
    assert polygon.turning_number(circle) == 1
    assert polygon.turning_number(double) == 2
    assert polygon.turning_number(eight) == 0
    assert polygon.turning_number(circle[::-1]) == -1
    for a, b in ((circle, double), (eight, circle), (circle, eight)):
        bl = core.blend(a, b, 0.5)
        assert bl.closure_error <= 1e-10


# --- hairpins ------------------------------------------------------------------------------------


def _spiky(n_spikes: int, outward=True):
    """A counterclockwise circle-like polygon with zero-width spikes (tip angle exactly ±π)."""
    m = 60
    s = 2 * np.pi * np.arange(m) / m
    base = 0.4 * np.exp(1j * s) * (1 + 0.1 * np.cos(3 * s))
    pts, plain = [], []
    where = {int(k * m / n_spikes) + 3 for k in range(n_spikes)}
    for k, p in enumerate(base):
        pts.append(p)
        plain.append(p)
        if k in where:
            tip = p * (1.25 if outward else 0.6)
            pts += [tip, p]
    return np.array(pts), np.array(plain)


@pytest.mark.parametrize("n_spikes", [1, 2, 3])
@pytest.mark.parametrize("outward", [True, False])
def test_hairpins_are_stable_and_keep_the_turning(n_spikes, outward):
    z, plain = _spiky(n_spikes, outward)
    ref = polygon.invariants(z)
    hair = np.abs(np.abs(ref.angles) - np.pi) < 1e-6
    assert hair.sum() == n_spikes
    # the spikes enclose nothing: the total turning is the plain polygon's (Gauss–Bonnet)
    assert ref.angles.sum() == pytest.approx(polygon.invariants(plain).angles.sum(), abs=1e-9)
    assert ref.angles.sum() > 2 * np.pi
    assert polygon.turning_number(z) == 1
    rng = np.random.default_rng(n_spikes)
    for _ in range(6):
        zp = z + 1e-12 * (rng.standard_normal(z.size) + 1j * rng.standard_normal(z.size))
        np.testing.assert_allclose(polygon.invariants(zp).angles, ref.angles, atol=1e-9)


def test_hairpin_blend_does_not_change_under_a_tiny_perturbation():
    z, _ = _spiky(2)
    other = examples.blob(z.size, radius=0.35)
    rng = np.random.default_rng(5)
    base = core.blend(z, other, 0.5, method="angle")
    for _ in range(3):
        zp = z + 1e-15 * (rng.standard_normal(z.size) + 1j * rng.standard_normal(z.size))
        b = core.blend(zp, other, 0.5, method="angle")
        assert abs(b.objective - base.objective) <= 1e-9 * (1 + base.objective)
        assert np.max(np.abs(b.vertices - base.vertices)) < 1e-9


# --- equivariance --------------------------------------------------------------------------------


def _isometry(rng, reach=0.6):
    a = reach * math.sqrt(rng.uniform()) * np.exp(2j * np.pi * rng.uniform())
    rot = np.exp(2j * np.pi * rng.uniform())
    return lambda z: rot * (z + a) / (1 + np.conj(a) * z)


@pytest.mark.parametrize("method", METHODS)
def test_transport_start_commutes_with_isometries(method):
    rng = np.random.default_rng(11)
    z0 = examples.blob(80, radius=0.35, wobble=0.2, center=0.1 - 0.05j)
    z1 = examples.ellipse(80, 0.3, 0.18, center=-0.15 + 0.1j)
    for _ in range(4):
        g = _isometry(rng)
        if max(np.max(np.abs(g(z0))), np.max(np.abs(g(z1)))) > 0.95:
            continue
        for t in (0.3, 0.5, 0.8):
            moved = core.blend(g(z0), g(z1), t, method=method).vertices
            expect = g(core.blend(z0, z1, t, method=method).vertices)
            lam = float(np.max(disc.conformal_factor(expect)))
            assert np.max(np.abs(moved - expect)) <= 1e-8 * (1 + lam)


def test_blend_of_a_curve_and_its_translate_is_the_partial_translate():
    """B = T_D(A) for the translation T along the geodesic through A's start vertex: the blend at t
    is T_{tD}(A) (same invariants, so ε = 0; the start frame is carried along the geodesic)."""
    a = examples.blob(64, radius=0.3, center=0.2 + 0.1j)
    p, direction, dist = complex(a[0]), 2.2, 1.4

    def translate(z, s):
        return core.translate_along(z, direction, s, base=p)

    b = translate(a, dist)
    for t in (0.25, 0.6):
        bl = core.blend(a, b, t, method="angle")
        assert np.max(np.abs(bl.correction)) < 1e-9
        assert np.max(disc.dist(bl.vertices, translate(a, t * dist))) < 1e-9
    # the paper's eq. 18 measures directions against the x-axis and misses it
    paper = core.blend(a, b, 0.6, method="angle", start="paper")
    assert np.max(disc.dist(paper.vertices, translate(a, 0.6 * dist))) > 1e-3


@pytest.mark.parametrize("method", METHODS)
def test_paper_start_is_eq_18(method):
    z0, z1 = examples.pair("ellipse-blob", 64)
    z1 = (z1 + 0.2j) / (1 - 0.2j * z1)
    a0, a1 = polygon.start_direction(z0), polygon.start_direction(z1)
    turn = (a1 - a0 + np.pi) % (2 * np.pi) - np.pi
    for t in (0.2, 0.7):
        b = core.blend(z0, z1, t, method=method, start="paper")
        got = polygon.start_direction(b.vertices)
        assert abs(np.angle(np.exp(1j * (got - (a0 + t * turn))))) < 1e-9
    with pytest.raises(ValueError, match="unknown start 'x'"):
        core.blend(z0, z1, 0.5, start="x")


# --- fallback, messages, folds -------------------------------------------------------------------


def test_fallback_sqp_from_zero_closes_where_no_branch_reaches(monkeypatch):
    z0, z1 = examples.pair("star-heart", 40)
    monkeypatch.setattr(closure.Path, "along", lambda self, end, t: (False, np.zeros(40), np.zeros(3), float("nan")))
    b = core.blend(z0, z1, 0.3, method="angle")
    assert b.closure_error <= 1e-10 and math.isnan(b.branch)
    assert b.iterations > 0
    # a KKT point: W ε is in the row space of a finite-difference Jacobian of the closure equations
    p = _Pair(z0, z1, "angle")
    d, delta, w = closure.interpolate(p.d0, p.d1, p.x0, p.x1, p.code, 0.3)
    f = lambda e: polygon.closure_residual(polygon.closure_matrix(d, delta + e))
    jac = np.array([(f(b.correction + h) - f(b.correction - h)) / 2e-6 for h in 1e-6 * np.eye(40)]).T
    g = w * b.correction
    lam = np.linalg.lstsq(jac.T, -g, rcond=None)[0]
    assert np.max(np.abs(g + jac.T @ lam) / w) < 1e-6
    assert np.max(np.abs(f(b.correction))) < 1e-12


def test_blend_error_message_has_no_nan(monkeypatch):
    monkeypatch.setattr(closure.Path, "along", lambda self, end, t: (False, np.zeros(40), np.zeros(3), float("nan")))
    monkeypatch.setattr(closure, "_from_zero", lambda *a, **k: (False, np.zeros(40), np.zeros(3), float("inf"), 3))
    monkeypatch.setattr(shooting, "SHOOT_MAX_N", 0)  # multiple shooting, the last resort, would close it
    z0, z1 = examples.pair("star-heart", 40)
    with pytest.raises(BlendError) as info:
        core.blend(z0, z1, 0.3)
    assert "nan" not in str(info.value).lower()
    assert "branch" in str(info.value)


def test_turning_from_counts_the_turns_the_vertices_cannot_show():
    """Known curves: a circle winds once, a doubly wound one twice, a figure eight not at all; a
    full turn added to one angle leaves the vertices as they are (R(θ + 2π) = −R(θ)) but is one
    more turn of the tangent; a walk that cannot be placed in the disc is unknown."""
    s = np.linspace(0, 2 * np.pi, 96, endpoint=False)
    rng = np.random.default_rng(5)
    curves = {1: 0.4 * np.exp(1j * s), 2: 0.3 * np.exp(2j * s) * (1 + 0.2 * np.cos(s)),
              0: 0.5 * np.sin(s) + 0.3j * np.sin(2 * s) + 0.05, -1: 0.4 * np.exp(-1j * s)}
    for m, z in curves.items():
        for _ in range(3):  # anywhere in the disc
            a = 0.8 * rng.random() * np.exp(2j * np.pi * rng.random())
            inv = polygon.invariants((z + a) / (1 + np.conj(a) * z))
            assert polygon.turning_from(inv.lengths, inv.angles) == m
            for k, turns in ((0, 1), (17, -1), (50, 2)):
                theta = inv.angles.copy()
                theta[k] += 2 * np.pi * turns
                np.testing.assert_allclose(polygon.rebuild(0j, 0.0, inv.lengths, theta),
                                           polygon.rebuild(0j, 0.0, inv.lengths, inv.angles), atol=1e-12)
                assert polygon.turning_from(inv.lengths, theta) == m + turns
    assert polygon.turning_from(np.full(8, 400.0), np.full(8, 0.1)) is None


@pytest.mark.parametrize("length", [30.0, 40.0, 50.0])
def test_turning_from_a_needle_whose_apex_is_off_float64s_disc(length):
    """A closed hyperbolic triangle with two sides of ``length`` and a base of 1 (the long sides cut
    into 40 edges each), counterclockwise, winds once (exterior angles π − α, π − α, π − γ with
    ``cos α = tanh(1/2) / tanh(L)`` and ``sin(γ/2) = sinh(1/2) / sinh(L)``); its mirror image winds
    −1, whichever vertex the list starts at. At L = 40 walked from the base its apex is at
    ``tanh(20)``, which rounds to 1, as on the far minima of curves of hyperbolic radius 5."""
    alpha = math.acos(math.tanh(0.5) / math.tanh(length))
    gamma = 2.0 * math.asin(math.sinh(0.5) / math.sinh(length))
    k = 40
    theta = np.concatenate([[math.pi - alpha, math.pi - alpha], np.zeros(k - 1), [math.pi - gamma], np.zeros(k - 1)])
    d = np.concatenate([[1.0], np.full(2 * k, length / k)])
    assert abs(np.sum(theta) - 2.0 * math.pi - (math.pi - 2.0 * alpha - gamma)) < 1e-12  # Gauss-Bonnet
    z = polygon.rebuild(0j, 0.0, d, theta)
    if length >= 40.0:
        assert np.max(np.abs(z)) >= 1.0 - 1e-15  # from vertex 0 the apex is on float64's circle
    for shift in (0, 1, 20, 41, 60):
        assert polygon.turning_from(np.roll(d, shift), np.roll(theta, shift)) == 1
        assert polygon.turning_from(np.roll(d, shift), -np.roll(theta, shift)) == -1


def _tripod(arms: tuple[int, ...], width: float = 0.5):
    """A thin tripod: a polygon star-shaped about 0 (so simple, counterclockwise, turning number 1)
    whose three arms, of these hyperbolic lengths at angles 0, 2π/3, 4π/3, are ``width`` wide,
    with vertices 1 apart along each side; its invariants at 60 digits, vertex 0 at arm 0's tip."""
    with mpmath.workdps(60):
        z = []
        for j, length in enumerate(arms):
            phi = 2 * mpmath.pi * j / 3
            def eta(s):
                return mpmath.asinh(width / 2 / mpmath.sinh(s))
            side = [(s, phi - eta(s)) for s in range(1, length)] + [(length, phi)]
            side += [(s, phi + eta(s)) for s in range(length - 1, 0, -1)]
            z += [mpmath.tanh(mpmath.mpf(r) / 2) * mpmath.expj(a) for r, a in side]
        z = z[arms[0] - 1:] + z[:arms[0] - 1]
        n = len(z)

        def direction(p, q):  # of the geodesic from p to q, at p
            return mpmath.arg((q - p) / (1 - mpmath.conj(p) * q))

        d = [2 * mpmath.asinh(abs(z[k] - z[(k + 1) % n]) / mpmath.sqrt((1 - abs(z[k]) ** 2) * (1 - abs(z[(k + 1) % n]) ** 2)))
             for k in range(n)]
        theta = [mpmath.arg(mpmath.expj(direction(z[k], z[(k + 1) % n]) - direction(z[k], z[k - 1]) - mpmath.pi))
                 for k in range(n)]
        return np.array([float(x) for x in d]), np.array([float(x) for x in theta])


def test_turning_from_a_tripod_whose_half_way_vertex_is_off_centre():
    """Arms of 8, 30 and 30, walked from the short arm's tip: the far tips are 38 away, where
    ``tanh(19)`` rounds to 1. The vertices half that distance away lie 11 out on the long arms, 41
    from the other tip, still off float64's disc; the middle of the tripod's diameter (its centre,
    30 from every tip) is not."""
    d, theta = _tripod((8, 30, 30))
    z = polygon.rebuild(0j, 0.0, d, theta)
    assert np.max(np.abs(z)) >= 1.0 - 1e-15
    for shift in (0, 5, 30, 60):
        assert polygon.turning_from(np.roll(d, shift), np.roll(theta, shift)) == 1
        assert polygon.turning_from(np.roll(d, shift), -np.roll(theta, shift)) == -1


def test_last_resorts_refuse_a_closed_polygon_of_another_turning_number(monkeypatch):
    """A closed polygon whose turning number neither end has is another curve: where every last
    resort lands on one, the blend raises, naming it, instead of returning it."""
    z0, z1 = examples.pair("star-heart", 40)
    good = core.blend(z0, z1, 0.3)
    twice = good.correction.copy()
    twice[7] += 2 * np.pi  # the same vertices, S = +I: closed, and one more turn
    monkeypatch.setattr(closure.Path, "along", lambda self, end, t: (False, np.zeros(40), np.zeros(3), float("nan")))
    monkeypatch.setattr(closure, "_from_zero", lambda *a, **k: (True, twice.copy(), np.zeros(3), 1e-15, 3))
    monkeypatch.setattr(shooting, "SHOOT_MAX_N", 0)  # multiple shooting, the last resort, would close it
    with pytest.raises(BlendError, match=r"turns counterclockwise \(turning number 2\).*another curve"):
        core.blend(z0, z1, 0.3)
    monkeypatch.setattr(closure, "_from_zero", lambda *a, **k: (True, good.correction.copy(), np.zeros(3), 1e-15, 3))
    assert np.max(np.abs(core.blend(z0, z1, 0.3).vertices - good.vertices)) < 1e-12


def test_a_real_last_resort_of_another_turning_number_is_refused(monkeypatch):
    """Held-out pair (seed 0 of the robustness benchmark, jagged -> jagged, n = 1370, Alg. 2):
    neither end's branch reaches t = 0.3, and the SQP from ε = 0 closes the polygon only as a
    curve winding another number of times than the two inputs (counted independently from the
    vertices). A branch found around a fold (core.closure.around_fold) closes it as the inputs wind; without
    those branches the last resorts alone give only the other curve, and the blend raises."""
    from tiler.bench import robust

    rng = np.random.default_rng(0)
    pairs = {label: (a, b) for label, a, b in (robust._pair(rng, 2000) for _ in range(40))}
    z0, z1 = pairs["jagged->jagged n=1370"]
    p = _Pair(z0, z1, "curvature")
    ok, eps, _, _, _ = closure._from_zero(p.d0, p.d1, p.x0, p.x1, p.code, 0.3)
    d, delta, w = robust._problem(z0, z1, "curvature", 0.3)
    m = robust._turning(d, delta + eps)
    ends = (polygon.turning_number(z0), polygon.turning_number(z1))
    assert ok and m is not None and m not in ends
    res = core.blend(z0, z1, 0.3, method="curvature")
    assert robust._turning(d, delta + res.correction) in ends and res.closure_error < 1e-9
    monkeypatch.setattr(closure.Path, "_around", lambda self, lo, hi, out: (lo, hi))
    with pytest.raises(BlendError, match="another curve"):
        core.blend(z0, z1, 0.3, method="curvature")


@pytest.mark.parametrize("method", METHODS)
def test_no_folds_means_continuous_in_t(method):
    z0, z1 = examples.pair("ellipse-blob", 60)
    bl = Blender(z0, z1, method=method)
    assert bl.folds == ()
    a = bl.at(0.5).vertices
    b = bl.at(0.5 + 1e-9).vertices
    assert np.max(np.abs(a - b)) < 1e-6
    assert isinstance(bl.at(0.5), Blend) and bl.at(0.25).branch == 0.0 and bl.at(0.75).branch == 1.0


def test_first_run_announces_the_compile_once(monkeypatch, capsys):
    import sys

    blend_module = sys.modules["core.blend"]

    monkeypatch.setattr(blend_module.SOLVER_NOTICE, "announced", False)
    monkeypatch.setattr(blend_module.SOLVER_NOTICE, "cache_is_empty", lambda: True)
    z0, z1 = examples.pair("ellipse-blob", 20)
    core.blend(z0, z1, 0.5)
    core.blend(z0, z1, 0.6)
    err = capsys.readouterr().err
    assert err.count("compiling the closing solver") == 1
    monkeypatch.setattr(blend_module.SOLVER_NOTICE, "announced", False)
    monkeypatch.setattr(blend_module.SOLVER_NOTICE, "cache_is_empty", lambda: False)
    core.blend(z0, z1, 0.5)
    assert capsys.readouterr().err == ""
    assert blend_module.SOLVER_NOTICE.cache_is_empty() is False  # this test run has compiled the kernels


@pytest.mark.slow
def test_branch_stops_at_its_fold_instead_of_returning_a_saddle():
    """A held-out pair (the robustness benchmark's seed 0, star → deep non-convex, n = 145, Alg. 2)
    on which the branch once ran past its fold onto saddles (objective 868 at t = 0.35 where
    another closed solution has 800): every returned correction is now a strict local minimum
    by a dense reduced-Hessian check, and no worse than an independent SQP from ε = 0."""
    from tiler.bench import robust

    rng = np.random.default_rng(0)
    drawn = {label: (a, b) for label, a, b in (robust._pair(rng, 2000) for _ in range(40))}
    z0, z1 = drawn["star->nonconvex n=145"]
    blender = Blender(z0, z1, method="curvature")
    for t in (0.35, 0.5, 0.65):
        b = blender.at(t)
        d, delta, w = robust._problem(z0, z1, "curvature", t)
        assert robust._reduced_hessian_min(d, delta, w, b.correction) > 1e-9
        closed, eps = robust._sqp_from_zero(d, delta, w)
        if closed:
            assert b.objective <= 1.001 * float(np.sum(w * eps**2))


# --- continuation in t ---------------------------------------------------------------------------


def _held_out(label: str):
    from tiler.bench import robust

    rng = np.random.default_rng(0)
    drawn = {name: (a, b) for name, a, b in (robust._pair(rng, 2000) for _ in range(14))}
    return drawn[label]


def test_continuation_stays_on_one_branch_where_two_minima_coexist():
    """A held-out pair (the robustness benchmark's seed 0, deep non-convex → Fourier, n = 147,
    Alg. 2) with two strict local minima for t around 0.36–0.53 (objectives ≈ 600 and ≈ 1900):
    a leg straight from an end once landed on the other one for some t, so the vertices jumped
    by ~0.1 at t ≈ 0.4408, 0.4706, 0.5247 with no listed fold. Bisected here to Δt = 1e−6 across
    those times: no jump, and the Blender and a cold blend agree."""
    z0, z1 = _held_out("nonconvex->fourier n=147")
    bl = Blender(z0, z1, method="curvature")
    assert bl.folds == ()
    for tj in (0.3634022, 0.4408237, 0.4706135, 0.4921139, 0.5247082):
        a = bl.at(tj - 1e-6).vertices
        b = bl.at(tj + 1e-6).vertices
        assert np.max(np.abs(a - b)) < 1e-4
    for t in (0.3634022, 0.45, 0.55):
        assert np.max(np.abs(core.blend(z0, z1, t, method="curvature").vertices - bl.at(t).vertices)) < 1e-9


def test_tangent_at_an_end_is_the_derivative_of_the_branch():
    """The closed-form tangent at t = 0 against a central difference of the followed branch."""
    z0, z1 = examples.pair("star-heart", 40)
    for method in METHODS:
        p = _Pair(z0, z1, method)
        ve, vl = np.empty(40), np.empty(3)
        assert closure._end_tangent(p.d0, p.d1, p.x0, p.x1, p.code, 0.0, ve, vl, *closure.scratch(40))
        h = 1e-4
        path = closure.Path(p.d0, p.d1, p.x0, p.x1, p.code)
        e1 = path.along(0.0, h)[1]
        e2 = path.along(0.0, 2 * h)[1]
        slope = (4 * e1 - e2) / (2 * h)  # one-sided second-order difference from ε(0) = 0
        assert np.max(np.abs(slope - ve)) < 1e-5 * (1 + np.max(np.abs(ve)))


def test_second_order_predictor_is_nearer_the_branch_than_the_tangent():
    """From every node after the first, ``ε_i + h ε'_i + ½ h² ε''_i`` (ε'' from the previous
    node's tangent) predicts the followed branch better than the tangent alone (30% nearer in
    all, and at no node more than 10% farther): star → heart (ε(t) bends), both methods, steps 0.05 and 0.1 in t, against the branch point solved there."""
    z0, z1 = examples.pair("star-heart", 200)
    for method in METHODS:
        p = _Pair(z0, z1, method)
        path = closure.Path(p.d0, p.d1, p.x0, p.x1, p.code)
        branch = path.branch(0.0)
        branch.extent(0.9)
        assert len(branch.nodes) >= 3
        errors = []
        for (tau, e, _, ve, _, _), (ae, _) in zip(branch.nodes[1:], branch.accel[1:]):
            for h in (0.05, 0.1):
                ok, on_branch, _, _ = path.along(0.0, tau + h)
                assert ok
                first = np.sum(np.abs(on_branch - (e + h * ve)))
                second = np.sum(np.abs(on_branch - (e + h * ve + 0.5 * h * h * ae)))
                assert second < 1.1 * first
                errors.append((first, second))
        first, second = np.sum(errors, axis=0)
        assert second < 0.7 * first
