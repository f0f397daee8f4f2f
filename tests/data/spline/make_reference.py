#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""Reference values for ClosedSpline, computed independently with scipy.

Run once from this folder with Debian's python3-scipy (`/usr/bin/python3 make_reference.py`);
the outputs are committed beside it and tests/core/tst_closedspline.cpp compares against
them to 1e-9 mm.

The arc length is scipy's adaptive quadrature (quad, 1e-13 absolute and relative), taken
piecewise between the places where |S'| has a minimum within a segment, so that a near-cusp
(cusp16: |S'| falls to ~0.007 of a knot step) is an endpoint of quad's intervals, not a spike
inside one. The script prints the largest error quad estimates for each case.

For each input and knot spacing it writes
  <input>_<knots>_eval.csv       t,x,y,z at 7 parameter values per segment
  <input>_<knots>_resampled.csv  x,y,z of N points equally spaced in arc length, from
                                 landmark 0, the seam included (quad + brentq)
"""
import csv
import numpy as np
from scipy.interpolate import CubicSpline
from scipy.integrate import quad
from scipy.optimize import brentq

INPUTS = {"annulus15": 500, "irregular7": 37, "triangle3": 12, "cusp16": 500}


def read(name):
    rows = []
    with open(name + ".csv") as f:
        for line in f:
            line = line.strip()
            if not line or line.startswith("#") or line.startswith("x"):
                continue
            rows.append([float(v) for v in line.split(",")])
    return np.array(rows)


def speed_minima(d, a, b):
    """Where |S'|² (a quartic on the segment [a, b]) has a local minimum inside it."""
    c = d.c[:, d.x.searchsorted(0.5 * (a + b), side="right") - 1, :]  # highest power first
    square = sum(np.convolve(c[:, k], c[:, k]) for k in range(c.shape[1]))
    slope = np.polyder(square)
    curvature = np.polyder(slope)
    roots = [r.real for r in np.roots(slope) if abs(r.imag) < 1e-12]
    return sorted(a + r for r in roots if 0.0 < r < b - a and np.polyval(curvature, r) > 0.0)


def knots(p, kind):
    chords = np.linalg.norm(np.roll(p, -1, axis=0) - p, axis=1)
    step = {"uniform": np.ones(len(p)), "chord": chords, "centripetal": np.sqrt(chords)}[kind]
    return np.concatenate([[0.0], np.cumsum(step)])


for name, count in INPUTS.items():
    p = read(name)
    for kind in ("uniform", "chord", "centripetal"):
        t = knots(p, kind)
        spline = CubicSpline(t, np.vstack([p, p[:1]]), bc_type="periodic")
        d = spline.derivative()
        speed = lambda u: np.linalg.norm(d(u))
        worst_estimate = [0.0]

        def arc(a, b):
            """Arc length from a to b within one segment, split at |S'|'s minima."""
            cuts = [a] + [m for m in speed_minima(d, a, b) if a < m < b] + [b]
            total = 0.0
            for lo, hi in zip(cuts, cuts[1:]):
                value, estimate = quad(speed, lo, hi, epsabs=1e-13, epsrel=1e-13, limit=500)
                worst_estimate[0] = max(worst_estimate[0], estimate)
                total += value
            return total

        with open(f"{name}_{kind}_eval.csv", "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["t", "x", "y", "z"])
            for i in range(len(p)):
                for frac in np.linspace(0.0, 1.0, 7, endpoint=False):
                    u = t[i] + frac * (t[i + 1] - t[i])
                    w.writerow([repr(float(u))] + [repr(float(v)) for v in spline(u)])

        seg = [arc(t[i], t[i + 1]) for i in range(len(p))]
        start = np.concatenate([[0.0], np.cumsum(seg)])
        total = start[-1]
        with open(f"{name}_{kind}_resampled.csv", "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["x", "y", "z"])
            for k in range(count):
                target = total * k / count
                i = min(np.searchsorted(start, target, side="right") - 1, len(p) - 1)
                local = target - start[i]
                if local <= 0.0:
                    u = t[i]
                else:
                    f_ = lambda u: arc(t[i], u) - local
                    u = brentq(f_, t[i], t[i + 1], xtol=1e-14, rtol=1e-15)
                w.writerow([repr(float(v)) for v in spline(u)])
        print(name, kind, "length", repr(total), "largest quad error estimate", worst_estimate[0])
