"""trace_pixel runs the pixel shader once per question: the probed draw merges the traced
quads' outputs, and every result (traces, fragment outcomes) is the one a whole-chunk run of
the draw's pixel shader gives."""

from __future__ import annotations

import json
from functools import cache

import numpy as np
import pytest

import hlslpy
from hlslpy import tutorial as tut
from hlslpy.debug import pixel as P
from hlslpy.debug.capture import Capture, capture, probe_draw
from hlslpy.debug.trace import trace_run
from hlslpy.pipeline.states import Filter, SamplerDesc
from hlslpy.runtime import footprint as FP
from hlslpy.runtime.resources import Sampler, TextureView
from hlslpy.runtime.sampling import TextureData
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


_READS = """Texture2D t; SamplerState s; SamplerState aniso;
float4 main(float2 uv : TEXCOORD0, float k : TEXCOORD1) : SV_Target {
    float4 acc = 0;
    [loop] for (int i = 0; i < 6; ++i)
        acc += t.Sample(s, uv * (1.0 + i * k)) + t.Sample(aniso, uv * float2(1.0, 8.0 + i));
    acc += t.SampleLevel(s, uv, k * 3.0) + t.SampleLevel(s, uv + 0.5, 0.25);
    acc += t.SampleGrad(s, uv, float2(k, 0), float2(0, 0.5)) + t.SampleBias(s, uv, -1.0 + k);
    acc += t.Load(int3(uv * 8.0, 1)) + t.Load(int3(9, 1, 0)) + t[uint2(uv * 16.0)];
    return acc;
}"""


def test_footprints_resolved_in_batches_equal_those_resolved_one_read_at_a_time(monkeypatch):
    """Every sampling step is per lane (D3D11.3 7.18): batching the reads of a trace by texture,
    sampler and method changes no coordinate, LOD, mip or texel weight."""
    data = TextureData.from_array(np.random.default_rng(3).random((32, 32, 4), dtype=np.float32), mips=6)
    res = {"t": TextureView(data, name="t"), "s": Sampler(SamplerDesc(filter=Filter.MIN_MAG_MIP_LINEAR)),
           "aniso": Sampler(SamplerDesc(filter=Filter.ANISOTROPIC, max_anisotropy=8))}
    ps = hlslpy.compile(_READS, profile="ps_5_0")
    uv = np.array([[0.1, 0.2], [0.13, 0.2], [0.1, 0.26], [0.13, 0.26]], np.float32)
    k = np.array([0.1, 0.2, 0.3, 0.4], np.float32)

    def reads() -> str:
        tr = trace_run(ps, {"uv": uv, "k": k}, quads=True, resources=res)
        fetches = [f.to_json() for s in tr.steps for f in s.fetches]
        assert len(fetches) == 6 * 2 + 7 and all(all(ln is not None for ln in f["lanes"]) for f in fetches)
        return json.dumps(fetches)

    batched = reads()
    real = FP.resolve
    monkeypatch.setattr(FP, "resolve", lambda rs: [real([r]) for r in rs])
    assert reads() == batched
    assert '"probes": 1' in batched and any(f'"probes": {p}' in batched for p in range(2, 9))


class _Quads:
    """A pixel probe that keeps each rasterized quad's pixels, coverage and primitive."""

    def __init__(self) -> None:
        self.quads: list[tuple[np.ndarray, np.ndarray, np.ndarray, int]] = []

    def record(self, stage, fr, inputs, covered) -> None:
        xs, ys = np.asarray(fr.x).reshape(-1, 4), np.asarray(fr.y).reshape(-1, 4)
        cov = np.asarray(covered).reshape(-1, 4)
        self.quads += [(xs[q], ys[q], cov[q], int(p)) for q, p in enumerate(np.asarray(fr.prim))]


def _lanes(tr, lanes: list[int]) -> list:
    """Every recorded value of the trace at the given lanes of its quad."""
    at = lambda v: [v[i] for i in lanes] if isinstance(v, list) else v           # noqa: E731
    return [(s["line"], at(s["active"]), [(w["name"], at(w["after"])) for w in s["writes"]])
            for s in tr.to_json()["steps"]] + [{k: np.asarray(v)[lanes].tolist() for k, v in tr.outputs.items()}]


# D3D11.3 16.13: a helper lane runs the shader for its quad's derivatives, its outputs discarded
@pytest.mark.parametrize("lid", ["2.6", "3.3"])
def test_a_pixel_that_is_only_a_helper_of_a_quad_gets_that_quads_trace_marked_not_covered(lid):
    cap, draw = _lesson(lid)
    probe = _Quads()
    probe_draw(cap, draw, probe, "tests")
    xs, ys, cov, prim = next(q for q in probe.quads if q[2].any() and not q[2].all())   # a triangle's edge
    lane = int(np.argmin(cov))
    helper = next(f for f in P.trace_pixel(cap, draw, int(xs[lane]), int(ys[lane])).fragments
                  if f.primitive == prim and not f.covered)
    assert helper.lane == lane and helper.outcome is None and helper.survived is None
    assert helper.trace is not None and helper.trace.lane == lane
    lanes = [int(i) for i in np.flatnonzero(cov)]
    other = lanes[0]
    covered = next(f for f in P.trace_pixel(cap, draw, int(xs[other]), int(ys[other])).fragments
                   if f.primitive == prim and f.covered)
    assert covered.lane == other and covered.outcome is not None and covered.trace is not None
    assert _lanes(helper.trace, lanes) == _lanes(covered.trace, lanes)
    assert len(helper.trace.steps) > 1


@pytest.mark.parametrize("lid", ["2.10", "3.3"])
def test_hidden_surface_removal_keeps_every_quad_at_the_pixel_helpers_included(monkeypatch, lid):
    """16.12.2: skipping invocations must change nothing observable, the debugger's included:
    at pixels that are helper lanes of some quad, the fragments, traces and outcomes equal those
    of the draw run without hidden-surface removal (it skipped quads whose covered lanes were
    all hidden, losing their helper lanes at the pixel)."""
    from hlslpy.pipeline import draw as D

    cap, draw = _lesson(lid)
    probe = _Quads()
    probe_draw(cap, draw, probe, "tests")
    pix = sorted({(int(xs[i]), int(ys[i])) for xs, ys, cov, _ in probe.quads if cov.any()
                  for i in np.flatnonzero(~cov)})[::25]
    on = [_dump(P.trace_pixel(cap, draw, x, y)) for x, y in pix]
    monkeypatch.setattr(D._Visibility, "create", staticmethod(lambda *a: None))
    assert [_dump(P.trace_pixel(cap, draw, x, y)) for x, y in pix] == on
    assert sum('"covered": false' in d and '"trace"' in d for d in on) > 5
