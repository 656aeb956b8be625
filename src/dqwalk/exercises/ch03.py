"""Exercises of chapter 3: quaternions (クォータニオン) — the product by hand, axis–angle, DirectXMath's
multiply, the shortest turn from a to b, and slerp with its hemisphere flip."""
from __future__ import annotations

import math
import warnings

import numpy as np

from ..quaternion import Quaternion, slerp
from ._core import Wrong, exercise
from .answers import as_array

__all__ = ["check_hamilton", "check_axis_angle", "check_xm_multiply", "check_quat_from_to", "check_slerp"]

_rng = np.random.default_rng(303)


def _num(v) -> str:
    """A number printed short: 0.7071, not np.float64(0.7071067811865476)."""
    try:
        v = float(v)
    except (TypeError, ValueError):
        return repr(v)
    return "0" if v == 0 else f"{v:.4g}"


def _fq(q) -> str:
    """A quaternion printed short, scalar first: (0.7071, 0, 0, 0.7071)."""
    if isinstance(q, Quaternion):
        try:
            return "(" + ", ".join(_num(c) for c in q.to_array()) + ")"
        except (TypeError, ValueError):
            return repr(q)
    return repr(q)


def _fv(v) -> str:
    return "(" + ", ".join(_num(c) for c in np.ravel(v)) + ")"


def _short(v) -> str:
    """Any answer printed short: numbers to 4 digits, never np.float64(...) with 16."""
    try:
        a = np.asarray(v, dtype=float)
    except (TypeError, ValueError):
        return repr(v)
    return _num(a) if a.ndim == 0 else _fv(a) if a.ndim == 1 else repr(np.round(a, 4))


def _roll_last(a):
    """(w, x, y, z) → (x, y, z, w): what a scalar-last habit writes."""
    a = np.asarray(a, dtype=float)
    return np.array([a[1], a[2], a[3], a[0]])


def _need_quaternion(got, what) -> Quaternion:
    if not isinstance(got, Quaternion):
        raise Wrong(f"{what}: expected a dqwalk Quaternion, got {type(got).__name__} {_short(got)} — wrap the four "
                    "numbers as Quaternion(w, x, y, z)")
    a = np.asarray(got.to_array(), dtype=float)
    if a.shape != (4,):
        raise Wrong(f"{what}: expected one Quaternion, got a batch of shape {a.shape[:-1]}")
    if not np.all(np.isfinite(a)):
        raise Wrong(f"{what}: got {_fq(got)}, which is not finite (NaN or infinity)")
    return got


def _four(got, what):
    """The four components (w, x, y, z) of a hand-written product, with a clear message for anything else."""
    if isinstance(got, Quaternion):
        raise Wrong(f"{what}: got a dqwalk Quaternion {_fq(got)} — this exercise asks for the four numbers "
                    "(w, x, y, z) as a tuple, computed by hand from the table (not with Quaternion's product)")
    return as_array(got, what, (4,), "return the four numbers (w, x, y, z)")


def _hamilton_hint(p, q, got) -> str:
    """Name the likely slip of a hand-written product p q."""
    P, Q = Quaternion.from_array(np.asarray(p, dtype=float)), Quaternion.from_array(np.asarray(q, dtype=float))
    if np.allclose(got, (Q * P).to_array()):
        return (" — that is q p, the product in the other order: ij = k but ji = −k, so the cross-product terms "
                "change sign")
    last = Quaternion.from_array(_roll_last(p)) * Quaternion.from_array(_roll_last(q))
    if np.allclose(got, [last.x, last.y, last.z, last.w]) or np.allclose(got, _roll_last((P * Q).to_array())):
        return " — that reads the tuples scalar last (x, y, z, w); this course stores them scalar first (w, x, y, z)"
    if np.allclose(got[0], (P * Q).w) and not np.allclose(got[1:], (P * Q).to_array()[1:]):
        return (" — the scalar part is right; check the vector part p0 q⃗ + q0 p⃗ + p⃗ × q⃗ term by term "
                "(ij = k, jk = i, ki = j)")
    return ""


