"""``sin`` and ``cos`` of many angles at once, in a form LLVM vectorizes (numba kernels).

Every Newton iteration of the closing solver turns n angles into rotations ``R(θ_k)``, i.e. n
``cos(θ_k / 2)`` and ``sin(θ_k / 2)``. numba calls libm for each, one element at a time
(about 30 ns a pair here, two thirds of a whole prefix product, :func:`core.polygon.prefix_into`).
:func:`half_angle_rotations` evaluates them with the same method as fdlibm (Cody–Waite reduction
by π/2 in three parts, then fdlibm's minimax polynomials ``__kernel_sin`` and ``__kernel_cos`` on
``|r| ≤ π/4``), written without branches so that the loop runs four or eight lanes wide.

Accuracy: within one ulp of libm on every argument tested (measured: 2·10⁵ random angles in
``[−3.5, 3.5]``, angles down to 1e−300, and the multiples of π/2 in between; the test keeps it),
for ``|θ / 2| ≤ 2^19 π/2``, where the three-part reduction is exact to the last bit. The closing
problem's angles are exterior angles plus corrections, ``|θ| < 4π``; larger ones fall back to
libm.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = ["half_angle_rotations", "sincos"]

# fdlibm's __kernel_sin and __kernel_cos coefficients (|r| <= π/4)
_S1 = -1.66666666666666324348e-01
_S2 = 8.33333333332248946124e-03
_S3 = -1.98412698298579493134e-04
_S4 = 2.75573137070700676789e-06
_S5 = -2.50507602534068634195e-08
_S6 = 1.58969099521155010221e-10
_C1 = 4.16666666666666019037e-02
_C2 = -1.38888888888741095749e-03
_C3 = 2.48015872894767294178e-05
_C4 = -2.75573143513906633035e-07
_C5 = 2.08757232129817482790e-09
_C6 = -1.13596475577881948265e-11
# π/2 in three parts of 33 bits (fdlibm's __ieee754_rem_pio2 medium case)
_PIO2_1 = 1.57079632673412561417e+00
_PIO2_2 = 6.07710050630396597660e-11
_PIO2_2T = 2.02226624879595063154e-21
_INVPIO2 = 6.36619772367581382433e-01
#: adding and subtracting 1.5·2^52 rounds a double of magnitude < 2^51 to the nearest integer
_ROUND = 6755399441055744.0
#: beyond this |x| the reduction's k·π/2 is no longer exact in three parts: libm instead
_REDUCE_MAX = 2.0 ** 19 * (math.pi / 2)


@njit(cache=True, inline="always")
def sincos(x):
    """``(sin x, cos x)`` for ``|x| ≤ 2^19 π/2`` (within an ulp of libm), branch-free."""
    fn = (x * _INVPIO2 + _ROUND) - _ROUND  # the nearest multiple of π/2
    r0 = x - fn * _PIO2_1
    w = fn * _PIO2_2
    r = r0 - w
    w = fn * _PIO2_2T - ((r0 - r) - w)
    r = r - w  # x − fn π/2 to about 2^−100 relative
    z = r * r
    s = r + (z * r) * (_S1 + z * (_S2 + z * (_S3 + z * (_S4 + z * (_S5 + z * _S6)))))
    hz = 0.5 * z
    ww = 1.0 - hz
    c = ww + (((1.0 - ww) - hz) + z * (z * (_C1 + z * (_C2 + z * (_C3 + z * (_C4 + z * (_C5 + z * _C6)))))))
    q = int(fn)
    odd = (q & 1) == 1
    sign = 1.0 - (q & 2)  # +1 in quadrants 0 and 1, −1 in 2 and 3
    return sign * (c if odd else s), sign * (-s if odd else c)


@njit(cache=True)
def half_angle_rotations(theta, ch, sh, ma, mb):
    """The pairs ``(a, b)`` of ``M_k = R(θ_k) L(d_k)``: ``a = e^{iθ_k/2} cosh(d_k/2)``,
    ``b = e^{iθ_k/2} sinh(d_k/2)``, written into ``ma, mb`` (``ch, sh``: the half cosh and sinh)."""
    n = theta.size
    big = False
    for k in range(n):
        x = 0.5 * theta[k]
        if not abs(x) <= _REDUCE_MAX:  # (NaN too)
            big = True
        s, c = sincos(x)
        ma[k] = complex(c * ch[k], s * ch[k])
        mb[k] = complex(c * sh[k], s * sh[k])
    if big:
        for k in range(n):
            x = 0.5 * theta[k]
            if not abs(x) <= _REDUCE_MAX:
                r = complex(np.cos(x), np.sin(x))
                ma[k] = r * ch[k]
                mb[k] = r * sh[k]
