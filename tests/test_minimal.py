"""``Blend.minimal``: a closed in-between that is not a strict local minimum is never passed off as one.

The solver's last resorts on curves of large hyperbolic size can close a polygon at a saddle, or
(multiple shooting) at a point that is not stationary (docs/solver.md §8); ``Blend.minimal`` says so,
and the animations and ``tiler blend`` tell the user. The expectations are independent of the code
under test: the benchmark's dense second-order check (tiler.bench.robust, plain sequential
products), saddles that the solver is known to return without its descent (circle → star of
hyperbolic radius 4, n = 64, Alg. 1, t = 0.05, as in test_descent.py), and closed polygons built
here to be no KKT point.
"""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest

import core
from core import closure, descent, examples, shapes
from core.blend import _Pair
from tiler.bench import robust


@pytest.fixture(scope="module")
def large():
    p = _Pair(shapes.get("circle", 64, radius=4.0), shapes.get("star", 64, radius=4.0), "angle", "transport")
    args = (p.d0, p.d1, p.x0, p.x1, p.code)
    t = 0.05
    saddle = closure.solve(*args, t, grow=p.grow)  # the last resorts without the descent: a saddle
    minimum = closure.solve(*args, t, grow=p.grow, descend=descent.descend)
    return p, args, t, saddle, minimum


def _not_stationary(args, t: float, eps):
    """A closed polygon beside the KKT point ``eps`` that is none: a step along the closed polygons'
    tangent space (a direction that changes the objective to first order), pulled back onto them."""
    d, delta, w = closure.interpolate(*args, t)
    jac, _ = robust._jacobian(robust._frames(d, delta + eps))
    q, _ = np.linalg.qr(jac.T, mode="complete")
    z = q[:, 3:]
    v = z @ (z.T @ np.cos(np.arange(d.size)))  # tangent to the closed polygons, not along W ε
    moved = closure.pull_back(d, delta, w, eps + 0.02 * v / np.max(np.abs(v)))
    return d, delta, w, moved


def test_the_second_order_check_agrees_with_the_benchmarks(large) -> None:
    p, args, t, saddle, minimum = large
    d, delta, w = closure.interpolate(*args, t)
    assert saddle.converged and minimum.converged
    for eps, strict in ((saddle.correction, False), (minimum.correction, True)):
        assert robust._not_strict_minimum(d, delta, w, eps, -descent.SADDLE_TOL)[0] is (not strict)
        assert descent.is_strict_minimum(d, delta, w, eps) is strict
    d, delta, w, moved = _not_stationary(args, t, minimum.correction)
    assert np.max(np.abs(robust._f(robust._frames(d, delta + moved)[-1]))) < 1e-8  # closed
    bad, moving = robust._not_strict_minimum(d, delta, w, moved, -descent.SADDLE_TOL)
    assert bad and moving  # not stationary, by the benchmark's check
    assert descent.is_strict_minimum(d, delta, w, moved) is False


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_followed_branches_are_strict_minima_by_both_checks(seed: int) -> None:
    # random smooth curves under random isometries: the corrector's word and the dense check agree
    rng = np.random.default_rng(seed)
    z0, z1 = examples.pair("star-heart", 40)
    a = 0.5 * rng.uniform() * np.exp(2j * np.pi * rng.uniform())
    z0, z1 = (z0 + a) / (1 + np.conj(a) * z0), (z1 + a) / (1 + np.conj(a) * z1)
    for method in ("angle", "curvature"):
        t = float(rng.uniform(0.1, 0.9))
        b = core.blend(z0, z1, t, method=method)
        assert b.minimal is True and b.branch in (0.0, 1.0)
        d, delta, w = robust._problem(z0, z1, method, t)
        assert not robust._not_strict_minimum(d, delta, w, b.correction, -descent.SADDLE_TOL)[0]
        assert descent.is_strict_minimum(d, delta, w, b.correction)


def test_blend_reports_a_last_resorts_saddle_and_non_stationary_polygon(large) -> None:
    p, args, t, saddle, minimum = large
    assert np.isnan(saddle.branch) and saddle.minimal is None  # nothing confirmed it
    assert p.finish(t, saddle).minimal is False
    assert minimum.minimal is True  # confirmed by the descent's corrector
    assert p.finish(t, minimum).minimal is True
    d, delta, w, moved = _not_stationary(args, t, minimum.correction)
    res = dataclasses.replace(minimum, correction=moved, minimal=None)
    assert p.finish(t, res).minimal is False
    # the cold blend and the Blender take the descent, so they return the strict minimum
    z0, z1 = shapes.get("circle", 64, radius=4.0), shapes.get("star", 64, radius=4.0)
    assert core.blend(z0, z1, t).minimal is True