@exercise("3.1", "The Hamilton product by hand")
def check_hamilton(hamilton):
    """``hamilton(p, q)`` takes two 4-tuples (w, x, y, z) and returns the 4 components of p q."""
    basis = {"1": (1, 0, 0, 0), "i": (0, 1, 0, 0), "j": (0, 0, 1, 0), "k": (0, 0, 0, 1)}
    for a, b, c in (("i", "j", (0, 0, 0, 1)), ("j", "i", (0, 0, 0, -1)), ("i", "i", (-1, 0, 0, 0))):
        got = _four(hamilton(basis[a], basis[b]), f"hamilton({a}, {b})")
        if not np.allclose(got, c):
            raise Wrong(f"{a}{b} should be {_fv(c)}, got {_fv(got)}{_hamilton_hint(basis[a], basis[b], got)}")
    for _ in range(5):
        p, q = _rng.normal(size=4), _rng.normal(size=4)
        want = (Quaternion.from_array(p) * Quaternion.from_array(q)).to_array()
        got = _four(hamilton(tuple(p), tuple(q)), "hamilton(p, q)")
        if not np.allclose(got, want):
            raise Wrong(f"hamilton({_fv(p)}, {_fv(q)}) should be {_fv(want)}, got {_fv(got)}"
                        f"{_hamilton_hint(p, q, got)}")


@exercise("3.2", "The quaternion of an axis and an angle")
def check_axis_angle(quat_from_axis_angle):
    """``quat_from_axis_angle(axis, theta)`` returns the unit Quaternion cos(θ/2) + u sin(θ/2), u = axis/|axis|.

    −q is accepted too: it is the same rotation (the double cover)."""
    for axis, theta in (([0.0, 0.0, 1.0], np.pi / 2), ([1.0, 1.0, 0.0], 1.0), ([0.0, 3.0, 4.0], -2.2)):
        q = _need_quaternion(quat_from_axis_angle(np.asarray(axis), theta),
                             f"quat_from_axis_angle({axis}, {theta:.4g})")
        want = Quaternion.from_axis_angle(axis, theta)
        if not q.isclose(want, up_to_sign=True):
            u = np.asarray(axis) / np.linalg.norm(axis)
            full = Quaternion(np.cos(theta), *(np.sin(theta) * u))
            hint = ""
            if q.isclose(full, up_to_sign=True):
                hint = " — the half angle θ/2 is missing: the sandwich q p q* uses q twice, each turns by θ/2"
            elif not q.is_unit():
                hint = f" — its norm is {_num(q.norm())}, not 1: normalise the axis"
            elif q.isclose(want.conjugate(), up_to_sign=True):
                hint = " — that turns by −θ: the sign of the vector part is flipped"
            elif np.allclose(q.to_array(), _roll_last(want.to_array())) or \
                    np.allclose(q.to_array(), -_roll_last(want.to_array())):
                hint = (" — the scalar cos(θ/2) is last, as DirectXMath stores it; Quaternion(w, x, y, z) takes it "
                        "first")
            elif q.isclose(Quaternion.from_axis_angle(axis, math.radians(theta)), up_to_sign=True):
                hint = " — θ was read as degrees; it is in radians (math.cos and math.sin take radians)"
            elif q.isclose(Quaternion(np.sin(theta / 2), *(np.cos(theta / 2) * u)), up_to_sign=True):
                hint = " — cos and sin are swapped: the scalar part is cos(θ/2), the vector part u sin(θ/2)"
            raise Wrong(f"axis {axis}, θ = {theta:.4g}: expected {_fq(want)} (or its negative, the same rotation), "
                        f"got {_fq(q)}{hint}")


@exercise("3.3", "Port XMQuaternionMultiply")
def check_xm_multiply(compose):
    """``compose(q1, q2)`` with dqwalk Quaternions must give what ``XMQuaternionMultiply(Q1, Q2)`` gives:
    the rotation q1 followed by q2."""
    from .. import directxmath as xm
    for _ in range(5):
        q1 = Quaternion.from_array(_rng.normal(size=4)).normalized()
        q2 = Quaternion.from_array(_rng.normal(size=4)).normalized()
        want = xm.quaternion_from_xm(xm.XMQuaternionMultiply(xm.xm_from_quaternion(q1), xm.xm_from_quaternion(q2)))
        got = _need_quaternion(compose(q1, q2), "compose(q1, q2)")
        if not got.isclose(want):
            hint = " (DirectXMath returns Q2·Q1 in Hamilton order)"
            if got.isclose(q1 * q2):
                hint = (" — that is q1·q2, which applies q2 first; XMQuaternionMultiply(Q1, Q2) means \"Q1 then "
                        "Q2\", i.e. Q2·Q1 in Hamilton order")
            elif got.isclose(want, up_to_sign=True):
                hint = " — the same rotation with the opposite sign; XMQuaternionMultiply returns the product itself"
            elif got.isclose(want.conjugate()):
                hint = " — that is the inverse of the right rotation: where did a conjugate sneak in?"
            elif np.allclose(got.to_array(), _roll_last(want.to_array())):
                hint = (" — those are XMVECTOR's numbers (x, y, z, w), scalar last; a dqwalk Quaternion takes them "
                        "scalar first")
            raise Wrong(f"for q1 = {_fq(q1)}, q2 = {_fq(q2)}: XMQuaternionMultiply gives {_fq(want)}, "
                        f"got {_fq(got)}{hint}")


