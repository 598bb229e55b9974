"""Built-in shapes: at least ten, simple, counterclockwise, at the documented default size."""

from __future__ import annotations

import numpy as np
import pytest

from core import disc, self_intersections, shapes
from core.correspond import signed_area


def test_catalogue():
    names = shapes.names()
    assert len(names) >= 10
    for required in ("circle", "ellipse", "star", "heart", "bat", "butterfly", "fish", "wolf", "bird"):
        assert required in names
    assert all(shapes.describe(n) for n in names)
    assert set(shapes.descriptions()) == set(names)


@pytest.mark.parametrize("name", shapes.names())
def test_shape_is_simple_ccw_and_default_size(name):
    z = shapes.get(name, 200)
    assert z.shape == (200,) and z.dtype == np.complex128
    assert signed_area(z) > 0
    assert self_intersections(z) == 0
    # fitted about 0: the farthest point of the drawing from its box centre at hyperbolic radius 2;
    # resampled vertices lie on the outline, so they reach that radius up to the sampling
    r = disc.dist(0, z)
    assert r.max() <= shapes.DEFAULT_RADIUS + 1e-9
    assert r.max() >= shapes.DEFAULT_RADIUS - 0.05


def test_equal_hyperbolic_spacing():
    z = shapes.get("ellipse", 300)
    d = disc.dist(z, np.roll(z, -1))
    # a smooth outline: chords equal up to the curvature of the dense outline (arc-length spacing exact)
    assert np.ptp(d) / d.mean() < 1e-3


def test_circle_is_a_hyperbolic_circle():
    z = shapes.get("circle", 64, radius=1.3)
    assert np.allclose(disc.dist(0, z), 1.3, atol=1e-12)


def test_unknown_name_lists_known():
    with pytest.raises(ValueError, match=r"unknown shape 'dragon'.*circle.*bat"):
        shapes.get("dragon", 10)


def test_outline_is_a_copy():
    a = shapes.outline("bat")[0]
    a[:] = 0
    assert np.ptp(shapes.outline("bat")[0].real) > 0
