"""Shared fixtures of the report tests."""

from __future__ import annotations

import pytest


@pytest.fixture
def no_examples(monkeypatch):
    """Build sites without evaluating the seed examples (their own tests and the browser tests cover them;
    some take tens of seconds). The examples table then says that no example is registered."""
    import parakin.report.site as site

    monkeypatch.setattr(site, "evaluate_examples", lambda: [])
