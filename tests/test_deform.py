"""dqwalk.deform: weights, blends, Jacobian, rasteriser."""
import numpy as np
import pytest

from dqwalk import DualComplex
from dqwalk.blend import dual_complex_blend
from dqwalk.deform import (Handle, blend_transforms, deform_image, deform_points, grid_points, handle_transforms,
                           inverse_square_weights, jacobian_determinant, lbs_matrices, local_linear_parts,
                           rasterise, sample_image)

G = grid_points(512.0, 600.0, nx=33)
HANDLES = [Handle((256.0, 430.0), angle=2.0, translation=(30.0, -20.0)), Handle((110.0, 180.0), angle=-0.4),
           Handle((400.0, 180.0), translation=(10.0, 5.0)), Handle((256.0, 40.0), angle=0.3)]


def _image(h=60, w=50):
    rng = np.random.default_rng(3)
    return rng.integers(0, 256, (h, w, 3), dtype=np.uint8)


def test_grid_shape_and_orientation():
    g = grid_points(512.0, 600.0, nx=33)
    assert g.shape == (39, 33, 2)
    assert np.allclose(g[0, 0], [0, 600]) and np.allclose(g[-1, -1], [512, 0])   # row 0 at the top


def test_handle_transform_rotates_about_its_position():
    h = Handle((3.0, -1.0), angle=0.7, translation=(2.0, 5.0))
    q = h.transform()
    assert q.is_unit()
    assert np.allclose(q.apply(h.position), [5.0, 4.0])
    p = np.array([10.0, 2.0])
    c, s = np.cos(0.7), np.sin(0.7)
    assert np.allclose(q.apply(p), np.array([[c, -s], [s, c]]) @ (p - [3.0, -1.0]) + [3.0, -1.0] + [2.0, 5.0])
    assert handle_transforms([h, h]).shape == (2,)


def test_weights_partition_of_unity_and_inverse_square(rng):
    pos = np.array([h.position for h in HANDLES])
    pts = rng.uniform(0, 600, (200, 2))
    w = inverse_square_weights(pts, pos)
    assert w.shape == (200, 4) and np.all(w > 0) and np.allclose(w.sum(1), 1)
    d2 = ((pts[:, None] - pos) ** 2).sum(-1)
    assert np.allclose(w[:, 0] / w[:, 1], d2[:, 1] / d2[:, 0])          # 1/d², not 1/d
    w1 = inverse_square_weights(pts, pos, power=1)
    assert not np.allclose(w1, w)
    assert np.allclose(w1[:, 0] / w1[:, 1], np.sqrt(d2[:, 1] / d2[:, 0]))


def test_weights_exact_at_handles_without_warnings():
    pos = np.array([h.position for h in HANDLES])
    assert np.array_equal(inverse_square_weights(pos, pos), np.eye(4))
    # coincident handles split their point equally
    assert np.allclose(inverse_square_weights([[0.0, 0.0]], [[0.0, 0.0], [0.0, 0.0], [1.0, 0.0]]), [[0.5, 0.5, 0]])


def test_handles_own_points_follow_exactly():
    pos = np.array([h.position for h in HANDLES])
    for method in ("dc", "lbs"):
        out = deform_points(pos, HANDLES, method)
        assert np.allclose(out, [h.transform().apply(h.position) for h in HANDLES], atol=1e-9)


def test_single_handle_moves_everything_rigidly():
    h = Handle((100.0, 200.0), angle=1.2, translation=(-30.0, 12.0))
    for method in ("dc", "lbs"):
        out = deform_points(G, [h], method)
        assert np.allclose(out, h.transform().apply(G))
        assert np.allclose(jacobian_determinant(G, out), 1.0)


def test_identity_handles_leave_the_image_unchanged():
    hs = [Handle(h.position) for h in HANDLES]
    for method in ("dc", "lbs"):
        assert np.allclose(deform_points(G, hs, method), G, atol=1e-9)
    img = _image()
    g = grid_points(50.0, 60.0, nx=11)
    out = rasterise(img, g, deform_points(g, [Handle((10.0, 10.0)), Handle((40.0, 50.0))]), (0, 50, 0, 60), (60, 50))
    assert np.allclose(out[..., 3], 1.0)                         # fully covered
    assert np.allclose(out[..., :3], img / 255.0, atol=1e-5)     # pixel for pixel the same picture


