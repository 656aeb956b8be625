"""Speed of the chapter-6 image deformation widget (``make bench``; also ``python benchmarks/bench_deform.py``).

Target (issue 4): one widget update — blend + apply on the default grid — takes ≤ 16 ms of compute. Reported:
blend + apply (dual complex) on the default 33 × 39 grid and on a 512 × 512 grid; the widget's whole compute
(both blends, both Jacobians); the texture rasteriser for one picture, at the live widget's panel size (from the
half-size photo, as the widget draws it) and at 416 × 420 from the full photo; a live slider move (compute, the
two pictures rasterised and blitted with the handles, JPEG); and a full redraw of the widget's figure to an Agg
canvas. Times are the best of several repeats, in ms.
"""
from __future__ import annotations

import timeit

import matplotlib

matplotlib.use("Agg")

from dqwalk.deform import deform_points, grid_points, rasterise  # noqa: E402
from dqwalk.widgets._base import LiveCanvas, new_figure  # noqa: E402
from dqwalk.widgets.ch06 import (CANVAS, NX, LiveDeformationScene, PhotoMesh, compute_deformation,  # noqa: E402
                                 draw_deformation, handles_from_params, photo, photo_level)

TARGET_MS = 16.0


def best_ms(fn, repeat=7, number=1):
    fn()
    return min(timeit.repeat(fn, repeat=repeat, number=number)) / number * 1e3


def run():
    img = photo()
    handles = handles_from_params(head_angle=75.0, head_tx=30.0, left_angle=-20.0)
    g = grid_points(img.shape[1], img.shape[0], nx=NX)
    g512 = grid_points(img.shape[1], img.shape[0], nx=512, ny=512)
    table = []
    t = best_ms(lambda: deform_points(g, handles, "dc"), repeat=15, number=10)
    table.append((f"blend+apply, default grid {g.shape[1]}x{g.shape[0]} (ms)", t,
                  f"target <= {TARGET_MS:g} ms: {'PASS' if t <= TARGET_MS else 'FAIL'}"))
    t = best_ms(lambda: compute_deformation(head_angle=75.0, head_tx=30.0, left_angle=-20.0), repeat=15, number=5)
    table.append(("widget compute: DC + LBS + Jacobians (ms)", t,
                  f"target <= {TARGET_MS:g} ms: {'PASS' if t <= TARGET_MS else 'FAIL'}"))
    t = best_ms(lambda: deform_points(g512, handles, "dc"), repeat=5)
    table.append(("blend+apply, 512x512 grid (ms)", t, f"{g512.shape[0] * g512.shape[1]} points"))
    f = deform_points(g, handles, "dc")
    params = dict(head_angle=75.0, head_tx=30.0, left_angle=-20.0)
    live = LiveCanvas(LiveDeformationScene(new_figure(LiveDeformationScene.figsize)))
    live.frame(compute_deformation(**params))
    mesh = next(a for a in live.scene.moving_artists if isinstance(a, PhotoMesh))
    rows, cols = mesh.last_rgba.shape[:2]
    half = photo_level(2)
    t = best_ms(lambda: rasterise(half, g / 2, f, mesh.last_extent, (rows, cols), dtype="uint8"), repeat=15)
    table.append((f"rasterise one picture {cols}x{rows} px, live widget (ms)", t,
                  "the panel's canvas pixels, from the half-size photo, as bytes"))
    t = best_ms(lambda: rasterise(img, g, f, CANVAS, (420, 416)), repeat=7)
    table.append(("rasterise one picture 416x420 px, full photo (ms)", t, "float32 RGBA, scanline texture mapping"))
    angles = [75.0, 80.0]

    def move():
        angles.reverse()
        live.frame(compute_deformation(**{**params, "head_angle": angles[0]}))

    t = best_ms(move, repeat=15)
    table.append(("live slider move: compute + 2 pictures blitted + JPEG (ms)", t,
                  f"{live.canvas.get_width_height()[0]}x{live.canvas.get_width_height()[1]} px canvas; target <= 20 ms "
                  f"on a quiet machine: {'PASS' if t <= 20 else 'FAIL'}"))
    state = compute_deformation(**params)

    def redraw():
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        fig = new_figure((9, 5))
        FigureCanvasAgg(fig)
        draw_deformation(state, fig)
        fig.canvas.draw()

    t = best_ms(redraw, repeat=5)
    table.append(("full redraw to Agg: 2 pictures + handles (ms)", t,
                  "a new figure laid out and drawn in full (a slider move blits instead: the row above)"))
    return table


if __name__ == "__main__":
    for name, value, note in run():
        print(f"{name:<52} {value:9.3f}  {note}")
