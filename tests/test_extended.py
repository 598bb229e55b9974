"""The double-double walk (core.extended) and the descent that uses it (core.descent.descend_extended).

References are independent: a 60-digit mpmath walk written here, and the 60-digit check of the
robustness benchmark (``tiler.bench.robust._precise_check``) for minimality.
"""

from __future__ import annotations

import math
from pathlib import Path

import mpmath
import numpy as np
import pytest

import core
from core import closure, descent, extended, polygon, reference, shapes
from core.blend import _Pair
from tiler.bench import robust

DATA = Path(__file__).parent / "data"


def _stored(name: str, *keys: str) -> tuple:
    """The arrays ``keys`` of ``tests/data/<name>.npz``."""
    z = np.load(DATA / f"{name}.npz")
    return tuple(z[k] for k in keys)


def _mp_walk(d, delta, eps, low):
    """First row of every prefix product, at 60 digits, with the problem data rounded as the solver
    takes them (float64 ``cos, sin(δ/2)``, ``cosh, sinh(d/2)``)."""
    with mpmath.workdps(60):
        a, b = mpmath.mpc(1), mpmath.mpc(0)
        rows = [(a, b)]
        for k in range(d.size):
            r = mpmath.mpc(math.cos(0.5 * delta[k]), math.sin(0.5 * delta[k]))
            r *= mpmath.expj((mpmath.mpf(eps[k]) + mpmath.mpf(low[k])) / 2)
            ch, sh = math.cosh(0.5 * d[k]), math.sinh(0.5 * d[k])
            a2, b2 = r * ch, r * sh
            a, b = a * a2 + b * mpmath.conj(b2), a * b2 + b * mpmath.conj(a2)
            rows.append((a, b))
        return rows


def _large_problem(n: int = 48, radius: float = 4.0, t: float = 0.5, seed: int = 0):
    """A blend problem of large hyperbolic size and a random correction of it (not closed)."""
    z0, z1 = shapes.get("heart", n, radius=radius), shapes.get("circle", n, radius=radius)
    d, delta, w = robust._problem(z0, z1, "angle", t)
    rng = np.random.default_rng(seed)
    return d, delta, w, 0.05 * rng.standard_normal(n), 1e-18 * rng.standard_normal(n)


def test_walk_matches_a_60_digit_walk_where_float64_loses_its_digits():
    d, delta, w, eps, low = _large_problem()
    walk = extended.Walk(d, delta)
    f, jac, _, s1, cmax = walk.evaluate(eps, low)
    assert s1 == complex(walk.pa[-1])
    rows = _mp_walk(d, delta, eps, low)
    a, b = rows[-1]
    ref = np.array([float(b.real), float(b.imag), float(a.imag)])
    scale = max(abs(complex(a)), abs(complex(b)))
    assert cmax > 1e6  # a walk far from its start vertex
    # double-double: about 1e-31 of the walk's size, against ~1e-16 x cmax for float64
    assert np.max(np.abs(f - ref)) <= 1e-28 * scale * cmax
    prefix = np.array([complex(x) for x, _ in rows])
    assert np.allclose(walk.pa, prefix, rtol=1e-15, atol=0.0)
    m = reference._closure(d, delta + eps)  # float64 sequential products
    f64 = np.array([m[0, 1].real, m[0, 1].imag, m[0, 0].imag])
    assert np.max(np.abs(f64 - ref)) > 1e6 * np.max(np.abs(f - ref))  # float64 is far worse here


def test_half_turn_series_is_exact_to_double_double():
    rng = np.random.default_rng(1)
    for x in np.concatenate([rng.uniform(-3.0, 3.0, 20), [0.0, 1e-300, 7.5]]):
        lo = 1e-17 * x
        c, cl, s, sl = extended._half_turn(x, lo)
        with mpmath.workdps(50):
            ref = mpmath.expj((mpmath.mpf(x) + mpmath.mpf(lo)) / 2)
            assert abs((mpmath.mpf(c) + cl) - ref.real) < 1e-31
            assert abs((mpmath.mpf(s) + sl) - ref.imag) < 1e-31


