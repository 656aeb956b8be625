"""Exercises of chapter 2: rigid transforms, homogeneous matrices, Rodrigues."""
from __future__ import annotations

import math

import numpy as np

from ._core import Wrong, exercise
from .answers import as_array, short

__all__ = ["check_invert", "check_swap_order", "check_rodrigues", "check_hinge"]

_rng = np.random.default_rng(202)


def _rot2(theta):
    c, s = math.cos(theta), math.sin(theta)
    return np.array([[c, -s], [s, c]])


def _random_rotation(n):
    A = np.linalg.qr(_rng.normal(size=(n, n)))[0]
    A[:, 0] *= np.sign(np.linalg.det(A))
    return A


def _homogeneous(R, t):
    n = len(t)
    T = np.eye(n + 1)
    T[:n, :n], T[:n, n] = R, t
    return T


@exercise("2.1", "Undo a rigid transform")
def check_invert(invert):
    """``invert(R, t)`` returns the pair (R2, t2) of the rigid transform x ↦ R2 x + t2 that undoes
    x ↦ R x + t (R a rotation matrix, t a vector; n = 2 and n = 3 are tried)."""
    for n in (2, 3):
        R, t = _random_rotation(n), _rng.normal(size=n)
        got = invert(R, t)
        what = f"invert(R, t) for n = {n}"
        if got is None:
            raise Wrong(f"{what}: got None — did the function forget to `return` its result?")
        if isinstance(got, (str, bytes, np.ndarray)) or not hasattr(got, "__len__") or len(got) != 2:
            shape = f" of shape {got.shape}" if isinstance(got, np.ndarray) else ""
            extra = (" — return the pair (R2, t2), not the homogeneous matrix" if isinstance(got, np.ndarray)
                     and got.shape == (n + 1, n + 1) else "")
            raise Wrong(f"{what}: expected a pair (R2, t2), got {type(got).__name__}{shape}{extra}")
        R2 = as_array(got[0], f"{what}: R2", (n, n))
        t2 = as_array(got[1], f"{what}: t2", (n,))
        xs = _rng.normal(size=(4, n))
        backs = (xs @ R.T + t) @ R2.T + t2
        bad = int(np.argmax(np.abs(backs - xs).max(axis=1)))
        x, back = xs[bad], backs[bad]
        if not np.allclose(backs, xs, atol=1e-9):
            hint = ""
            if np.allclose(R2, R.T) and np.allclose(t2, -t):
                hint = (" — R2 = Rᵀ is right, but t2 = −t forgets that t2 is added after R2 has turned "
                        "everything: R2 t + t2 must be 0")
            elif np.allclose(R2, R.T) and np.allclose(t2, R.T @ t):
                hint = " — the sign of t2: R2 (R x + t) + t2 = x + R2 t + t2"
            elif np.allclose(R2, R.T) and np.allclose(t2, -R @ t):
                hint = " — t2 = −R t turns t the wrong way: it is turned by R2 = Rᵀ, the rotation that acts after t"
            elif np.allclose(R2, R.T) and np.allclose(t2, R @ t):
                hint = " — t2 must cancel R2 t: R2 t + t2 = 0"
            elif np.allclose(R2, R):
                hint = " — R2 = R turns further; the inverse of a rotation matrix is its transpose"
            raise Wrong(f"{what}: doing x ↦ R x + t and then yours sends x = {short(x)} to {short(back)}, "
                        f"not back to x{hint}")
        if not np.allclose(R2 @ R2.T, np.eye(n), atol=1e-9):
            raise Wrong(f"{what}: R2 is not a rotation matrix (R2 R2ᵀ ≠ I)")


@exercise("2.2", "Swap the order of rotation and translation")
def check_swap_order(swap_order):
    """``swap_order(theta, t)``: "translate by t, then rotate by theta" (2D) equals "rotate by theta, then
    translate by t'"; return t'."""
    for theta, t in ((0.8, [0.5, -2.0]), (math.pi / 2, [1.0, 0.0]), (-2.5, [3.0, 1.0])):
        t = np.asarray(t)
        want = _rot2(theta) @ t
        what = f"swap_order({theta:.4g}, {short(t)})"
        got = as_array(swap_order(theta, t), what, (2,), "t′ is one 2D vector")
        if not np.allclose(got, want):
            hint = ""
            if np.allclose(got, _rot2(theta).T @ t):
                hint = " — that is Rᵀ t, the turn the wrong way"
            elif np.allclose(got, t):
                hint = (" — that is t itself: moving first and turning after turns the move too, R T(t) = T(R t) R; "
                        "t′ = t only when θ = 0")
            elif np.allclose(got, -want):
                hint = " — the sign: t′ is t turned by θ, not its opposite"
            elif np.allclose(got, _rot2(np.radians(theta)) @ t):
                hint = " — theta is in radians: do not convert it with math.radians"
            raise Wrong(f"{what} should be {short(want)}, got {short(got)}{hint}")


