"""Per-family report sections (parakin.report.sections): registry, errors shown red, the maneuvers' content.

The seed numbers themselves are tested by the families' own tests; here we check that the report's
sections compute what they say through the public API (independent checks where cheap).
"""

from __future__ import annotations

import numpy as np
import pytest

from parakin.geometry.pose import Pose
from parakin.report import ReportOptions, build_site
from parakin.report import sections as S
from parakin.robots import load_robot

FAST = ReportOptions(resolution=4, frames=3, workspace=False)


def _one(name, title=None):
    """The robot's one family section (or the one whose title starts with ``title``)."""
    out, errors = S.run_sections(load_robot(name), FAST)
    assert not errors, errors
    if title is not None:
        out = [s for s in out if s["title"].startswith(title)]
    assert len(out) == 1, [s["title"] for s in out]
    return out[0]


def _fig(section, prefix):
    return next(f for f in section["figures"] if f["id"].startswith(prefix))


def test_registry_and_a_raising_section_is_a_red_note(tmp_path, monkeypatch, no_examples):
    def boom(robot, options):
        raise RuntimeError("planner exploded")

    def good(robot, options):
        return [{"title": "A good one", "note": "n", "parameters": {"answer": 42},
                 "figures": [{"id": "good-fig", "kind": "2d", "figure": {"data": [], "layout": {}}}]}]

    monkeypatch.setitem(S._SECTIONS, "s-3sps", [])
    S.register_section("s-3sps", boom)
    S.register_section("s-3sps", good)
    S.register_section("s-3sps", good)  # registering twice does not duplicate
    assert S.sections_for("s-3sps") == [boom, good]
    with pytest.raises(TypeError):
        S.register_section("s-3sps", 3)
    summary = build_site(["s-3sps"], tmp_path, FAST)
    html = (tmp_path / "robots" / "s-3sps.html").read_text()
    assert '<p class="error">Section failed: section boom: RuntimeError: planner exploded</p>' in html
    assert 'id="good-fig"' in html and "<td>answer</td>" in html  # the other section is still drawn
    assert summary["robots"][0]["errors"] == ["section boom: RuntimeError: planner exploded"]
    assert summary["errors"] >= 1


def test_malformed_section_is_an_error():
    robot = load_robot("s-3sps")
    S._SECTIONS.setdefault("test-arch", [])
    try:
        S.register_section("test-arch", lambda r, o: [{"no": "title"}])
        robot_arch = type("R", (), {"architecture": "test-arch", "name": "x"})()
        out, errors = S.run_sections(robot_arch, FAST)
        assert errors and "title" in errors[0] and out[0]["error"]
    finally:
        S._SECTIONS.pop("test-arch")
    assert robot.architecture == "s-3sps"


def test_ns2ups_sec_8_6_plans_cross_a_singularity():
    """Seed 000 sec. 8.6: det J changes sign along every plan; the verification stops; the animation's legs
    are the robot's leg lengths at the animated orientations (checked against the plotted samples)."""
    robot = load_robot("ns2ups")
    s = _one("ns2ups")
    assert s["parameters"]["q_I"] == [0.9355, 0.0233, -0.2188, 0.2765]
    rows = {r[0]: r for r in s["table"]["rows"]}
    assert sorted(rows) == ["one-move", "three-move", "two-move"]
    for r in rows.values():
        assert r[1] != "ok" and "near-singularity" in r[2] and r[6] != "none"
    det = _fig(s, "det-")["figure"]
    curves = {t["name"]: np.array(t["y"], dtype=float) for t in det["data"] if t["mode"] == "lines"}
    assert sorted(curves) == ["one-move", "three-move", "two-move"]
    for y in curves.values():
        assert y.min() < 0 < y.max()
    marks = {t["name"]: t for t in det["data"] if t["mode"] == "markers"}
    assert len(marks["det J = 0 (crossing)"]["x"]) == sum(len(r[6].split(",")) for r in rows.values())
    assert len(marks["the integration of the leg rates stops"]["x"]) == 3
    anim = _fig(s, "maneuver-")["figure"]
    assert len(anim["frames"]) > 10 and anim["layout"]["updatemenus"][0]["buttons"][0]["label"] == "play"
    legs_trace = [t for t in anim["frames"][-1]["data"] if t["name"] == "legs"][0]
    x, y, z = (np.array([v for v in legs_trace[c] if v is not None], dtype=float) for c in "xyz")
    seg = np.stack([x, y, z], -1).reshape(-1, 2, 3)
    lengths = np.linalg.norm(seg[:, 1] - seg[:, 0], axis=-1)
    plotted = _fig(s, "legs-")["figure"]["data"]
    two = [np.array(t["y"], dtype=float)[-1] for t in plotted if t["name"].startswith("two-move")]
    assert np.allclose(lengths, two, atol=1e-12)
    assert np.allclose(lengths, robot.leg_lengths(np.array(_two_move_end(robot))), atol=1e-9)


