"""The registry of the seeds' numeric examples: published value vs parakin's, through the public API.

Each :class:`SeedExample` names the seed file and section, the quantity, the
published value, and a function that computes parakin's value *through the
public API* (never a stored copy of the answer). ``agrees`` compares them with
the example's absolute tolerance (usually half a unit of the last printed digit;
more, with a ``note``, where the published value is known to be rounded from
rounded inputs or garbled). The seed tests, ``parakin examples`` and the report
all evaluate this registry, so they cannot disagree.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Callable

import numpy as np

SEEDS = {
    "thesis": "000_da51c03f9b928e57.txt",
    "par4": "001_9f9bc0f5974e89fd.txt",
    "h4": "002_5d8f96ce2ad845c4.txt",
    "redundant": "003_80e174555dacf005.txt",
}


@dataclass(frozen=True)
class SeedExample:
    """One published number (or vector) of a seed and how parakin computes it."""

    id: str
    seed: str
    section: str
    quantity: str
    published: Any
    compute: Callable[[], Any]
    tolerance: float
    note: str = ""
    robot: str | None = None
    known_discrepancy: bool = False
    """True when the published value is known to be wrong (garbled, a typo); ``note`` says why
    and what is right. Such an example is still computed and shown, but does not fail."""

    def evaluate(self) -> dict[str, Any]:
        """Compute parakin's value and compare it with the published one."""
        computed = _plain(self.compute())
        return {
            "id": self.id,
            "seed": self.seed,
            "section": self.section,
            "quantity": self.quantity,
            "published": self.published,
            "computed": computed,
            "tolerance": self.tolerance,
            "agrees": agrees(self.published, computed, self.tolerance),
            "note": self.note,
            "robot": self.robot,
            "known_discrepancy": self.known_discrepancy,
        }


def _plain(value: Any) -> Any:
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, (np.floating, np.integer)):
        return value.item()
    if isinstance(value, (np.bool_,)):
        return bool(value)
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    return value


def agrees(published: Any, computed: Any, tolerance: float) -> bool:
    """Element-wise ``|computed - published| <= tolerance`` (booleans and strings must be equal)."""
    if isinstance(published, (bool, str)) or published is None:
        return published == computed
    pub = np.asarray(published, dtype=float)
    try:
        com = np.asarray(computed, dtype=float)
    except (TypeError, ValueError):
        return False
    if pub.shape != com.shape or not np.all(np.isfinite(com)):
        return False
    return bool(np.all(np.abs(com - pub) <= tolerance + 1e-15 * np.abs(pub)))


_REGISTRY: dict[str, SeedExample] = {}


def register(example: SeedExample) -> SeedExample:
    """Add an example; ids are unique."""
    if example.id in _REGISTRY:
        raise ValueError(f"duplicate seed example id {example.id!r}")
    if not (example.tolerance >= 0 and math.isfinite(example.tolerance)):
        raise ValueError(f"{example.id}: tolerance must be a finite number >= 0")
    _REGISTRY[example.id] = example
    return example


def examples() -> dict[str, SeedExample]:
    """Every registered example by id (the built-in ones are loaded on first use)."""
    import parakin.examples.catalog  # noqa: F401  (registers the built-in examples)

    return dict(_REGISTRY)
