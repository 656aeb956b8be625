import math

import numpy as np
from nbtools import solution_namespace

from dqwalk import Quaternion
from dqwalk.exercises import ch02

NB = "notebooks/02_rigid_transforms.ipynb"


def test_2_1_invert():
    ns = solution_namespace(NB, "2.1")
    assert ch02.check_invert(ns["invert"])
    r = ch02.check_invert(lambda R, t: (R.T, -t))                        # forgot to turn the translation back
    assert r.status == "failed" and "R2 t + t2 must be 0" in r.message and "np.float64" not in r.message
    r = ch02.check_invert(lambda R, t: (R, -t))
    assert r.status == "failed" and "transpose" in r.message
    r = ch02.check_invert(lambda R, t: np.eye(len(t) + 1))               # a matrix, not a pair
    assert r.status == "failed" and "expected a pair" in r.message
    r = ch02.check_invert(lambda R, t: (R.T, [float("nan")] * len(t)))
    assert r.status == "failed" and "not finite" in r.message


def test_2_2_swap_order():
    ns = solution_namespace(NB, "2.2")
    assert ch02.check_swap_order(ns["swap_order"])
    assert ch02.check_swap_order(lambda th, t: np.asarray(t)).status == "failed"
    inverse = lambda th, t: ns["swap_order"](-th, t)                      # Rᵀ t
    r = ch02.check_swap_order(inverse)
    assert r.status == "failed" and "wrong way" in r.message
    r = ch02.check_swap_order(lambda th, t: "t")
    assert r.status == "failed" and "raised" not in r.message


def test_2_3_rodrigues():
    ns = solution_namespace(NB, "2.3")
    assert ch02.check_rodrigues(ns["rodrigues"])
    assert ch02.check_rodrigues(lambda a, t: ns["rodrigues"](a, t).T).status == "failed"          # wrong sign
    assert ch02.check_rodrigues(lambda a, t: ns["rodrigues"](a, t / 2)).status == "failed"        # half angle
    unnormalised = lambda a, t: (np.eye(3) + math.sin(t) * np.cross(np.eye(3), a) * -1)
    assert ch02.check_rodrigues(unnormalised).status == "failed"
    r = ch02.check_rodrigues(lambda a, t: np.eye(4))
    assert r.status == "failed" and "shape (4, 4)" in r.message


def test_2_4_hinge():
    ns = solution_namespace(NB, "2.4")
    assert ch02.check_hinge(ns["hinge"])

    def through_origin(axis, point, theta):
        T = np.eye(4)
        T[:3, :3] = Quaternion.from_axis_angle(np.asarray(axis) / np.linalg.norm(axis), theta).to_matrix()
        return T
    r = ch02.check_hinge(through_origin)
    assert r.status == "failed" and "through the origin" in r.message

    def swapped(axis, point, theta):
        T = through_origin(axis, point, theta)
        T[:3, 3] = T[:3, :3] @ point - point
        return T
    r = ch02.check_hinge(swapped)
    assert r.status == "failed" and "swapped" in r.message
    assert ch02.check_hinge(lambda a, p, t: np.eye(3)).status == "failed"


def _rod(axis, t, normalise=True):
    u = np.asarray(axis, dtype=float)
    u = u / np.linalg.norm(u) if normalise else u
    K = np.array([[0, -u[2], u[1]], [u[2], 0, -u[0]], [-u[1], u[0], 0]])
    return np.eye(3) + math.sin(t) * K + (1 - math.cos(t)) * K @ K


def test_each_checker_names_the_common_slips():
    r = ch02.check_invert(lambda R, t: (R.T, -R @ t))
    assert r.status == "failed" and "wrong way" in r.message
    r = ch02.check_invert(lambda R, t: np.eye(len(t) + 1))
    assert "homogeneous matrix" in r.message
    rot = lambda th: np.array([[math.cos(th), -math.sin(th)], [math.sin(th), math.cos(th)]])
    for wrong, words in ((lambda th, t: np.asarray(t), "t itself"), (lambda th, t: -rot(th) @ t, "sign"),
                         (lambda th, t: rot(math.radians(th)) @ t, "radians")):
        r = ch02.check_swap_order(wrong)
        assert r.status == "failed" and words in r.message, r.message
    for wrong, words in ((lambda a, t: _rod(a, t).T, "−θ"), (lambda a, t: _rod(a, t / 2), "θ/2"),
                         (lambda a, t: _rod(a, t, normalise=False), "normalise"),
                         (lambda a, t: _rod(a, math.radians(t)), "radians")):
        r = ch02.check_rodrigues(wrong)
        assert r.status == "failed" and words in r.message, r.message

    def hinge(axis, point, theta, sign=1, transpose=False):
        R = _rod(axis, sign * theta)
        T = np.eye(4)
        T[:3, :3], T[:3, 3] = R, np.asarray(point) - R @ np.asarray(point)
        return T.T if transpose else T
    r = ch02.check_hinge(lambda a, p, t: hinge(a, p, t, sign=-1))
    assert r.status == "failed" and "−θ" in r.message
    r = ch02.check_hinge(lambda a, p, t: hinge(a, p, t, transpose=True))
    assert r.status == "failed" and "last column" in r.message
    assert ch02.check_hinge(hinge)
