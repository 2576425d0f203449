"""The Adept pick-and-place cycle of seed 001 sec. V: limits, time laws, cycle times, torques."""

import numpy as np
import pytest

from parakin.planning.pick_and_place import (
    PAPER_CYCLES,
    adept_path,
    cycle_profile,
    cycle_report,
    paper_comparison,
    scurve_time,
    trapezoid_time,
)
from parakin.dynamics import Par4DynamicParameters
from parakin.dynamics.virtual_work_reference import virtual_work_inverse_dynamics
from parakin.robots.h4 import h4_example
from parakin.robots.par4 import i4, par4

PAPER = [(2.5, 100.0, 0.45), (3.8, 130.0, 0.28)]  # seed 001 sec. V, measured round trips


@pytest.mark.parametrize("vmax, amax, _", PAPER)
@pytest.mark.parametrize("radius", [0.0, 0.0125, 0.025])
def test_profiles_respect_the_limits_and_the_path(vmax, amax, _, radius):
    """|v| <= v_max and |a| <= a_max (Cartesian norms, normal part v^2 kappa included) on the whole
    round trip; the path is 305 mm across and 25 mm up and down (seed 001 sec. V) and closes."""
    prof = cycle_profile(vmax, amax, path=adept_path(blend_radius=radius), n_samples=3001)
    speed = np.linalg.norm(prof.velocity, axis=-1)
    acc = np.linalg.norm(prof.acceleration, axis=-1)
    assert speed.max() <= vmax * (1 + 1e-9) and acc.max() <= amax * (1 + 1e-9)
    assert speed.max() > 0.9 * min(vmax, np.sqrt(amax * 0.15))  # the limits are actually used
    assert acc.max() > 0.99 * amax
    p = prof.position
    assert np.ptp(p[:, 0]) == pytest.approx(0.305, abs=1e-9) and np.ptp(p[:, 2]) == pytest.approx(0.025, abs=1e-9)
    assert np.allclose(p[0], p[-1], atol=1e-9) and speed[0] < 1e-9 and speed[-1] < 1e-6
    # The sampled velocity is the derivative of the sampled position.  Trapezoidal integration of
    # v is exact where a is constant over a sample step; where the time law switches between
    # +a_max and -a_max inside a step (the velocity has a kink there) its error is
    # |delta a| tau (dt - tau) / 2 <= |delta a| dt^2 / 8 <= a_max dt^2 / 4 (|delta a| <= 2 a_max).
    # That bound (about 5e-7 m at 3001 samples) is the tolerance; a velocity inconsistent with the
    # positions would be off by ~ v dt ~ 3e-4 m.  (A fixed 2e-7 m, used before, sat below it.)
    dt = np.diff(prof.t)
    err = np.linalg.norm(p[1:] - p[:-1] - 0.5 * (prof.velocity[1:] + prof.velocity[:-1]) * dt[:, None], axis=-1)
    assert np.all(err <= amax * dt**2 / 4 + 1e-12)
    # and it is exact (to rounding) over the steps where the sampled acceleration does not change
    steady = np.linalg.norm(np.diff(prof.acceleration, axis=0), axis=-1) < 1e-9
    assert steady.sum() > 0.2 * steady.size and np.max(err[steady]) < 1e-12


@pytest.mark.parametrize("vmax, amax, _", PAPER)
def test_stop_and_go_equals_three_trapezoids(vmax, amax, _):
    """On the sharp-cornered path the time-optimal law stops at each corner: each segment is the
    rest-to-rest trapezoid D/v + v/a (or 2 sqrt(D/a)); the phase-plane integration must agree."""
    path = adept_path(blend_radius=0.0)
    expected = 2 * sum(trapezoid_time(d, vmax, amax) for d in path.lengths)
    assert cycle_profile(vmax, amax, path=path).cycle_time == pytest.approx(expected, rel=1e-5)


def test_speed_on_a_blend_is_limited_by_the_normal_acceleration():
    """On an arc of radius r the speed cannot exceed sqrt(a_max r) (v^2 / r <= a_max)."""
    r, amax = 0.0125, 100.0
    prof = cycle_profile(2.5, amax, path=adept_path(blend_radius=r), n_samples=4001)
    on_arc = np.linalg.norm(np.cross(prof.velocity, prof.acceleration), axis=-1) > 1e-6
    speed = np.linalg.norm(prof.velocity, axis=-1)
    assert speed[on_arc].max() <= np.sqrt(amax * r) * (1 + 1e-9)
    assert speed[on_arc].max() > 0.99 * np.sqrt(amax * r)