def _mp_generators(rows):
    """``S`` and ``Y_k = [[i c_k/2, y_k], [ȳ_k, −i c_k/2]]`` (``c = |a|² + |b|²``, ``y = −i a b``;
    ``∂S/∂ε_k = Y_k S``) of a 60-digit walk, as mpmath matrices."""
    with mpmath.workdps(60):
        a_n, b_n = rows[-1]
        s = mpmath.matrix([[a_n, b_n], [mpmath.conj(b_n), mpmath.conj(a_n)]])
        ys = []
        for a, b in rows[:-1]:
            c = abs(a) ** 2 + abs(b) ** 2
            y = -1j * a * b
            ys.append(mpmath.matrix([[1j * c / 2, y], [mpmath.conj(y), -1j * c / 2]]))
        return s, ys


def test_hessian_matches_a_60_digit_reference():
    d, delta, w, eps, low = _large_problem(n=20, radius=3.0)
    walk = extended.Walk(d, delta)
    walk.walk(eps, low)
    lam = np.array([0.3, -0.7, 0.2]) * 1e-4
    h = walk.hessian(w, lam)
    s, ys = _mp_generators(_mp_walk(d, delta, eps, low))
    with mpmath.workdps(60):
        ref = np.diag(w).astype(float)
        for j in range(d.size):
            for k in range(j, d.size):
                m = ys[j] * ys[k] * s
                v = float(lam[0] * m[0, 1].real + lam[1] * m[0, 1].imag + lam[2] * m[0, 0].imag)
                ref[j, k] += v
                if k != j:
                    ref[k, j] += v
    assert np.max(np.abs(h - ref)) <= 1e-12 * np.max(np.abs(ref))


def _mp_jacobian(rows):
    """``∂(Re s2, Im s2, Im s1)/∂ε_k`` (n, 3) at 60 digits: the first row of ``Y_k S``."""
    s, ys = _mp_generators(rows)
    with mpmath.workdps(60):
        return [(m[0, 1].real, m[0, 1].imag, m[0, 0].imag) for m in (y * s for y in ys)]


def test_jacobian_and_lagrangian_gradient_match_60_digits():
    d, delta, w, eps, low = _large_problem()
    walk = extended.Walk(d, delta)
    ev = walk.evaluate(eps, low)
    assert ev.cmax > 1e6
    rows = _mp_walk(d, delta, eps, low)
    ref = _mp_jacobian(rows)
    scale = max(abs(complex(rows[-1][0])), abs(complex(rows[-1][1])))  # |S|: this polygon is not closed
    rng = np.random.default_rng(3)
    lam, lam_lo = 1e-2 * rng.standard_normal(3), 1e-19 * rng.standard_normal(3)
    r = extended.lagrangian_gradient(ev, lam, lam_lo, w, eps, low)
    with mpmath.workdps(60):
        err_j = max(abs(mpmath.mpf(ev.jacobian[c, k]) + mpmath.mpf(ev.jacobian_lo[c, k]) - ref[k][c])
                    for k in range(d.size) for c in range(3))
        r_ref = [mpmath.mpf(w[k]) * (mpmath.mpf(eps[k]) + mpmath.mpf(low[k]))
                 + sum(ref[k][c] * (mpmath.mpf(lam[c]) + mpmath.mpf(lam_lo[c])) for c in range(3)) for k in range(d.size)]
        err_r = max(abs(mpmath.mpf(r[k]) - r_ref[k]) for k in range(d.size))
        top = max(abs(x) for x in r_ref)
    size = float(np.max(np.abs(ev.jacobian))) * float(np.max(np.abs(lam)))
    assert float(err_j) <= 1e-28 * scale * ev.cmax  # to double-double; the entries are of order |S| cmax
    assert float(err_r) <= 2.3e-16 * float(top) + 1e-28 * size  # the gradient rounded once


@pytest.fixture(scope="module")
def far_kkt_point():
    """circle → star at hyperbolic radius 5 (n = 256, Alg. 1, t = 0.15): the strict minimum that the
    double-double descent reached (ε = hi + lo), where ``max |P|² = 2.8e14``."""
    return _stored("large_kkt", "d", "delta", "w", "hi", "lo")


