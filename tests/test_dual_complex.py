"""Anti-commutative dual complex numbers: 2D rigid transforms, their matrices, powers and 2D ScLERP."""
from __future__ import annotations

import math

import numpy as np
import pytest
import sympy as sp

from dqwalk import DualComplex
from dqwalk.dual_complex import sclerp2d



def rot(a):
    return np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])


def test_rotation_then_translation_and_about_a_centre(rng):
    a, t, p = 0.9, np.array([1.0, -2.0]), rng.normal(size=2)
    np.testing.assert_allclose(DualComplex.from_rotation_translation(a, t).apply(p), rot(a) @ p + t, atol=1e-12)
    c = np.array([2.0, 1.0])
    q = DualComplex.from_rotation_about(a, c)
    np.testing.assert_allclose(q.apply(c), c, atol=1e-12)                     # the centre stays
    np.testing.assert_allclose(q.apply(p), rot(a) @ (p - c) + c, atol=1e-12)
    # a pure translation is 1 + (t/2) ε
    np.testing.assert_allclose(DualComplex.from_rotation_translation(0.0, t).to_array(), [1, 0, 0.5, -1.0])


def test_apply_is_the_sandwich_for_batches(rng):
    q = DualComplex.from_rotation_translation(rng.uniform(-3, 3, 7), rng.normal(size=(7, 2)))
    p = rng.normal(size=(7, 2))
    s = q.sandwich(DualComplex.point(p))
    np.testing.assert_allclose(q.apply(p), np.stack([s.a2, s.a3], -1), atol=1e-12)
    np.testing.assert_allclose(s.a0, 1.0)
    np.testing.assert_allclose(s.a1, 0.0, atol=1e-12)


def test_matrix_round_trip_and_composition(rng):
    angles, ts = rng.uniform(-3, 3, 10), rng.normal(size=(10, 2))
    q = DualComplex.from_rotation_translation(angles, ts)
    m = q.to_matrix()
    assert m.shape == (10, 3, 3)
    assert np.all(DualComplex.from_matrix(m).isclose(q, up_to_sign=True, atol=1e-12))
    a, b = q[0], q[1]
    np.testing.assert_allclose((a * b).to_matrix(), a.to_matrix() @ b.to_matrix(), atol=1e-12)
    ang, t = q[3].to_rotation_translation()
    assert math.isclose(ang, angles[3], abs_tol=1e-12) and np.allclose(t, ts[3])


def test_power_keeps_the_centre_and_scales_the_angle():
    c = np.array([1.0, -1.0])
    q = DualComplex.from_rotation_about(1.2, c)
    half = q ** 0.5
    assert half.isclose(DualComplex.from_rotation_about(0.6, c), up_to_sign=True, atol=1e-12)
    assert (half * half).isclose(q, up_to_sign=True, atol=1e-12)
    assert (q ** 0).isclose(DualComplex.identity(), up_to_sign=True)


def test_sclerp2d_rotates_about_a_fixed_centre_at_constant_speed():
    c = np.array([0.5, 2.0])
    a = DualComplex.from_rotation_about(0.2, c)
    b = DualComplex.from_rotation_about(1.4, c)
    ts = np.linspace(0, 1, 7)
    path = sclerp2d(a, b, ts)
    np.testing.assert_allclose(path.apply(c), np.broadcast_to(c, (7, 2)), atol=1e-12)
    ang = 2 * np.arctan2(path.a1, path.a0)
    np.testing.assert_allclose(ang, 0.2 + 1.2 * ts, atol=1e-12)


def test_inverse_and_symbolic_product_rule():
    q = DualComplex.from_rotation_translation(0.4, [2.0, 1.0])
    assert (q * q.inverse()).isclose(DualComplex.identity()) and (q.inverse() * q).isclose(DualComplex.identity())
    a = sp.symbols("a0:4", real=True)
    b = sp.symbols("b0:4", real=True)
    A, Bq = complex_parts(a), complex_parts(b)
    prod = DualComplex(*a) * DualComplex(*b)
    # (A + Bε)(C + Dε) = AC + (AD + B C̄) ε with the complex numbers of sympy
    expect = (A[0] * Bq[0], A[0] * Bq[1] + A[1] * sp.conjugate(Bq[0]))
    got = (prod.a0 + sp.I * prod.a1, prod.a2 + sp.I * prod.a3)
    assert all(sp.expand(g - e) == 0 for g, e in zip(got, expect))


def complex_parts(c):
    return (c[0] + sp.I * c[1], c[2] + sp.I * c[3])


def test_repr_latex_and_shape():
    q = DualComplex(1.0, 2.0, 0.5, -1.0)
    assert eval(repr(q), {"DualComplex": DualComplex}).isclose(q)
    assert DualComplex(1, 2, 3, 4)._repr_latex_() == r"$$1 + 2 i + 3 \varepsilon + 4 i\varepsilon$$"
    assert DualComplex.from_rotation_translation(np.zeros(3), [0.0, 0.0]).shape == (3,)


def test_from_matrix_is_one_formula_for_floats_and_symbols():
    a, x, y = sp.symbols("a x y", real=True)
    exact = DualComplex.from_rotation_translation(a, [x, y])
    back = DualComplex.from_matrix(exact.to_matrix())
    values = {a: 0.7, x: 1.5, y: -2.0}
    got = DualComplex(*(float(sp.N(c.subs(values))) for c in back._components()))
    assert got.isclose(DualComplex.from_rotation_translation(0.7, [1.5, -2.0]), up_to_sign=True)
    m = exact.to_matrix()
    assert m.dtype == object and m[2, 2] == 1 and m[2, 0] == 0     # exact constants, not 1.0 / 0.0
    with pytest.raises(ValueError, match=r"last row \(0, 0, 1\), got"):
        DualComplex.from_matrix(np.array([[1.0, 0, 0], [0, 1, 0], [0, 1, 1]]))
