"""Tests of the nS-2UPS maneuvers (thesis ch. 8, seed 000_da51c03f9b928e57.txt)."""

import json

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from parakin.geometry import quat_conjugate, quat_distance, quat_from_axis_angle, quat_multiply
from parakin.planning import orienting as o
from parakin.robots.ns2ups import bilinear_design, example_design, workspace_example_design

Q_I = np.array([0.9355, 0.0233, -0.2188, 0.2765])
Q_F = np.array([0.9664, 0.2543, 0.0335, -0.0188])
ROBOT = example_design()


def test_sec_8_6_relative_rotation():
    """Seed 000 sec. 8.6: q_T = q_F q_I* = (0.8974, 0.2102, 0.3136, -0.2283) (4-digit inputs, agreement to 3e-4)."""
    assert np.allclose(o.relative_rotation(Q_I, Q_F), [0.8974, 0.2102, 0.3136, -0.2283], atol=3e-4)


def test_sec_8_6_1_three_move():
    """Seed 000 sec. 8.6.1: (8.8)-(8.10) give (0.8594, 0.7967, -0.3993); 4-digit inputs -> agreement to 5e-4."""
    th = o.three_move_parameters(Q_I, Q_F)
    assert np.allclose(th, [0.8594, 0.7967, -0.3993], atol=5e-4)
    assert quat_distance(o.compose_three_move(th), o.relative_rotation(Q_I, Q_F)) < 1e-12


def test_sec_8_6_2_two_move_mapping():
    """Seed 000 sec. 8.6.2 prints alpha_2 = 1.7384, theta_1 = 1.1713, alpha_1 = 2.5829, theta_2 = -1.1708.

    With the axes (sin a, cos a, 0) of sec. 8.4 the composition equals q_T only if 1.7384 is the axis angle of
    the *first* move and 2.5829 that of the second (the text swaps the names): q(-1.1708, n(2.5829))
    q(1.1713, n(1.7384)) = q_T to 1e-4. Our minimiser of theta_1^2 + theta_2^2 gives the same move up to the
    equivalences (a, theta) ~ (a + pi, -theta): alpha = (1.7393, -0.5579) ~ (1.7393, 2.5837), theta =
    (1.1712, 1.1712) ~ (1.1712, -1.1712). The cost is flat at its minimum, so its location moves by ~1e-3 with
    the rounding of the inputs; the minimal cost agrees to 2e-3.
    """
    n = lambda a: [np.sin(a), np.cos(a), 0.0]  # noqa: E731
    composed = quat_multiply(quat_from_axis_angle(n(2.5829), -1.1708), quat_from_axis_angle(n(1.7384), 1.1713))
    assert quat_distance(composed, o.relative_rotation(Q_I, Q_F)) < 3e-4
    swapped = quat_multiply(quat_from_axis_angle(n(1.7384), -1.1708), quat_from_axis_angle(n(2.5829), 1.1713))
    assert quat_distance(swapped, o.relative_rotation(Q_I, Q_F)) > 0.1
    alpha, theta = o.two_move_parameters(Q_I, Q_F)
    assert quat_distance(o.compose_two_move(alpha, theta), o.relative_rotation(Q_I, Q_F)) < 1e-12
    # canonical representative with alpha_1 in [0, pi)
    if alpha[0] < 0:
        alpha, theta = alpha + [np.pi, 0], theta * [-1, 1]
    a2, t2 = (alpha[1] + np.pi, -theta[1]) if theta[1] > 0 else (alpha[1], theta[1])
    assert abs(alpha[0] - 1.7384) < 2e-3 and abs(theta[0] - 1.1713) < 1e-3
    assert abs(((a2 - 2.5829 + np.pi) % (2 * np.pi)) - np.pi) < 2e-3 and abs(t2 + 1.1708) < 1e-3
    assert abs(np.sum(theta**2) - (1.1713**2 + 1.1708**2)) < 2e-3
    # it is the minimum over the free angle
    a1 = np.linspace(-np.pi, np.pi, 2001)
    qT = o.relative_rotation(Q_I, Q_F)
    _, th = o.two_move_from_free_angle(np.broadcast_to(qT, (2001, 4)), a1)
    assert np.sum(theta**2) <= np.min(np.sum(th**2, axis=-1)) + 1e-9