def test_multipliers_in_double_double_find_the_kkt_point_float64_cannot(far_kkt_point):
    d, delta, w, hi, lo = far_kkt_point
    ev = extended.Walk(d, delta).evaluate(hi, lo)
    assert ev.cmax > 1e14
    lam, lam_lo, r, z = descent._extended_multipliers(ev, w, hi, lo)
    g = w * (hi + lo)
    stationarity = float(np.max(np.abs(r) / np.max(np.abs(g))))
    # a KKT point by the independent 60-digit check, and by the double-double multipliers
    precise, smallest = robust._precise_check(d, delta, w, hi, lo)
    assert precise <= 1e-8 and smallest > 0.0
    assert stationarity <= 1e-8
    # J^T lam cancels W eps from terms 1e13 times larger ...
    assert float(np.max(np.abs(ev.jacobian).T @ np.abs(lam))) > 1e12 * float(np.max(np.abs(g)))
    # ... so float64's least squares on J rounded once reads no KKT point at all
    lam64 = np.linalg.lstsq(ev.jacobian.T, -g, rcond=None)[0]
    assert float(np.max(np.abs(g + ev.jacobian.T @ lam64))) > 10.0 * descent.STATIONARY_TOL * float(np.max(np.abs(g)))
    # z: an orthonormal basis of the tangent space
    assert np.allclose(z.T @ z, np.eye(d.size - 3), atol=1e-12)
    assert np.max(np.abs((ev.jacobian / np.max(np.abs(ev.jacobian), axis=1)[:, None]) @ z)) < 1e-12


def test_row_space_resolves_gradients_float64_cannot_tell_apart():
    """Far out the three closure gradients are nearly parallel: scaled singular values 1, 7e−15 and
    6e−16 here, as at the minimum of heart → circle at radius 5 (t = 0.7). Rounded to float64, J
    has no digit left in its two weak directions; given in double-double (hi + lo), the row space
    orthogonalised in double-double gives the least-norm solution to float64's rounding."""
    rng = np.random.default_rng(4)
    n = 256
    with mpmath.workdps(50):
        u = mpmath.matrix(np.linalg.qr(rng.standard_normal((3, 3)))[0].tolist())
        v = mpmath.matrix(np.linalg.qr(rng.standard_normal((n, 3)))[0].tolist())
        sigma = mpmath.diag([mpmath.mpf(1), mpmath.mpf("7e-15"), mpmath.mpf("6e-16")])
        a = u * sigma * v.T * mpmath.mpf(2) ** 50  # entries ~1e14, as J's far out
        hi = np.array([[float(a[i, k]) for k in range(n)] for i in range(3)])
        lo = np.array([[float(a[i, k] - mpmath.mpf(hi[i, k])) for k in range(n)] for i in range(3)])
        b = np.array([1e-13, -2e-13, 3e-13])
        ref = a.T * mpmath.lu_solve(a * a.T, mpmath.matrix(b.tolist()))  # aᵀ (a aᵀ)⁻¹ b
        ref = np.array([float(x) for x in ref])
    ev = extended.Evaluation(np.zeros(3), hi, lo, -1.0 + 0.0j, 1.0)
    q, r, sc = extended.row_space(ev)
    assert np.allclose(q.T @ q, np.eye(3), atol=1e-14) and np.all(np.tril(r, -1) == 0.0)
    assert np.all(sc == np.exp2(np.round(np.log2(sc))))  # powers of two: the scaling is exact
    x = q @ descent._solve_upper(r, b * sc, transposed=True)
    assert np.linalg.norm(x - ref) <= 1e-14 * np.linalg.norm(ref)
    # r's diagonal carries the two weak singular values (about 2^50 × 7e-15 and 6e-16 times sc)
    assert 1e-16 < abs(r[2, 2] / r[0, 0]) < 1e-14
    # float64's least norm on J rounded once, by QR as by an SVD without cut-off, is off by O(1)
    qq, rr = np.linalg.qr(hi.T)
    assert np.linalg.norm(qq @ np.linalg.solve(rr.T, b) - ref) > 1e-2 * np.linalg.norm(ref)
    assert np.linalg.norm(np.linalg.lstsq(hi, b, rcond=1e-30)[0] - ref) > 1e-2 * np.linalg.norm(ref)


@pytest.fixture(scope="module")
def far_valley():
    """heart → circle at hyperbolic radius 5 (n = 256, Alg. 1, t = 0.7): the closed polygon the
    solver's last resorts returned before the double-double descent (no KKT point). Its minimum
    lies where ``max |P|² = 6.5e16`` and the scaled closure gradients' singular values are 1.9,
    7e−15 and 6e−16; the descent before they were orthogonalised in double-double did not reach it
    in 6000 steps (0.0532 after 300 s, stationarity 7e−3)."""
    return _stored("far_valley", "d", "delta", "w", "eps")


@pytest.fixture(scope="module")
def valley_minimum(far_valley):
    return descent.descend_extended(*far_valley)