def test_jerk_limited_scurves():
    """Closed form D/v + v/a + a/j when every limit is reached; the S-curve converges to the
    trapezoid as j -> inf; sampled jerk within the limit."""
    D, v, a, j = 0.305, 2.5, 100.0, 1e4
    assert scurve_time(D, v, a, j) == pytest.approx(D / v + v / a + a / j, rel=1e-12)
    assert scurve_time(D, v, a, 1e12) == pytest.approx(trapezoid_time(D, v, a), rel=1e-6)
    assert scurve_time(0.001, v, a, j) > trapezoid_time(0.001, v, a)
    path = adept_path(blend_radius=0.0)
    prof = cycle_profile(v, a, jmax=j, path=path, n_samples=20001)
    acc = np.linalg.norm(prof.acceleration, axis=-1)
    assert acc.max() <= a * (1 + 1e-9) and np.linalg.norm(prof.velocity, axis=-1).max() <= v * (1 + 1e-9)
    jerk = np.abs(np.diff(prof.s_ddot) / np.diff(prof.t))
    assert jerk.max() <= j * (1 + 1e-6)
    assert prof.cycle_time > cycle_profile(v, a, path=path).cycle_time
    with pytest.raises(ValueError, match="jmax"):
        cycle_profile(v, a, jmax=j, path=adept_path(blend_radius=0.01))


def test_cycle_times_next_to_the_papers_measured_ones():
    """Seed 001 sec. V: 0.45 s at (2.5 m/s, 100 m/s^2) and 0.28 s at (3.8 m/s, 130 m/s^2), measured
    with a P/PI joint controller.  Our times are computed ideal time laws:

    * (2.5, 100): stop-and-go 0.420 s, 12.5 mm blends 0.374 s, both below the measured 0.45 s; the
      gap is the controller (a P/PI loop without feedforward lags the reference and must settle at
      the pick and place points) plus whatever blending the controller used.
    * (3.8, 130): stop-and-go 0.330 s is *above* the measured 0.28 s, so the prototype cannot have
      stopped at the corners with these limits on the path: it blended them (25 mm quarter circles
      give 0.267 s, 12.5 mm blends 0.292 s) or applied the limits per axis, for which the 305 mm
      horizontal trapezoid alone (0.219 s) is the lower bound.  The overshoot of Fig. 9 shows the
      tracking was not exact either.
    """
    times = {}
    for vmax, amax, measured in PAPER:
        blended = cycle_profile(vmax, amax).cycle_time
        quarter = cycle_profile(vmax, amax, path=adept_path(blend_radius=0.025)).cycle_time
        ref = paper_comparison(vmax, amax, blended)
        assert ref["measured_cycle_time"] == measured
        assert ref["overlap_lower_bound"] < quarter < blended < ref["stop_and_go_cycle_time"]
        assert ref["overlap_lower_bound"] < measured
        times[vmax] = (ref["stop_and_go_cycle_time"], blended, quarter, measured)
    stop, blended, _, measured = times[2.5]
    assert stop < measured and blended < measured
    stop, blended, quarter, measured = times[3.8]
    assert quarter < measured < blended < stop
    assert paper_comparison(1.0, 10.0, 1.0) is None


def test_cycle_report_keys_and_torques():
    """cycle_report: cycle time, peak torque per actuator = max |tau| of the samples, reachable path."""
    rep = cycle_report(par4(), 3.8, 130.0, n_samples=201)
    assert {"cycle_time", "peak_torque", "samples", "parameters"} <= rep.keys()
    assert set(rep["samples"]) == {"t", "position", "theta", "joints", "torque"}
    tau = np.asarray(rep["samples"]["torque"])
    assert tau.shape == (201, 4) and np.all(np.isfinite(tau)) and rep["reachable"] and rep["status"] == "ok"
    assert np.allclose(rep["peak_torque"], np.abs(tau).max(0))
    assert rep["cycle_time"] == pytest.approx(cycle_profile(3.8, 130.0).cycle_time)
    assert rep["paper"]["measured_cycle_time"] == 0.28
    slow = cycle_report(par4(), 2.5, 100.0, n_samples=201)
    assert max(slow["peak_torque"]) < max(rep["peak_torque"])  # faster cycle, larger torques
    jerk = cycle_report(par4(), 2.5, 100.0, jmax=1e4, n_samples=201)
    assert jerk["parameters"]["path"]["blend_radius"] == 0.0 and jerk["cycle_time"] > slow["cycle_time"]


