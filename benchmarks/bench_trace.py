"""Time the debugger's pixel trace on every lesson of the book (run by hand, not a test).

    python benchmarks/bench_trace.py [--size 800x600] [--pixels 5] [--lesson 3.3 ...]

For each lesson: capture its render (not timed), find the pixels the last draw covers (a
coverage probe on that draw, not timed), then time ``trace_pixel`` — the draw with the pixel
probe, scissored to the pixel's quad, in which the quads at the pixel run traced — at a few of those
pixels, spread over the draw's footprint: each pixel's time is the minimum of ``--repeat`` runs
(the machine is shared; the minimum is the least disturbed figure), and the lesson's figure the
median over its pixels; pixels at a primitive's edge (helper lanes of some quad, traced too) are
timed apart the same way ("edge").  The first question about a draw also replays the frame up to it
(printed apart: "first trace", one run); later ones reuse that state.  Also times
``trace_vertex`` of the draw's first vertex.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))   # run from a source checkout
sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_raster import best_ms  # noqa: E402  (a warm-up run, then the minimum of `repeat`)

from hlslpy import tutorial as tut  # noqa: E402
from hlslpy.debug.capture import _BEFORE, capture, probe_draw, replay  # noqa: E402
from hlslpy.debug.pixel import trace_pixel  # noqa: E402
from hlslpy.debug.vertex import trace_vertex  # noqa: E402


class CoverageProbe:
    """A pixel probe that keeps every covered (x, y) of the draw, and the helper lanes' (x, y)."""

    def __init__(self) -> None:
        self.xy: list[np.ndarray] = []
        self.helpers: list[np.ndarray] = []

    def record(self, stage: Any, fr: Any, inputs: Any, covered: np.ndarray) -> None:
        cov = np.asarray(covered).reshape(-1)
        xy = np.stack([np.asarray(fr.x).reshape(-1), np.asarray(fr.y).reshape(-1)], axis=1)
        self.xy.append(xy[cov])
        self.helpers.append(xy[~cov])


def _spread(xy: list[np.ndarray], k: int) -> list[tuple[int, int]]:
    if not xy:
        return []
    u = np.unique(np.concatenate(xy), axis=0)
    if not len(u):
        return []
    pick = np.linspace(0, len(u) - 1, k + 2)[1:-1].round().astype(int)    # spread, no ends
    return [(int(x), int(y)) for x, y in u[pick]]


def covered_pixels(cap: Any, event: int, k: int) -> tuple[list[tuple[int, int]], list[tuple[int, int]]]:
    """k covered pixels spread over the draw, and k pixels that are a helper lane of some quad."""
    probe = CoverageProbe()
    probe_draw(cap, event, probe, "benchmarks")
    return _spread(probe.xy, k), _spread(probe.helpers, k)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--size", default="800x600")
    ap.add_argument("--pixels", type=int, default=5)
    ap.add_argument("--lesson", action="append", default=None)
    ap.add_argument("--repeat", type=int, default=3, help="runs per pixel; the minimum counts")
    args = ap.parse_args()
    w, h = tut.parse_size(args.size)
    lessons = [les for les in tut.lessons() if les.has_scene and (not args.lesson or les.id in args.lesson)]
    rows, edge_rows = [], []
    for les in lessons:
        cap = capture(lambda les=les: les.render(width=w, height=h, time=1.0 if les.animated else 0.0))
        draws = [e.id for e in cap.events if e.call.startswith("draw")]
        if not draws:
            continue
        ev = draws[-1]
        replay(cap, until=ev - 1)                  # not timed: warms the compile cache
        pixels, edges = covered_pixels(cap, ev, args.pixels)
        if not pixels:
            print(f"{les.id:6s} event {ev}: the draw covers no pixel")
            continue
        _BEFORE.clear()                            # the first question replays the frame
        t = time.perf_counter()
        trace_pixel(cap, ev, *pixels[0])
        cold = (time.perf_counter() - t) * 1000
        times = [best_ms(lambda c=cap, e=ev, x=x, y=y: trace_pixel(c, e, x, y), args.repeat) for x, y in pixels]
        edge = statistics.median([best_ms(lambda c=cap, e=ev, x=x, y=y: trace_pixel(c, e, x, y), args.repeat)
                                  for x, y in edges]) if edges else 0.0
        tv = best_ms(lambda c=cap, e=ev: trace_vertex(c, e, 0), args.repeat)
        med = statistics.median(times)
        rows.append((med, les.id))
        edge_rows.append((edge, les.id))
        print(f"{les.id:6s} event {ev:4d}  {len(cap.events):4d} events  first trace (replays the frame) "
              f"{cold:7.1f} ms  then per pixel: median {med:6.1f} ms (pixels {min(times):.1f}-{max(times):.1f});  "
              f"edge {edge:6.1f} ms;  vertex trace {tv:6.1f} ms", flush=True)
    if rows:
        worst = max(rows)
        print(f"worst lesson: {worst[1]} ({worst[0]:.1f} ms per pixel trace at {args.size}, median over pixels "
              f"of the minimum of {args.repeat} runs); at edges: {max(edge_rows)[1]} ({max(edge_rows)[0]:.1f} ms)")


if __name__ == "__main__":
    main()