def test_descent_reaches_a_minimum_where_the_closure_gradients_are_nearly_parallel(far_valley, valley_minimum):
    d, delta, w, eps = far_valley
    ok, hi, lo, lam, residual, steps = valley_minimum
    assert ok and steps < 500  # 68 here
    e = hi + lo
    assert np.sum(w * e * e) < 0.4 * np.sum(w * eps * eps)  # 0.0532 from 0.155
    ev = extended.Walk(d, delta).evaluate(hi, lo)
    singular = np.linalg.svd(ev.jacobian / np.max(np.abs(ev.jacobian), axis=1)[:, None], compute_uv=False)
    assert ev.cmax > 1e16 and singular[1] < 1e-13 * singular[0]
    # closed, S = -I as at the start, and a strict local minimum, by the independent 60-digit check
    a, b = _mp_walk(d, delta, hi, lo)[-1]
    assert max(abs(complex(b)), abs(complex(a).imag)) < 1e-11 and complex(a).real < 0.0
    stationarity, smallest = robust._precise_check(d, delta, w, hi, lo)
    assert stationarity <= descent.EXTENDED_MARGIN * descent.STATIONARY_TOL and smallest > 0.0


def test_pull_back_closes_where_the_closure_gradients_are_nearly_parallel(far_valley, valley_minimum, monkeypatch):
    """From that minimum, tangent steps of 1e−5 … 1e−2 in random directions: the pull-back closes
    each of them (within the double-double allowance, and at 60 digits), with S and the turning
    number kept and a correction far smaller than the step. Without the Newton steps onto the
    strongest condition inside each trial it leaves some from 1e−3 on open."""
    d, delta, w, _ = far_valley
    _, hi, lo, _, _, _ = valley_minimum
    walk = extended.Walk(d, delta)
    ev = walk.evaluate(hi, lo)
    z = descent._extended_multipliers(ev, w, hi, lo)[3]
    rng = np.random.default_rng(1)
    directions = [z @ rng.standard_normal(z.shape[1]) for _ in range(3)]
    directions = [u / np.max(np.abs(u)) for u in directions]

    def pulled(size, u):
        return descent._extended_pull_back(walk, w, *extended.add_into(hi, lo, size * u))

    for size in (1e-5, 1e-4, 1e-3, 1e-2):
        for u in directions:
            closed, h2, l2, ev2 = pulled(size, u)
            assert closed and ev2.s1.real < 0.0 and walk.turning(h2, l2) == 1
            assert np.max(np.abs((h2 - hi) + (l2 - lo) - size * u)) < 1e-2 * size
    a, b = _mp_walk(d, delta, h2, l2)[-1]
    assert max(abs(complex(b)), abs(complex(a).imag)) < 1e-11  # the 1e-2 step's landing, at 60 digits
    monkeypatch.setattr(descent, "PULL_BACK_INNER", 0)
    assert not all(pulled(1e-3, u)[0] for u in directions)


def test_add_into_keeps_the_sum_exactly():
    rng = np.random.default_rng(2)
    hi, lo = rng.standard_normal(50), 1e-17 * rng.standard_normal(50)
    step = 1e-9 * rng.standard_normal(50)
    h2, l2 = extended.add_into(hi, lo, step)
    with mpmath.workdps(50):
        for k in range(50):
            exact = mpmath.mpf(hi[k]) + mpmath.mpf(lo[k]) + mpmath.mpf(step[k])
            assert abs(mpmath.mpf(h2[k]) + mpmath.mpf(l2[k]) - exact) <= 1e-31 * abs(exact)
    assert np.all(np.abs(l2) <= 1.2e-16 * np.abs(h2))


@pytest.fixture(scope="module")
def shooting_polygon():
    """heart → circle at hyperbolic radius 5 (n = 256, Alg. 1, t = 1/2): the closed polygon that the
    solver's multiple shooting returned before the double-double descent (no KKT point)."""
    return _stored("large_shooting", "d", "delta", "w", "eps")


@pytest.fixture(scope="module")
def descended(shooting_polygon):
    return descent.descend_extended(*shooting_polygon)