def _quiet(f, *args):
    """Call the reader's function with numpy's NaN warnings silenced: a NaN result is diagnosed instead."""
    with warnings.catch_warnings(), np.errstate(all="ignore"):
        warnings.simplefilter("ignore", RuntimeWarning)
        return f(*args)


_NUMERIC_ERRORS = (ZeroDivisionError, FloatingPointError, ValueError, RuntimeWarning)


def _unit(v):
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v)


@exercise("3.4", "The shortest turn from a to b")
def check_quat_from_to(quat_from_to):
    """``quat_from_to(a, b)`` returns the unit Quaternion of the shortest rotation that turns the direction of a
    onto the direction of b (non-zero 3-vectors, not necessarily unit; −q accepted)."""
    cases = [([1.0, 0.0, 0.0], [0.0, 1.0, 0.0]), ([0.0, 0.0, 2.0], [1.0, 1.0, 1.0])]
    cases += [tuple(np.random.default_rng(304).normal(size=(3, 2, 3))[k]) for k in range(3)]
    cases += [([0.0, 3.0, 0.0], [0.0, 1.0, 0.0]),               # the same direction: no turn
              ([1.0, 2.0, 3.0], [-1.0, -2.0, -3.0]),            # opposite: a × b = 0
              ([0.0, 0.0, 1.0], [1e-9, 0.0, -1.0])]             # almost opposite
    for a, b in cases:
        a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
        ua, ub = _unit(a), _unit(b)
        what = f"quat_from_to({_fv(a)}, {_fv(b)})"
        try:
            got = _quiet(quat_from_to, a.copy(), b.copy())
        except _NUMERIC_ERRORS as e:
            raise Wrong(f"{what} raised {type(e).__name__}: {e} — when b is parallel to a, a × b = 0 has no "
                        "direction: for the same direction return the identity, for b = −a any axis perpendicular "
                        "to a gives the 180° turn onto b") from None
        if isinstance(got, Quaternion) and not np.all(np.isfinite(np.asarray(got.to_array(), dtype=float))):
            raise Wrong(f"{what}: got {_fq(got)}, not finite — when b is parallel to a, a × b = 0 and normalising "
                        "it divides by zero: for the same direction return the identity, for b = −a any axis "
                        "perpendicular to a gives the 180° turn onto b")
        q = _need_quaternion(got, what)
        if not q.is_unit(atol=1e-8):
            raise Wrong(f"{what}: got {_fq(q)} with norm {_num(q.norm())}; a rotation needs a unit quaternion "
                        "(normalise the axis, or the whole quaternion)")
        lands = q.rotate(ua)
        phi = math.acos(float(np.clip(ua @ ub, -1.0, 1.0)))          # the angle between a and b
        if not np.allclose(lands, ub, atol=1e-7):
            if np.allclose(q.rotate(ub), ua, atol=1e-7):
                hint = " — that turns b onto a: the inverse rotation (swap the order in the cross product)"
            elif np.allclose(q.conjugate().rotate(ua), ub, atol=1e-7):
                hint = " — the opposite turn: the sign of the axis (or of the vector part) is flipped"
            elif phi > math.pi - 1e-6:
                hint = (" — b points exactly the opposite way: a × b = 0, yet the turn is 180° about any axis "
                        "perpendicular to a")
            else:
                _, ang = q.to_axis_angle()
                hint = (f" — it turns by {math.degrees(ang):.1f}°, the angle between a and b is "
                        f"{math.degrees(phi):.1f}°" + (": the half angle is missing" if
                                                       math.isclose(ang, min(2 * phi, 2 * math.pi - 2 * phi),
                                                                    abs_tol=1e-6) else ""))
            raise Wrong(f"{what}: the direction of a lands on {_fv(lands)}, not on that of b, {_fv(ub)}{hint}")
        _, ang = q.to_axis_angle()
        if not math.isclose(ang, phi, abs_tol=1e-6):
            raise Wrong(f"{what}: it does land on b, but turns by {math.degrees(ang):.1f}° where "
                        f"{math.degrees(phi):.1f}° is enough — the shortest turn is about the axis a × b "
                        "(perpendicular to both)")


