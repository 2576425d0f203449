"""Par4 inverse dynamics (seed 001 sec. IV, eqs. (17)-(35)) against an independent full multibody computation.

Seed 001 sec. IV-C validated its simplified model against Adams (Fig. 7,
qualitative: "simplifications ... have very few consequences"); it prints no
numbers, so the tests compare with our own independent multibody computation
(:mod:`parakin.dynamics.virtual_work_reference`: every body with its mass and
inertia, written as a function of the pose through the geometric model, torques
by virtual power with every derivative a finite difference).  A MuJoCo model of
the same robot (constraint-closed loops) agreed with that reference to 1e-7 N m
(peak 44 N m) when checked by hand; MuJoCo is not a dependency of parakin.
"""

from dataclasses import replace

import numpy as np
import pytest

from parakin.dynamics import (
    Par4DynamicParameters,
    half_plate_accelerations,
    half_plate_jacobians,
    half_plate_positions,
    inverse_dynamics,
    lumped_energies,
    rod_inertia_correction,
)
from parakin.planning.pick_and_place import adept_path, cycle_profile
from parakin.robots.par4 import par4
from parakin.robots.schoenflies import inverse_jacobian

from parakin.dynamics.virtual_work_reference import virtual_work_inverse_dynamics

ROBOT = par4()
PARAMS = Par4DynamicParameters()


def _sinusoid(n=121, duration=0.4, amp=(0.1, 0.05, 0.05, 1.0)):
    """A smooth motion through the workspace with a large rotation (3 Hz)."""
    t = np.linspace(0.0, duration, n)
    w = 2 * np.pi * 3
    ph = np.array([0.0, np.pi / 2, 0.3, 0.0])
    f = np.array([1, 1, 2, 1])
    arg = w * f * t[:, None] + ph
    c = np.array([0.0, 0.0, -0.8, 0.0])
    a = np.array(amp)
    return t, c + a * np.sin(arg), a * w * f * np.cos(arg), -a * (w * f) ** 2 * np.sin(arg)


def _adept_with_rotation(vmax=3.8, amax=130.0, n=161):
    """The Adept cycle (seed 001 sec. V) with the tool turning +-pi/2 once per cycle."""
    pr = cycle_profile(vmax, amax, path=adept_path(origin=np.array([-0.1525, 0.0, -0.8])), n_samples=n)
    w, A = 2 * np.pi / pr.cycle_time, np.pi / 2
    th = np.stack([A * np.sin(w * pr.t), A * w * np.cos(w * pr.t), -A * w**2 * np.sin(w * pr.t)])
    return (pr.t, np.c_[pr.position, th[0]], np.c_[pr.velocity, th[1]], np.c_[pr.acceleration, th[2]])


def test_point_mass_rods_make_the_two_models_identical():
    """With rods whose inertia equals two end point masses (radius of gyration l/2), simplifications
    i)-iii) of seed 001 sec. IV-A are exact: eq. (35) must equal the full multibody torques to rounding.
    Any error in either model (Jacobians (18)-(20), (26)-(28), accelerations (31)-(32), gravity (34),
    the body list of the reference) would show up here."""
    params = replace(PARAMS, forearm_rod_gyration=float(ROBOT.rod_lengths[0] / 2), plate_rod_gyration=0.05)
    _, pose, pd, pdd = _sinusoid()
    simp = inverse_dynamics(ROBOT, params, pose, pd, pdd).total
    full = virtual_work_inverse_dynamics(ROBOT, params, pose, pd, pdd)
    peak = np.max(np.abs(full.torque))
    assert peak > 10.0
    # tolerance: the finite differences of the reference (O(h^2) and O(eps / s^2), about 1e-9 relative)
    assert np.max(np.abs(simp - full.torque)) < 1e-7 * peak


