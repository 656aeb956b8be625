"""Chapter 9 widget: LBS against DQS on the arm — pure compute and draw, the demo and its twins."""
import numpy as np
import pytest

from dqwalk.widgets import ch09
from dqwalk.widgets import new_figure


def test_widget_arm_size_and_cache():
    arm = ch09.widget_arm()
    assert arm.n_vertices == 10_042 and arm.n_rings % 2 == 1      # a ring on the elbow
    assert ch09.widget_arm() is arm
    with pytest.raises(ValueError, match="at least 100 vertices"):
        ch09.widget_arm(10)


def test_compute_candy_wrapper_and_rigidity():
    s = ch09.compute_skinning(twist=180.0, bend=0.0)
    assert s["lbs_radius"] < 1e-9 and s["lbs_volume"] < 0.9
    assert s["dqs_radius"] == pytest.approx(1.0, abs=1e-9) and s["dqs_volume"] == pytest.approx(1.0, abs=5e-3)
    assert s["lbs"].shape == s["dqs"].shape == (10_042, 3)
    rest = ch09.compute_skinning(twist=0.0, bend=0.0)
    np.testing.assert_allclose(rest["dqs"], rest["arm"].vertices, atol=1e-12)
    np.testing.assert_allclose(rest["lbs"], rest["arm"].vertices, atol=1e-12)
    half = ch09.compute_skinning(twist=120.0)
    assert half["lbs_radius"] == pytest.approx(0.5, abs=1e-9)       # cos(60°)


def test_compute_compensation_switch():
    off = ch09.compute_skinning(twist=0.0, bend=90.0, compensation=False)
    on = ch09.compute_skinning(twist=0.0, bend=90.0, compensation=True)
    assert off["dqs_bulge"] > 0.08 and on["dqs_bulge"] < off["dqs_bulge"] / 4
    np.testing.assert_array_equal(on["lbs"], off["lbs"])           # LBS untouched by the switch
    with pytest.raises(ValueError, match="finite twist"):
        ch09.compute_skinning(twist=np.inf)


def test_draw_two_3d_panels_with_measures():
    fig = ch09.draw_skinning(ch09.compute_skinning(twist=150.0, bend=40.0, compensation=True), new_figure())
    axes = fig.get_axes()
    assert len(axes) == 2 and all(a.name == "3d" for a in axes)
    assert axes[0].get_title().startswith("LBS: min radius") and "compensation" in axes[1].get_title()
    rings = axes[0].lines[0].get_data_3d()[0]
    assert len(axes[0].lines) == 3 and np.isnan(rings).sum() > 20      # the rings: one polyline, NaN-separated


def test_demo_refresh_and_twins():
    box = ch09.skinning_demo()
    box.refresh()
    assert box.last_state["twist"] == 90.0 and box.last_compute_seconds < 1.0
    twin = ch09.skinning_twin()
    assert len(twin) == 20 and twin.values[-1] == 180 and twin.params[1][1][-1] == 135
    assert len(ch09.skinning_twin("twist")) == 9
    assert "<img" in twin._repr_html_()
    assert len(ch09.skinning_twin("bend")) == 10
    with pytest.raises(ValueError, match="'both', 'twist' or 'bend'"):
        ch09.skinning_twin("scale")


def test_readout_reports_compute_time_and_measures():
    box = ch09.skinning_demo()
    s, text = box.last_state, box.children[-1].value          # the readout under the picture
    assert s["twist"] == 90.0
    assert 0 < s["seconds"] < 1.0 and "ms (budget 16 ms)" in text
    assert f"radius {s['lbs_radius']:.3f} r" in text


def test_live_widget_and_twin_follow_the_house_rules():
    from widget_checks import check_live_widget, check_twin
    check_live_widget(ch09.skinning_demo)
    check_twin(ch09.skinning_twin())