def _two_move_end(robot):
    from parakin.planning.orienting import plan_maneuver
    from parakin.report.sections_ns2ups import Q_F_86, Q_I_86

    return plan_maneuver(robot, Q_I_86, Q_F_86, "two-move", verify=False).quaternion[-1]


def test_ns2ups_bilinear_sec_8_2_plan_is_ok():
    """Seed 000 sec. 8.2: the bilinear three-move plan verifies; legs span 0.570 to 1.175 (Fig. 8.1)."""
    s = _one("ns2ups-bilinear")
    (row,) = s["table"]["rows"]
    assert row[0] == "three-move-bilinear" and row[1] == "ok" and row[6] == "none"
    assert np.allclose(s["parameters"]["omega"], [-1.1793, 0.1413, 1.1793], atol=1e-3)
    ys = np.concatenate([np.array(t["y"], float) for t in _fig(s, "legs-")["figure"]["data"]])
    assert abs(ys.min() - 0.570) < 2e-3 and abs(ys.max() - 1.175) < 2e-3


def test_3nspu_warm_starts_reproduce_the_plans():
    """Seed 000 sec. 6.3: from the stored coefficients the planner re-converges; the thesis path crosses
    det M = 0 twice (docs/robots/3nspu.md), the avoiding one does not and its replay verifies."""
    s = _one("3nspu")
    thesis, avoiding = s["table"]["rows"]
    assert thesis[1] == "converged" and thesis[2] <= 3
    assert np.allclose([float(v) for v in thesis[4].split(",")], [0.1902, 0.3683], atol=1e-3)
    assert avoiding[1] == "converged" and avoiding[4] == "none" and avoiding[6].startswith("verified")
    dets = {t["name"]: np.array(t["y"], float) for t in _fig(s, "det-")["figure"]["data"]}
    th = dets["thesis (T = 1)"]
    assert np.sum(np.sign(th[:-1]) != np.sign(th[1:])) == 2
    av = dets["singularity-avoiding (T = 2)"]
    assert np.all(np.sign(av) == np.sign(av[0]))
    assert "stored converged coefficients" in s["note"]


def test_linapod_fig_2_3_sequence():
    """Seed 000 sec. 2.3, Fig. 2.3: 6 states, 5 transitions, reaches the target, no singular state."""
    s = _one("linapod")
    assert len(s["table"]["rows"]) == 6 and "reaches the Fig. 2.3 target: True" in s["note"]
    anim = _fig(s, "maneuver-")["figure"]
    assert len(anim["frames"]) == 6
    assert "singular states: none" in s["note"]


@pytest.mark.parametrize("name", ["4brrps", "5brrps"])
def test_brrps_maneuver_turns_the_level_platform(name):
    """Seed 000 sec. 3.3/3.5: a turn about z at the centre of the sampling region by a maneuver
    through a via pose; the animation's platform turns, the clutches switch once, the table has
    one row per locking sequence, and the re-simulated program reaches the goal."""
    from parakin.report.sections_brrps import YAW

    robot = load_robot(name)
    s = _one(name)
    assert len(s["table"]["rows"]) == len(robot.locking_sequences())
    assert sum(r[2].startswith("yes") for r in s["table"]["rows"]) >= 1
    assert "every motion tracked" in s["note"]
    error = float(s["note"].split("final error ")[1].split(" m")[0])
    assert error < 1e-6 * robot.characteristic_length
    frames = _fig(s, "maneuver-")["figure"]["frames"]
    assert len(frames) > 10
    def platform(frame):
        trace = next(t for t in frame["data"] if t.get("name") == "platform joints")
        return np.c_[trace["x"], trace["y"], trace["z"]]
    first, last = platform(frames[0]), platform(frames[-1])
    turn = np.arctan2(*(last - last.mean(0))[0, 1::-1]) - np.arctan2(*(first - first.mean(0))[0, 1::-1])
    assert np.isclose(turn, YAW, atol=1e-6)
    legs = _fig(s, "legs-")["figure"]["data"]
    assert len([t for t in legs if t["name"].startswith("l")]) == robot.n_legs