def test_uniform_rods_within_the_size_of_the_simplification():
    """Realistic (uniform) forearm and plate rods along the Adept cycle at (3.8 m/s, 130 m/s^2).

    Tolerance, and why: the only difference between the two models is the rotational inertia of the
    rods (previous test), which the point masses overstate (m l^2/4 instead of m l^2/12).  Gravity is
    exact in both, so the torque error is an inertial error and is bounded by the share of kinetic
    energy the lumped model overstates, max (T_lumped - T_full) / max T_full, computed here from the
    two models' energies (about 12% for 0.1 kg uniform forearm rods).  The measured error is about 10%
    of the peak torque: larger than the paper's "very few consequences", because uniform tubes are the
    worst case (real rods carry much of their mass in the end cups, see the next test).
    """
    _, pose, pd, pdd = _adept_with_rotation()
    simp = inverse_dynamics(ROBOT, PARAMS, pose, pd, pdd).total
    full = virtual_work_inverse_dynamics(ROBOT, PARAMS, pose, pd, pdd)
    T_lumped, _ = lumped_energies(ROBOT, PARAMS, pose, pd)
    share = np.max(T_lumped - full.kinetic_energy) / np.max(full.kinetic_energy)
    assert 0.0 < share < 0.15
    peak = np.max(np.abs(full.torque))
    error = np.max(np.abs(simp - full.torque))
    assert error <= share * peak
    assert error > 1e-3 * peak  # the simplification is visible: the comparison is not vacuous


def test_rods_with_heavy_end_cups_agree_closer():
    """Forearm rods with k^2 = 0.183 l^2 (40 g tube and two 30 g ball cups per 0.1 kg rod): the
    simplification shrinks in proportion to (1/4 - k^2/l^2), here 40% of the uniform case."""
    params = replace(PARAMS, forearm_rod_gyration=float(np.sqrt(0.04 / 12 / 0.1 + 0.06 / 4 / 0.1)
                                                         * ROBOT.rod_lengths[0]))
    _, pose, pd, pdd = _adept_with_rotation(n=81)
    simp = inverse_dynamics(ROBOT, params, pose, pd, pdd).total
    full = virtual_work_inverse_dynamics(ROBOT, params, pose, pd, pdd).torque
    assert np.max(np.abs(simp - full)) < 0.05 * np.max(np.abs(full))


def test_rod_inertia_correction_closes_the_gap():
    """Eq. (35) plus the Lagrange term of the neglected rod inertia equals the multibody torques."""
    _, pose, pd, pdd = _sinusoid()
    simp = inverse_dynamics(ROBOT, PARAMS, pose, pd, pdd).total
    corr = rod_inertia_correction(ROBOT, PARAMS, pose, pd, pdd)
    full = virtual_work_inverse_dynamics(ROBOT, PARAMS, pose, pd, pdd).torque
    assert np.max(np.abs(corr)) > 0.01 * np.max(np.abs(full))
    assert np.max(np.abs(simp + corr - full)) < 1e-7 * np.max(np.abs(full))


def test_power_balance_of_the_full_multibody_model():
    """sum tau_i q_dot_i = d(kinetic + potential energy)/dt for the reference's bodies, derivative
    by central differences in time (dt = 2e-4 s, O(dt^2) error): the virtual-power torques are
    those of the Lagrangian the reference describes."""
    t, pose, pd, pdd = _sinusoid(n=201, duration=0.04)
    full = virtual_work_inverse_dynamics(ROBOT, PARAMS, pose, pd, pdd)
    dE = np.gradient(full.kinetic_energy + full.potential_energy, t)
    power = np.sum(full.torque * full.q_dot, -1)
    assert np.max(np.abs(power)) > 10.0
    assert np.max(np.abs(dE - power)[2:-2]) < 1e-4 * np.max(np.abs(power))


def test_power_balance_of_the_lumped_model():
    """Eq. (35) is the Lagrange equation of the lumped system: tau . q_dot = d(T + V)/dt."""
    t, pose, pd, pdd = _sinusoid(n=801, duration=0.1)
    res = inverse_dynamics(ROBOT, PARAMS, pose, pd, pdd)
    T, V = lumped_energies(ROBOT, PARAMS, pose, pd)
    power = np.sum(res.total * res.q_dot, -1)
    assert np.max(np.abs(np.gradient(T + V, t) - power)[2:-2]) < 2e-4 * np.max(np.abs(power))


