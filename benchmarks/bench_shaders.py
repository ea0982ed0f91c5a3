"""Lanes per second of the book's shaders run directly (no pipeline), and the vectorization win.

Run by hand:  python benchmarks/bench_shaders.py [--lanes 1000000]
Blinn-Phong pixel shader (Appendix 2) and FXAA (Appendix 10, on a 1000x1000 synthetic image),
each at 1,000,000 lanes (median of 3 runs, after one warm-up run that builds the module), and
the same module run one lane at a time for a sample of lanes (the speed-up is the ratio), and
the traced variant on one quad (the minimum of 10 runs).
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

import numpy as np

import hlslpy
from hlslpy.runtime.resources import Sampler, TextureView
from hlslpy.runtime.sampling import TextureData

L = Path(__file__).resolve().parent.parent / "tutorials" / "book" / "listings"


def timed(fn, repeat: int = 3, best: bool = False) -> float:
    """Seconds of one run of fn after a warm-up: the median of ``repeat`` runs, or the minimum
    (``best``: the least disturbed figure of a short run on a shared machine)."""
    fn()
    ts = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t)
    return min(ts) if best else statistics.median(ts)


def phong_inputs(n: int) -> dict:
    rng = np.random.default_rng(0)
    return {"position": np.zeros((n, 4), np.float32), "normal": rng.normal(size=(n, 3)).astype(np.float32),
            "tex": rng.random((n, 2)).astype(np.float32), "V": rng.normal(size=(n, 3)).astype(np.float32),
            "L": rng.normal(size=(n, 3)).astype(np.float32)}


def fxaa_setup(side: int):
    img = np.zeros((side, side, 4), np.float32)
    img[..., 3] = 1
    yy, xx = np.mgrid[0:side, 0:side]
    img[((xx // 37) + (yy // 23)) % 2 == 0, :3] = 1           # hard-edged checkerboard
    img[(xx - side / 2) ** 2 + (yy - side / 2) ** 2 < (side / 3) ** 2, :3] = 0.5
    qx, qy = np.meshgrid(np.arange(0, side, 2), np.arange(0, side, 2))
    qx, qy = qx.ravel(), qy.ravel()
    px = np.stack([qx, qx + 1, qx, qx + 1], 1).ravel()
    py = np.stack([qy, qy, qy + 1, qy + 1], 1).ravel()
    inputs = {"position": np.stack([px + 0.5, py + 0.5, 0 * px, 0 * px + 1], 1).astype(np.float32),
              "uv": np.stack([(px + 0.5) / side, (py + 0.5) / side], 1).astype(np.float32)}
    res = {"shaderTexture": TextureView(TextureData.from_array(img, dimension="2d")), "SampleType": Sampler()}
    return inputs, res


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--lanes", type=int, default=1_000_000)
    ap.add_argument("--single", type=int, default=200, help="lanes to run one at a time")
    args = ap.parse_args()
    n = args.lanes
    rows = []

    sh = hlslpy.compile(L / "app2_ps_phong.hlsl")
    inp = phong_inputs(n)
    t = timed(lambda: sh.run(inp))
    one = phong_inputs(args.single)
    t1 = timed(lambda: [sh.run({k: v[i:i + 1] for k, v in one.items()}) for i in range(args.single)], 1) / args.single
    rows.append(("Blinn-Phong PS (App. 2)", n, t, n / t, t1 * n / t))

    sh = hlslpy.compile(L / "app10_ps_fxaa.hlsl")
    side = int(round(n ** 0.5)) // 2 * 2
    inp, res = fxaa_setup(side)
    consts = {"resolution": [side, side]}
    t = timed(lambda: sh.run(inp, constants=consts, resources=res, quads=True))
    m = side * side
    k = max(4, args.single // 4 * 4)
    sub = {kk: v[:k] for kk, v in inp.items()}
    t1 = timed(lambda: [sh.run({kk: v[i:i + 4] for kk, v in sub.items()}, constants=consts, resources=res, quads=True)
                        for i in range(0, k, 4)], 1) / k
    rows.append(("FXAA PS (App. 10)", m, t, m / t, t1 * m / t))

    # The traced variant on one quad (what the debugger runs for a pixel).
    from hlslpy.debug.trace import trace_run
    sh = hlslpy.compile(L / "app2_ps_phong.hlsl")
    quad = phong_inputs(4)
    tp = timed(lambda: trace_run(sh, quad), 10, best=True)
    sh = hlslpy.compile(L / "app10_ps_fxaa.hlsl")
    q4 = {kk: v[:4] for kk, v in inp.items()}
    tf = timed(lambda: trace_run(sh, q4, constants=consts, resources=res, quads=True), 10, best=True)
    print(f"traced run of one quad (minimum of 10 runs): Blinn-Phong {tp * 1000:.1f} ms, FXAA {tf * 1000:.1f} ms")
    print(f"{'shader':28s} {'lanes':>9s} {'seconds':>8s} {'Mlanes/s':>9s} {'speed-up vs 1 lane (1 quad for FXAA)':>38s}")
    for name, lanes, secs, rate, speed in rows:
        print(f"{name:28s} {lanes:9d} {secs:8.3f} {rate / 1e6:9.2f} {speed:30.0f}x")


if __name__ == "__main__":
    main()
