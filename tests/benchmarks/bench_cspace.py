"""Benchmarks of the constrained-region analysis (run on demand, not part of the suite):

    python tests/benchmarks/bench_cspace.py [--quick]

1. the whole analysis of the crankshaft pair (9.75 / 9.80, through bore) -- target <= 1 s;
2. a 200 x 200 height map z*(x, y) at 10 deg -- target <= 0.3 s;
3. the exact method against a naive one at the same orientation: the C-obstacle built with
   manifold3d as the union of conv(H_k - P) over the convex pieces of pieces.py (hull of the
   pairwise vertex differences, ``batch_boolean(Add)``), z* by ``ray_cast`` down each vertical
   of the same grid, the stable point by Nelder-Mead on ray casts. Reported per polygon
   resolution: build and ray-cast times, the stable point's error against the closed form of
   arie.md, and the speed ratio to the exact method.

Times are the best of ``--repeat`` runs (the machine is shared).
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

from arie_cli.cspace import Orientation, Scene, analyze_region  # noqa: E402
from arie_cli.cspace.pieces import hole_convex_pieces, peg_convex_pieces  # noqa: E402
from arie_cli.cspace.region import test_region  # noqa: E402
from arie_cli.cspace.testing import round_pair  # noqa: E402
from arie_cli.cspace.testing import three_point_closed_form as closed_form  # noqa: E402


CPU = {}


def best_of(fn, repeat):
    """Best wall time of ``repeat`` runs; the CPU time of that process is kept in CPU[fn]."""
    best, out, cpu = np.inf, None, np.inf
    for _ in range(repeat):
        t, c = time.perf_counter(), time.process_time()
        out = fn()
        best = min(best, time.perf_counter() - t)
        cpu = min(cpu, time.process_time() - c)
    CPU["last"] = cpu
    return best, out


def naive(pair, orientation, n, xs, ys, x0):
    """manifold3d Minkowski union of the polyhedral pieces + vertical ray casts."""
    import manifold3d as m3
    from scipy.optimize import minimize

    t0 = time.perf_counter()
    rot = orientation.matrix()
    hole = [p for p in hole_convex_pieces(pair.hole, segments=n) if p[:, 2].max() > -3.0]
    peg = [p @ rot.T for p in peg_convex_pieces(pair.peg, segments=n)]
    parts = []
    for h in hole:
        for p in peg:
            d = (h[:, None, :] - p[None, :, :]).reshape(-1, 3)
            parts.append(m3.Manifold.hull_points(d))
    union = m3.Manifold.batch_boolean(parts, m3.OpType.Add)
    t_build = time.perf_counter() - t0
    top, bot = 50.0, -50.0

    def zstar(x, y):
        hits = union.ray_cast((x, y, top), (x, y, bot))
        return top + (bot - top) * hits[0].distance if hits else -np.inf

    t0 = time.perf_counter()
    z = np.array([[zstar(x, y) for x in xs] for y in ys])
    t_rays = time.perf_counter() - t0
    i, j = np.unravel_index(int(np.argmin(z)), z.shape)
    t0 = time.perf_counter()
    r = minimize(lambda q: zstar(q[0], q[1]), [xs[j], ys[i]], method="Nelder-Mead",
                 options={"xatol": 1e-8, "fatol": 1e-12,
                          "initial_simplex": [[xs[j], ys[i]], [xs[j] + 0.1, ys[i]],
                                              [xs[j], ys[i] + 0.1]]})
    t_refine = time.perf_counter() - t0
    return t_build, t_rays, t_refine, z, (r.x[0], r.x[1], r.fun)


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--quick", action="store_true", help="skip the naive comparison's 256-gon")
    a = ap.parse_args(argv)
    print(f"load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores")
    pair = round_pair(9.75, 9.80)

    t, res = best_of(lambda: analyze_region(pair), a.repeat)
    print(f"1. crankshaft analysis, default friction {res.friction:g} "
          f"(tilt {res.tilt_deg:.2f} deg, {len(res.arie)} region(s), "
          f"{res.rotate_back.steps} rotate-back steps): wall {t:.3f} s, CPU {CPU['last']:.3f} s"
          "  [target <= 1 s]")
    t0, res0 = best_of(lambda: analyze_region(pair, friction=0.0), a.repeat)
    print(f"   crankshaft analysis, friction 0 (tilt {res0.tilt_deg:.2f} deg): wall {t0:.3f} s, "
          f"CPU {CPU['last']:.3f} s")

    o = Orientation("x", 10.0)
    scene = Scene.from_pair(pair, o)
    hw = 4.9 * 1.35
    xs = np.linspace(-hw, hw, 200)
    ys = 4.8 + np.linspace(-hw, hw, 200)
    gx, gy = np.meshgrid(xs, ys)
    th, zmap = best_of(lambda: scene.zstar(gx, gy), a.repeat)
    print(f"2. 200 x 200 height map at 10 deg: wall {th:.3f} s, CPU {CPU['last']:.3f} s"
          "  [target <= 0.3 s]")

    z0, y0 = closed_form(4.875, 4.9, 10.0)
    te, reg = best_of(lambda: test_region(scene, friction=0.0), 1)
    ex = reg.stable_point_mm
    err_e = max(abs(ex[2] - z0), math.hypot(ex[0], ex[1] - y0))
    print(f"3. exact: ARIE test (grid, refined stable point, basin, capture) {te:.3f} s, "
          f"stable point error {err_e * 1e3:.4f} um; height map {th:.3f} s")
    for n in ((64, 128) if a.quick else (64, 128, 256)):
        tb, tr, tf, zn, sp = naive(pair, o, n, xs, ys, None)
        err = max(abs(sp[2] - z0), math.hypot(sp[0], sp[1] - y0))
        fin = np.isfinite(zn) & np.isfinite(zmap)
        dz = float(np.abs(zn[fin] - zmap[fin]).max())
        print(f"   naive {n}-gon Minkowski: build {tb:.2f} s + rays {tr:.2f} s + refine {tf:.2f} s;"
              f" stable point error {err * 1e3:.2f} um; max |z* - exact| on the grid "
              f"{dz * 1e3:.2f} um; height map ratio {(tb + tr) / th:.0f}x, "
              f"analysis ratio {(tb + tr + tf) / te:.1f}x")


if __name__ == "__main__":
    main()
