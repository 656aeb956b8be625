"""Reading and printing the reader's answers: the helpers that several chapters' checkers share.

A checker converts what the reader's function returned itself (never a bare numpy error: that is the checker's
job) and prints numbers short, as a reader writes them.

>>> short(0.7071067811865476), short(complex(0.5, -1)), short([0.5, 1.0])
('0.7071', '0.5-1j', '(0.5, 1)')
>>> a_plus_bi(1, -7)
'1 − 7i'
"""
from __future__ import annotations

import cmath

import numpy as np

from ._core import Wrong

__all__ = ["short", "a_plus_bi", "as_array", "as_complex"]


def short(x) -> str:
    """A short printable form of a number, a complex number or an array: 0.7071, 0.7071+0.7071j, (0.5, 1).
    Rounding noise below 1e-9 prints as 0 (cos(π/2) is 0 to the reader, not 6.123e-17)."""
    def r(v):
        v = float(v)
        return 0.0 if abs(v) < 1e-9 else v
    if isinstance(x, (complex, np.complexfloating)):
        return f"{complex(r(x.real), r(x.imag)):.4g}"
    if isinstance(x, (int, float, np.integer, np.floating)) and not isinstance(x, bool):
        return f"{r(x):.4g}"
    a = np.asarray(x)
    if a.ndim == 0:
        return short(a.item())
    return "(" + ", ".join(short(v) for v in a) + ")"


def a_plus_bi(a, b) -> str:
    """a + bi written as a reader would: 1 − 7i, not 1 + -7i."""
    return f"{short(a)} {'−' if b < 0 else '+'} {short(abs(b))}i"


def as_array(got, what, shape, fix=""):
    """``got`` as a finite float array of ``shape``, or :class:`Wrong` saying what came instead (never a bare
    numpy error: converting the reader's answer is the checker's job)."""
    if got is None:
        raise Wrong(f"{what}: got None — did the function forget to `return` its result?")
    if isinstance(got, (str, bytes, dict, set)):
        raise Wrong(f"{what}: expected an array of shape {shape}, got {type(got).__name__} {got!r}" +
                    (f" — {fix}" if fix else ""))
    try:
        a = np.asarray(got, dtype=float)
    except (TypeError, ValueError):
        try:
            np.asarray(got, dtype=complex)
            kind = "complex numbers: return the real coordinates"
        except (TypeError, ValueError):
            kind = f"a {type(got).__name__} that is not an array of numbers"
        raise Wrong(f"{what}: expected an array of shape {shape} of real numbers, got {kind}" +
                    (f" — {fix}" if fix else "")) from None
    if a.shape != tuple(shape):
        shown = f"{short(a)} of shape {a.shape}" if 0 < a.size <= 8 else f"shape {a.shape}"
        raise Wrong(f"{what}: expected shape {tuple(shape)}, got {shown}" +
                    (f" — {fix}" if fix else ""))
    if not np.all(np.isfinite(a)):
        raise Wrong(f"{what} contains {short(a[~np.isfinite(a)][0])}, which is not finite (NaN or infinity) — is "
                    "something divided by zero?")
    return a


def as_complex(got, what, fix):
    """``got`` as a Python complex, or :class:`Wrong` saying what came instead."""
    if got is None:
        raise Wrong(f"{what}: got None — did the function forget to `return` its result?")
    if (isinstance(got, (complex, int, float, np.number)) and not isinstance(got, bool)) or \
            (isinstance(got, np.ndarray) and got.shape == () and np.issubdtype(got.dtype, np.number)):
        z = complex(got)
        if not cmath.isfinite(z):
            raise Wrong(f"{what} is {short(z)}, which is not finite (NaN or infinity) — is something divided by "
                        "zero?")
        return z
    if isinstance(got, np.ndarray):
        raise Wrong(f"{what}: expected a complex number, got an array of shape {got.shape} — {fix}")
    shown = f"({', '.join(short(v) if isinstance(v, (int, float, complex)) else repr(v) for v in got)})" \
        if isinstance(got, (tuple, list)) else repr(got)
    raise Wrong(f"{what}: expected a complex number, got {type(got).__name__} {shown} — {fix}")
