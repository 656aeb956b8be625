"""LaTeX for ``_repr_latex_`` of the number types: ``1 + 2i + 3j + 4k``, ``3 + 2\\varepsilon``."""
from __future__ import annotations

import numpy as np

from . import _backend as B


def _fmt(c):
    if B.is_symbolic(c):  # printing: sympy writes its own LaTeX
        import sympy
        return sympy.latex(c)
    if isinstance(c, np.ndarray) and c.ndim > 0:
        return None
    c = float(c)
    return f"{c:.6g}"


def latex_terms(terms):
    """Join ``(coefficient, unit)`` pairs into ``a + b u + …``, dropping zero terms; batches show a shape."""
    parts = []
    for c, unit in terms:
        s = _fmt(c)
        if s is None:
            shape = np.shape(c)
            return r"\text{batch of shape } " + str(tuple(shape)).replace(" ", "")
        if s in ("0", "-0"):
            continue
        if unit and s == "1":
            s = ""
        elif unit and s == "-1":
            s = "-"
        if B.is_symbolic(c) and unit:  # printing: a sympy sum times a unit needs parentheses
            import sympy
            if isinstance(c, sympy.Add):
                s = r"\left(" + s + r"\right)"
        parts.append(f"{s}{' ' if unit and s and s != '-' else ''}{unit}")
    if not parts:
        return "0"
    out = parts[0]
    for p in parts[1:]:
        out += (" - " + p[1:]) if p.startswith("-") else (" + " + p)
    return out