def test_half_plate_jacobians_of_eqs_18_and_26_equal_the_chain_rule():
    """J_k = J_xk^{-1} J_qk written at D_k (eqs. (18)-(20), (26)-(28)) equals T_k (dX/dq)."""
    _, pose, pd, pdd = _sinusoid(n=21)
    Jk = half_plate_jacobians(ROBOT, pose)
    T, xd, _ = half_plate_accelerations(ROBOT, pose, pd, pdd)
    J = np.linalg.inv(inverse_jacobian(ROBOT, pose))
    assert np.allclose(Jk, T @ J[:, None], atol=1e-10)
    qd = np.einsum("nij,nj->ni", inverse_jacobian(ROBOT, pose), pd)
    assert np.allclose(np.einsum("nkij,nj->nki", Jk, qd), xd, atol=1e-10)


def test_half_plate_accelerations_match_finite_differences():
    """X_ddot_k = T_k X_ddot + T_dot_k X_dot (eq. (31)) against differences of D_k(t)."""
    t, pose, pd, pdd = _sinusoid(n=2001, duration=0.2)
    D = half_plate_positions(ROBOT, pose)
    _, xd, xdd = half_plate_accelerations(ROBOT, pose, pd, pdd)
    dt = t[1] - t[0]
    vel = np.gradient(D, dt, axis=0)
    acc = (D[2:] - 2 * D[1:-1] + D[:-2]) / dt**2
    assert np.allclose(vel[1:-1], xd[1:-1, :, :3], atol=1e-4 * np.max(np.abs(xd)))
    assert np.allclose(acc, xdd[1:-1, :, :3], atol=1e-4 * np.max(np.abs(xdd)))


def test_contributions_sum_and_static_gravity():
    """Eq. (35) is the sum of (17), (25), (33), (34); at rest only gravity remains, equal to the
    multibody holding torques (exact: gravity has no simplification)."""
    _, pose, pd, pdd = _sinusoid(n=11)
    r = inverse_dynamics(ROBOT, PARAMS, pose, pd, pdd)
    assert np.allclose(r.total, r.inertia + r.half_plate_1 + r.half_plate_2 + r.gravity)
    z = np.zeros_like(pose)
    static = inverse_dynamics(ROBOT, PARAMS, pose, z, z).total
    full = virtual_work_inverse_dynamics(ROBOT, PARAMS, pose, z, z).torque
    assert np.max(np.abs(static)) > 1.0
    assert np.allclose(static, full, atol=1e-8)


def test_misuse_raises():
    from parakin.robots.par4 import i4

    with pytest.raises(ValueError, match="Par4"):
        inverse_dynamics(i4(), PARAMS, ROBOT.home_pose, np.zeros(4), np.zeros(4))
    with pytest.raises(ValueError, match="arm_inertia"):
        Par4DynamicParameters(arm_inertia=0.001)
    with pytest.raises(ValueError, match="pose"):
        inverse_dynamics(ROBOT, PARAMS, np.zeros(3), np.zeros(4), np.zeros(4))
    with pytest.raises(ValueError, match="out of reach"):
        virtual_work_inverse_dynamics(ROBOT, PARAMS, np.array([2.0, 0, -0.8, 0]), np.zeros(4), np.zeros(4))


def test_benchmark_quick():
    """benchmarks/bench_dynamics.py runs and returns the keys `make bench` expects."""
    import importlib.util
    from pathlib import Path

    path = Path(__file__).resolve().parents[2] / "benchmarks" / "bench_dynamics.py"
    spec = importlib.util.spec_from_file_location("bench_dynamics", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    rows = mod.run(quick=True)
    assert len(rows) == 3 and all({"benchmark", "parakin", "baseline", "ratio", "target", "met"} <= set(r) for r in rows)