def test_sec_8_6_3_one_move():
    """Seed 000 sec. 8.6.3: delta = 4.1578, omega = 3.7496, A = 1.7965, omega0 = -0.8945 (4-digit inputs: 5e-4).

    (8.28) has, in the complete bracket |omega| <= 2 pi, one root for q_T (the printed one) and one for -q_T
    (omega = -0.434, A = 5.49); the smallest-rotation criterion selects the printed one.
    """
    sol = o.one_move_parameters(Q_I, Q_F)
    assert sol["converged"] and sol["sign"] == 1.0
    for key, val in (("delta", 4.1578), ("omega", 3.7496), ("A", 1.7965), ("omega0", -0.8945)):
        assert abs(sol[key] - val) < 5e-4, key
    cand = o.one_move_candidates(o.relative_rotation(Q_I, Q_F))
    ok = np.isfinite(cand["A"])
    assert ok.sum() == 2 and np.nanmax(cand["A"]) > 5.0
    q = o.compose_one_move(sol["omega"], sol["delta"], sol["A"], sol["omega0"])
    assert quat_distance(q, o.relative_rotation(Q_I, Q_F)) < 1e-12
    assert abs(o.one_move_residual(o.relative_rotation(Q_I, Q_F), sol["omega"])) < 1e-12


def test_sec_8_6_plans_cross_a_singularity():
    """Seed 000 sec. 8.6 (Fig. 8.6): all three maneuvers reach q_F in closed form, but det J changes sign along
    each of them (q_I, q_F have det J < 0, the paths pass det J > 0; leg 1 comes within 1e-3 of l1 = 1 - k, a
    Type I configuration). Leg rates cannot drive the platform through det J = 0, so the independent
    integration does not reach q_F and the plans are reported as near-singular (sec. 8.1 warns that the
    planners ignore singularities)."""
    for method in ("three-move", "two-move", "one-move"):
        plan = o.plan_maneuver(ROBOT, Q_I, Q_F, method)
        assert plan.closed_form_error < 1e-12
        assert plan.max_constraint_rate < 1e-12
        det = ROBOT.singularity_measures(plan.quaternion).det
        assert det.min() < 0 < det.max()
        assert "near-singularity" in plan.issues and plan.status != "ok"
        assert len(plan.t) >= 100


def test_sec_8_2_bilinear_three_move_plan():
    """Seed 000 sec. 8.2: the printed quaternions are bilinear states p; the platform is at q = p*. The
    maneuver reaches q_F (closed form and integration of the leg rates) and the legs span 0.570 to 1.175
    (printed "about 0.6 to 1.18", read from Fig. 8.1; l_i depends on R_ii only, the same for q and q*)."""
    robot = bilinear_design()
    pI = np.array([0.9537, 0.2300, -0.1835, 0.0624])
    pF = np.array([0.9537, 0.1835, -0.2300, -0.0624])
    plan = o.plan_maneuver(robot, quat_conjugate(pI), quat_conjugate(pF), "three-move-bilinear")
    assert np.allclose(plan.parameters["omega"], [-1.1793, 0.1413, 1.1793], atol=1e-3)
    assert plan.orientation_error < 1e-9 and plan.closed_form_error < 1e-12
    assert np.all(np.abs(plan.leg_lengths.min(0) - 0.570) < 2e-3)
    assert np.all(np.abs(plan.leg_lengths.max(0) - 1.175) < 2e-3)
    assert plan.max_constraint_rate < 1e-12
    with pytest.raises(ValueError, match="three-move-bilinear"):
        o.plan_maneuver(ROBOT, Q_I, Q_F, "three-move-bilinear")