def test_cycle_torques_against_the_full_multibody_reference():
    """The cycle's torques are eq. (35) (seed 001 sec. IV) along the sampled motion: recomputed from the
    samples by the independent virtual-power model of every body with point-mass rods (where eq. (35)
    is exact), they agree to the reference's finite-difference accuracy; with uniform rods they differ
    by the size of simplifications i)-iii) (a few percent of the peak, never zero)."""
    robot = par4()
    rep = cycle_report(robot, 3.8, 130.0, n_samples=121)
    prof = cycle_profile(3.8, 130.0, path=adept_path(origin=np.asarray(rep["parameters"]["path"]["origin"])),
                         n_samples=121)
    z = np.zeros((121, 1))
    pose, vel, acc = (np.c_[prof.position, z], np.c_[prof.velocity, z], np.c_[prof.acceleration, z])
    tau = np.asarray(rep["samples"]["torque"])
    assert np.allclose(np.asarray(rep["samples"]["position"]), prof.position, atol=1e-15)
    point = Par4DynamicParameters(forearm_rod_gyration=float(robot.rod_lengths[0] / 2),
                                  plate_rod_gyration=float(robot.lever[2] - robot.lever[0]) / 2)
    ref_point = virtual_work_inverse_dynamics(robot, point, pose, vel, acc).torque
    rep_point = cycle_report(robot, 3.8, 130.0, n_samples=121, params=point)
    peak = np.abs(ref_point).max()
    assert np.max(np.abs(np.asarray(rep_point["samples"]["torque"]) - ref_point)) < 1e-7 * peak
    uniform = virtual_work_inverse_dynamics(robot, Par4DynamicParameters(), pose, vel, acc).torque
    gap = np.max(np.abs(tau - uniform)) / np.abs(uniform).max()
    assert 1e-3 < gap < 0.15


def test_cycle_without_a_dynamic_model_or_out_of_reach():
    """I4 has no dynamic model here: time law and joints only (peak_torque None); the millimetre H4 of
    seed 002 cannot reach a 305 mm path: status says so."""
    rep = cycle_report(i4(), 2.5, 100.0, n_samples=101)
    assert rep["status"] == "ok" and rep["peak_torque"] is None and rep["samples"]["torque"] is None
    assert len(rep["peak_joint_velocity"]) == 4 and max(rep["peak_joint_velocity"]) > 0.5
    assert rep["cycle_time"] == pytest.approx(cycle_profile(2.5, 100.0).cycle_time)
    far = cycle_report(h4_example(), 2.5, 100.0, n_samples=51)
    assert not far["reachable"] and far["status"].startswith("unreachable") and far["peak_torque"] is None


def test_misuse_raises():
    with pytest.raises(ValueError, match="blend_radius"):
        adept_path(blend_radius=0.03)
    with pytest.raises(ValueError, match="vmax"):
        cycle_profile(0.0, 100.0)
    with pytest.raises(ValueError, match="jmax"):
        cycle_profile(1.0, 100.0, jmax=-1.0, path=adept_path(blend_radius=0.0))


def test_seed_001_sec_v_examples():
    """Seed 001 abstract and sec. V through parakin.examples.schoenflies: "13 G" is the (3.8, 130) limit
    reached by the time law; the measured cycle times are registered next to our ideal ones as known
    discrepancies (a different quantity: the controller's lag and blending, see the note), and the ideal
    times are those of cycle_profile."""
    from parakin.examples import schoenflies as ex

    rows = {e.id: e.evaluate() for e in ex.EXAMPLES if e.id.startswith("par4-") and "cycle" in e.id or
            e.id == "par4-peak-acceleration"}
    assert rows["par4-peak-acceleration"]["agrees"]
    for key, (v, a) in {"par4-cycle-2.5-100": (2.5, 100.0), "par4-cycle-3.8-130": (3.8, 130.0)}.items():
        row = rows[key]
        assert row["known_discrepancy"] and row["computed"] == pytest.approx(cycle_profile(v, a).cycle_time)
        assert row["published"] == PAPER_CYCLES[(v, a)]
