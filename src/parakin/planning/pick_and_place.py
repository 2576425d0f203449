"""The Adept pick-and-place cycle of seed 001 sec. V: path, time-optimal time law, torques.

Seed 001 sec. V runs the "Adept motion": 25 mm up, 305 mm across, 25 mm down,
and back (the cycle time is the round trip), with limits ``v_max, a_max`` of
(2.5 m/s, 100 m/s^2) and (3.8 m/s, 130 m/s^2), measured cycle times 0.45 s and
0.28 s with a P/PI joint controller.

The path (a vertical plane) is the rectangle's three sides with the two
corners replaced by circular arcs of radius ``r`` (``blend_radius``; default
12.5 mm, half the height, which keeps 12.5 mm vertical approaches at the pick
and place points).  ``r = 0`` is the sharp-cornered path, on which the motion
must stop at the corners (stop-and-go segments).

Time law: the time-optimal traversal under ``|v| <= v_max`` and
``|a| <= a_max`` (Cartesian norms, ``a = s_ddot t + s_dot^2 kappa n``) is computed
by the phase-plane method (maximum-velocity curve ``min(v_max,
sqrt(a_max / kappa))``, forward and backward integration of ``s_ddot = +-sqrt(a_max^2 -
kappa^2 s_dot^4)``).  With a jerk limit, only the stop-and-go path (``r = 0``) is
supported: each straight segment gets the rest-to-rest time-optimal 7-phase
S-curve.

These are ideal times: the measured ones also contain the controller's tracking
lag (a P/PI loop without feedforward trails the reference and needs a settling
time at each end before the next move), the settling tolerance, and whatever
path smoothing and limit definition (per axis or path) the industrial
controller used; see :func:`paper_comparison`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from parakin.dynamics.par4_dynamics import Par4DynamicParameters, has_dynamic_model, inverse_dynamics
from parakin.robots.schoenflies import SchoenfliesRobot, inverse_kinematics, joint_velocities

__all__ = ["AdeptPath", "CycleProfile", "PAPER_CYCLES", "adept_path", "cycle_profile", "cycle_report",
           "paper_comparison", "scurve_time", "trapezoid_time"]

#: Seed 001 sec. V: (v_max m/s, a_max m/s^2) -> measured round-trip cycle time (s).
PAPER_CYCLES: dict[tuple[float, float], float] = {(2.5, 100.0): 0.45, (3.8, 130.0): 0.28}


@dataclass(frozen=True)
class AdeptPath:
    """A planar path of lines and arcs, in (u, w) = (across, up) coordinates of a vertical plane.

    ``segments`` are ``("line", p0, p1)`` or ``("arc", centre, radius, a0, a1)``
    (angles in the plane, from ``a0`` to ``a1``); ``corners`` are the arc lengths
    where the tangent jumps (the motion must stop there).  ``origin`` (3,) and
    ``direction`` (3,) horizontal unit vector place the plane in space.
    """

    segments: tuple
    lengths: NDArray[np.float64]
    corners: tuple[float, ...]
    origin: NDArray[np.float64]
    direction: NDArray[np.float64]
    length: float
    height: float
    blend_radius: float

    @property
    def total_length(self) -> float:
        return float(np.sum(self.lengths))

    def evaluate(self, s: NDArray) -> tuple[NDArray, NDArray, NDArray]:
        """Point, unit tangent and curvature vector (..., 3) at arc lengths ``s``."""
        s = np.clip(np.asarray(s, dtype=float), 0.0, self.total_length)
        ends = np.cumsum(self.lengths)
        idx = np.minimum(np.searchsorted(ends, s, side="right"), len(self.segments) - 1)
        local = s - (ends - self.lengths)[idx]
        p = np.zeros(s.shape + (2,))
        t = np.zeros(s.shape + (2,))
        k = np.zeros(s.shape + (2,))
        for n, seg in enumerate(self.segments):
            sel = idx == n
            if not np.any(sel):
                continue
            if seg[0] == "line":
                p0, p1 = np.asarray(seg[1]), np.asarray(seg[2])
                d = (p1 - p0) / self.lengths[n]
                p[sel] = p0 + local[sel][:, None] * d
                t[sel] = d
            else:
                c, r, a0, a1 = np.asarray(seg[1]), seg[2], seg[3], seg[4]
                sgn = np.sign(a1 - a0)
                a = a0 + sgn * local[sel] / r
                radial = np.stack([np.cos(a), np.sin(a)], -1)
                p[sel] = c + r * radial
                t[sel] = sgn * np.stack([-np.sin(a), np.cos(a)], -1)
                k[sel] = -radial / r
        up = np.array([0.0, 0.0, 1.0])
        to3 = lambda v: v[..., :1] * self.direction + v[..., 1:] * up  # noqa: E731
        return self.origin + to3(p), to3(t), to3(k)


def adept_path(length: float = 0.305, height: float = 0.025, blend_radius: float = 0.0125,
               origin: NDArray | None = None, direction: NDArray | None = None) -> AdeptPath:
    """The one-way Adept path: up ``height``, across ``length``, down (seed 001 sec. V: 305 mm, 25 mm).

    ``origin`` is the pick point (default ``(-length/2, 0, 0)``), ``direction``
    the horizontal direction of travel (default ``e_x``).
    """
    if not length > 0 or not height > 0:
        raise ValueError(f"length and height must be positive, got {length}, {height}")
    r = float(blend_radius)
    if not 0 <= r <= min(height, length / 2):
        raise ValueError(f"blend_radius must be in [0, min(height, length/2)], got {blend_radius}")
    origin = np.array([-length / 2, 0.0, 0.0]) if origin is None else np.asarray(origin, dtype=float)
    direction = np.array([1.0, 0.0, 0.0]) if direction is None else np.asarray(direction, dtype=float)
    if origin.shape != (3,) or direction.shape != (3,) or abs(direction[2]) > 1e-12 or not np.isclose(
            np.linalg.norm(direction), 1.0):
        raise ValueError(f"origin must be (3,) and direction a horizontal unit (3,) vector, got {origin}, {direction}")
    L, H = float(length), float(height)
    segs, lens = [], []

    def line(p0, p1):
        lv = float(np.hypot(p1[0] - p0[0], p1[1] - p0[1]))
        if lv > 1e-15:
            segs.append(("line", tuple(p0), tuple(p1)))
            lens.append(lv)

    line((0.0, 0.0), (0.0, H - r))
    if r > 0:
        segs.append(("arc", (r, H - r), r, np.pi, np.pi / 2))
        lens.append(np.pi / 2 * r)
    line((r, H), (L - r, H))
    if r > 0:
        segs.append(("arc", (L - r, H - r), r, np.pi / 2, 0.0))
        lens.append(np.pi / 2 * r)
    line((L, H - r), (L, 0.0))
    lens = np.array(lens)
    corners = () if r > 0 else (float(lens[0]), float(lens[0] + lens[1]))
    return AdeptPath(segments=tuple(segs), lengths=lens, corners=corners, origin=origin, direction=direction,
                     length=L, height=H, blend_radius=r)


def trapezoid_time(distance: float, vmax: float, amax: float) -> float:
    """Rest-to-rest time-optimal time on a line: ``D/v + v/a`` or ``2 sqrt(D/a)`` (bang-bang)."""
    if distance >= vmax**2 / amax:
        return float(distance / vmax + vmax / amax)
    return float(2.0 * np.sqrt(distance / amax))


def _scurve_phases(distance: float, vmax: float, amax: float, jmax: float) -> tuple[float, float, float]:
    """Durations ``(t_j, t_a, t_v)``: jerk phase, constant-acceleration phase, cruise."""
    def accel(v):  # durations and distance of 0 -> v
        if v * jmax >= amax**2:
            tj, ta = amax / jmax, v / amax - amax / jmax
        else:
            tj, ta = np.sqrt(v / jmax), 0.0
        return tj, ta, v * (2 * tj + ta)  # accelerate and decelerate: v * (2 tj + ta)

    tj, ta, d = accel(vmax)
    if d <= distance:
        return tj, ta, (distance - d) / vmax
    lo, hi = 0.0, vmax
    for _ in range(200):  # the rest-to-rest distance grows with the peak speed
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if accel(mid)[2] < distance else (lo, mid)
    tj, ta, _ = accel(0.5 * (lo + hi))
    return tj, ta, 0.0


def scurve_time(distance: float, vmax: float, amax: float, jmax: float) -> float:
    """Rest-to-rest time-optimal time under velocity, acceleration and jerk limits (7 phases)."""
    tj, ta, tv = _scurve_phases(distance, vmax, amax, jmax)
    return 4 * tj + 2 * ta + tv


def _scurve_samples(distance: float, vmax: float, amax: float, jmax: float,
                    t: NDArray) -> tuple[NDArray, NDArray, NDArray]:
    """``s, s_dot, s_ddot`` of the S-curve at times ``t`` (exact piecewise-cubic integration)."""
    tj, ta, tv = _scurve_phases(distance, vmax, amax, jmax)
    durations = [tj, ta, tj, tv, tj, ta, tj]
    jerks = [jmax, 0.0, -jmax, 0.0, -jmax, 0.0, jmax]
    s, v, a = np.zeros_like(t), np.zeros_like(t), np.zeros_like(t)
    s0 = v0 = a0 = 0.0
    start = 0.0
    for dur, j in zip(durations, jerks):
        sel = (t >= start) & (t <= start + dur)
        dt = t[sel] - start
        s[sel] = s0 + v0 * dt + a0 * dt**2 / 2 + j * dt**3 / 6
        v[sel] = v0 + a0 * dt + j * dt**2 / 2
        a[sel] = a0 + j * dt
        s0, v0, a0 = s0 + v0 * dur + a0 * dur**2 / 2 + j * dur**3 / 6, v0 + a0 * dur + j * dur**2 / 2, a0 + j * dur
        start += dur
    s[t > start] = s0
    return s, v, a


@dataclass(frozen=True)
class CycleProfile:
    """A sampled round trip on the Adept path (leading axis: samples, SI units).

    ``t`` (N,), ``position``, ``velocity``, ``acceleration`` (N, 3), ``s``,
    ``s_dot``, ``s_ddot`` (N,) along the one-way path (going back, ``s`` runs
    from the end to the start); ``cycle_time`` is the round trip, ``one_way_time``
    half of it.
    """

    t: NDArray[np.float64]
    position: NDArray[np.float64]
    velocity: NDArray[np.float64]
    acceleration: NDArray[np.float64]
    s: NDArray[np.float64]
    s_dot: NDArray[np.float64]
    s_ddot: NDArray[np.float64]
    cycle_time: float
    one_way_time: float
    path: AdeptPath
    limits: dict[str, float | None] = field(default_factory=dict)


def _phase_plane(path: AdeptPath, vmax: float, amax: float, ds: float) -> tuple[NDArray, NDArray]:
    """Grid ``s`` and time-optimal ``s_dot(s)`` under ``|v| <= vmax``, ``|a| <= amax``."""
    ends = np.concatenate([[0.0], np.cumsum(path.lengths)])
    # one grid per segment so that corners and line/arc junctions are grid points
    s = np.unique(np.concatenate([np.linspace(a, b, max(int(np.ceil((b - a) / ds)), 2) + 1)
                                  for a, b in zip(ends[:-1], ends[1:])]))
    hs = np.diff(s)
    _, _, kv = path.evaluate(s)
    kappa = np.linalg.norm(kv, axis=-1)
    vlim = np.minimum(vmax, np.sqrt(amax / np.maximum(kappa, 1e-300)))
    for c in path.corners:
        vlim[np.argmin(np.abs(s - c))] = 0.0
    vlim[0] = vlim[-1] = 0.0

    def sweep(order):
        v = vlim.copy()
        k_step = np.maximum(kappa[order[:-1]], kappa[order[1:]])
        h_step = hs[np.minimum(order[:-1], order[1:])]
        n_steps = order.size - 1
        m = 0
        while m < n_steps:
            if k_step[m] == 0.0:
                # a run of straight steps: v_b^2 = min(vlim_b^2, v_a^2 + 2 a_max h) in closed form,
                # w = v^2 - 2 a_max (distance) is a running minimum
                end = m
                while end < n_steps and k_step[end] == 0.0:
                    end += 1
                run = order[m:end + 1]
                dist = np.concatenate([[0.0], np.cumsum(h_step[m:end])])
                w = vlim[run] ** 2 - 2 * amax * dist
                w[0] = v[run[0]] ** 2
                v[run] = np.sqrt(np.maximum(np.minimum.accumulate(w) + 2 * amax * dist, 0.0))
                m = end
                continue
            a, b = order[m], order[m + 1]
            # tangential acceleration left once the normal part kappa v^2 is paid (sampled at both ends)
            # (conservative: the largest curvature and speed of the step); Python floats: scalar loop
            k, h, va, cap = float(k_step[m]), float(h_step[m]), float(v[a]), float(v[b])
            vb = cap
            for _ in range(3):
                at = math.sqrt(max(amax**2 - (k * max(va, vb) ** 2) ** 2, 0.0))
                vb = min(cap, math.sqrt(va**2 + 2 * at * h))
            v[b] = vb
            m += 1
        return v

    idx = np.arange(s.size)
    return s, np.minimum(sweep(idx), sweep(idx[::-1]))


def cycle_profile(vmax: float, amax: float, jmax: float | None = None, path: AdeptPath | None = None,
                  n_samples: int = 401, ds: float = 5e-5) -> CycleProfile:
    """Time-optimal round trip on the Adept path under ``v_max``, ``a_max`` (and ``j_max``), sampled in time.

    Parameters
    ----------
    vmax, amax : float
        Path speed (m/s) and acceleration-norm (m/s^2) limits.
    jmax : float, optional
        Jerk limit (m/s^3); needs the stop-and-go path (``blend_radius = 0``).
    path : AdeptPath, optional
        Default :func:`adept_path` ``()``.
    n_samples : int
        Samples of the round trip (uniform in time).
    ds : float
        Arc-length step of the phase-plane integration (m).
    """
    if not vmax > 0 or not amax > 0:
        raise ValueError(f"vmax and amax must be positive, got {vmax}, {amax}")
    if jmax is not None and not jmax > 0:
        raise ValueError(f"jmax must be positive, got {jmax}")
    if n_samples < 3:
        raise ValueError(f"n_samples must be >= 3, got {n_samples}")
    path = adept_path() if path is None else path
    if jmax is None:
        sg, vg = _phase_plane(path, vmax, amax, ds)
        dt = 2 * np.diff(sg) / np.maximum(vg[:-1] + vg[1:], 1e-300)
        tg = np.concatenate([[0.0], np.cumsum(dt)])
        one_way = float(tg[-1])
        accel_g = np.diff(vg**2) / (2 * np.diff(sg))  # constant on each step

        def law(tt):
            i = np.clip(np.searchsorted(tg, tt, side="right") - 1, 0, sg.size - 2)
            dtau = tt - tg[i]
            return (sg[i] + vg[i] * dtau + accel_g[i] * dtau**2 / 2, vg[i] + accel_g[i] * dtau, accel_g[i])
    else:
        if path.blend_radius > 0:
            raise ValueError("jmax needs the stop-and-go path: build it with adept_path(blend_radius=0)")
        seg_t = [scurve_time(d, vmax, amax, jmax) for d in path.lengths]
        starts = np.concatenate([[0.0], np.cumsum(seg_t)])
        sstart = np.concatenate([[0.0], np.cumsum(path.lengths)])
        one_way = float(starts[-1])

        def law(tt):
            s, v, a = np.zeros_like(tt), np.zeros_like(tt), np.zeros_like(tt)
            for n, d in enumerate(path.lengths):
                sel = (tt >= starts[n]) & (tt <= starts[n + 1])
                s[sel], v[sel], a[sel] = _scurve_samples(d, vmax, amax, jmax, tt[sel] - starts[n])
                s[sel] += sstart[n]
            return s, v, a

    t = np.linspace(0.0, 2 * one_way, n_samples)
    back = t > one_way
    tt = np.where(back, t - one_way, t)
    s, sd, sdd = law(tt)
    s = np.where(back, path.total_length - s, s)
    sign = np.where(back, -1.0, 1.0)
    p, tan, kv = path.evaluate(s)
    vel = (sign * sd)[:, None] * tan
    acc = (sign * sdd)[:, None] * tan + (sd**2)[:, None] * kv
    return CycleProfile(t=t, position=p, velocity=vel, acceleration=acc, s=s, s_dot=sign * sd,
                        s_ddot=sign * sdd, cycle_time=2 * one_way, one_way_time=one_way, path=path,
                        limits={"vmax": float(vmax), "amax": float(amax),
                                "jmax": None if jmax is None else float(jmax)})


def paper_comparison(vmax: float, amax: float, cycle_time: float, length: float = 0.305,
                     height: float = 0.025) -> dict[str, Any] | None:
    """The paper's measured cycle time for these limits (seed 001 sec. V) next to ideal ones, or None.

    Besides ``cycle_time`` (ours, on the chosen path) it gives two computed
    references: ``stop_and_go_cycle_time`` (sharp corners, stop at each,
    trapezoids on the three segments) and ``overlap_lower_bound`` (the 305 mm
    horizontal trapezoid alone: a lower bound for any path when the limits
    hold per axis and the vertical moves overlap the horizontal one entirely).
    For (2.5 m/s, 100 m/s^2) the measured 0.45 s exceeds the stop-and-go ideal
    0.42 s by the controller's lag and settling (P/PI without feedforward); for
    (3.8, 130) the measured 0.28 s is below the stop-and-go ideal 0.33 s, so the
    prototype's controller must have blended the corners (our 25 mm quarter
    circles give 0.267 s, the 12.5 mm blends 0.292 s) or applied the limits per
    axis; the Fig. 9 overshoot shows the tracking was not exact.
    """
    for (v, a), measured in PAPER_CYCLES.items():
        if np.isclose(v, vmax) and np.isclose(a, amax):
            stop = 2 * (2 * trapezoid_time(height, vmax, amax) + trapezoid_time(length, vmax, amax))
            return {"measured_cycle_time": measured, "computed_cycle_time": cycle_time,
                    "stop_and_go_cycle_time": stop,
                    "overlap_lower_bound": 2 * trapezoid_time(length, vmax, amax),
                    "ratio_measured_to_computed": measured / cycle_time,
                    "source": "seed 001 sec. V (Figs. 8-9), P/PI joint control",
                    "explanation": "computed times are ideal time laws; the measured ones add the tracking lag "
                                   "and settling of a P/PI loop without feedforward and depend on the corner "
                                   "blending and limit definition (path norm or per axis) of the controller"}
    return None


def cycle_report(robot: SchoenfliesRobot, vmax: float, amax: float, jmax: float | None = None, *,
                 blend_radius: float | None = None, params: Par4DynamicParameters | None = None,
                 n_samples: int = 401, theta: float = 0.0) -> dict[str, Any]:
    """Cycle time and actuator torques of the Adept cycle (seed 001 sec. IV-V).

    The plate centre (the pose reference of :mod:`parakin.robots.par4`) runs the
    path centred below the robot at the height of ``robot.home_pose`` (pick and
    place at ``z_home``, across at ``z_home + 25 mm``) with the constant angle
    ``theta``.  For a Par4 the torques are those of the simplified model, eq.
    (35); the other four-rod robots (H4, I4) have no dynamic model here and get
    the time law and joint motion only (``"peak_torque"`` None).

    Returns
    -------
    dict
        ``"status"`` (``"ok"`` or ``"unreachable: ..."``), ``"reachable"``,
        ``"cycle_time"`` (s), ``"one_way_time"``, ``"peak_torque"`` (per actuator,
        N m, or None), ``"peak_joint_velocity"`` (per actuator, rad/s or m/s),
        ``"samples"``: ``{"t", "position", "theta", "joints", "torque"}`` (lists;
        ``"torque"`` None without a dynamic model), ``"paper"`` (measured value for
        the paper's limits, else None), ``"parameters"`` (limits, path, time law,
        dynamic parameters or None), ``"robot"``.
    """
    dynamic = has_dynamic_model(robot)
    params = (Par4DynamicParameters() if params is None else params) if dynamic else None
    if blend_radius is None:
        blend_radius = 0.0 if jmax is not None else 0.0125
    home = np.asarray(robot.home_pose, dtype=float)
    path = adept_path(blend_radius=blend_radius, origin=np.array([home[0] - 0.1525, home[1], home[2]]))
    prof = cycle_profile(vmax, amax, jmax, path, n_samples=n_samples)
    n = prof.t.size
    pose = np.concatenate([prof.position, np.full((n, 1), theta)], -1)
    vel = np.concatenate([prof.velocity, np.zeros((n, 1))], -1)
    acc = np.concatenate([prof.acceleration, np.zeros((n, 1))], -1)
    q, ok = inverse_kinematics(robot, pose)
    reachable = bool(np.all(ok))
    torque = peak = None
    if dynamic and reachable:
        torque = inverse_dynamics(robot, params, pose, vel, acc).total
        peak = np.max(np.abs(torque), axis=0).tolist()
    qd = joint_velocities(robot, pose, vel) if reachable else None
    status = "ok" if reachable else (f"unreachable: {int(np.sum(~ok))} of {n} samples of the path are out of "
                                     f"reach (path centred at the home pose {home[:3].tolist()} m)")
    return {
        "robot": robot.name,
        "status": status,
        "reachable": reachable,
        "cycle_time": prof.cycle_time,
        "one_way_time": prof.one_way_time,
        "peak_torque": peak,
        "peak_joint_velocity": None if qd is None else np.max(np.abs(qd), axis=0).tolist(),
        "samples": {"t": prof.t.tolist(), "position": prof.position.tolist(), "theta": pose[:, 3].tolist(),
                    "joints": q.tolist(), "torque": None if torque is None else torque.tolist()},
        "paper": paper_comparison(vmax, amax, prof.cycle_time),
        "parameters": {"vmax": float(vmax), "amax": float(amax), "jmax": None if jmax is None else float(jmax),
                       "path": {"length": path.length, "height": path.height, "blend_radius": path.blend_radius,
                                "path_length": path.total_length, "origin": path.origin.tolist()},
                       "time_law": "phase-plane time-optimal" if jmax is None else "stop-and-go 7-phase S-curves",
                       "dynamics": None if params is None else params.to_json(),
                       "torque_model": "seed 001 eq. (35)" if dynamic else None,
                       "units": "s, m, rad, N m"},
    }