def test_dc_blend_is_rigid_at_every_point_and_lbs_is_not():
    pts = G.reshape(-1, 2)
    R = local_linear_parts(pts, HANDLES, "dc")
    assert np.allclose(np.einsum("nji,njk->nik", R, R), np.eye(2), atol=1e-12)
    assert np.allclose(np.linalg.det(R), 1.0, atol=1e-12)
    L = local_linear_parts(pts, HANDLES, "lbs")
    assert np.linalg.det(L).min() < 0.8
    # and the deformed points are exactly those blended transforms applied
    w = inverse_square_weights(pts, [h.position for h in HANDLES])
    q = blend_transforms(handle_transforms(HANDLES), w)
    assert np.all(q.is_unit())
    assert np.allclose(q.apply(pts), deform_points(pts, HANDLES))


def test_blend_equals_dual_complex_blend_and_by_hand_sum():
    qs = handle_transforms(HANDLES)
    w = inverse_square_weights(G, [h.position for h in HANDLES])
    mine = blend_transforms(qs, w)
    assert mine.shape == G.shape[:2]
    ref = dual_complex_blend(qs, w.reshape(-1, 4))
    assert np.allclose(mine.to_array().reshape(-1, 4), ref.to_array())
    k = (7, 11)
    by_hand = sum((w[k][j] * qs[j] for j in range(4)), DualComplex(0.0, 0.0, 0.0, 0.0)).normalized()
    assert by_hand.isclose(mine[k], atol=1e-12, up_to_sign=True)


def test_lbs_matrices_are_the_weighted_matrices(rng):
    qs = handle_transforms(HANDLES)
    w = rng.dirichlet(np.ones(4), size=5)
    M = lbs_matrices(qs, w)
    want = np.einsum("nk,kij->nij", w, qs.to_matrix())
    assert np.allclose(M, want)
    half = lbs_matrices(handle_transforms([Handle(), Handle(angle=np.pi)]), [0.5, 0.5])
    assert np.allclose(half[:2, :2], 0.0)


def test_jacobian_determinant_of_known_maps():
    g = grid_points(4.0, 3.0, nx=9, ny=7)
    A = np.array([[2.0, 1.0], [0.5, 3.0]])
    assert np.allclose(jacobian_determinant(g, g @ A.T + [1.0, -2.0]), np.linalg.det(A))
    flip = g * [-1.0, 1.0]
    assert np.allclose(jacobian_determinant(g, flip), -1.0)
    # a nonlinear map: f(x, y) = (x², y), det = 2x (exact for central differences of a quadratic inside)
    f = np.stack([g[..., 0] ** 2, g[..., 1]], -1)
    assert np.allclose(jacobian_determinant(g, f)[:, 1:-1], 2 * g[:, 1:-1, 0])


def test_far_points_move_less():
    hs = [Handle((0.0, 0.0), translation=(10.0, 0.0)), Handle((100.0, 0.0)), Handle((0.0, 100.0))]
    xs = np.array([[5.0, 5.0], [20.0, 20.0], [40.0, 40.0]])
    shift = np.linalg.norm(deform_points(xs, hs) - xs, axis=1)
    assert shift[0] > shift[1] > shift[2] > 0


def test_sample_image_bilinear_and_orientation():
    img = np.zeros((2, 2), dtype=float)
    img[0, 1] = 1.0                                           # the top-right pixel
    assert np.isclose(sample_image(img, [1.5, 1.5])[0], 1.0)  # its centre (x = 1.5, y = 1.5 with y up)
    assert np.isclose(sample_image(img, [1.0, 1.0])[0], 0.25)


def test_rasterise_translates_the_picture():
    img = _image(40, 40)
    g = grid_points(40.0, 40.0, nx=5)
    out = rasterise(img, g, g + [10.0, 0.0], (0, 60, 0, 40), (40, 60))
    assert np.allclose(out[:, :10, 3], 0.0) and np.allclose(out[:, 10:50, 3], 1.0)
    assert np.allclose(out[:, 10:50, :3], img / 255.0, atol=1e-5)


