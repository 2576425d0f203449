"""``parakin plan 4brrps --animate F`` (issue #6 item 5; thesis 000 sec. 3.3-3.4): the plotly page of the
re-simulated program: written atomically beside its plotly.min.js, one frame per trajectory sample (or the
stated subsample), the platform of each frame where FK tracking put it, the engaged clutches of each frame
those of its motion, play/pause and a slider, a leg-length subplot, ``files.animation`` in the JSON, and a
bad extension refused with exit code 2."""

from __future__ import annotations

import base64
import json
import re
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

import parakin.planning.brrps_cli  # noqa: F401  (registers the nbRRPS planner until planning/__init__ does)
from parakin.cli.main import app
from parakin.geometry.pose import TaskSpace
from parakin.model.poses import parse_pose
from parakin.planning.roadmap import execute_steps
from parakin.robots import load_robot
from parakin.viz.brrps_animation import animate_execution_html, frame_indices

runner = CliRunner()
START = '{"position": [0.01, 0, 0.42], "rpy": [0, 0.01, 0]}'
GOAL = '{"position": [0, 0.012, 0.421], "rpy": [0.01, 0, 0.02]}'
ANIMATED = ("platform", "legs, clutch engaged", "legs, clutch released", "clutch engaged", "clutch released",
            "current sample")


@pytest.fixture(scope="module")
def robot():
    return load_robot("4brrps")


@pytest.fixture(scope="module")
def planned(tmp_path_factory):
    page = tmp_path_factory.mktemp("anim") / "plan.html"
    result = runner.invoke(app, ["plan", "4brrps", "--from", START, "--to", GOAL, "--animate", str(page), "--json"])
    assert result.exit_code == 0, (result.stdout, result.stderr)
    return json.loads(result.stdout), page


def _array(value):
    """A plotly array from the page: a list, or the base64 typed array plotly >= 6 writes."""
    if isinstance(value, dict):
        return np.frombuffer(base64.b64decode(value["bdata"]), dtype=np.dtype(value["dtype"]))
    return np.array([np.nan if v is None else v for v in value], dtype=float)


def _frames(html: str) -> list[dict]:
    """The frames passed to ``Plotly.addFrames`` (decoded from the page's own JSON)."""
    match = re.search(r"Plotly\.addFrames\('[^']+',\s*", html)
    assert match, "no Plotly.addFrames call in the page"
    frames, _ = json.JSONDecoder().raw_decode(html, match.end())
    return frames


def _layout(html: str) -> dict:
    match = re.search(r"Plotly\.newPlot\(\s*\"[^\"]+\",\s*", html)
    assert match
    decoder = json.JSONDecoder()
    _, end = decoder.raw_decode(html, match.end())
    layout, _ = decoder.raw_decode(html, html.index("{", end))
    return layout


def test_animation_file_and_json_key(planned):
    """The page is written (no temporary left), works offline (plotly.min.js beside it), JSON names it."""
    out, page = planned
    assert out["status"] == "ok" and out["verified"]
    assert out["files"] == {"animation": str(page)}
    assert page.is_file() and (page.parent / "plotly.min.js").is_file()
    assert sorted(p.name for p in page.parent.iterdir()) == ["plan.html", "plotly.min.js"]
    html = page.read_text()
    assert html.lstrip().lower().startswith("<!doctype html>") and html.rstrip().endswith("</html>")
    assert 'src="plotly.min.js"' in html and "cdn.plot.ly" not in html


def test_one_frame_per_sample_following_the_simulation(planned, robot):
    """81 samples (2 motions x 40 + the start) -> 81 frames; each frame's platform is the re-simulated pose
    (recomputed here from the payload's actuator program) and its engaged clutches are its motion's."""
    out, page = planned
    html = page.read_text()
    frames = _frames(html)
    start = parse_pose(START, TaskSpace.SE3, "from")
    run = execute_steps(robot, start, out["steps"])
    assert len(frames) == len(run.lengths) == 81
    assert [f["name"] for f in frames] == [str(k) for k in range(81)]
    world = robot.legs(run.poses)[3]
    for k, frame in enumerate(frames):
        names = [trace["name"] for trace in frame["data"]]
        assert tuple(names) == ANIMATED and frame["traces"] == list(range(len(ANIMATED)))
        platform = frame["data"][0]
        xyz = np.stack([_array(platform[c]) for c in "xyz"], axis=-1)
        assert np.allclose(xyz[:-1], world[k], atol=1e-12) and np.allclose(xyz[-1], xyz[0])
        engaged = frame["data"][3]
        locked = [i - 1 for i in out["steps"][int(run.motion[k])]["locked"]]
        got = np.stack([_array(engaged[c]) for c in "xyz"], axis=-1)
        assert np.allclose(got, robot.base_points[locked], atol=1e-15)
        assert f"clutches {', '.join(str(i + 1) for i in locked)} engaged" in frame["layout"]["title"]["text"]
        assert np.allclose(_array(frame["data"][5]["x"]), k)


def test_controls_and_leg_length_subplot(planned):
    """Play and pause buttons, one slider step per frame, the 3-D scene and a leg-length axis."""
    _, page = planned
    layout = _layout(page.read_text())
    labels = [b["label"] for b in layout["updatemenus"][0]["buttons"]]
    assert labels == ["play", "pause"]
    assert len(layout["sliders"][0]["steps"]) == 81
    assert "scene" in layout and layout["yaxis"]["title"]["text"] == "leg length (mm)"


def test_subsample_is_stated(tmp_path, robot):
    """More samples than ``max_frames``: that many frames, evenly spaced, first and last included."""
    start = parse_pose(START, TaskSpace.SE3, "from")
    goal_lengths = robot.legs(parse_pose(GOAL, TaskSpace.SE3, "to"))[0]
    steps = [{"locked": [1, 2], "leg_lengths": {"start": robot.legs(start)[0].tolist(),
                                                 "end": goal_lengths.tolist()}}]
    run = execute_steps(robot, start, steps, samples=30)
    page = animate_execution_html(robot, run, tmp_path / "sub.html", max_frames=7)
    frames = _frames(page.read_text())
    assert [int(_array(f["data"][5]["x"])[0]) for f in frames] == [0, 5, 10, 15, 20, 25, 30]
    assert frame_indices(31, 7).tolist() == [0, 5, 10, 15, 20, 25, 30]
    assert frame_indices(5, 7).tolist() == [0, 1, 2, 3, 4]
    with pytest.raises(ValueError, match="HTML"):
        animate_execution_html(robot, run, tmp_path / "sub.png")


def test_bad_extension_refused(tmp_path):
    """``--animate x.png``: exit 2 with a message naming the option, nothing written."""
    bad = tmp_path / "plan.png"
    result = runner.invoke(app, ["plan", "4brrps", "--from", START, "--to", GOAL, "--animate", str(bad), "--json"])
    assert result.exit_code == 2
    assert "--animate" in result.stderr and "HTML" in result.stderr
    assert not bad.exists() and list(Path(tmp_path).iterdir()) == []
