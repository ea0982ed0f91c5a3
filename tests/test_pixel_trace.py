"""trace_pixel runs the pixel shader once per question: the probed draw merges the traced
quads' outputs, and every result (traces, fragment outcomes) is the one a whole-chunk run of
the draw's pixel shader gives."""

from __future__ import annotations

import json
from functools import cache

import numpy as np
import pytest

from hlslpy import tutorial as tut
from hlslpy.debug import pixel as P
from hlslpy.debug.capture import Capture, capture, probe_draw
from hlslpy.shader import Shader

W, H = 64, 48


@cache
def _lesson(lid: str) -> tuple[Capture, int]:
    les = tut.lesson(lid)
    cap = capture(lambda: les.render(width=W, height=H, time=1.0 if les.animated else 0.0))
    return cap, [e.id for e in cap.events if e.call.startswith("draw")][-1]


def _dump(pt: P.PixelTrace) -> str:
    out = []
    for f in pt.fragments:
        d: dict = {"prim": f.primitive, "lane": f.lane, "covered": f.covered,
                   "outcome": None if f.outcome is None else f.outcome.to_json()}
        if f.trace is not None:
            d["trace"] = f.trace.to_json()
            d["outputs"] = {k: np.asarray(v).tolist() for k, v in f.trace.outputs.items()}
        out.append(d)
    return json.dumps(out, sort_keys=True, default=lambda o: type(o).__name__)   # views: by type


class _Coverage:
    """A pixel probe that keeps the draw's covered pixels."""

    def __init__(self) -> None:
        self.xy: list[np.ndarray] = []

    def record(self, stage, fr, inputs, covered) -> None:
        xy = np.stack([np.asarray(fr.x).reshape(-1), np.asarray(fr.y).reshape(-1)], axis=1)
        self.xy.append(xy[np.asarray(covered).reshape(-1)])


def _middle_pixel(cap: Capture, draw: int) -> tuple[int, int]:
    probe = _Coverage()
    probe_draw(cap, draw, probe, "tests")
    xy = np.unique(np.concatenate(probe.xy), axis=0)
    return int(xy[len(xy) // 2][0]), int(xy[len(xy) // 2][1])


# 2.10 at (40, 30): a fragment failing the depth test and quads not covered at the pixel (run
# untraced); 2.9: discard; 3.4: blending; 4.3: SSAO; 4.4c: PCF comparison sampling; 4.6: FXAA;
# 4.5: a PS with UAVs (the draw runs it, pixel history orders its accesses)
@pytest.mark.parametrize(("lid", "x", "y"), [("2.10", 40, 30), ("2.9", -1, -1), ("3.4", -1, -1),
                                             ("4.3", -1, -1), ("4.4c", -1, -1), ("4.6", -1, -1),
                                             ("4.5", -1, -1)])
def test_traces_and_outcomes_equal_those_of_the_draws_own_pixel_shader_run(monkeypatch, lid, x, y):
    cap, draw = _lesson(lid)
    if x < 0:
        x, y = _middle_pixel(cap, draw)
    fast = _dump(P.trace_pixel(cap, draw, x, y))
    monkeypatch.delattr(P.PixelProbe, "shade")        # the draw runs the PS, then the quads traced
    assert _dump(P.trace_pixel(cap, draw, x, y)) == fast
    assert '"trace"' in fast                          # the pixel is covered: something compared


def test_the_pixel_shader_runs_only_traced_when_every_quad_is_covered_at_the_pixel(monkeypatch):
    cap, draw = _lesson("4.4c")
    x, y = _middle_pixel(cap, draw)                   # also replays the frame up to the draw
    runs: list[bool] = []
    real = Shader.run

    def run(self, *a, **kw):
        if self.stage == "ps":
            runs.append(kw.get("tracer") is not None)
        return real(self, *a, **kw)

    monkeypatch.setattr(Shader, "run", run)
    pt = P.trace_pixel(cap, draw, x, y)
    assert all(f.covered for f in pt.fragments)
    assert runs == [True] * len(pt.fragments) and pt.traces
