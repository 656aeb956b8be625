"""Chapter 4 widget: the tangent explorer's numbers, drawing, demo and static twin."""
import numpy as np
import pytest
import sympy as sp

from dqwalk.widgets import ch04
from dqwalk.widgets import new_figure


@pytest.mark.parametrize("name, sym", [
    ("x³ − 2x", lambda x: x**3 - 2 * x),
    ("x · sin 3x", lambda x: x * sp.sin(3 * x)),
    ("exp(−x²)", lambda x: sp.exp(-x**2)),
    ("√(1 + x²) + cos x", lambda x: sp.sqrt(1 + x**2) + sp.cos(x)),
])
def test_value_and_slope_match_sympy(name, sym):
    x = sp.Symbol("x")
    for x0 in (-1.7, 0.0, 0.8, 2.0):
        s = ch04.compute_tangent(name, x0)
        assert s["value"] == pytest.approx(float(sym(x).subs(x, x0)), abs=1e-13)
        assert s["slope"] == pytest.approx(float(sp.diff(sym(x), x).subs(x, x0)), abs=1e-12)
        assert abs(s["central_difference"] - s["slope"]) < 1e-8


def test_bezier_program_slope_and_tangent_line():
    s = ch04.compute_tangent("Bézier arc length (handle height x)", 0.0)
    assert s["slope"] == pytest.approx(0.0, abs=1e-14)          # symmetric: the flat road is a minimum
    assert s["value"] == pytest.approx(3.0, abs=1e-12)
    s = ch04.compute_tangent("Bézier arc length (handle height x)", 1.0)
    i = np.argmin(abs(s["xs"] - 1.0))
    # the tangent touches the graph at x and stays below it (the length is convex in h here)
    assert abs(s["tangent"][i] - s["ys"][i]) < 0.02
    assert np.all(s["ys"] - s["tangent"] > -1e-9)
    assert s["ys"].shape == s["xs"].shape == s["tangent"].shape


def test_bad_input_raises():
    with pytest.raises(ValueError, match="expected a function among"):
        ch04.compute_tangent("tan", 0.5)
    with pytest.raises(ValueError, match=r"expected x in \[-2.0, 2.0\]"):
        ch04.compute_tangent("x³ − 2x", 5.0)
    with pytest.raises(ValueError, match="n ≥ 2"):
        ch04.compute_tangent("x³ − 2x", 0.5, n=1)


def test_draw_has_curve_tangent_and_title():
    fig = ch04.draw_tangent(ch04.compute_tangent("x³ − 2x", 1.0), new_figure())
    ax = fig.axes[0]
    assert len(ax.lines) >= 3
    assert "f(1.00 + ε) = -1.0000 + 1.0000 ε" in ax.get_title()


def test_demo_and_twin():
    box = ch04.tangent_demo()
    box.refresh()
    assert box.last_state["slope"] == pytest.approx(ch04.compute_tangent()["slope"])
    twin = ch04.tangent_twin()
    assert 8 <= len(twin) <= 40 and "<img" in twin._repr_html_()


def test_live_widget_and_twin_follow_the_house_rules():
    from widget_checks import check_live_widget, check_twin
    check_live_widget(ch04.tangent_demo)
    check_twin(ch04.tangent_twin())
