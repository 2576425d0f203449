"""The one-motor 6-PUS linapod: states, hooking rules, 6-US structure and inverse kinematics arrangements.

Issue #8 deliverables 1-2; thesis 000_da51c03f9b928e57.txt ch. 2, sec. 2.2 (racks, housings, hooking
rules 1-3) and sec. 2.3 (inverse kinematics: sphere / T-path intersections, at most 4^6 arrangements,
filtered by segments, distinct housings, hook pitch and non-singularity).
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from parakin.examples.linapod import EXAMPLES, FIG23_START
from parakin.geometry.pose import Pose
from parakin.geometry.rotations import so3_exp
from parakin.robots import load_robot
from parakin.robots.linapod import HousingState
from parakin.robots.linapod_ik import FILTERS, arrangements, leg_intersections


@pytest.fixture(scope="module")
def robot():
    return load_robot("linapod")


@pytest.fixture(scope="module")
def fig23_pose(robot):
    fk = robot.forward_kinematics(FIG23_START)
    assert bool(fk.converged)
    return fk.pose


# ---- states and the hooking rules (sec. 2.2) ------------------------------------------------------

def test_state_json_and_name_round_trip():
    state = HousingState.from_housings([("II", 3), ("X", 0), ("I", 2), ("II", -2), ("I", -3), ("II", -5)])
    assert state.housings[1] == ("X", 0)
    assert HousingState.from_name(state.name()) == state
    assert HousingState.from_housings(state.to_json()["housings"]) == state
    with pytest.raises(ValueError, match="same hook"):
        HousingState.from_housings([("II", 3), ("II", 3), ("I", 2), ("II", -2), ("I", -3), ("II", -5)])
    with pytest.raises(ValueError, match="six housings"):
        HousingState(((1, 0),))


def test_moving_rack_carries_its_housings_and_the_crossing_one(robot):
    """Rules 1-3: a rack moves its own housings and tows the one at the crossing; the others stay."""
    p = robot.pitch
    state = HousingState.from_housings([("II", 3), ("X", 0), ("I", 2), ("II", -2), ("I", -3), ("II", -5)])
    after = robot.move(state, "I", 2 * p)
    assert after.housings == [("II", 3), ("I", 2), ("I", 4), ("II", -2), ("I", -1), ("II", -5)]
    after = robot.move(state, "II", -p)
    assert after.housings == [("II", 2), ("II", -1), ("I", 2), ("II", -3), ("I", -3), ("II", -6)]
    # A housing passing through the crossing is towed through (the other rack is aligned).
    after = robot.move(state, "I", -3 * p)
    assert after.housings[2] == ("I", -1) and after.housings[1] == ("I", -3)


def test_moves_off_the_guide_or_through_a_misaligned_crossing_raise(robot):
    p = robot.pitch
    with pytest.raises(ValueError, match="off its guide"):
        robot.move(FIG23_START, "I", 6 * p)  # housing II at +5 would go to +11 > 10 hooks
    half = robot.move(FIG23_START, "II", 0.3 * p)  # rack II no longer aligned
    assert not half.aligned and half.offsets[1] == pytest.approx(0.3 * p)
    with pytest.raises(ValueError, match="not aligned"):
        robot.move(half, "I", -4 * p)  # housings V and III would reach the crossing


def test_state_off_the_guide_is_rejected(robot):
    with pytest.raises(ValueError, match=r"housings\[0\]"):
        robot.check_state(HousingState.from_housings([("II", 11), ("I", 4), ("I", 2), ("II", -2), ("I", -3), ("II", -5)]))


# ---- the 6-US structure of a state (sec. 2.3) -----------------------------------------------------

def test_home_is_an_assembly_mode_of_home_state(robot):
    assert np.max(np.abs(robot.leg_length_residual(robot.home_state, robot.home))) < 1e-9
    fk = robot.forward_kinematics(robot.home_state)
    assert bool(fk.converged)
    assert np.allclose(fk.pose.position, robot.home.position, atol=1e-9)
    assert robot.describe()["home"]["position"] == pytest.approx(robot.home.position.tolist())


def test_leg_lines_are_the_rows_of_the_finite_difference_jacobian(robot, fig23_pose):
    """Cross-check: d(leg length)/d(twist) by central differences equals the (unit) leg-line rows.

    The leg-line matrix of sec. 2.3 is singular exactly when the 6-US structure is an uncertainty
    configuration; its rows must be the gradients of the leg lengths, which we differentiate here.
    """
    pose, L, h = fig23_pose, robot.characteristic_length, 1e-6
    jac = np.zeros((6, 6))
    for k in range(6):
        t = np.zeros(6)
        t[k] = h
        plus = Pose(pose.position + t[:3], so3_exp(t[3:]) @ pose.rotation)
        t[k] = -h
        minus = Pose(pose.position + t[:3], so3_exp(t[3:]) @ pose.rotation)
        jac[:, k] = (robot.leg_length_residual(FIG23_START, plus) - robot.leg_length_residual(FIG23_START, minus)) / (2 * h)
    lines = robot.leg_lines(FIG23_START, pose)
    lines[:, 3:] *= L  # undo the homogenisation: moments about the platform point
    lines /= np.linalg.norm(lines[:, :3], axis=1, keepdims=True)
    assert np.allclose(np.abs(jac), np.abs(lines), atol=1e-6)
    jac[:, 3:] /= L
    sv = np.linalg.svd(jac, compute_uv=False)
    assert robot.singularity_measure(FIG23_START, pose) == pytest.approx(sv[-1] / sv[0], rel=1e-5)


# ---- inverse kinematics: arrangements and counts (sec. 2.3) --------------------------------------

def _brute_force_counts(robot, pose):
    """An independent implementation of the sec. 2.3 filters: a Python loop over all arrangements."""
    s = pose.position + robot.platform_points @ pose.rotation.T
    cands = []  # per leg: list of (rack, position, on_segment)
    for i in range(6):
        legs = []
        for rack in (0, 1):
            # point x(t) = t e_rack + h_i e_z; |x - s|^2 = l^2  <=>  t^2 - 2 t s_r + (|s|^2 - 2 h s_z + h^2 - l^2) = 0
            c = s[i] @ s[i] - 2 * robot.heights[i] * s[i, 2] + robot.heights[i] ** 2 - robot.leg_lengths[i] ** 2
            roots = np.roots([1.0, -2 * s[i, rack], c])
            for t in np.sort(roots.real) if np.all(np.isreal(roots)) else []:
                lo, hi = robot.extents[rack]
                legs.append((rack, float(t), lo - 1e-12 <= t <= hi + 1e-12))
        cands.append(legs)
    counts = dict.fromkeys(FILTERS, 0)
    counts["intersections"] = int(np.prod([len(c) for c in cands]))
    p, tol, w = robot.pitch, robot.pitch_tolerance, robot.housing_width
    survivors = []
    for combo in itertools.product(*[[c for c in legs if c[2]] for legs in cands]):
        counts["segments"] += 1
        xy = [(t, 0.0) if r == 0 else (0.0, t) for r, t, _ in combo]
        if any(max(abs(a[0] - b[0]), abs(a[1] - b[1])) < w - tol for a, b in itertools.combinations(xy, 2)):
            continue
        counts["distinct"] += 1
        ok = True
        for (ra, ta, _), (rb, tb, _) in itertools.combinations(combo, 2):
            ca, cb = abs(ta) <= tol, abs(tb) <= tol
            if ra == rb:
                delta = ta - tb
            elif ca or cb:
                delta = tb if ca else ta
            else:
                continue
            if abs(delta - p * round(delta / p)) > tol:
                ok = False
        if not ok:
            continue
        counts["pitch"] += 1
        survivors.append(combo)
    return counts, survivors


@pytest.mark.parametrize("which", ["home", "fig23"])
def test_counts_match_a_brute_force_implementation(robot, fig23_pose, which):
    pose = robot.home if which == "home" else fig23_pose
    result = arrangements(robot, pose)
    expected, survivors = _brute_force_counts(robot, pose)
    for key in ("intersections", "segments", "distinct", "pitch"):
        assert result.counts[key] == expected[key], key
    counts = [result.counts[k] for k in FILTERS]
    assert counts == sorted(counts, reverse=True) and counts[0] <= 4 ** 6
    assert result.counts["non_singular"] == len(result.states) >= 1


def test_ik_contains_the_state_of_the_pose_and_leg_lengths_match(robot, fig23_pose):
    for state, pose in ((robot.home_state, robot.home), (FIG23_START, fig23_pose)):
        result = arrangements(robot, pose)
        assert state in result.states
        s = pose.position + robot.platform_points @ pose.rotation.T
        # The exact intersections are at the leg lengths; the hook-grid states within their rounding.
        exact = np.linalg.norm(result.universal_joint_centres - s, axis=-1)
        assert np.allclose(exact, robot.leg_lengths, atol=1e-12)
        for k, st in enumerate(result.states):
            residual = np.abs(robot.leg_length_residual(st, pose))
            assert np.max(residual) <= result.rounding[k] + 1e-12
            assert result.rounding[k] <= robot.pitch_tolerance
            assert result.singularity_measure[k] >= robot.singular_tolerance


def test_leg_intersections_at_most_four_and_on_the_t_path(robot, fig23_pose):
    legs = leg_intersections(robot, fig23_pose)
    assert legs.position.shape == (6, 4) and np.all(legs.real.sum(axis=1) <= 4)


def test_pose_off_the_hook_grid_has_no_arrangement(robot):
    pose = Pose(robot.home.position + np.array([0.0123, 0.0, 0.0]), robot.home.rotation)
    payload, ok = robot.inverse_kinematics_report(pose)
    assert not ok and payload["status"].startswith("unreachable")
    assert payload["arrangements"]["counts"]["non_singular"] == 0
    assert list(payload["arrangements"]["counts"]) == list(FILTERS)


def test_inverse_kinematics_report_keys(robot):
    payload, ok = robot.inverse_kinematics_report(robot.home)
    assert ok and payload["status"] == "ok"
    assert set(payload["arrangements"]) >= {"counts", "states"}
    assert robot.home_state.to_json() in payload["arrangements"]["states"]


def test_seed_example_ik_bound():
    entry = next(e for e in EXAMPLES if e.id == "linapod-ik-arrangements-bound")
    assert entry.evaluate()["agrees"]


def test_assembly_modes_of_a_state(robot, fig23_pose):
    """Sec. 2.3: the 6-US structure of a state has at most 40 assembly modes (all-solutions solver).

    Every real mode has the leg lengths of the robot, and the mode reached by Newton from home is
    among them (an independent computation).
    """
    modes = robot.assembly_modes(FIG23_START)
    assert modes["complete"] and modes["count"] <= 40 and 1 <= modes["real_count"] <= modes["count"]
    positions = []
    for pose_json in modes["poses"]:
        pose = Pose.from_quaternion(np.array(pose_json["position"]), np.array(pose_json["quaternion"]))
        assert np.max(np.abs(robot.leg_length_residual(FIG23_START, pose))) < 1e-8
        positions.append(pose.position)
    assert np.min(np.linalg.norm(np.array(positions) - fig23_pose.position, axis=1)) < 1e-8