def test_descent_reaches_a_strict_minimum_beyond_float64(shooting_polygon, descended):
    d, delta, w, eps = shooting_polygon
    stationarity, _ = robust._precise_check(d, delta, w, eps, np.zeros_like(eps))
    assert stationarity > 0.5  # the start is no KKT point, by the independent check
    ok, hi, lo, lam, residual, steps = descended
    assert ok and np.all(np.isfinite(lam))
    e = hi + lo
    assert np.sum(w * e * e) < 0.6 * np.sum(w * eps * eps)  # far lower than where it started
    # closed, and a strict local minimum, by the independent 60-digit check
    a, b = _mp_walk(d, delta, hi, lo)[-1]
    assert max(abs(complex(b)), abs(complex(a).imag)) < 1e-15 and complex(a).real < 0.0  # S = -I, as before
    stationarity, smallest = robust._precise_check(d, delta, w, hi, lo)
    assert stationarity <= descent.STATIONARY_TOL and smallest > 0.0
    # float64 cannot see it: the rounded correction's float64 walk misses closure by far more than 1e-8
    m = reference._closure(d, delta + e)
    assert np.max(np.abs([m[0, 1].real, m[0, 1].imag, m[0, 0].imag])) > 1e-7
    assert polygon.turning_from(d, delta + e) == 1


def test_descent_stays_at_the_solvers_strict_minimum():
    """From a minimum the corrector has confirmed, the double-double descent is a second method that
    must agree: it ends where it started, at the same objective."""
    z0, z1 = shapes.get("heart", 64, radius=1.5), shapes.get("star", 64, radius=1.5)
    d, delta, w = robust._problem(z0, z1, "angle", 0.4)
    b = core.blend(z0, z1, 0.4, method="angle")
    assert b.minimal is True and b.correction_low is None
    eps = b.correction
    ok, hi, lo, _, residual, steps = descent.descend_extended(d, delta, w, eps)
    assert ok and residual < 1e-25
    assert np.max(np.abs(hi + lo - eps)) < 1e-9
    assert abs(np.sum(w * (hi + lo) ** 2) - np.sum(w * eps**2)) <= 1e-12 * np.sum(w * eps**2)


def test_finish_places_the_double_double_polygon(shooting_polygon, descended):
    d, delta, w, eps = shooting_polygon
    ok, hi, lo, lam, residual, _ = descended
    assert ok
    z0, z1 = shapes.get("heart", 256, radius=5.0), shapes.get("circle", 256, radius=5.0)
    pair = _Pair(z0, z1, "angle")
    dp, deltap, _ = robust._problem(pair.z0, pair.z1, "angle", 0.5)
    # the stored problem is this pair's: lengths bitwise, angles to an ulp (the invariants kernels,
    # compiled with FMA contraction, round differently in a fresh and in a cached compilation)
    assert np.array_equal(dp, d) and np.max(np.abs(deltap - delta)) <= 4e-16
    res = closure.ClosureResult(hi, lam, d, delta, True, 1, residual, minimal=True, low=lo)
    b = pair.finish(0.5, res)
    assert b.minimal is True and b.correction_low is lo and b.closure_error < 1e-12
    assert np.all(np.abs(b.vertices) < 1.0)
    # the vertices near the start vertex agree with the float64 walk, which is accurate there
    direction = pair.direction(0.5, complex(b.vertices[0]))
    z64 = polygon.rebuild(complex(b.vertices[0]), direction, d, delta + hi)
    assert np.max(np.abs(z64[:8] - b.vertices[:8])) < 1e-9


@pytest.fixture(scope="module")
def far_turning_point():
    """circle → star at hyperbolic radius 5 (n = 256, Alg. 1, t = 0.45): a closed polygon (in
    double-double) that the descent reached, ``max |P|² = 4.8e15``, still no minimum."""
    return _stored("far_turning", "d", "delta", "w", "hi", "lo")


