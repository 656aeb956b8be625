"""Chapter 6 widget: pure compute and draw, the demo wrapper and the static twin."""
import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")

from dqwalk.deform import Handle, deform_points  # noqa: E402
from dqwalk.widgets import new_figure  # noqa: E402
from dqwalk.widgets.ch06 import (DEFAULTS, HANDLE_NAMES, PhotoMesh, compute_deformation,  # noqa: E402
                                 deformation_demo, deformation_twin, draw_deformation, handles_from_params, photo)


def test_photo_is_the_sample_photograph():
    img = photo()
    assert img.shape == (600, 512, 3) and img.dtype == np.uint8 and 60 < img.mean() < 200


def test_handles_from_params():
    hs = handles_from_params(head_angle=90.0, left_tx=5.0)
    assert [h.position for h in hs][0] == (256.0, 430.0)
    assert np.isclose(hs[0].angle, np.pi / 2) and hs[1].translation == (5.0, 0.0)
    with pytest.raises(TypeError):
        handles_from_params(neck_angle=3.0)


def test_compute_matches_the_library_and_lbs_shrinks():
    s = compute_deformation(head_angle=120.0)
    assert s["grid"].shape == (39, 33, 2)
    assert np.allclose(s["dc"], deform_points(s["grid"], s["handles"], "dc"))
    assert np.allclose(s["lbs"], deform_points(s["grid"], s["handles"], "lbs"))
    assert s["det_local_lbs"].min() < 0.3                       # cos²(60°) = 0.25 midway
    near = np.linalg.norm(s["grid"] - s["handles"][0].position, axis=-1) < 100
    assert abs(s["det_dc"][near].mean() - 1) < 0.02 and s["det_lbs"][near].mean() < 0.7


def test_compute_at_rest_is_the_identity():
    s = compute_deformation(head_angle=0.0)
    assert np.allclose(s["dc"], s["grid"]) and np.allclose(s["lbs"], s["grid"])


def test_draw_shows_the_photo_deformed():
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    s = compute_deformation(head_angle=45.0, head_tx=30.0)
    fig = draw_deformation(s, new_figure((9, 5)))
    axes = fig.axes
    assert len(axes) == 2
    FigureCanvasAgg(fig).draw()
    meshes = [[a for a in ax.get_children() if isinstance(a, PhotoMesh)] for ax in axes]
    assert all(len(m) == 1 for m in meshes)
    pics = [m[0].last_rgba for m in meshes]
    assert all(p.dtype == np.uint8 and p.shape[-1] == 4 and (p[..., 3] > 0).mean() > 0.3 for p in pics)
    assert not np.array_equal(pics[0], pics[1])                 # DC and LBS differ
    # drawn at the canvas's own pixels: as many columns as the panel is wide on the canvas
    for ax, p in zip(axes, pics):
        assert abs(p.shape[1] - ax.bbox.width) <= 1 and abs(p.shape[0] - ax.bbox.height) <= 1


def test_photo_mesh_shows_the_rasterised_photo_the_right_way_up():
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    s = compute_deformation(head_angle=0.0)                     # at rest: the photograph itself
    from matplotlib.figure import Figure
    fig = Figure((4, 4), dpi=100)
    FigureCanvasAgg(fig)
    ax = fig.add_axes((0, 0, 1, 1))
    ax.set_axis_off()
    mesh = ax.add_artist(PhotoMesh((0.0, 512.0, 0.0, 600.0)))
    mesh.set_mesh(s.grid, s.dc)
    ax.set_xlim(0, 512)
    ax.set_ylim(0, 600)
    fig.canvas.draw()
    shown = np.asarray(fig.canvas.buffer_rgba())[..., :3].astype(float)
    # the canvas is 400 px square, the photo squeezed into it: compare with the photo sampled there
    rows = ((np.arange(400) + 0.5) / 400 * 600).astype(int)
    cols = ((np.arange(400) + 0.5) / 400 * 512).astype(int)
    want = photo()[rows][:, cols].astype(float)
    assert np.abs(shown - want).mean() < 12                     # same picture (box-filtered), not flipped
    assert np.abs(shown[::-1] - want).mean() > 30


def test_photo_levels_average_blocks():
    from dqwalk.widgets.ch06 import photo_level
    full = photo_level(1)
    assert np.allclose(full, photo() / 255.0, atol=1e-6)
    half = photo_level(2)
    assert half.shape == (300, 256, 3) and not half.flags.writeable
    assert np.allclose(half[10, 20], full[20:22, 40:42].mean(axis=(0, 1)), atol=1e-6)
    with pytest.raises(ValueError):
        photo_level(3)


def test_demo_refreshes():
    box = deformation_demo()
    assert box.last_state["handles"][0].angle == pytest.approx(np.radians(DEFAULTS["head_angle"]))
    tab = box.children[0]
    assert len(tab.children) == len(HANDLE_NAMES)
    slider = tab.children[0].children[2]                        # head rotation
    slider.value = -90.0
    assert box.last_state["handles"][0].angle == pytest.approx(-np.pi / 2)
    assert box.last_compute_seconds < 1.0


def test_twin_has_frames():
    twin = deformation_twin(values=[-90.0, 0.0, 90.0])
    assert len(twin) == 3 and "dqwalk-twin" in twin._repr_html_()
    assert len(set(twin.frames)) == 3


def test_live_widget_and_twin_follow_the_house_rules():
    from widget_checks import check_live_widget, check_twin
    from dqwalk.widgets import ch06
    check_live_widget(ch06.deformation_demo)
    check_twin(ch06.deformation_twin())