unit_quats = st.lists(st.floats(-1, 1), min_size=4, max_size=4).filter(lambda v: np.linalg.norm(v) > 0.1).map(
    lambda v: np.array(v) / np.linalg.norm(v))


@settings(max_examples=30, deadline=None)
@given(unit_quats, unit_quats, st.sampled_from([(0, 0, 1), (1, 1, 0), (0.3, -0.5, 0.8)]))
def test_closed_forms_reach_any_target(q1, q2, r):
    """Every method's closed form reaches q_F to 1e-9 rad for any pair and any r_hat (change of reference)."""
    qT = o.relative_rotation(q1, q2, r)
    assert quat_distance(o.compose_three_move(o.three_move_parameters(q1, q2, r)), qT) < 1e-9
    assert quat_distance(o.compose_two_move(*o.two_move_parameters(q1, q2, r)), qT) < 1e-9
    s = o.one_move_parameters(q1, q2, r)
    assert s["converged"]
    assert quat_distance(o.compose_one_move(s["omega"], s["delta"], s["A"], s["omega0"]), qT) < 1e-9
    assert s["constraint_residual"] < 1e-9 and s["target_error"] < 1e-9
    g, w = o.three_move_bilinear_parameters(q1, q2)
    assert np.allclose(g, o.bl.three_move_gamma(w), atol=1e-12)


@settings(max_examples=12, deadline=None)
@given(st.floats(-0.5, 0.5), st.floats(-0.5, 0.5), st.floats(-np.pi, np.pi), unit_quats, st.floats(0.05, 0.6),
       st.sampled_from(["three-move", "two-move", "one-move"]))
def test_integration_agrees_with_closed_form(ex, ey, g, axis, angle, method):
    """Every move's angular velocity is normal to r_hat, and integrating the leg rates through J reaches the
    target to 1e-9 rad whenever the path keeps away from singularities (inverse condition > 0.02); the plan
    reports near-singularity exactly below the planner's threshold 0.01, and between 0.01 and 0.02 it
    either reaches the target or says not-reached (hypothesis found a three-move at 0.0109 that reached
    q_F to 3e-12 with no near-singularity flag, which the former either/or at 0.02 rejected)."""
    robot = workspace_example_design()
    q1 = robot.orientation_from_midpoint(ex, ey, g)
    q2 = quat_multiply(quat_from_axis_angle(axis[1:] + 1e-3, angle), q1)
    plan = o.plan_maneuver(robot, q1, q2, method, n_samples=121)
    assert np.max(np.abs(plan.angular_velocity @ robot.r_hat)) < 1e-9
    assert plan.closed_form_error < 1e-9
    assert ("near-singularity" in plan.issues) == (plan.min_inverse_condition < 0.01)
    if plan.min_inverse_condition > 0.02:
        assert plan.orientation_error < 1e-9, plan.issues
    else:
        assert plan.orientation_error < 1e-8 or "not-reached" in plan.issues


def test_bilinear_plan_integration_random():
    robot = bilinear_design()
    rng = np.random.default_rng(3)
    n_checked = 0
    for _ in range(6):
        q1 = robot.reference_orientation
        q2 = quat_multiply(quat_from_axis_angle(rng.normal(size=3), 0.4), q1)
        plan = o.plan_maneuver(robot, q1, q2, "three-move-bilinear")
        assert plan.closed_form_error < 1e-9
        if plan.min_inverse_condition > 0.02:
            assert plan.orientation_error < 1e-9
            n_checked += 1
    assert n_checked >= 1


def test_one_move_grid_is_complete():
    """The roots found with the default 64-point grid are those of a 4096-point grid (no root missed)."""
    rng = np.random.default_rng(9)
    a, b = rng.normal(size=(300, 4)), rng.normal(size=(300, 4))
    s1 = o.one_move_parameters(a, b)
    s2 = o.one_move_parameters(a, b, n_grid=4096)
    assert np.allclose(s1["A"], s2["A"], atol=1e-9)


