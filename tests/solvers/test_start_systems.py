"""The command that regenerates the start systems (issue #9, deliverable 1: "a command to regenerate them")."""

from __future__ import annotations

import numpy as np
import pytest

from parakin.solvers.allsolutions import forward_kinematics_all
from parakin.solvers.homotopy import distinct_points, newton
from parakin.solvers.study import StudyHomotopy
from parakin.solvers.start_systems import load_start_system, main, read_start_system, start_system_path


def _random_3_3(rng: np.random.Generator) -> tuple[np.ndarray, ...]:
    """A real octahedral 3-3 robot in the canonical leg order, leg lengths from a known pose."""
    a = rng.uniform(-1, 1, (6, 3))
    b = rng.uniform(-0.6, 0.6, (6, 3))
    a[[1, 3, 5]] = a[[0, 2, 4]]
    b[[2, 4, 0]] = b[[1, 3, 5]]
    angle = rng.normal(size=3) * 0.3
    c, s = np.cos(angle[2]), np.sin(angle[2])
    R = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    p = np.array([0.1, -0.05, 0.9])
    return a, b, np.linalg.norm(p + b @ R.T - a, axis=1), p, R


def test_main_writes_a_usable_start_system(tmp_path, capsys) -> None:
    """`python -m parakin.solvers.start_systems --family 3-3 --output PATH`, run in-process.

    Monodromy from one point of the 3-3 family must find all 16 solutions, each
    a regular root of the start instance, and the new file (another seed than
    the shipped one) must solve an instance: the
    16 solutions of a random 3-3 robot (seed 000, thesis sec. 5.2 count), the
    generating pose among them, the same set as from the shipped start system.
    """
    out = tmp_path / "sub" / "my-3-3"  # no .npz suffix: written at exactly this path
    assert main(["--family", "3-3", "--output", str(out), "--seed", "123", "--extra-loops", "1"]) == 0
    assert out.exists() and not list(out.parent.glob(".*"))  # no temporary file left behind
    assert "3-3: 16 solutions" in capsys.readouterr().out
    start = read_start_system(out)
    assert start.family == "3-3" and start.solutions.shape == (16, 8)
    shipped = load_start_system("3-3")
    assert not np.allclose(start.patch, shipped.patch)  # really a new start system
    hom = StudyHomotopy(start.parameters, start.parameters, start.patch)
    _, last, _ = newton(hom.evaluate, start.solutions, np.ones(16), 2)
    assert np.all(last < 1e-12)
    assert len(distinct_points(start.solutions, 1e-6)) == 16

    a, b, lengths, p, R = _random_3_3(np.random.default_rng(5))
    sol = forward_kinematics_all(a, b, lengths, start_system=start)
    assert sol.count == 16 and sol.complete and sol.paths_failed == 0
    ref = forward_kinematics_all(a, b, lengths)
    assert ref.count == 16
    d = np.linalg.norm(sol.position[:, None] - ref.position[None], axis=2)
    assert np.all(np.min(d, axis=1) < 1e-9)
    assert sol.real_count == ref.real_count
    w = np.sqrt(1.0 + np.trace(R)) / 2.0
    q = np.array([w, (R[2, 1] - R[1, 2]) / (4 * w), (R[0, 2] - R[2, 0]) / (4 * w), (R[1, 0] - R[0, 1]) / (4 * w)])
    err = np.linalg.norm(sol.position - p, axis=1) + np.linalg.norm(sol.quaternion - q, axis=1)
    assert np.min(err) < 1e-9


def test_main_argument_errors(tmp_path) -> None:
    with pytest.raises(SystemExit) as exc:
        main(["--family", "6-4"])
    assert exc.value.code == 2
    with pytest.raises(SystemExit) as exc:
        main(["--family", "3-3", "--family", "6-3", "--output", str(tmp_path / "x.npz")])
    assert exc.value.code == 2
    assert not (tmp_path / "x.npz").exists()


def test_start_system_family_must_match() -> None:
    a, b, lengths, _, _ = _random_3_3(np.random.default_rng(1))
    with pytest.raises(ValueError, match="family"):
        forward_kinematics_all(a, b, lengths, family="6-6", start_system=load_start_system("3-3"))


def test_package_data_path_is_inside_the_package() -> None:
    path = start_system_path("6-6")
    assert path.name == "6-6_start.npz" and path.parent.name == "data" and path.exists()
