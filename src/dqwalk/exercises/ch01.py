"""Exercises of chapter 1: complex numbers and 2D rotation."""
from __future__ import annotations

import cmath

import numpy as np

from ._core import Wrong, exercise
from .answers import a_plus_bi, as_array, as_complex, short

__all__ = ["check_multiply", "check_rotation_matrix", "check_rotate_about", "check_fixed_point", "check_undo"]

_rng = np.random.default_rng(101)


def _pair(got, what):
    """``got`` as a pair of finite real numbers (a tuple, list or array of two), else :class:`Wrong`.

    Exercise 1.1 is about doing the product with real arithmetic, so a Python ``complex`` is refused with a
    message that says so (it is not the reader's code that failed, it is the form of the answer)."""
    if got is None:
        raise Wrong(f"{what}: got None — did the function forget to `return` its result?")
    if isinstance(got, (complex, np.complexfloating)):
        raise Wrong(f"{what} returned the complex number {short(got)}: return the pair (real part, imaginary part), "
                    "computed with real arithmetic and i² = −1 — Python's complex type does that work for you")
    if isinstance(got, (str, bytes, dict, set)) or got is None or np.ndim(got) != 1 or len(got) != 2:
        raise Wrong(f"{what}: expected a pair (real part, imaginary part), got {type(got).__name__} {got!r}")
    out = []
    for v in got:
        if isinstance(v, bool) or not isinstance(v, (int, float, np.integer, np.floating)):
            raise Wrong(f"{what}: expected two real numbers, got {type(v).__name__} {v!r} in the pair")
        out.append(float(v))
    if not all(np.isfinite(out)):
        raise Wrong(f"{what} returned ({short(out[0])}, {short(out[1])}): not finite numbers")
    return tuple(out)


@exercise("1.1", "Multiply with the rule i² = −1")
def check_multiply(multiply):
    """``multiply((a, b), (c, d))`` returns the pair (real, imaginary) of (a + bi)(c + di), using only i² = −1.
    It is called with pairs of integers; a Python ``complex`` as the result is refused (the point of the
    exercise is the real arithmetic)."""
    for _ in range(6):
        a, b, c, d = _rng.integers(-5, 6, 4).tolist()
        got = _pair(multiply((a, b), (c, d)), f"multiply(({a}, {b}), ({c}, {d}))")
        want = (a + b * 1j) * (c + d * 1j)
        if not (abs(got[0] - want.real) <= 1e-9 and abs(got[1] - want.imag) <= 1e-9):
            hint = ""
            if abs(got[0] - (a * c + b * d)) <= 1e-9:
                hint = " — the real part has +bd: but b·d·i·i = −bd"
            elif abs(got[0] - want.imag) <= 1e-9 and abs(got[1] - want.real) <= 1e-9:
                hint = " — the real and imaginary parts are swapped"
            elif abs(got[0] - want.real) <= 1e-9 and abs(got[1] - (a * d - b * c)) <= 1e-9:
                hint = " — the imaginary part is a·d + b·c: both cross terms a·di and bi·c count with +"
            elif abs(got[0] - a * c) <= 1e-9 and abs(got[1] - b * d) <= 1e-9:
                hint = " — complex numbers do not multiply part by part: expand (a + bi)(c + di), four terms"
            raise Wrong(f"({a_plus_bi(a, b)})({a_plus_bi(c, d)}) = {a_plus_bi(want.real, want.imag)}, "
                        f"got {a_plus_bi(*got)}{hint}")


@exercise("1.2", "The rotation matrix of e^(iθ)")
def check_rotation_matrix(rotation_matrix):
    """``rotation_matrix(theta)`` returns the 2×2 matrix M with M (x, y) = the point of e^(iθ)(x + iy)."""
    for theta in (0.5, 2.0, -1.1):
        M = as_array(rotation_matrix(theta), f"rotation_matrix({theta:g})", (2, 2), "a list of two rows, or a 2×2 array")
        p = np.array([1.0, 2.0])
        z = cmath.exp(1j * theta) * complex(*p)
        if not np.allclose(M @ p, [z.real, z.imag], atol=1e-9):
            want = np.array([z.real, z.imag])
            c, s = np.cos(theta), np.sin(theta)
            if np.allclose(M.T @ p, want):
                extra = " (this is the clockwise rotation: the transpose)"
            elif np.allclose(M, [[np.cos(np.radians(theta)), -np.sin(np.radians(theta))],
                                 [np.sin(np.radians(theta)), np.cos(np.radians(theta))]]):
                extra = " — theta is in radians: do not convert it with math.radians"
            elif np.allclose(M, [[s, -c], [c, s]]) or np.allclose(M, [[s, c], [-c, s]]):
                extra = " — cos and sin are swapped: the image of 1 is (cos θ, sin θ), the first column"
            else:
                extra = " — its columns are the images of 1 and of i: e^{iθ}·1 and e^{iθ}·i"
            raise Wrong(f"theta = {theta:g}: M @ (1, 2) = {short(M @ p)}, expected {short([z.real, z.imag])}{extra}")