def test_vertices_and_turning_of_a_polygon_closed_only_in_double_double(far_turning_point):
    d, delta, w, hi, lo = far_turning_point
    walk = extended.Walk(d, delta)
    ev = walk.evaluate(hi, lo)
    assert ev.cmax > 1e15 and np.max(np.abs(ev.residual)) <= descent._extended_closed_tol(d.size, ev.cmax)
    # its float64 walk does not close: it ends 0.45 (hyperbolic) from where it began
    pa, pb = polygon.prefix_products(delta + hi, d)
    assert 2.0 * math.asinh(abs(pb[-1])) > 0.4
    # the double-double vertices, against the same vertices at 60 digits (seen from the same vertex)
    m, cm = walk.middle()
    z = walk.vertices()
    rows = _mp_walk(d, delta, hi, lo)
    with mpmath.workdps(60):
        am, bm = rows[m]
        ref = []
        for a, b in rows[:-1]:
            qa, qb = mpmath.conj(am) * a - bm * mpmath.conj(b), mpmath.conj(am) * b - bm * mpmath.conj(a)
            ref.append(complex(qb / mpmath.conj(qa)))
    ref = np.array(ref)
    error = 2.0 * np.arcsinh(np.abs(z - ref) / np.sqrt((1.0 - np.abs(z) ** 2) * (1.0 - np.abs(ref) ** 2)))
    assert np.max(error) < 1e-5  # complex128's rounding 1e-10 from the circle
    assert walk.turning(hi, lo) == 1 == polygon.turning_of(ref, delta + hi)
    # the middle vertex against every vertex as a centre (distances from the placed vertices):
    # its farthest vertex is within 1 of the best centre's, and some 16 nearer than vertex 0's
    h = (1.0 - np.abs(z)) * (1.0 + np.abs(z))
    log_cosh = np.log1p(2.0 * np.abs(z[:, None] - z[None, :]) ** 2 / np.outer(h, h))
    radius = log_cosh.max(axis=1)
    assert abs(math.log(cm) - radius[m]) < 1e-6
    assert radius[m] <= radius.min() + 1.0 and radius[m] < math.log(ev.cmax) - 10.0


def test_descent_goes_on_where_float64s_turning_flickers(far_turning_point):
    """The descent refuses a step that changes the polygon's turning number. Counted by float64's
    walk, which does not close here, from the vertex halfway out (the code before), it refused
    nearly every step from this point on: the objective fell by 0.003 in 60 steps, all of it in
    the first 20."""
    d, delta, w, hi, lo = far_turning_point
    ok, h2, l2, _, residual, steps = descent.descend_extended(d, delta, w, hi + lo, steps=60)
    assert steps == 60 and not ok
    before, after = np.sum(w * (hi + lo) ** 2), np.sum(w * (h2 + l2) ** 2)
    assert before - after > 0.01
    walk = extended.Walk(d, delta)
    ev = walk.evaluate(h2, l2)
    assert residual <= descent._extended_closed_tol(d.size, ev.cmax) and walk.turning(h2, l2) == 1


@pytest.fixture(scope="module")
def far_minimum(far_turning_point):
    d, delta, w, hi, lo = far_turning_point
    return descent.descend_extended(d, delta, w, hi + lo)


def test_descent_reaches_a_minimum_where_the_double_double_hessian_cancels_to_noise(far_turning_point, far_minimum):
    """circle → star at radius 5, t = 0.45: the descent goes on to a strict minimum at
    ``max |P|² = 1.1e18``, where the second derivatives ``Y_j Y_k S`` cancel terms of order
    ``|P|⁴ ~ 1e36`` that double-double resolves to about 1e4. There the reduced Hessian from
    vertex 0 has a negative eigenvalue; from the middle vertex it agrees with the 60-digit check."""
    d, delta, w, hi0, lo0 = far_turning_point
    ok, hi, lo, lam, residual, steps = far_minimum
    assert ok and steps < 1000  # 188 here
    assert np.sum(w * (hi + lo) ** 2) < np.sum(w * (hi0 + lo0) ** 2) - 0.4  # 22.13 from 22.57
    walk = extended.Walk(d, delta)
    ev = walk.evaluate(hi, lo)
    assert ev.cmax > 1e17 and residual <= descent._extended_closed_tol(d.size, ev.cmax)
    assert walk.turning(hi, lo) == 1 and ev.s1.real < 0.0
    stationarity, ratio = robust._precise_check(d, delta, w, hi, lo)
    assert stationarity <= descent.EXTENDED_MARGIN * descent.STATIONARY_TOL and ratio > 0.0

    lam, lam_lo, _, z = descent._extended_multipliers(ev, w, hi, lo)

    def smallest_over_largest(h):
        values = np.linalg.eigvalsh(0.5 * (z.T @ h @ z + (z.T @ h @ z).T))
        return values[0] / values[-1]

    walk.walk(hi, lo)
    assert smallest_over_largest(walk.hessian(w, lam, lam_lo)) < 0.0
    middle = descent._lagrangian_hessian(walk, {}, d, delta, w, hi, lo, lam, lam_lo)
    assert abs(smallest_over_largest(middle) - ratio) <= 0.02 * ratio
