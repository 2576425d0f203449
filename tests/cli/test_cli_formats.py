"""Static figures in PNG, PDF or SVG (`--format` of `workspace`; `--plot` follows its extension)."""

from __future__ import annotations

import json

import pytest
from typer.testing import CliRunner

from parakin.cli.main import app

runner = CliRunner()
MAGIC = {"png": b"\x89PNG", "pdf": b"%PDF", "svg": b"<?xml"}


@pytest.mark.parametrize("fmt", ["pdf", "svg"])
def test_workspace_figure_format(tmp_path, fmt):
    res = runner.invoke(app, ["workspace", "s-3sps", "--resolution", "5", "-o", str(tmp_path), "--format", fmt, "--json"])
    assert res.exit_code == 0, res.output
    files = json.loads(res.stdout)["files"]
    assert set(files) == {"npz", fmt, "html"}
    with open(files[fmt], "rb") as fh:
        assert fh.read(5).startswith(MAGIC[fmt])


def test_custom_workspace_figure_format(tmp_path):
    """The nS-2UPS sweep (its own registered workspace) honours --format too."""
    res = runner.invoke(app, ["workspace", "ns2ups", "--resolution", "5", "-o", str(tmp_path), "--format", "svg", "--json"])
    assert res.exit_code == 0, res.output
    files = json.loads(res.stdout)["files"]
    static = [k for k in files if k.endswith("svg")]
    assert len(static) == 3 and not any(k.endswith("png") for k in files)
    for key in static:
        with open(files[key], "rb") as fh:
            assert fh.read(5) == MAGIC["svg"]


def test_bad_format_is_exit_2(tmp_path):
    res = runner.invoke(app, ["workspace", "hexapod", "-o", str(tmp_path), "--format", "gif"])
    assert res.exit_code == 2 and "--format" in res.stderr
    assert not any(tmp_path.iterdir())


def test_plot_follows_the_extension(tmp_path):
    out = tmp_path / "cycle.pdf"
    res = runner.invoke(app, ["cycle", "par4", "--vmax", "2.5", "--amax", "100", "--plot", str(out), "--json"])
    assert res.exit_code == 0, res.output
    assert out.read_bytes()[:4] == MAGIC["pdf"]
