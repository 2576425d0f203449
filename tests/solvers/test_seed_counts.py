"""Seed 000 (thesis) sec. 5.2: "at most sixteen end-effector poses" of the 6-3 robot, via the examples registry."""

from __future__ import annotations

import parakin.examples.allsolutions as module
from parakin.examples.registry import examples


def test_thesis_sec_5_2_sixteen_poses_of_the_6_3_platform() -> None:
    """The bound is attained: 16 distinct certified solutions (complete), the real ones among them."""
    entry = examples()["thesis-sec5.2-6-3-sixteen-poses"]
    result = entry.evaluate()
    assert result["agrees"], result
    assert result["computed"] == 16 and result["seed"].startswith("000_")
    count, complete, real = module._stewart_6_3()
    assert complete and count == 16
    assert real % 2 == 0 and 2 <= real <= 16  # the generating pose and its mirror at least