def test_intermediate_poses():
    """Sec. 8.6.4 / Fig. 8.7: maneuvers chained through via poses pass through them and reach the target;
    plan_within_strokes never returns a larger stroke overshoot than the direct maneuver."""
    robot = workspace_example_design()
    q1 = robot.orientation_from_midpoint(0.3, 0.1, 0.2)
    q2 = robot.orientation_from_midpoint(-0.4, 0.3, -1.5)
    split = o.plan_with_intermediate_poses(robot, q1, q2, 3, verify=False)
    assert split.closed_form_error < 1e-9 and len(split.moves) == 8
    assert len(split.parameters["alpha"]) == 4 and len(split.parameters["via"]) == 3
    for k, via in enumerate(split.parameters["via"]):
        assert quat_distance(split.moves[2 * k + 1].end(), np.array(via)) < 1e-9

    def overshoot(plan):
        legs = plan.leg_lengths
        return np.max(np.maximum(robot.strokes[:, 0] - legs, 0) + np.maximum(legs - robot.strokes[:, 1], 0))

    direct = o.plan_with_intermediate_poses(robot, q1, q2, 0, verify=False)
    best = o.plan_within_strokes(robot, q1, q2, max_via=4, verify=False)
    assert overshoot(best) <= overshoot(direct)
    assert ("stroke-violation" in best.issues) == (overshoot(best) > 0)


def test_one_move_min_stroke_criterion_and_json():
    plan = o.plan_maneuver(ROBOT, Q_I, Q_F, "one-move", criterion="min-stroke", verify=False)
    assert plan.parameters["criterion"] == "min-stroke" and plan.closed_form_error < 1e-12
    data = json.loads(json.dumps(o.plan_to_json(plan, ROBOT)))
    for key in ("status", "method", "target", "reached", "orientation_error", "parameters", "leg_lengths", "samples"):
        assert key in data
    assert set(("omega", "delta", "A", "omega0")) <= set(data["parameters"])
    assert len(data["samples"]["t"]) >= 100 and len(data["leg_lengths"]["min"]) == 2
    with pytest.raises(ValueError, match="method"):
        o.plan_maneuver(ROBOT, Q_I, Q_F, "four-move")
    with pytest.raises(ValueError, match="criterion"):
        o.plan_maneuver(ROBOT, Q_I, Q_F, "one-move", criterion="fastest")


def test_registered_seed_examples_agree():
    """The sec. 8.2 and 8.6 numbers as registered seed examples (parakin.examples.orienting), the
    entries `parakin examples` and the report show."""
    from parakin.examples import examples

    entries = [e for e in examples().values() if e.id.startswith("thesis-8.")]
    assert len(entries) == 7
    for entry in entries:
        row = entry.evaluate()
        assert row["agrees"], row


def test_one_move_of_a_full_turn_quaternion_is_no_motion():
    """q_F = -q_I is the same orientation (q_T = -1; found by hypothesis). (8.28) vanishes where
    q' = q(w, z)* q_T = +-1, where the axis of q' is undefined: the candidate with the axis taken from q'
    had A = 0 but a rate 2 pi about r_hat. There A now comes from (8.29), A = sqrt(delta^2 - w^2), and
    delta from (8.20), so every candidate is admissible; the smallest is the rest A = 0 (see
    test_one_move_degenerate.py)."""
    q = np.array([0.0, 0.0, 1.0, 0.0])
    s = o.one_move_parameters(q, -q)
    assert s["converged"] and s["constraint_residual"] < 1e-9 and s["A"] < 1e-9
    assert quat_distance(o.compose_one_move(s["omega"], s["delta"], s["A"], s["omega0"]),
                         o.relative_rotation(q, -q)) < 1e-9