@exercise("1.3", "Rotate about a point")
def check_rotate_about(rotate_about):
    """``rotate_about(p, c, theta)`` turns the point p (a complex number) by theta about the centre c."""
    cases = [(3 - 2j, -1 + 0.5j, 0.7), (2 + 1j, 1 + 1j, np.pi / 2), (0j, 1 + 0j, np.pi)]
    for p, c, th in cases:
        what = f"rotate_about({short(p)}, {short(c)}, {th:.4g})"
        got = as_complex(rotate_about(p, c, th), what, "the turned point, as one complex number")
        want = c + cmath.exp(1j * th) * (p - c)
        if not abs(got - want) <= 1e-9:
            e = cmath.exp(1j * th)
            slips = [(e * (p - c), "you moved c to the origin and turned, but did not move back: add c"),
                     (e * p + c, "that turns p about 0 and then moves it by c; move c to the origin first: p − c"),
                     (e * p, "that turns about the origin, not about c"),
                     (c + cmath.exp(-1j * th) * (p - c), "that turns clockwise: counter-clockwise is e^{+iθ}"),
                     (c + cmath.exp(1j * np.radians(th)) * (p - c),
                      "theta is in radians: do not convert it with math.radians"),
                     (c + e * (p + c), "the sign: move c to the origin with p − c"),
                     (-c + e * (p + c), "the signs: p − c moves c to the origin, + c moves it back")]
            hint = next((f" — {h}" for w, h in slips if abs(got - w) <= 1e-9), "")
            raise Wrong(f"{what} should be {short(want)}, got {short(got)}{hint}")
    got = as_complex(rotate_about(1 + 1j, 1 + 1j, 2.0), "rotate_about(1+1j, 1+1j, 2)", "one complex number")
    if not abs(got - (1 + 1j)) <= 1e-9:
        raise Wrong(f"the centre must stay where it is: rotate_about(1+1j, 1+1j, 2) gave {short(got)}")


def _motions():
    """(a, t) of a few motions z ↦ a z + t with |a| = 1 and a ≠ 1 (a rotation about one point)."""
    return [(cmath.exp(0.5j), 2 + 1j), (1j, 1 - 1j), (cmath.exp(-2.6j), -0.5 + 3j), (-1 + 0j, 4 + 0j)]


@exercise("1.4", "Find the centre of a motion")
def check_fixed_point(fixed_point):
    """``fixed_point(motion)`` is given a black-box motion of the plane, a function z ↦ e^{iθ} z + t with
    θ ≠ 0 (neither θ nor t is told), and returns its centre: the one point it does not move."""
    for a, t in _motions():
        def motion(z, a=a, t=t):
            return a * z + t
        got = as_complex(fixed_point(motion), "fixed_point(motion)", "the centre, as one complex number")
        want = t / (1 - a)
        if not abs(got - want) <= 1e-9:
            moved = motion(got)
            hint = ""
            if abs(got - t / (1 + a)) <= 1e-9:
                hint = " — solve c = a c + t for c: the sign in 1 − a"
            elif abs(got - t) <= 1e-9:
                hint = " — that is where the motion sends 0, the translation part t, not the centre"
            elif abs(got - t / (a - 1)) <= 1e-9:
                hint = " — the sign is flipped: c = t / (1 − a)"
            elif abs(got - t / (1 - (a + t))) <= 1e-9:
                hint = " — motion(1) is a + t, not a: subtract motion(0) to get the turn a = e^{iθ}"
            elif abs(got - t / (1 - a.conjugate())) <= 1e-9:
                hint = " — that is the centre of the turn the other way (ā instead of a)"
            raise Wrong(f"for the motion z ↦ ({short(a)})·z + ({short(t)}) the centre is {short(want)}; your point "
                        f"{short(got)} is moved to {short(moved)}{hint}")


@exercise("1.5", "Undo a motion")
def check_undo(undo):
    """``undo(a, t)`` returns the pair (a2, t2) of the motion z ↦ a2 z + t2 that undoes z ↦ a z + t (|a| = 1)."""
    for a, t in _motions() + [(1 + 0j, 2 - 1j)]:
        got = undo(a, t)
        if got is None:
            raise Wrong(f"undo({short(a)}, {short(t)}): got None — did the function forget to `return` its result?")
        if isinstance(got, (str, bytes)) or np.ndim(got) != 1 or len(got) != 2:
            raise Wrong(f"undo({short(a)}, {short(t)}): expected a pair (a2, t2) of complex numbers, "
                        f"got {type(got).__name__} {got!r}")
        a2 = as_complex(got[0], f"undo({short(a)}, {short(t)})[0]", "a2, one complex number")
        t2 = as_complex(got[1], f"undo({short(a)}, {short(t)})[1]", "t2, one complex number")
        want_a, want_t = a.conjugate(), -a.conjugate() * t
        z = 0.7 - 1.3j
        back = a2 * (a * z + t) + t2
        if not (abs(a2 - want_a) <= 1e-9 and abs(t2 - want_t) <= 1e-9):
            hint = ""
            if abs(a2 - want_a) <= 1e-9 and abs(t2 + t) <= 1e-9:
                hint = " — t2 = −t undoes the translation but forgets that a2 turns it too: a2·t + t2 must be 0"
            elif abs(a2 - a) <= 1e-9:
                hint = " — a2 = a turns further; undoing a turn is the conjugate (the inverse of a unit number)"
            elif abs(a2 - want_a) <= 1e-9 and abs(t2 + a * t) <= 1e-9:
                hint = " — t2 = −a·t turns t the wrong way: t2 is turned back by a2 = ā, so t2 = −ā·t"
            elif abs(a2 - want_a) <= 1e-9 and abs(t2 - a2 * t) <= 1e-9:
                hint = " — the sign of t2: a2·(a z + t) + t2 = z + a2·t + t2, and a2·t + t2 must be 0"
            elif abs(a2 - want_t) <= 1e-9 and abs(t2 - want_a) <= 1e-9:
                hint = " — the pair is in the order (a2, t2): the turn first, then the translation"
            elif abs(a2 + a) <= 1e-9:
                hint = " — −a is a half turn more, not the turn back; the turn back is ā"
            raise Wrong(f"undo({short(a)}, {short(t)}) gave ({short(a2)}, {short(t2)}): doing the motion and then "
                        f"yours sends {short(z)} to {short(back)}, not back to itself{hint}")
