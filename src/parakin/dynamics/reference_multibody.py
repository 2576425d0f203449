"""Full multibody model of Par4 in MuJoCo, the independent reference for seed 001 sec. IV-C.

Seed 001 validated its simplified dynamic model against a complete Adams
model (Fig. 7).  We build the same robot, every body with its own mass and
inertia tensor, in MuJoCo and compute the actuator torques along a motion:

* 4 arms on hinges (motor axes), the rotor and gear inertia as joint armature;
* 8 forearm rods (two per spatial parallelogram), each a free body with its
  distributed inertia, tied to its arm and to its half plate by ball joints
  (``connect`` equality constraints: the loops are closed by constraint forces);
* 2 half plates (free bodies), 2 planar-parallelogram rods hinged on half 1
  (vertical revolute joints) and tied to half 2 by ``connect`` constraints;
* the tool on a vertical hinge of half 1, geared to the parallelogram rod by
  a joint equality ``theta = rho tau`` (the belt amplification, seed 001 sec. II).

Contacts are off.  MuJoCo gives the tree dynamics ``M(q) q_ddot + c(q, q_dot)``
(recursive Newton-Euler with gravity) and the constraint Jacobian ``J_c``; the
motion is imposed on every body (positions, velocities and accelerations from
the exact kinematics, consistent with all constraints) and the inverse dynamics
of the closed-loop system is the least-squares solution of

``M q_ddot + c = S^T tau + J_c^T lambda``

for the actuator torques ``tau`` and the (partly redundant) constraint forces
``lambda``.  Its residual is returned as a check (zero when the imposed motion
is consistent: passive joints carry no torque).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from parakin.dynamics.par4_dynamics import (
    Par4DynamicParameters,
    half_plate_accelerations,
    half_plate_positions,
    plate_parallelogram_length,
)
from parakin.geometry import matrix_to_quat
from parakin.robots.schoenflies import (
    SchoenfliesRobot,
    actuator_point_derivatives,
    actuator_points,
    as_pose_array,
    internal_coordinate,
    inverse_kinematics,
    joint_accelerations,
    joint_velocities,
    platform_point_derivatives,
    platform_points,
)

__all__ = ["MultibodyTorques", "Par4Multibody", "build_par4_mjcf", "multibody_inverse_dynamics",
           "par4_multibody"]

_EZ = np.array([0.0, 0.0, 1.0])


def _mujoco():
    try:
        import mujoco
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise ImportError("the multibody reference needs MuJoCo: pip install 'mujoco>=3.1'") from exc
    return mujoco


def _fmt(v) -> str:
    return " ".join(f"{float(x):.17g}" for x in np.ravel(v))


def _rod_frame(u: NDArray, t: NDArray) -> NDArray:
    """Rotation (..., 3, 3) whose z column is the rod direction ``u`` (the spin about it is free)."""
    x = np.cross(t, u)
    x /= np.linalg.norm(x, axis=-1, keepdims=True)
    return np.stack([x, np.cross(u, x), u], -1)


def _rod_gyration(value: float | None, length: float) -> float:
    return length / np.sqrt(12.0) if value is None else float(value)


def _inertia_xml(mass: float, com, I: NDArray) -> str:
    """``<inertial>`` with a full (symmetric) inertia tensor about the centre of mass, body frame."""
    full = [I[0, 0], I[1, 1], I[2, 2], I[0, 1], I[0, 2], I[1, 2]]
    return f'<inertial pos="{_fmt(com)}" mass="{mass:.17g}" fullinertia="{_fmt(full)}"/>'


def build_par4_mjcf(robot: SchoenfliesRobot, params: Par4DynamicParameters,
                    home: NDArray | None = None) -> str:
    """MJCF text of the full Par4 multibody model, assembled at ``home`` (default ``robot.home_pose``).

    The model is written in an assembled configuration because a ``connect``
    constraint between bodies locates its point on the second body at the
    reference configuration.  Body frames are world-aligned there; arm hinges
    use ``ref`` so that the joint value is the actuator coordinate ``q``.
    """
    home = np.asarray(robot.home_pose if home is None else home, dtype=float)
    q, ok = inverse_kinematics(robot, home)
    if not ok:
        raise ValueError(f"home pose {home} is out of reach")
    h = plate_parallelogram_length(robot)
    tau = float(internal_coordinate(robot, home[3]))
    A, B = actuator_points(robot, q), platform_points(robot, home)
    D = half_plate_positions(robot, home)
    t_axes = robot.rod_pair_axes
    g = params.gravity
    m5, M = params.forearm_rod_mass, robot.rod_lengths
    lines = ['<mujoco model="par4_reference">',
             '  <compiler angle="radian" autolimits="true"/>',
             f'  <option gravity="0 0 {-g:.17g}" timestep="1e-4" jacobian="dense">',
             '    <flag contact="disable"/>',
             '  </option>',
             '  <worldbody>']
    for i in range(4):
        a = robot.actuator_axes[i]
        d = np.cos(q[i]) * a - np.sin(q[i]) * _EZ  # arm direction at home
        It = params.arm_inertia - params.arm_mass * params.arm_com_distance**2
        I = It * (np.eye(3) - np.outer(d, d)) + 0.05 * It * np.outer(d, d)
        lines += [f'    <body name="arm{i}" pos="{_fmt(robot.base_points[i])}">',
                  f'      <joint name="motor{i}" type="hinge" axis="{_fmt(t_axes[i])}" ref="{q[i]:.17g}" '
                  f'armature="{params.motor_inertia:.17g}"/>',
                  f'      {_inertia_xml(params.arm_mass, params.arm_com_distance * d, I)}',
                  '    </body>']
    for i in range(4):
        u = (B[i] - A[i]) / M[i]
        R = _rod_frame(u, t_axes[i])
        k = _rod_gyration(params.forearm_rod_gyration, M[i])
        for j, s in enumerate((-0.5, 0.5)):
            c = 0.5 * (A[i] + B[i]) + s * robot.rod_pair_widths[i] * t_axes[i]
            Ib = np.diag([m5 * k**2, m5 * k**2, 1e-3 * m5 * k**2])
            lines += [f'    <body name="rod{i}{j}" pos="{_fmt(c)}" quat="{_fmt(matrix_to_quat(R))}">',
                      '      <freejoint/>',
                      f'      {_inertia_xml(m5, np.zeros(3), Ib)}',
                      '    </body>']
    m1, m2 = params.half_plate_masses
    box = lambda m, a: m * a**2 / 6.0 * np.eye(3)  # noqa: E731  (cube of side a; translation only)
    kp = _rod_gyration(params.plate_rod_gyration, h)
    m3 = params.plate_rod_mass
    Ilink = np.diag([1e-3 * m3 * kp**2, m3 * kp**2, m3 * kp**2])
    w = params.plate_rod_spacing / 2
    lines += [f'    <body name="half0" pos="{_fmt(D[0])}">',
              '      <freejoint/>',
              f'      {_inertia_xml(m1, np.zeros(3), box(m1, 0.05))}']
    for r, y in enumerate((-w, w)):
        lines += [f'      <body name="link{r}" pos="0 {y:.17g} 0">',
                  f'        <joint name="plate{r}" type="hinge" axis="0 0 1" ref="{tau:.17g}"/>',
                  f'        {_inertia_xml(m3, [h / 2 * np.cos(tau), h / 2 * np.sin(tau), 0], Ilink if tau == 0 else _rotz(Ilink, tau))}',
                  '      </body>']
    Itool = max(params.tool_inertia, 1e-12) * np.eye(3)  # MuJoCo needs a positive inertia on a hinged body
    lines += ['      <body name="tool" pos="0 0 0">',
              f'        <joint name="tool" type="hinge" axis="0 0 1" ref="{float(home[3]):.17g}"/>',
              f'        {_inertia_xml(max(params.tool_mass, 1e-9), np.zeros(3), Itool)}',
              '      </body>',
              '    </body>',
              f'    <body name="half1" pos="{_fmt(D[1])}">',
              '      <freejoint/>',
              f'      {_inertia_xml(m2, np.zeros(3), box(m2, 0.05))}',
              '    </body>',
              '  </worldbody>',
              '  <equality>']
    for i in range(4):
        k_half = int(robot.halves[i])
        for j in range(2):
            lines += [f'    <connect body1="rod{i}{j}" body2="arm{i}" anchor="0 0 {-M[i] / 2:.17g}"/>',
                      f'    <connect body1="rod{i}{j}" body2="half{k_half}" anchor="0 0 {M[i] / 2:.17g}"/>']
    for r in range(2):
        lines.append(f'    <connect body1="link{r}" body2="half1" anchor="{_fmt([h * np.cos(tau), h * np.sin(tau), 0])}"/>')
    lines += [f'    <joint joint1="tool" joint2="plate0" polycoef="0 {robot.ratio:.17g} 0 0 0"/>',
              '  </equality>',
              '</mujoco>']
    return "\n".join(lines)


def _rotz(I: NDArray, angle: float) -> NDArray:
    c, s = np.cos(angle), np.sin(angle)
    R = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])
    return R @ I @ R.T


@dataclass(frozen=True, eq=False)
class Par4Multibody:
    """A compiled MuJoCo model of Par4 with its joint addresses (build with :func:`par4_multibody`)."""

    robot: SchoenfliesRobot
    params: Par4DynamicParameters
    xml: str
    model: object
    qpos_adr: dict[str, int] = field(default_factory=dict)
    dof_adr: dict[str, int] = field(default_factory=dict)


def par4_multibody(robot: SchoenfliesRobot, params: Par4DynamicParameters,
                   home: NDArray | None = None) -> Par4Multibody:
    """Compile the model of :func:`build_par4_mjcf`."""
    mujoco = _mujoco()
    xml = build_par4_mjcf(robot, params, home)
    model = mujoco.MjModel.from_xml_string(xml)
    qadr, dadr = {}, {}
    for jid in range(model.njnt):
        jname = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, jid)
        bname = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, int(model.jnt_bodyid[jid]))
        key = jname if jname else bname
        qadr[key] = int(model.jnt_qposadr[jid])
        dadr[key] = int(model.jnt_dofadr[jid])
    return Par4Multibody(robot=robot, params=params, xml=xml, model=model, qpos_adr=qadr, dof_adr=dadr)


@dataclass(frozen=True)
class MultibodyTorques:
    """Result of :func:`multibody_inverse_dynamics`, per sample (leading axis N).

    ``torque`` (N, 4) actuator torques (N m); ``residual`` (N,) relative
    residual of the least-squares closed-loop balance; ``constraint_violation``
    (N,) max ``|phi(q)|`` (m) and ``velocity_violation`` (N,) max ``|J_c q_dot|``
    of the imposed state; ``kinetic_energy``, ``potential_energy`` (N,) (J) of
    the whole multibody system (gravity potential, zero at ``z = 0``);
    ``actuator_power`` (N,) ``tau . q_dot`` (W); ``q_dot`` (N, 4).
    """

    torque: NDArray[np.float64]
    residual: NDArray[np.float64]
    constraint_violation: NDArray[np.float64]
    velocity_violation: NDArray[np.float64]
    kinetic_energy: NDArray[np.float64]
    potential_energy: NDArray[np.float64]
    actuator_power: NDArray[np.float64]
    q_dot: NDArray[np.float64]


def _body_states(robot: SchoenfliesRobot, pose, pose_dot, pose_ddot) -> dict[str, NDArray]:
    """Positions, velocities and accelerations of every body, from the exact kinematics (batched)."""
    q, ok = inverse_kinematics(robot, pose)
    if not np.all(ok):
        raise ValueError(f"{int(np.sum(~ok))} pose(s) of the motion are out of reach")
    qd = joint_velocities(robot, pose, pose_dot)
    qdd = joint_accelerations(robot, pose, pose_dot, pose_ddot)
    A = actuator_points(robot, q)
    dA, ddA = actuator_point_derivatives(robot, q)
    Ad, Add = dA * qd[..., None], dA * qdd[..., None] + ddA * qd[..., None] ** 2
    B = platform_points(robot, pose)
    dB, ddB = platform_point_derivatives(robot, pose)
    Bd = np.einsum("...ikj,...j->...ik", dB, pose_dot)
    Bdd = np.einsum("...ikj,...j->...ik", dB, pose_ddot) + ddB * pose_dot[..., 3, None, None] ** 2
    _, Dd, Ddd = half_plate_accelerations(robot, pose, pose_dot, pose_ddot)
    M2 = robot.rod_lengths[:, None] ** 2
    l, ld, ldd = B - A, Bd - Ad, Bdd - Add
    return {"q": q, "qd": qd, "qdd": qdd, "A": A, "B": B, "c": 0.5 * (A + B), "cd": 0.5 * (Ad + Bd),
            "cdd": 0.5 * (Add + Bdd), "u": l / robot.rod_lengths[:, None],
            "w": np.cross(l, ld) / M2, "wd": np.cross(l, ldd) / M2,
            "D": half_plate_positions(robot, pose), "Dd": Dd[..., :3], "Ddd": Ddd[..., :3],
            "tau": internal_coordinate(robot, pose[..., 3]), "taud": pose_dot[..., 3] / robot.ratio,
            "taudd": pose_ddot[..., 3] / robot.ratio}


def multibody_inverse_dynamics(robot: SchoenfliesRobot, params: Par4DynamicParameters, pose: NDArray,
                               pose_dot: NDArray, pose_ddot: NDArray,
                               multibody: Par4Multibody | None = None) -> MultibodyTorques:
    """Actuator torques of the full multibody Par4 along a motion of the plate centre.

    Solves ``[S^T  J_c^T] [tau; lambda] = M q_ddot + c`` in the least-squares
    sense at each sample (module notes); the spin of each forearm rod about
    its axis (a free passive mobility of a rod between two ball joints) is set
    to zero, which is consistent because the rods are axisymmetric.

    Parameters
    ----------
    pose, pose_dot, pose_ddot : (N, 4) or (4,) arrays
        ``(x, y, z, theta)`` of the plate centre and its derivatives.
    multibody : Par4Multibody, optional
        A compiled model (built from ``robot, params`` when omitted).
    """
    mujoco = _mujoco()
    pose, pose_dot, pose_ddot = np.broadcast_arrays(as_pose_array(pose), as_pose_array(pose_dot, "pose_dot"),
                                                    as_pose_array(pose_ddot, "pose_ddot"))
    pose, pose_dot, pose_ddot = (np.atleast_2d(a).reshape(-1, 4) for a in (pose, pose_dot, pose_ddot))
    mb = par4_multibody(robot, params) if multibody is None else multibody
    m = mb.model
    d = mujoco.MjData(m)
    st = _body_states(robot, pose, pose_dot, pose_ddot)
    n, nv = pose.shape[0], m.nv
    qpos, qvel, qacc = np.zeros((n, m.nq)), np.zeros((n, nv)), np.zeros((n, nv))
    qa, da = mb.qpos_adr, mb.dof_adr
    for i in range(4):
        qpos[:, qa[f"motor{i}"]], qvel[:, da[f"motor{i}"]], qacc[:, da[f"motor{i}"]] = (
            st["q"][:, i], st["qd"][:, i], st["qdd"][:, i])
        R = _rod_frame(st["u"][:, i], robot.rod_pair_axes[i])
        quat = matrix_to_quat(R)
        w_loc = np.einsum("nji,nj->ni", R, st["w"][:, i])
        wd_loc = np.einsum("nji,nj->ni", R, st["wd"][:, i])
        for j, s in enumerate((-0.5, 0.5)):
            off = s * robot.rod_pair_widths[i] * robot.rod_pair_axes[i]
            a0, v0 = qa[f"rod{i}{j}"], da[f"rod{i}{j}"]
            qpos[:, a0:a0 + 3], qpos[:, a0 + 3:a0 + 7] = st["c"][:, i] + off, quat
            qvel[:, v0:v0 + 3], qvel[:, v0 + 3:v0 + 6] = st["cd"][:, i], w_loc
            qacc[:, v0:v0 + 3], qacc[:, v0 + 3:v0 + 6] = st["cdd"][:, i], wd_loc
    for k in range(2):
        a0, v0 = qa[f"half{k}"], da[f"half{k}"]
        qpos[:, a0:a0 + 3], qpos[:, a0 + 3] = st["D"][:, k], 1.0
        qvel[:, v0:v0 + 3], qacc[:, v0:v0 + 3] = st["Dd"][:, k], st["Ddd"][:, k]
    for r in range(2):
        qpos[:, qa[f"plate{r}"]], qvel[:, da[f"plate{r}"]], qacc[:, da[f"plate{r}"]] = (
            st["tau"], st["taud"], st["taudd"])
    qpos[:, qa["tool"]], qvel[:, da["tool"]], qacc[:, da["tool"]] = pose[:, 3], pose_dot[:, 3], pose_ddot[:, 3]

    act = [da[f"motor{i}"] for i in range(4)]
    torque, resid = np.zeros((n, 4)), np.zeros(n)
    viol, vviol, kin, pot = np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(n)
    Mq = np.zeros(nv)
    for s in range(n):
        d.qpos[:], d.qvel[:] = qpos[s], qvel[s]
        mujoco.mj_fwdPosition(m, d)
        mujoco.mj_fwdVelocity(m, d)
        Jc = np.array(d.efc_J).reshape(d.nefc, nv)
        mujoco.mj_mulM(m, d, Mq, qacc[s])
        rhs = Mq + d.qfrc_bias
        system = np.zeros((nv, 4 + d.nefc))
        system[act, np.arange(4)] = 1.0
        system[:, 4:] = Jc.T
        sol, *_ = np.linalg.lstsq(system, rhs, rcond=None)
        torque[s] = sol[:4]
        resid[s] = np.linalg.norm(system @ sol - rhs) / max(np.linalg.norm(rhs), 1e-300)
        viol[s] = np.max(np.abs(d.efc_pos)) if d.nefc else 0.0
        vviol[s] = np.max(np.abs(Jc @ qvel[s])) if d.nefc else 0.0
        mujoco.mj_mulM(m, d, Mq, qvel[s])
        kin[s] = 0.5 * qvel[s] @ Mq
        pot[s] = -np.sum(m.body_mass * (d.xipos @ m.opt.gravity))
    power = np.sum(torque * st["qd"], -1)
    return MultibodyTorques(torque=torque, residual=resid, constraint_violation=viol, velocity_violation=vviol,
                            kinetic_energy=kin, potential_energy=pot, actuator_power=power, q_dot=st["qd"])