def test_no_dense_check_above_the_dense_size() -> None:
    n = closure._DENSE_MAX_N + 8
    z0, z1 = examples.pair("star-heart", n)
    p = _Pair(z0, z1, "angle", "transport")
    res = closure.solve(p.d0, p.d1, p.x0, p.x1, p.code, 0.5)
    assert res.minimal is True and p.finish(0.5, res).minimal is True
    assert p.finish(0.5, dataclasses.replace(res, minimal=None)).minimal is None


@pytest.fixture
def not_minimal(monkeypatch):
    real = core.Blender.at

    def at(self, t):
        b = real(self, t)
        return dataclasses.replace(b, minimal=False) if 0.0 < t < 1.0 else b

    monkeypatch.setattr(core.Blender, "at", at)


def test_the_animation_says_once_that_an_in_between_is_not_minimal(not_minimal) -> None:
    from tiler.animate.motifs import motif_pair
    from tiler.animate.track import BlendTrack

    src, tgt = motif_pair("heart", "star", n=32)
    messages: list[str] = []
    track = BlendTrack(src, tgt, warn=messages.append)
    for t in (0.0, 0.25, 0.5, 1.0):
        track.at(t)
    assert len(messages) == 1 and messages[0].startswith("t = 0.2500") and "not the smallest correction" in messages[0]


def test_tiler_blend_reports_minimal(tmp_path, capsys, not_minimal) -> None:
    from tiler.cli import main

    out = tmp_path / "b.json"
    assert main(["blend", "--source", "heart", "--target", "star", "--n", "32", "--frames", "3", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    frames = json.loads(out.read_text())["frames"]
    assert [f["minimal"] for f in frames] == [True, False, True]
    lines = [line for line in text.splitlines() if line.startswith("t = ")]
    assert ["not a strict local minimum" in line for line in lines] == [False, True, False]


def _dense_reduced_hessian(d, delta, w, eps):
    """The reference: the Lagrangian Hessian from all (n, n) products Y_j Y_k S at once, on the null
    space of J from a complete QR (plain sequential prefix products of the benchmark)."""
    fr = robust._frames(d, delta + eps)
    jac, s = robust._jacobian(fr)
    lam = np.linalg.lstsq(jac.T, -w * eps, rcond=None)[0]
    x = np.diag([0.5j, -0.5j])
    y = np.array([p @ x @ np.linalg.inv(p) for p in fr[:-1]])
    prod = np.einsum("jab,kbc->jkac", y, y @ s)
    second = lam[0] * prod[..., 0, 1].real + lam[1] * prod[..., 0, 1].imag + lam[2] * prod[..., 0, 0].imag
    h = np.triu(second) + np.triu(second, 1).T + np.diag(w)
    q, _ = np.linalg.qr(jac.T, mode="complete")
    return h, q[:, 3:], jac


def test_the_fast_reduced_hessian_has_the_eigenvalues_of_the_dense_one(large) -> None:
    # core.descent builds it in O(n^2) on another orthonormal basis of the same null space: the same
    # eigenvalues, and eigenvectors (carried back into ε) of the dense one, at a saddle and a minimum
    p, args, t, saddle, minimum = large
    d, delta, w = closure.interpolate(*args, t)
    for eps in (saddle.correction, minimum.correction):
        h, z, jac = _dense_reduced_hessian(d, delta, w, eps)
        expected = np.linalg.eigvalsh(z.T @ h @ z)
        values, vectors = descent.reduced_hessian(d, delta, w, eps)
        fast, _, _ = descent._reduced(d, delta, w, eps)
        # the two sums round differently, on second derivatives with entries of size max_k |P_k|² ~ 1e4
        # here: they agree to 1e-8 of the largest eigenvalue (1e-16 x 1e4 x the walk's length)
        tol = 1e-7 * np.max(np.abs(expected))
        np.testing.assert_allclose(values, expected, rtol=0, atol=tol)
        np.testing.assert_allclose(np.linalg.eigvalsh(fast), expected, rtol=0, atol=tol)
        np.testing.assert_allclose(vectors.T @ vectors, np.eye(vectors.shape[1]), atol=1e-12)
        assert np.max(np.abs(jac @ vectors)) < 1e-9 * np.max(np.abs(jac))  # tangent to the closed polygons
        projected = z @ (z.T @ (h @ vectors))  # the dense reduced Hessian applied to them, in ε
        np.testing.assert_allclose(projected, vectors * values, rtol=0, atol=tol)
    assert descent.is_strict_minimum(d, delta, w, saddle.correction) is False
