import math

import numpy as np
import pytest

from dqwalk.widgets import ch02
from dqwalk.widgets import new_figure


def test_orders_same_rotation_translation_R_t():
    s = ch02.compute_orders(angle=90.0, tx=1.0, ty=0.0)
    assert np.allclose(s["equivalent_t"], [0.0, 1.0])
    assert np.allclose(s["translate_then_rotate"], s["shape"] @ s["R"].T + s["equivalent_t"])
    assert not np.allclose(s["translate_then_rotate"], s["rotate_then_translate"])
    assert s["gap"] == pytest.approx(math.sqrt(2))
    # homogeneous matrices agree with the point maps
    P = np.c_[s["shape"], np.ones(len(s["shape"]))]
    assert np.allclose((P @ s["M_rt"].T)[:, :2], s["rotate_then_translate"])
    assert np.allclose((P @ s["M_tr"].T)[:, :2], s["translate_then_rotate"])


def test_orders_agree_at_zero_angle():
    s = ch02.compute_orders(angle=0.0, tx=1.0, ty=2.0)
    assert s["gap"] == 0.0 and np.allclose(s["translate_then_rotate"], s["rotate_then_translate"])


def test_bad_input():
    with pytest.raises(ValueError, match="finite"):
        ch02.compute_orders(angle=float("nan"))
    with pytest.raises(ValueError, match="shape"):
        ch02.homogeneous_2d(np.eye(3), [0, 0])


def test_draw_demo_twin():
    fig = ch02.draw_orders(ch02.compute_orders(), new_figure())
    assert len(fig.axes) == 2 and all(len(ax.patches) == 2 for ax in fig.axes)
    box = ch02.orders_demo()
    box.refresh()
    assert box.last_state["gap"] > 0
    assert 8 <= len(ch02.orders_twin()) <= 40


def test_live_widget_and_twin_follow_the_house_rules():
    from widget_checks import check_live_widget, check_twin
    check_live_widget(ch02.orders_demo)
    check_twin(ch02.orders_twin())