def _rasterise_reference(image, grid, deformed, extent, shape, background=(1.0, 1.0, 1.0, 0.0)):
    """The first, plain rasteriser (before the scanline one): every pixel of each triangle's bounding box is
    tested by its barycentric coordinates; kept here as the reference the fast one must reproduce."""
    a = np.asarray(image)
    a = a.astype(np.float32) / 255 if a.dtype == np.uint8 else a.astype(np.float32)
    if a.ndim == 2:
        a = a[..., None]
    g, f = np.asarray(grid, float), np.asarray(deformed, float)
    x0, x1, y0, y1 = map(float, extent)
    rows, cols = shape
    sx, sy = cols / (x1 - x0), rows / (y1 - y0)
    u = (f[..., 0] - x0) * sx - 0.5
    v = (y1 - f[..., 1]) * sy - 0.5

    def corners(arr):
        a00, a01, a10, a11 = arr[:-1, :-1], arr[:-1, 1:], arr[1:, :-1], arr[1:, 1:]
        return np.concatenate([np.stack([a00, a01, a10], -1).reshape(-1, 3),
                               np.stack([a11, a10, a01], -1).reshape(-1, 3)])

    U, V = corners(u), corners(v)
    SX, SY = corners(g[..., 0]), corners(g[..., 1])
    e1u, e1v = U[:, 1] - U[:, 0], V[:, 1] - V[:, 0]
    e2u, e2v = U[:, 2] - U[:, 0], V[:, 2] - V[:, 0]
    den = e1u * e2v - e1v * e2u
    umin = np.maximum(np.ceil(U.min(1)), 0).astype(np.int64)
    umax = np.minimum(np.floor(U.max(1)), cols - 1).astype(np.int64)
    vmin = np.maximum(np.ceil(V.min(1)), 0).astype(np.int64)
    vmax = np.minimum(np.floor(V.max(1)), rows - 1).astype(np.int64)
    nu, nv = umax - umin + 1, vmax - vmin + 1
    idx = np.nonzero((nu > 0) & (nv > 0) & (np.abs(den) > 1e-12))[0]
    nu, nv = nu[idx], nv[idx]
    counts = nu * nv
    out = np.empty((rows, cols, 4), dtype=np.float32)
    out[...] = np.asarray(background, dtype=np.float32)
    tri = np.repeat(idx, counts)
    local = np.arange(tri.size) - np.repeat(np.cumsum(counts) - counts, counts)
    nut = np.repeat(nu, counts)
    pu, pv = umin[tri] + local % nut, vmin[tri] + local // nut
    du, dv, dt = pu - U[tri, 0], pv - V[tri, 0], den[tri]
    l1 = (du * e2v[tri] - dv * e2u[tri]) / dt
    l2 = (e1u[tri] * dv - e1v[tri] * du) / dt
    inside = (l1 >= -1e-9) & (l2 >= -1e-9) & (l1 + l2 <= 1 + 1e-9)
    tri, pu, pv, l1, l2 = tri[inside], pu[inside], pv[inside], l1[inside], l2[inside]
    src = np.stack([SX[tri, 0] + l1 * (SX[tri, 1] - SX[tri, 0]) + l2 * (SX[tri, 2] - SX[tri, 0]),
                    SY[tri, 0] + l1 * (SY[tri, 1] - SY[tri, 0]) + l2 * (SY[tri, 2] - SY[tri, 0])], -1)
    colour = sample_image(a, src)
    if colour.shape[-1] == 1:
        colour = np.repeat(colour, 3, axis=-1)
    if colour.shape[-1] == 3:
        colour = np.concatenate([colour, np.ones(colour.shape[:-1] + (1,), np.float32)], -1)
    out[pv, pu] = colour
    return out


@pytest.mark.parametrize("handles", [
    HANDLES,                                                                      # a mild deformation
    [Handle((256.0, 430.0), angle=np.radians(170)), Handle((110.0, 180.0)), Handle((400.0, 180.0)),
     Handle((256.0, 40.0), angle=np.radians(-170))],                              # folds over itself
])
@pytest.mark.parametrize("method", ["dc", "lbs"])
def test_rasterise_matches_the_plain_reference(handles, method):
    # the photo-sized grid on a random picture, onto a canvas with a margin, at two resolutions: the same
    # pixels covered (folds included: the same triangle drawn last) and the same colours to float32 rounding
    img = np.random.default_rng(5).integers(0, 256, (600, 512, 3), dtype=np.uint8)
    f = deform_points(G, handles, method)
    for shape in [(210, 208), (321, 318)]:
        want = _rasterise_reference(img, G, f, (-160, 672, -120, 720), shape)
        got = rasterise(img, G, f, (-160, 672, -120, 720), shape)
        assert got.dtype == np.float32 and got.shape == want.shape
        assert np.array_equal(got[..., 3] > 0, want[..., 3] > 0)
        assert np.abs(got - want).max() < 1e-4


def test_rasterise_bytes_grey_and_alpha():
    img = _image()
    g = grid_points(50.0, 60.0, nx=6)
    f = deform_points(g, [Handle((10.0, 10.0), angle=0.5), Handle((40.0, 50.0))])
    ext, shape = (-20, 70, -20, 80), (50, 45)
    as_float = rasterise(img, g, f, ext, shape)
    as_bytes = rasterise(img, g, f, ext, shape, dtype=np.uint8)
    assert as_bytes.dtype == np.uint8
    assert np.abs(as_bytes.astype(float) - np.round(as_float * 255)).max() <= 1
    assert np.array_equal(as_bytes[0, 0], [255, 255, 255, 0])                  # the background, as bytes
    grey = rasterise(img[..., 0], g, f, ext, shape)
    assert np.allclose(grey[..., 1], grey[..., 0]) and np.allclose(grey[..., :3], as_float[..., :1], atol=1e-6)
    rgba = np.concatenate([img, np.full(img.shape[:2] + (1,), 128, np.uint8)], -1)
    half = rasterise(rgba, g, f, ext, shape, background=0.0)
    covered = as_float[..., 3] > 0
    assert np.allclose(half[covered, 3], 128 / 255) and np.all(half[~covered] == 0)
    with pytest.raises(ValueError):
        rasterise(img, g, f, ext, shape, dtype=np.float64)
    with pytest.raises(ValueError):
        rasterise(img, g, f, ext, shape, background=(1.0, 1.0, 1.0))


