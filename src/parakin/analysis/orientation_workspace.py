"""Orientation workspace of the nS-2UPS robot (thesis sec. 7.6, Figs. 7.5-7.10).

Orientations are sampled on a grid of the ``(e_x, e_y, gamma)`` representation
of sec. 7.6.1 (``e`` the unit vector to the midpoint of ``b_1 b_2``, upper
hemisphere, ``gamma`` the rotation about it). Each limit is evaluated
separately and the feasible set is their intersection:

* singularities: the sign of ``det J`` (eq. (7.3)); its zero set is the
  singularity locus (blue surfaces of Figs. 7.5-7.7); a grid point counts as
  non-singular when the inverse condition number is at least
  ``singularity_threshold``;
* conditioning: ``cond(J) <= max_condition`` (10 in the thesis, red surfaces);
* strokes: ``l_min <= l_i <= l_max`` for each leg (Figs. 7.8, 7.9);
* joint cones: each U and S joint within its cone about its direction at the
  reference pose (Fig. 7.10).

``J`` is homogenised by the robot's characteristic length (see
:meth:`parakin.robots.ns2ups.NS2UPSRobot.homogenised_jacobian`; for the thesis
designs it is ``J`` itself). :func:`workspace_report` is the ``parakin
workspace`` hook of the ``ns2ups`` architecture, registered at import.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from datetime import datetime, timezone
from pathlib import Path
from typing import Any, Callable

import numpy as np
from numpy.typing import NDArray

from parakin import __version__
from parakin.analysis.workspace import WorkspaceRequest, register_workspace
from parakin.fileio import atomic_path
from parakin.model.errors import InputError
from parakin.robots.ns2ups import NS2UPSRobot

FloatArray = NDArray[np.float64]

__all__ = ["OrientationWorkspace", "orientation_workspace", "boundary_mask", "workspace_report", "save_npz",
           "SWEEP", "MAX_RESOLUTION"]

#: Name of the sweep in the CLI summary.
SWEEP = "orientation-ex-ey-gamma"
#: Largest ``--resolution`` of the CLI hook (a (121, 121, 121) grid holds 1.8e6 orientations).
MAX_RESOLUTION = 121
#: Grid points evaluated at once (bounds the memory of the batched Jacobians and SVDs).
_CHUNK = 50_000


@dataclass(frozen=True)
class OrientationWorkspace:
    """Sampled workspace on a grid ``(n, n, m)`` of ``(e_x, e_y, gamma)``.

    ``inside_disk`` marks the grid points with ``e_x^2 + e_y^2 <= rho_max^2``;
    every mask is False outside it. ``masks`` maps a limit name to a boolean
    array of the grid shape: ``well_conditioned``, ``stroke_leg1``,
    ``stroke_leg2``, ``strokes``, ``cone_U1``, ``cone_U2``, ``cone_S1``,
    ``cone_S2``, ``cones``, ``singularity`` (inverse condition number at least
    the threshold) and ``feasible`` (the intersection of ``singularity``,
    ``well_conditioned``, ``strokes`` and ``cones``). ``condition`` is the
    condition number of the homogenised ``J``; ``leg_lengths`` (..., 2) and
    ``cone_angles`` (..., 4) are NaN outside the disk.
    """

    ex: FloatArray
    ey: FloatArray
    gamma: FloatArray
    quaternion: FloatArray
    inside_disk: NDArray[np.bool_]
    det: FloatArray
    condition: FloatArray
    leg_lengths: FloatArray
    cone_angles: FloatArray
    masks: dict[str, NDArray[np.bool_]]
    summary: dict[str, Any]


def orientation_workspace(robot: NS2UPSRobot, n: int = 41, m: int = 48, max_condition: float = 10.0,
                          rho_max: float = 0.98, singularity_threshold: float = 0.01,
                          progress: Callable[[int, int], None] | None = None) -> OrientationWorkspace:
    """Evaluate the workspace limits of thesis sec. 7.6 on a ``(n, n, m)`` grid.

    ``e_x, e_y`` span ``[-rho_max, rho_max]`` (points outside the disk of
    radius ``rho_max`` are excluded; the representation is singular at
    ``e = z`` and degenerate on the rim), ``gamma`` spans ``[-pi, pi)``.
    ``summary`` gives, for each mask, the fraction of in-disk grid points
    satisfying it, and the fraction of the in-disk points where ``det J``
    changes sign to a neighbour (a measure of the singularity locus). The grid
    is evaluated in chunks; ``progress(done, total)`` is called after each.
    """
    if n < 3 or m < 3:
        raise ValueError(f"n and m must be >= 3, got n={n}, m={m}")
    if not 0.0 < rho_max < 1.0:
        raise ValueError(f"rho_max must be in (0, 1), got {rho_max}")
    if max_condition <= 1.0:
        raise ValueError(f"max_condition must exceed 1, got {max_condition}")
    if not 0.0 <= singularity_threshold <= 1.0:
        raise ValueError(f"singularity_threshold must be in [0, 1], got {singularity_threshold}")
    x = np.linspace(-rho_max, rho_max, n)
    g = -np.pi + 2.0 * np.pi * np.arange(m) / m
    EX, EY, G = np.meshgrid(x, x, g, indexing="ij")
    inside = EX**2 + EY**2 <= rho_max**2
    # points outside the disk are evaluated at a harmless in-disk orientation and masked out
    q = robot.orientation_from_midpoint(np.where(inside, EX, 0.5), np.where(inside, EY, 0.0), G)
    flat_q = q.reshape(-1, 4)
    total = len(flat_q)
    det, ic = np.empty(total), np.empty(total)
    legs, cones = np.empty((total, 2)), np.empty((total, 4))
    for start in range(0, total, _CHUNK):
        part = slice(start, min(start + _CHUNK, total))
        measures = robot.singularity_measures(flat_q[part])
        det[part], ic[part] = measures.det, measures.inverse_condition
        legs[part], cones[part] = robot.leg_lengths(flat_q[part]), robot.joint_cone_angles(flat_q[part])
        if progress is not None:
            progress(part.stop, total)
    shape = inside.shape
    det, ic = det.reshape(shape), ic.reshape(shape)
    legs, cones = legs.reshape(shape + (2,)), cones.reshape(shape + (4,))
    with np.errstate(divide="ignore"):
        cond = np.where(ic > 0, 1.0 / ic, np.inf)
    in_stroke = (legs >= robot.strokes[:, 0]) & (legs <= robot.strokes[:, 1])
    in_cone = cones <= robot.cone_half_angle
    masks = {
        "singularity": ic >= singularity_threshold,
        "well_conditioned": cond <= max_condition,
        "stroke_leg1": in_stroke[..., 0],
        "stroke_leg2": in_stroke[..., 1],
        "strokes": in_stroke.all(axis=-1),
        "cone_U1": in_cone[..., 0],
        "cone_U2": in_cone[..., 1],
        "cone_S1": in_cone[..., 2],
        "cone_S2": in_cone[..., 3],
        "cones": in_cone.all(axis=-1),
    }
    masks["feasible"] = masks["singularity"] & masks["well_conditioned"] & masks["strokes"] & masks["cones"]
    masks = {k: v & inside for k, v in masks.items()}
    legs = np.where(inside[..., None], legs, np.nan)
    cones = np.where(inside[..., None], cones, np.nan)
    sign_change = boundary_mask(det > 0, periodic_last=True) & inside
    points = int(inside.sum())
    summary: dict[str, Any] = {
        "robot": robot.name,
        "grid": [n, n, m],
        "points": points,
        "max_condition": max_condition,
        "singularity_threshold": singularity_threshold,
        "rho_max": rho_max,
        "fractions": {k: float(v.sum() / points) for k, v in masks.items()},
        "singularity_locus_fraction": float(sign_change.sum() / points),
        "min_leg_lengths": np.nanmin(legs, axis=(0, 1, 2)).tolist(),
        "max_leg_lengths": np.nanmax(legs, axis=(0, 1, 2)).tolist(),
    }
    return OrientationWorkspace(EX, EY, G, q, inside, det, cond, legs, cones, masks, summary)


def boundary_mask(mask: NDArray[np.bool_], periodic_last: bool = True) -> NDArray[np.bool_]:
    """Grid points of a 3-D boolean array that differ from a face neighbour (the surface of the set).

    The last axis (``gamma``) wraps around when ``periodic_last``.
    """
    mask = np.asarray(mask, dtype=bool)
    out = np.zeros_like(mask)
    for axis in range(mask.ndim):
        if axis == mask.ndim - 1 and periodic_last:
            out |= mask != np.roll(mask, 1, axis=axis)
            out |= mask != np.roll(mask, -1, axis=axis)
            continue
        d = np.diff(mask, axis=axis)
        pad_lo = [(0, 0)] * mask.ndim
        pad_hi = [(0, 0)] * mask.ndim
        pad_lo[axis] = (1, 0)
        pad_hi[axis] = (0, 1)
        out |= np.pad(d, pad_lo) | np.pad(d, pad_hi)
    return out


def save_npz(ws: OrientationWorkspace, path: str | Path, summary: dict[str, Any] | None = None) -> Path:
    """Save the grid axes, masks, ``det``, ``condition``, leg lengths, cone angles and a JSON summary (atomically)."""
    arrays: dict[str, Any] = {
        "axis_e_x": ws.ex[:, 0, 0],
        "axis_e_y": ws.ey[0, :, 0],
        "axis_gamma": ws.gamma[0, 0, :],
        "inside_disk": ws.inside_disk,
        "det": ws.det,
        "condition": ws.condition,
        "leg_lengths": ws.leg_lengths,
        "cone_angles": ws.cone_angles,
        "summary_json": np.array(json.dumps(ws.summary if summary is None else summary)),
    }
    arrays.update({f"mask_{k}": v for k, v in ws.masks.items()})
    with atomic_path(path) as tmp:
        with open(tmp, "wb") as fh:
            np.savez_compressed(fh, **arrays)
    return Path(path)


def _grid_json(values: FloatArray) -> dict[str, Any]:
    return {"min": float(values[0]), "max": float(values[-1]), "count": int(len(values))}


def workspace_report(robot: NS2UPSRobot, request: WorkspaceRequest) -> dict[str, Any]:
    """The ``parakin workspace`` payload of an nS-2UPS robot (registered for architecture ``ns2ups``).

    A ``(N, N, N)`` grid of ``(e_x, e_y, gamma)``, ``N = request.resolution``
    (3 to :data:`MAX_RESOLUTION`), evaluated by :func:`orientation_workspace`
    with ``request.singularity_threshold``. ``"summary"`` counts the in-disk
    grid points that satisfy each constraint (``singularity``, ``condition``:
    ``cond J <= 10``, ``strokes``, ``joint_cones``) and all of them
    (``feasible``). When ``request.output`` is a directory, ``"files"`` holds
    the ``.npz`` of the sweep and the PNG / HTML figures of the singularity and
    condition surfaces (like Figs. 7.5-7.7), the stroke limits (Figs. 7.8,
    7.9) and the joint cones (Fig. 7.10).

    Raises
    ------
    InputError
        For a resolution out of range, or options this sweep does not take.
    """
    sweep = request.options.get("sweep")
    if sweep not in (None, "orientation", SWEEP):
        raise InputError(f"--sweep: {robot.name} has one sweep, {SWEEP!r} (or 'orientation'), got {sweep!r}")
    if request.options.get("pose") is not None:
        raise InputError(f"--pose: the {SWEEP} sweep of {robot.name} covers every orientation and holds no pose")
    fmt = request.options.get("format", "png")
    if fmt not in ("png", "pdf", "svg"):
        raise InputError(f"--format must be png, pdf or svg, got {fmt!r}")
    n = int(request.resolution)
    if not 3 <= n <= MAX_RESOLUTION:
        raise InputError(f"--resolution must be between 3 and {MAX_RESOLUTION} for {robot.name}, got {n}")
    ws = orientation_workspace(robot, n=n, m=n, singularity_threshold=request.singularity_threshold,
                               progress=request.progress)
    m = ws.masks
    satisfied = {"singularity": m["singularity"], "condition": m["well_conditioned"], "strokes": m["strokes"],
                 "joint_cones": m["cones"]}
    feasible = int(m["feasible"].sum())
    points = ws.summary["points"]
    summary: dict[str, Any] = {
        "robot": robot.name,
        "sweep": SWEEP,
        "grid": {"e_x": _grid_json(ws.ex[:, 0, 0]), "e_y": _grid_json(ws.ey[0, :, 0]),
                 "gamma": _grid_json(ws.gamma[0, 0, :])},
        "points": points,
        "satisfied": {k: int(v.sum()) for k, v in satisfied.items()},
        "satisfied_by_part": {k: int(m[k].sum()) for k in ("stroke_leg1", "stroke_leg2", "cone_U1", "cone_U2",
                                                             "cone_S1", "cone_S2")},
        "feasible": feasible,
        "feasible_fraction": feasible / points if points else 0.0,
        "singularity_locus_fraction": ws.summary["singularity_locus_fraction"],
        "leg_lengths": {"min": ws.summary["min_leg_lengths"], "max": ws.summary["max_leg_lengths"]},
        "parameters": {
            "representation": "(e_x, e_y, gamma) of thesis sec. 7.6.1: e the unit vector to the midpoint of "
                              "b_1 b_2 (e_z >= 0), gamma the rotation about e from b_1 b_2 horizontal; grid points "
                              "with e_x^2 + e_y^2 <= rho_max^2",
            "rho_max": ws.summary["rho_max"],
            "singularity_threshold": request.singularity_threshold,
            "max_condition": ws.summary["max_condition"],
            "characteristic_length": robot.characteristic_length,
            "strokes": {"min": robot.strokes[:, 0].tolist(), "max": robot.strokes[:, 1].tolist()},
            "cone_half_angle": robot.cone_half_angle,
            "reference_orientation": {"quaternion": robot.reference_orientation.tolist()},
            "r_hat": robot.r_hat.tolist(),
        },
        "parakin_version": __version__,
        "created": datetime.now(timezone.utc).isoformat(timespec="seconds"),
    }
    payload: dict[str, Any] = {"summary": summary}
    if request.output is not None:
        payload["files"] = _write_files(robot, ws, summary, Path(request.output), fmt)
    return payload


def _write_files(robot: NS2UPSRobot, ws: OrientationWorkspace, summary: dict[str, Any], out: Path,
                 fmt: str = "png") -> dict[str, str]:
    """The .npz and, per figure, the static ``fmt`` (png, pdf or svg) and HTML files; keys
    ``"npz"``, ``"<figure_>png"`` (or pdf/svg) and ``"<figure_>html"``."""
    from parakin.viz.orienting_figures import plot_workspace_html, plot_workspace_png

    stem = out / f"{robot.name}-{SWEEP}-workspace"
    figures = {
        "": (("singularity", "condition"), "singularity locus (blue) and cond J = 10 (red), like Figs. 7.5-7.7"),
        "strokes_": (("stroke_leg1", "stroke_leg2", "strokes"), "stroke limits, like Figs. 7.8-7.9"),
        "cones_": (("cone_U1", "cone_U2", "cone_S1", "cone_S2", "cones"), "joint cones, like Fig. 7.10"),
    }
    files = {"npz": str(save_npz(ws, stem.with_suffix(".npz"), summary))}
    for key, (layers, title) in figures.items():
        suffix = f"-{key.rstrip('_')}" if key else ""
        static = plot_workspace_png(ws, f"{stem}{suffix}.{fmt}", layers=layers, title=f"{robot.name}: {title}")
        html = plot_workspace_html(ws, f"{stem}{suffix}.html", layers=layers, title=f"{robot.name}: {title}")
        files[f"{key}{fmt}"], files[f"{key}html"] = str(static), str(html)
    return files


register_workspace("ns2ups", workspace_report)
