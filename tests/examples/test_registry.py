"""The seed-example registry and `parakin examples`: comparison rules, duplicates, exit codes."""

from __future__ import annotations

import json

import numpy as np
import pytest
from typer.testing import CliRunner

from parakin.cli.main import app
from parakin.examples import SEEDS, SeedExample, agrees, examples, register
from parakin.examples import registry as reg


@pytest.fixture
def scratch_registry(monkeypatch):
    """An empty registry for the duration of a test (the built-in examples are loaded first)."""
    examples()
    monkeypatch.setattr(reg, "_REGISTRY", {})
    return reg._REGISTRY


def test_agrees_elementwise_with_tolerance():
    assert agrees([1.0, 2.0], np.array([1.004, 1.996]), 0.005)
    assert not agrees([1.0, 2.0], [1.0, 2.006], 0.005)
    assert not agrees([1.0, 2.0], [1.0, 2.0, 3.0], 0.5)  # shapes differ
    assert not agrees(1.0, float("nan"), 1.0)
    assert agrees(True, True, 0.0) and not agrees(True, False, 0.0)
    assert not agrees(1.0, "one", 1.0)


def test_evaluate_computes_through_the_function(scratch_registry):
    calls = []

    def compute():
        calls.append(1)
        return np.float64(np.sqrt(2.0))

    ex = register(SeedExample("t.sqrt2", SEEDS["thesis"], "0.0", "sqrt 2", 1.4142, compute, 5e-5))
    row = ex.evaluate()
    assert calls == [1] and row["computed"] == pytest.approx(np.sqrt(2.0)) and isinstance(row["computed"], float)
    assert row["agrees"] and row["known_discrepancy"] is False
    with pytest.raises(ValueError, match="duplicate"):
        register(ex)
    with pytest.raises(ValueError, match="tolerance"):
        register(SeedExample("t.bad", SEEDS["thesis"], "0.0", "x", 1.0, compute, -1.0))


def test_cli_exit_codes_and_keys(scratch_registry):
    register(SeedExample("t.good", SEEDS["h4"], "III", "two", 2.0, lambda: 1.0 + 1.0, 0.0))
    register(SeedExample("t.typo", SEEDS["h4"], "IV", "three", 3.3, lambda: 3.0, 0.01, note="typo", known_discrepancy=True))
    runner = CliRunner()
    ok = runner.invoke(app, ["examples", "--json"])
    body = json.loads(ok.stdout)
    assert ok.exit_code == 0, ok.stdout
    assert (body["count"], body["agreeing"], body["failing"]) == (2, 1, [])
    row = {r["id"]: r for r in body["examples"]}["t.typo"]
    for key in ("id", "seed", "section", "quantity", "published", "computed", "agrees", "note", "known_discrepancy"):
        assert key in row
    register(SeedExample("t.wrong", SEEDS["h4"], "V", "four", 4.0, lambda: 5.0, 0.1))
    bad = runner.invoke(app, ["examples", "--json"])
    assert bad.exit_code == 1 and json.loads(bad.stdout)["failing"] == ["t.wrong"]
    one = runner.invoke(app, ["examples", "--id", "t.good", "--json"])
    assert one.exit_code == 0 and json.loads(one.stdout)["count"] == 1
    unknown = runner.invoke(app, ["examples", "--id", "nope", "--json"])
    assert unknown.exit_code == 2


def test_every_builtin_example_agrees_or_is_a_known_discrepancy():
    """The seed tests of the families evaluate their own entries; this checks them all together."""
    for ex in examples().values():
        row = ex.evaluate()
        assert row["agrees"] or (ex.known_discrepancy and ex.note), row
        assert ex.seed in SEEDS.values()