@exercise("2.3", "Rodrigues' formula")
def check_rodrigues(rodrigues):
    """``rodrigues(axis, theta)`` returns R = I + sin θ K + (1 − cos θ) K² for the unit axis (normalise it)."""
    for axis, theta in (([0.0, 0.0, 1.0], math.pi / 2), ([1.0, 2.0, 2.0], 0.7), ([-1.0, 0.5, 0.3], 2.9)):
        u = np.asarray(axis) / np.linalg.norm(axis)
        K = np.array([[0, -u[2], u[1]], [u[2], 0, -u[0]], [-u[1], u[0], 0]])
        want = np.eye(3) + math.sin(theta) * K + (1 - math.cos(theta)) * K @ K
        what = f"rodrigues({short(axis)}, {theta:.4g})"
        got = as_array(rodrigues(np.asarray(axis), theta), what, (3, 3))
        if not np.allclose(got, want, atol=1e-9):
            def rod(v, th):
                k = np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])
                return np.eye(3) + math.sin(th) * k + (1 - math.cos(th)) * k @ k
            a = np.asarray(axis, dtype=float)
            hint = ""
            if np.allclose(got, want.T, atol=1e-9):
                hint = (" — that is the turn by −θ (the transpose): check the signs of K, K v must be u × v, "
                        "and the sign of sin θ")
            elif np.allclose(got, rod(u, theta / 2), atol=1e-9):
                hint = " — that turns by θ/2: the half angle belongs to quaternions (chapter 3), not to matrices"
            elif np.allclose(got, rod(u, 2 * theta), atol=1e-9):
                hint = " — that turns by 2θ"
            elif np.allclose(got, rod(a, theta), atol=1e-9):
                hint = f" — normalise the axis first: |axis| = {short(np.linalg.norm(a))}, and the formula needs |u| = 1"
            elif np.allclose(got, rod(u, math.radians(theta)), atol=1e-9):
                hint = " — theta is in radians: do not convert it with math.radians"
            elif np.allclose(got, np.eye(3) + math.sin(theta) * K - (1 - math.cos(theta)) * K @ K, atol=1e-9):
                hint = (" — the sign of the K² term: + (1 − cos θ) K², since K² v = (u·v) u − v is minus the part "
                        "of v across the axis")
            elif np.allclose(got, np.eye(3) + math.sin(theta) * K + (1 + math.cos(theta)) * K @ K, atol=1e-9):
                hint = " — the K² term has 1 − cos θ (it vanishes at θ = 0, where R must be I)"
            elif np.allclose(got, np.eye(3) + math.cos(theta) * K + (1 - math.sin(theta)) * K @ K, atol=1e-9):
                hint = " — sin and cos are swapped: R = I + sin θ K + (1 − cos θ) K²"
            raise Wrong(f"{what} should rotate (1, 0, 0) to {short(want[:, 0])}, got {short(got[:, 0])}{hint}")


@exercise("2.4", "A hinge")
def check_hinge(hinge):
    """``hinge(axis, point, theta)`` returns the 4×4 homogeneous matrix of the turn by theta about the line
    through ``point`` with direction ``axis`` (not necessarily a unit vector)."""
    from ..quaternion import Quaternion
    for axis, point, theta in (([0.0, 0.0, 1.0], [1.0, 0.0, 0.0], np.pi / 2), ([1.0, 2.0, 2.0], [0.5, -1.0, 2.0], 0.9),
                               ([0.0, 1.0, 0.0], [2.0, 3.0, -1.0], -2.2)):
        what = f"hinge({short(axis)}, {short(point)}, {theta:.4g})"
        T = as_array(hinge(np.asarray(axis), np.asarray(point), theta), what, (4, 4))
        R = Quaternion.from_axis_angle(np.asarray(axis) / np.linalg.norm(axis), theta).to_matrix()
        c = np.asarray(point)
        want = _homogeneous(R, c - R @ c)
        if not np.allclose(T, want, atol=1e-9):
            x = np.array([0.0, 0.0, 0.0])
            hint = ""
            if np.allclose(T, _homogeneous(R, R @ c - c)):
                hint = (" — the translations are swapped: move the hinge's point to the origin first, turn, then "
                        "move it back (read right to left: T(c) R T(−c))")
            elif np.allclose(T, _homogeneous(R, np.zeros(3))):
                hint = " — that turns about the parallel line through the origin; the hinge passes through `point`"
            elif np.allclose(T, _homogeneous(R, c)):
                hint = " — points on the hinge must stay where they are: check T @ (point, 1)"
            elif np.allclose(T, _homogeneous(R.T, c - R.T @ c)):
                hint = " — that turns by −θ (Rᵀ): the turn is counter-clockwise seen from the tip of `axis`"
            elif np.allclose(T.T, want):
                hint = " — transposed: for column vectors the translation sits in the last column, not the last row"
            elif np.allclose(T[:3, :3], Quaternion.from_axis_angle(np.asarray(axis) / np.linalg.norm(axis),
                                                                  np.radians(theta)).to_matrix()):
                hint = " — theta is in radians: do not convert it with math.radians"
            elif not np.allclose(T[3], [0, 0, 0, 1]):
                hint = " — the last row of a homogeneous matrix is (0, 0, 0, 1)"
            elif not np.allclose(T[:3, :3].T @ T[:3, :3], np.eye(3), atol=1e-9):
                hint = " — the 3×3 block is not a rotation (RᵀR ≠ I): is the axis normalised?"
            on_line = T @ np.append(c, 1.0)
            raise Wrong(f"{what} should send the origin to {short(want[:3, 3])}, got {short((T @ np.append(x, 1))[:3])}; "
                        f"the hinge's point {short(c)} went to {short(on_line[:3])}{hint}")