@exercise("3.5", "Slerp, with the hemisphere flip")
def check_slerp(my_slerp):
    """``my_slerp(q0, q1, t)`` for unit Quaternions and t in [0, 1] returns the Quaternion at t on the shortest
    great arc from q0 to q1 (q1 flipped to −q1 when q0·q1 < 0), at constant angular speed."""
    rng = np.random.default_rng(305)

    def rand_q():
        return Quaternion.from_array(rng.normal(size=4)).normalized()

    q0, q1 = rand_q(), rand_q()
    if q0.dot(q1) < 0:
        q1 = -q1
    far = -(q0 * Quaternion.from_axis_angle([0.3, 1.0, -0.5], 2.2))       # q0·far = −cos 1.1 < 0
    cases = [(q0, q1, t) for t in (0.0, 1.0, 0.3, 0.5)]                 # the ends first: they name the slip
    cases += [(q0, far, t) for t in (0.25, 0.5, 0.8)]                     # q0·q1 < 0: the flip matters
    cases += [(q0, q0, 0.4), (q0, -q0, 0.4)]                             # the same rotation (θ = 0)
    for a, b, t in cases:
        what = f"my_slerp({_fq(a)}, {_fq(b)}, {t})"
        try:
            got = _quiet(my_slerp, a, b, t)
        except _NUMERIC_ERRORS as e:
            raise Wrong(f"{what} raised {type(e).__name__} ({e}): when q1 = ±q0 the angle θ is 0 and sin θ = 0 — "
                        "return q0 (or fall back to a normalised lerp) for tiny angles") from None
        if isinstance(got, Quaternion) and not np.all(np.isfinite(np.asarray(got.to_array(), dtype=float))):
            raise Wrong(f"{what}: got {_fq(got)}, not finite — when q1 = ±q0 the angle θ is 0 and sin θ = 0: "
                        "return q0 (or fall back to a normalised lerp) for tiny angles")
        got = _need_quaternion(got, what)
        want = slerp(a, b, t)
        if got.isclose(want, atol=1e-7, up_to_sign=True):
            continue
        hint = ""
        d = a.dot(b)
        th = math.acos(min(1.0, abs(d)))
        if not got.is_unit(atol=1e-8):
            hint = f" — its norm is {_num(got.norm())}: the result of slerp is a unit quaternion"
        elif d < 0:
            thl = math.acos(max(-1.0, d))
            long_way = a * (math.sin((1 - t) * thl) / math.sin(thl)) + b * (math.sin(t * thl) / math.sin(thl))
            if got.isclose(long_way, atol=1e-7, up_to_sign=True):
                hint = (" — here q0·q1 < 0, so the arc from q0 to q1 is the long way round (more than 180° of "
                        "rotation); flip q1 to −q1 (the same rotation) first")
        if not hint:
            bb = b if d >= 0 else -b
            if got.isclose((a * (1 - t) + bb * t).normalized(), atol=1e-7, up_to_sign=True):
                hint = " — that is nlerp (normalised lerp): right at t = 0, ½, 1, but it does not turn at constant speed"
            elif got.isclose(slerp(a, b, 1 - t), atol=1e-7, up_to_sign=True):
                hint = " — t runs backwards: t = 0 must give q0"
            elif t == 0.0:
                hint = " — at t = 0 the arc starts at q0"
            elif t == 1.0:
                hint = (" — at t = 1 the arc must end at q1 (or −q1); q0 (q0* q1)ᵗ ends there, q0 (q1 q0*)ᵗ does not: "
                        "mind the order of the product")
        raise Wrong(f"{what}: expected {_fq(want)} (or its negative), got {_fq(got)}{hint}")