def test_rasterise_sees_changes_of_a_writeable_image_and_caches_a_read_only_one():
    img = _image()
    g = grid_points(50.0, 60.0, nx=6)
    first = rasterise(img, g, g, (0, 50, 0, 60), (60, 50))
    img[...] = 0                                     # writeable: converted again on each call
    assert rasterise(img, g, g, (0, 50, 0, 60), (60, 50))[..., :3].max() == 0 and first[..., :3].max() > 0
    base = _image()
    view = base.view()
    view.setflags(write=False)                       # read-only, but a view of an array that can change
    assert rasterise(view, g, g, (0, 50, 0, 60), (60, 50))[..., :3].max() > 0
    base[...] = 0
    assert rasterise(view, g, g, (0, 50, 0, 60), (60, 50))[..., :3].max() == 0
    frozen = _image()
    frozen.setflags(write=False)
    again = [rasterise(frozen, g, g, (0, 50, 0, 60), (60, 50)) for _ in range(2)]
    assert np.array_equal(again[0], again[1]) and np.allclose(again[0][..., :3], frozen / 255.0, atol=1e-5)


def test_deform_image_keys_and_shapes():
    img = _image()
    r = deform_image(img, [Handle((25.0, 30.0), angle=0.2)], nx=9)
    assert r["rgba"].shape == (60, 50, 4) and r["grid"].shape == r["deformed"].shape == (11, 9, 2)
    assert np.allclose(r["det"], 1.0)


@pytest.mark.parametrize("call, exc", [
    (lambda: deform_points(G, [], "dc"), ValueError),
    (lambda: deform_points(G, HANDLES, "matrix"), ValueError),
    (lambda: deform_points(G, [(0.0, 0.0)]), TypeError),
    (lambda: deform_points(np.zeros((3, 3)), HANDLES), ValueError),
    (lambda: deform_points([[np.nan, 0.0]], HANDLES), ValueError),
    (lambda: Handle((0.0, 0.0, 0.0)), ValueError),
    (lambda: Handle((0.0, 0.0), angle="90"), TypeError),
    (lambda: Handle((0.0, 0.0), angle=np.inf), ValueError),
    (lambda: Handle().moved(scale=2.0), TypeError),
    (lambda: inverse_square_weights(G, np.zeros((0, 2))), ValueError),
    (lambda: inverse_square_weights(G, [[0.0, 0.0]], power=0), ValueError),
    (lambda: grid_points(0.0, 1.0), ValueError),
    (lambda: grid_points(1.0, 1.0, nx=1), ValueError),
    (lambda: blend_transforms(handle_transforms(HANDLES), np.ones((3, 5))), ValueError),
    (lambda: blend_transforms(handle_transforms(HANDLES), -np.ones((3, 4))), ValueError),
    (lambda: blend_transforms(np.ones((4, 4)), np.ones((3, 4))), TypeError),
    (lambda: blend_transforms(DualComplex(2.0, 0.0, 0.0, 0.0), np.ones((3, 1))), ValueError),
    (lambda: jacobian_determinant(G, G[:-1]), ValueError),
    (lambda: rasterise(np.zeros((4, 4, 2)), G, G, (0, 1, 0, 1), (4, 4)), ValueError),
    (lambda: rasterise(_image(), G, G, (1, 0, 0, 1), (4, 4)), ValueError),
    (lambda: rasterise(_image(), G, G, (0, 1, 0, 1), (0, 4)), ValueError),
    (lambda: rasterise(_image().astype(str), G, G, (0, 1, 0, 1), (4, 4)), TypeError),
])
def test_bad_input_raises(call, exc):
    with pytest.raises(exc):
        call()


def test_blend_of_opposite_turns_stays_unit_and_zero_weights_raise():
    qs = handle_transforms([Handle(), Handle(angle=np.pi)])      # p0 = 1 and p0 = i: never cancel with w ≥ 0
    assert blend_transforms(qs, [[0.5, 0.5]]).is_unit().all()
    with pytest.raises(ValueError):
        blend_transforms(qs, [[0.0, 0.0]])                        # no handle has a say: an error, not NaN