def test_h4_assembly_modes_and_conditioning_map():
    """Seed 002 sec. 3.2.2: eq. (33)'s joints have 8 assembly modes, 2 real (one per slider
    position), one of them the pose the seed started from; sec. 3.6: the map's value at a grid
    point equals the condition number of a finite-difference inverse Jacobian."""
    from parakin.report.sections_schoenflies import GRID

    robot = load_robot("h4-example")
    modes, cond = S.sections_for("h4")[0](robot, None)
    kinds = [r[1] for r in modes["table"]["rows"]]
    assert len(kinds) == 8 and kinds.count("real") == 2
    frames = _fig(modes, "modes-")["figure"]["frames"]
    assert len(frames) == 2
    seed_pose = np.array([5.0, -5.0, -30.0, np.pi / 6])
    real = np.array([[float(v) for v in r[2:6]] for r in modes["table"]["rows"] if r[1] == "real"])
    assert np.min(np.abs(real - seed_pose).max(axis=1)) < 5e-3
    heat = _fig(cond, "condition-")["figure"]["data"][0]
    i, j = GRID // 2, GRID // 3
    x, y = heat["x"][j] * 1e-3, heat["y"][i] * 1e-3
    ws = robot.geometry.workspace
    pose = np.array([x, y, 0.5 * (ws["z"][0] + ws["z"][1]), 0.0])
    h = 1e-7
    columns = []
    for k in range(4):
        e = np.zeros(4)
        e[k] = h
        columns.append((robot.inverse_kinematics(Pose.schoenflies((pose + e)[:3], (pose + e)[3])).joints
                        - robot.inverse_kinematics(Pose.schoenflies((pose - e)[:3], (pose - e)[3])).joints) / (2 * h))
    jinv = np.stack(columns, axis=-1) / np.array([1, 1, 1, robot.characteristic_length])
    assert np.isclose(10 ** heat["z"][i][j], np.linalg.cond(jinv), rtol=1e-5)


def test_par4_adept_cycle():
    """Seed 001 sec. V: the cycle at (3.8 m/s, 130 m/s^2); the paper measured 0.28 s; torques drawn."""
    s = _one("par4", "Adept cycle")
    rows = dict(s["table"]["rows"])
    assert 0.2 < float(rows["cycle time (s)"]) < 0.4 and rows["paper: measured_cycle_time"] == "0.28"
    torque = _fig(s, "torques-")["figure"]["data"]
    assert len(torque) == 4
    peak = max(max(abs(v) for v in t["y"]) for t in torque)
    assert np.isclose(peak, max(float(v) for v in rows["peak torque per actuator (N m)"].split(",")), rtol=1e-2)


@pytest.mark.parametrize("name", ["redundant-planar-binary", "redundant-planar-ternary", "redundant-spatial"])
def test_redundant_seed003_paths(name):
    """Seed 003 sec. V: A is a false positive (full rank throughout), B and C false negatives (a rank drop)."""
    s = _one(name)
    rank = np.array(_fig(s, "rank-")["figure"]["data"][0]["y"], float)
    if name == "redundant-planar-ternary":
        assert np.all(rank == rank[0]) and "Rank-deficient at: none" in s["note"]
    else:
        assert rank.min() < rank.max() and "Rank-deficient at: none" not in s["note"]
    assert "{" not in s["note"]  # every placeholder filled


def test_sections_in_the_page_and_report_json(tmp_path, no_examples):
    summary = build_site(["ns2ups-bilinear", "hexapod"], tmp_path, FAST)
    assert summary["robots"][0]["sections"] == ["Sec. 8.2: three-move bilinear maneuver"]
    assert summary["robots"][1]["sections"] == []
    html = (tmp_path / "robots" / "ns2ups-bilinear.html").read_text()
    assert 'id="maneuver-82"' in html and 'table class="parameters"' in html and "Parameters used" in html
    assert "<h2>Maneuvers and family figures</h2>" not in (tmp_path / "robots" / "hexapod.html").read_text()
    off = build_site(["ns2ups-bilinear"], tmp_path / "off", ReportOptions(resolution=4, frames=3, sections=False))
    assert off["robots"][0]["sections"] == []
