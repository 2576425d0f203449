"""Plans per second of the nS-2UPS closed-form planners (thesis ch. 8), batched vs per pair.

Batched: the vectorised closed forms of :mod:`parakin.planning.orienting` over
10^4 random (q_I, q_F) pairs (r_hat = z; the bilinear three-move on its own
model). Baseline: a straightforward per-pair implementation in plain Python/
math of the same equations (two-move: the same closed-form global minimum of
theta1^2 + theta2^2, no search; one-move: the same grid scan of (8.28) with
scipy's brentq).
"""

from __future__ import annotations

import math
import time

import numpy as np
from scipy.optimize import brentq

from parakin.planning import orienting as o


def _qmul(p, q):
    a1, b1, c1, d1 = p
    a2, b2, c2, d2 = q
    return (a1 * a2 - b1 * b2 - c1 * c2 - d1 * d2, a1 * b2 + b1 * a2 + c1 * d2 - d1 * c2,
            a1 * c2 - b1 * d2 + c1 * a2 + d1 * b2, a1 * d2 + b1 * c2 - c1 * b2 + d1 * a2)


def _qT(qi, qf):
    return _qmul(qf, (qi[0], -qi[1], -qi[2], -qi[3]))


def _three_move_pair(qi, qf):
    a, b, c, d = _qT(qi, qf)
    s, e = math.atan2(b, a), math.atan2(d, c)
    return s - e, math.acos(max(-1.0, min(1.0, a * a + b * b - c * c - d * d))), s + e


def _bilinear_pair(qi, qf):
    pi = (qi[0], -qi[1], -qi[2], -qi[3])
    pf = (qf[0], -qf[1], -qf[2], -qf[3])
    r = _qmul((pi[0], -pi[1], -pi[2], -pi[3]), pf)
    s = math.sqrt(0.5)
    g = (r[0], s * (r[2] - r[1]), r[3], -s * (r[1] + r[2]))
    sp, sm = math.atan2(g[1], g[0]), math.atan2(g[3], g[2])
    return 0.5 * (sp - sm), math.atan2(math.hypot(g[2], g[3]), math.hypot(g[0], g[1])), 0.5 * (sp + sm)


def _two_move_pair(qi, qf):
    """The closed-form global minimum (bisector of the projections of 1 and q_T, see two_move_parameters)."""
    a, b, c, d = _qT(qi, qf)
    if a < 0:
        a, b, c, d = -a, -b, -c, -d
    rho = math.hypot(b, c)
    bh, ch = (b / rho, c / rho) if rho > 0 else (1.0, 0.0)
    om = (b * b + c * c + d * d) / (1 + a)
    x, y = bh * om - ch * d, ch * om + bh * d
    a1, th1 = math.atan2(x, y), 2 * math.atan2(math.hypot(x, y), rho)
    s1, c1 = math.sin(th1 / 2), math.cos(th1 / 2)
    w2, x2, y2, _ = _qmul((a, b, c, d), (c1, -s1 * math.sin(a1), -s1 * math.cos(a1), 0.0))
    if w2 < 0:
        w2, x2, y2 = -w2, -x2, -y2
    return a1, th1, math.atan2(x2, y2), 2 * math.atan2(math.hypot(x2, y2), w2)


def _f828(w, q):
    a, b, c, d = q
    cw, sw = math.cos(w / 2), math.sin(w / 2)
    ap, bp, cp, dp = a * cw + d * sw, b * cw + c * sw, c * cw - b * sw, d * cw - a * sw
    v = math.sqrt(bp * bp + cp * cp + dp * dp)
    return 2 * dp * math.atan2(v, ap) + w * v


def _one_move_pair(qi, qf):
    qt = _qT(qi, qf)
    best = math.inf
    for q in (qt, tuple(-x for x in qt)):
        ws = [-2 * math.pi + 4 * math.pi * k / 63 for k in range(64)]
        fs = [_f828(w, q) for w in ws]
        for k in range(63):
            if fs[k] == 0 or fs[k] * fs[k + 1] < 0:
                w = brentq(_f828, ws[k], ws[k + 1], args=(q,), xtol=1e-14)
                a, b, c, d = q
                cw, sw = math.cos(w / 2), math.sin(w / 2)
                ap, bp, cp, dp = a * cw + d * sw, b * cw + c * sw, c * cw - b * sw, d * cw - a * sw
                v = math.sqrt(bp * bp + cp * cp + dp * dp)
                best = min(best, 2 * math.atan2(v, ap) * math.hypot(bp, cp) / v)
    return best


def _rate(fn, *args, repeat=3):
    best = math.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn(*args)
        best = min(best, time.perf_counter() - t0)
    return best


def run(quick: bool = False) -> list[dict[str, str]]:
    n = 1000 if quick else 10_000
    n_pair = 100 if quick else 1000
    rng = np.random.default_rng(0)
    qi = rng.normal(size=(n, 4))
    qf = rng.normal(size=(n, 4))
    qi /= np.linalg.norm(qi, axis=-1, keepdims=True)
    qf /= np.linalg.norm(qf, axis=-1, keepdims=True)
    pairs = [(tuple(a), tuple(b)) for a, b in zip(qi[:n_pair], qf[:n_pair])]
    cases = [
        ("three-move-bilinear (8.3)-(8.5)", lambda: o.three_move_bilinear_parameters(qi, qf), _bilinear_pair, 1e5),
        ("three-move XYX (8.8)-(8.10)", lambda: o.three_move_parameters(qi, qf), _three_move_pair, 1e5),
        ("two-move, min theta1^2+theta2^2 (8.13)-(8.15)", lambda: o.two_move_parameters(qi, qf), _two_move_pair, 1e5),
        ("one-move, all roots of (8.28)", lambda: o.one_move_parameters(qi, qf), _one_move_pair, 1e4),
    ]
    rows = []
    for name, batched, per_pair, target in cases:
        t_b = _rate(batched)
        t_p = _rate(lambda: [per_pair(a, b) for a, b in pairs], repeat=1)
        rate_b, rate_p = n / t_b, n_pair / t_p
        rows.append({
            "benchmark": f"nS-2UPS {name}: plans/s over {n} random pairs",
            "parakin": f"{rate_b:.2e} plans/s",
            "baseline": f"{rate_p:.2e} plans/s (per-pair Python loop, {n_pair} pairs)",
            "ratio": f"{rate_b / rate_p:.0f}x",
            "target": f">= {target:.0e} plans/s",
            "met": "yes" if rate_b >= target else "no",
        })
    return rows


if __name__ == "__main__":
    for row in run():
        print(row)
