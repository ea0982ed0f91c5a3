"""Vertex and geometry-shader traces of captured draws, mesh tables, texture reads in traced
steps (hlslpy.debug.vertex, hlslpy.runtime.footprint)."""

from __future__ import annotations

import json

import numpy as np
import pytest

import hlslpy
from hlslpy import tutorial as tut
from hlslpy.cli import main
from hlslpy.debug.capture import CaptureError, capture
from hlslpy.debug.pixel import trace_pixel
from hlslpy.debug.trace import trace_run
from hlslpy.debug.vertex import mesh_table, trace_primitive, trace_vertex
from hlslpy.pipeline.clip import Viewport
from hlslpy.pipeline.ia import InputElementDesc
from hlslpy.pipeline.resources import BufferDesc, SubresourceData, Texture2DDesc
from hlslpy.pipeline.states import Filter, RasterizerDesc, SamplerDesc
from hlslpy.runtime.resources import Sampler, TextureView
from hlslpy.runtime.sampling import TextureData
from hlslpy.runtime.tracer import Recorder


@pytest.fixture(scope="module")
def thick_lines():
    """Lesson 2.7: a closed line strip (indices 0, 1, 2, 0) through the thick-line GS."""
    les = tut.lesson("2.7")
    cap = capture(lambda: les.render(width=200, height=150))
    return cap, _last_draw(cap)


@pytest.fixture(scope="module")
def phong():
    """Lesson 3.3: the book's sphere, indexed triangles, the Appendix 2 VS."""
    les = tut.lesson("3.3")
    cap = capture(lambda: les.render(width=80, height=60))
    return cap, _last_draw(cap)


def _last_draw(cap):
    return [e.id for e in cap.events if e.call.startswith("draw")][-1]


def _bits(a):
    a = np.ascontiguousarray(np.asarray(a))
    return a.view(np.uint8) if a.dtype.kind == "f" else a


# ------------------------------------------------------------------------------- vertex traces

def test_vertex_trace_outputs_equal_the_draws_vs_outputs_bit_for_bit(phong):
    cap, ev = phong
    mt = mesh_table(cap, ev)
    assert mt.vs.rows > 100
    rows = [0, 1, 7, mt.vs.rows // 2, mt.vs.rows - 1]
    for r in rows:
        vtx = int(mt.vs.columns["vertex"][r])
        tr = trace_vertex(cap, ev, vtx)
        assert tr.steps and tr.steps[0].kind == "enter"
        for sem, v in tr.outputs.items():
            drawn = mt.vs.columns[f"out.{sem}"][r]
            assert np.array_equal(_bits(v[0]), _bits(drawn)), (vtx, sem)
        for sem, v in tr.inputs.items():          # the inputs the IA fetched for this vertex
            assert np.array_equal(_bits(v[0]), _bits(mt.vs.columns[f"in.{sem}"][r]))


def test_vertex_trace_steps_end_in_the_returned_output(thick_lines):
    cap, ev = thick_lines
    tr = trace_vertex(cap, ev, 2)
    ret = next(s for s in tr.steps if s.kind == "return")
    # the book's VS copies the position, colour and thickness of vertex 2 (0.6, -0.8), blue, 0.005
    assert np.array_equal(ret.value["m_position"][0], np.float32([0.6, -0.8, 0, 1]))
    assert np.array_equal(ret.value["m_color"][0], np.float32([0, 0, 1, 1]))
    assert ret.value["m_thick"][0] == np.float32(0.005)
    assert tr.to_json()["steps"][ret.index]["value"]["position"] == [[pytest.approx(0.6), pytest.approx(-0.8), 0, 1]]


VID_VS = """
Texture2D heights : register(t0);
SamplerState trilinear : register(s0);
struct VSIn { float2 pos : POSITION; uint vid : SV_VertexID; uint iid : SV_InstanceID; };
struct VSOut { float4 pos : SV_Position; float4 h : COLOR0; float4 t : COLOR1; uint2 ids : TEXCOORD0; };
VSOut main(VSIn i) {
    VSOut o;
    o.pos = float4(i.pos * 0.5 + float2(i.iid * 0.25, 0), 0, 1);
    o.h = heights.SampleLevel(trilinear, i.pos * 0.5 + 0.5, 1.5);
    o.t = heights.Load(int3(i.vid, 1, 0));
    o.ids = uint2(i.vid, i.iid);
    return o;
}
"""
VID_PS = "float4 main(float4 p : SV_Position) : SV_Target { return 1; }"


def _vid_frame():
    dev, ctx = hlslpy.create_device()
    rt = dev.create_texture2d(Texture2DDesc(32, 32, 1, 1, "R8G8B8A8_UNORM", bind_flags="RENDER_TARGET"))
    ctx.om_set_render_targets([dev.create_render_target_view(rt)], None)
    ctx.rs_set_viewports([Viewport(0, 0, 32, 32, 0.0, 1.0)])
    vs = dev.create_vertex_shader(hlslpy.compile(VID_VS, profile="vs_5_0"))
    ctx.vs_set_shader(vs)
    ctx.ps_set_shader(dev.create_pixel_shader(hlslpy.compile(VID_PS, profile="ps_5_0")))
    layout = dev.create_input_layout([InputElementDesc("POSITION", 0, "R32G32_FLOAT", 0, 0,
                                                       "D3D11_INPUT_PER_VERTEX_DATA", 0)], vs)
    pts = np.array([[-0.9, 0.9], [0.9, -0.9], [-0.9, -0.9], [0.3, 0.1], [0.5, 0.7], [0.2, -0.4]], np.float32)
    vb = dev.create_buffer(BufferDesc(pts.nbytes, "DEFAULT", "VERTEX_BUFFER"), SubresourceData(pts))
    img = (np.arange(16 * 16 * 4, dtype=np.uint32).reshape(16, 16, 4) * 37 % 251).astype(np.uint8)
    srv = dev.create_shader_resource_view(hlslpy.Texture.from_image(img))     # 16x16, 5 mips
    ctx.vs_set_shader_resources(0, 1, [srv])
    ctx.vs_set_samplers(0, 1, [dev.create_sampler_state(SamplerDesc(filter=Filter.MIN_MAG_MIP_LINEAR))])
    ctx.ia_set_input_layout(layout)
    ctx.ia_set_vertex_buffers(0, 1, [vb], [8], [0])
    ctx.ia_set_primitive_topology("TRIANGLELIST")
    ctx.rs_set_state(dev.create_rasterizer_state(RasterizerDesc(cull_mode="none")))
    ctx.draw_instanced(6, 2, 0, 0)


def test_vertex_trace_sees_sv_vertexid_sv_instanceid_and_its_texture_reads():
    cap = capture(_vid_frame)
    ev = _last_draw(cap)
    tr = trace_vertex(cap, ev, 4, instance=1)
    # 8.16/8.18: SV_VertexID counts the draw's vertices, SV_InstanceID its instances
    assert tr.inputs["SV_VertexID"][0] == 4 and tr.inputs["SV_InstanceID"][0] == 1
    assert list(tr.outputs["TEXCOORD0"][0]) == [4, 1]
    mt = mesh_table(cap, ev)
    r = int(np.flatnonzero((mt.vs.columns["vertex"] == 4) & (mt.vs.columns["instance"] == 1))[0])
    for sem, v in tr.outputs.items():
        assert np.array_equal(_bits(v[0]), _bits(mt.vs.columns[f"out.{sem}"][r])), sem
    reads = [f for s in tr.steps for f in s.fetches]
    assert [f.method for f in reads] == ["SampleLevel", "Load"]
    level, load = reads[0].lanes[0], reads[1].lanes[0]
    assert reads[0].texture == "heights"
    # 7.18.10: LOD 1.5 with a linear mip filter blends mips 2 and 1, half each, 4 texels from each
    assert level.lod == pytest.approx(1.5) and level.clamped_lod == pytest.approx(1.5)
    assert sorted(level.mips) == [(1, 0.5), (2, 0.5)]
    assert len(level.texels) == 8 and {t.mip for t in level.texels} == {1, 2}
    assert sum(t.weight for t in level.texels) == pytest.approx(1.0)
    assert level.result == pytest.approx(list(tr.outputs["COLOR0"][0]))
    # 22.4.6: Load(int3(vid, 1, mip 0)) is texel (4, 1) of mip 0
    assert [(t.mip, t.x, t.y) for t in load.texels] == [(0, 4, 1)] and not load.out_of_bounds


def test_footprint_weights_reproduce_the_filtered_result():
    rng = np.random.default_rng(7)
    data = TextureData.from_array(rng.random((32, 32, 4), dtype=np.float32), mips=6)
    view = TextureView(data, name="t")
    ps = hlslpy.compile("""
        Texture2D t; SamplerState s;
        float4 main(float2 uv : TEXCOORD0) : SV_Target { return t.Sample(s, uv); }""", profile="ps_5_0")
    uv = np.array([[0.1, 0.2], [0.16, 0.2], [0.1, 0.27], [0.16, 0.27]], np.float32)
    sampler = Sampler(SamplerDesc(filter=Filter.MIN_MAG_MIP_LINEAR))
    tr = trace_run(ps, {"uv": uv}, quads=True, resources={"t": view, "s": sampler})
    fe = next(f for s in tr.steps for f in s.fetches)
    for lane in range(4):
        lf = fe.lanes[lane]
        texels = np.stack([data.level(t.slice, t.mip)[t.y, t.x] for t in lf.texels])
        w = np.array([t.weight for t in lf.texels], np.float64)
        assert np.allclose((texels * w[:, None]).sum(0), tr.outputs["SV_Target"][lane], atol=1e-6)
        # 7.18.11: log2 of the longer derivative in texels: ddy = 0.07 uv x 32 texels
        assert lf.lod == pytest.approx(np.log2(0.07 * 32), abs=1e-3)


def test_sample_cmp_footprint_in_a_pixel_trace():
    data = TextureData.from_array(np.linspace(0, 1, 64, dtype=np.float32).reshape(8, 8, 1), kind="unorm")
    ps = hlslpy.compile("""
        Texture2D<float> shadow; SamplerComparisonState pcf;
        float4 main(float2 uv : TEXCOORD0, float z : DEPTH0) : SV_Target {
            return shadow.SampleCmp(pcf, uv, z); }""", profile="ps_5_0")
    uv = np.array([[0.5, 0.5], [0.55, 0.5], [0.5, 0.55], [0.55, 0.55]], np.float32)
    desc = SamplerDesc(filter=Filter.COMPARISON_MIN_MAG_LINEAR_MIP_POINT, comparison_func="LESS")
    tr = trace_run(ps, {"uv": uv, "z": np.full(4, 0.5, np.float32)}, quads=True,
                   resources={"shadow": TextureView(data), "pcf": Sampler(desc)})
    fe = next(f for s in tr.steps for f in s.fetches)
    assert fe.method == "SampleCmp" and fe.texture == "shadow"
    lf = fe.lanes[0]
    assert len(lf.texels) == 4 and isinstance(lf.result, float)
    assert lf.result == pytest.approx(float(tr.outputs["SV_Target"][0][0]))


def test_pixel_trace_of_the_textured_lesson_shows_the_sample():
    les = tut.lesson("2.9b")
    cap = capture(lambda: les.render(width=80, height=60))
    pt = trace_pixel(cap, _last_draw(cap), 40, 30)
    f = next(fr for fr in pt.fragments if fr.trace is not None)
    reads = [(s, fe) for s in f.trace.steps for fe in s.fetches]
    assert reads, "the lesson's pixel shader samples its texture"
    step, fe = reads[0]
    assert fe.method == "Sample" and fe.dimension == "2d"
    lf = fe.lanes[f.lane]
    assert lf.texels and sum(t.weight for t in lf.texels) == pytest.approx(1.0)
    js = f.trace.to_json()["steps"][step.index]["fetches"][0]
    assert js["method"] == "Sample" and js["lanes"][f.lane]["texels"]


def test_fast_path_has_no_tracing_calls():
    sh = hlslpy.compile(VID_VS, profile="vs_5_0")
    assert "tracer" not in sh.module.source
    assert "c.tracer.fetch" in sh.traced_module.source


def test_recorder_event_values_use_the_codegen_rank():
    """A uniform float4 returned on 4 lanes is one value per lane, not 4 lanes of a scalar."""
    sh = hlslpy.compile("float4 main(float x : X) : SV_Target { return float4(1, 2, 3, 4); }", profile="ps_5_0")
    rec = Recorder()
    sh.run({"x": np.zeros(4, np.float32)}, tracer=rec)
    ret = next(e for e in rec.events if e.kind == "return")
    assert ret.value.shape == (4, 4) and (ret.value == [1, 2, 3, 4]).all()


# ------------------------------------------------------------------------------- geometry shader

def test_thick_line_gs_appends_and_restarts_as_its_listing_does(thick_lines):
    """Listing 2.7 (ch2_07_gs_thick_line.hlsl, lines 25-42) appends 3 vertices, restarts the
    strip, appends 3 more and restarts again: six Appends and two RestartStrips per input line,
    two triangles per segment of the strip."""
    cap, ev = thick_lines
    mt = mesh_table(cap, ev)
    assert mt.gs is not None and mt.gs.rows == 18              # 3 lines x 6 vertices
    for prim in range(3):
        tr = trace_primitive(cap, ev, prim)
        kinds = [s.kind for s in tr.steps if s.kind in ("append", "restart")]
        assert kinds == ["append"] * 3 + ["restart"] + ["append"] * 3 + ["restart"]
        assert [s.line for s in tr.steps if s.kind == "append"] == [25, 28, 31, 35, 38, 41]
        assert [s.line for s in tr.steps if s.kind == "restart"] == [32, 42]
        mine = mt.gs.columns["primitive"] == prim
        drawn = mt.gs.columns["out.SV_POSITION"][mine]
        emitted = np.stack([s.value["m_position"][0] for s in tr.steps if s.kind == "append"])
        assert np.array_equal(_bits(emitted), _bits(drawn))
        assert np.array_equal(_bits(tr.outputs["position"]), _bits(drawn))
        assert np.array_equal(_bits(tr.outputs["color"]), _bits(mt.gs.columns["out.COLOR0"][mine]))


def test_mesh_table_positions_go_through_the_viewport(thick_lines):
    cap, ev = thick_lines
    mt = mesh_table(cap, ev)
    assert mt.topology == "LINESTRIP" and mt.vs.rows == 4
    assert list(mt.vs.columns["index"]) == [0, 1, 2, 0]
    assert mt.vs.screen is None                     # with a GS the VS positions are not rasterized
    clip, screen = mt.gs.clip, mt.gs.screen
    # 15.6 viewport (0, 0, 200, 150): x = (x/w + 1) * 100, y = (1 - y/w) * 75
    assert np.allclose(screen[:, 0], (clip[:, 0] / clip[:, 3] + 1) * 100, atol=1e-4)
    assert np.allclose(screen[:, 1], (1 - clip[:, 1] / clip[:, 3]) * 75, atol=1e-4)
    data = json.loads(json.dumps(mt.to_json()))
    assert data["gs"]["rows"] == 18 and len(data["gs"]["screen"]) == 18


# ------------------------------------------------------------------------------- errors

def test_errors_name_the_problem(thick_lines, phong):
    cap, ev = thick_lines
    with pytest.raises(CaptureError, match=r"vertex 4 is out of range: the draw has 4 vertices \(0\.\.3\)"):
        trace_vertex(cap, ev, 4)
    with pytest.raises(CaptureError, match=r"instance 2 is out of range"):
        trace_vertex(cap, ev, 0, instance=2)
    with pytest.raises(CaptureError, match=r"primitive 3 of instance 0 is out of range.*3 primitive\(s\)"):
        trace_primitive(cap, ev, 3)
    with pytest.raises(CaptureError, match=r"event 0 is ID3D11Device::\w+, not a draw; vertex traces need a Draw\* event"):
        trace_vertex(cap, 0, 0)
    with pytest.raises(CaptureError, match=r"event 99999 does not exist"):
        mesh_table(cap, 99999)
    pcap, pev = phong
    with pytest.raises(CaptureError, match=r"has no geometry shader bound .*--vertex N"):
        trace_primitive(pcap, pev, 0)


# ------------------------------------------------------------------------------- command line

def test_cli_trace_primitive_and_vertex(capsys):
    assert main(["trace", "2.7", "--primitive", "1", "--size", "200x150"]) == 0
    out = capsys.readouterr().out
    assert out.count("[append]") == 6 and out.count("[restart]") == 2
    assert "emitted 6 vertices" in out
    assert main(["trace", "2.7", "--vertex", "1", "--size", "200x150", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["vertex"] == 1 and data["trace"]["outputs"]["SV_POSITION"] == [[pytest.approx(-0.6), pytest.approx(-0.8), 0, 1]]


def test_cli_trace_errors(capsys):
    assert main(["trace", "2.6", "--primitive", "0", "--size", "64x48"]) == 1
    assert "has no geometry shader bound" in capsys.readouterr().err
    assert main(["trace", "2.6", "--vertex", "3", "--size", "64x48"]) == 1
    assert "vertex 3 is out of range: the draw has 3 vertices" in capsys.readouterr().err
    assert main(["trace", "2.6", "--vertex", "0", "--event", "2", "--size", "64x48"]) == 1
    assert "not a draw" in capsys.readouterr().err
    assert main(["trace", "2.6", "--pixel", "3,3", "--instance", "1", "--size", "64x48"]) == 2
    assert "--instance goes with --vertex or --primitive" in capsys.readouterr().err


def test_cli_mesh_table(capsys):
    assert main(["mesh", "2.7", "--size", "200x150", "--stage", "gs", "--limit", "3"]) == 0
    out = capsys.readouterr().out
    assert "GS outputs (18 vertices, LINESTRIP)" in out and "(15 more rows" in out
    assert main(["mesh", "2.7", "--size", "200x150", "--json", "--limit", "2"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert len(data["vs"]["columns"]["in.POSITION"]) == 2 and data["gs"]["rows"] == 18
    assert main(["mesh", "2.6", "--size", "64x48", "--stage", "gs"]) == 1
    assert "no geometry shader" in capsys.readouterr().err


# ------------------------------------------------------------------------------- probe runs

@pytest.mark.parametrize("lesson,pixel,draw", [("3.3", (40, 30), -1), ("2.9", (40, 30), -1), ("2.10", (41, 31), -1),
                                              ("4.1", (43, 36), 0), ("4.4", (31, 48), -1)])
def test_pixel_probe_under_the_quad_scissor_sees_what_the_whole_draw_sees(lesson, pixel, draw):
    """The probe run is scissored to the pixel's quad (§15.7): the quads at the pixel keep
    their primitives, coverage and interpolated inputs bit for bit.  ``draw`` indexes the
    lesson's draws (4.1: the first G-buffer draw, with its three render targets)."""
    from hlslpy.debug.capture import probe_draw
    from hlslpy.debug.pixel import PixelProbe

    les = tut.lesson(lesson)
    cap = capture(lambda: les.render(width=80, height=60, time=1.0 if les.animated else 0.0))
    ev = [e.id for e in cap.events if e.call.startswith("draw")][draw]
    whole, quad = PixelProbe(*pixel), PixelProbe(*pixel)
    probe_draw(cap, ev, whole, "test")
    x, y = pixel
    probe_draw(cap, ev, quad, "test", scissor=(x & ~1, y & ~1, (x & ~1) + 2, (y & ~1) + 2))
    assert whole.fragments, f"lesson {lesson}: pick a pixel the draw covers"
    assert [(f.primitive, f.lane, f.covered) for f in whole.fragments] == \
        [(f.primitive, f.lane, f.covered) for f in quad.fragments]
    for a, b in zip(whole.fragments, quad.fragments, strict=True):
        assert a.inputs.keys() == b.inputs.keys()
        for k in a.inputs:
            assert np.array_equal(_bits(a.inputs[k]), _bits(b.inputs[k])), k


def test_the_kept_replay_is_restored_after_every_probe_run():
    from hlslpy.debug.capture import replay
    from hlslpy.pipeline.resources import Texture2D

    les = tut.lesson("3.3")
    cap = capture(lambda: les.render(width=80, height=60))
    ev = _last_draw(cap)
    first = trace_pixel(cap, ev, 40, 30).traces[-1].outputs
    trace_pixel(cap, ev, 20, 25)
    trace_vertex(cap, ev, 5)
    again = trace_pixel(cap, ev, 40, 30).traces[-1].outputs
    for k in first:
        assert np.array_equal(_bits(first[k]), _bits(again[k]))
    from hlslpy.debug import capture as capmod
    kept = capmod._BEFORE["replay"]
    fresh = replay(cap, until=ev - 1)
    for oid, obj in fresh.objects.items():
        if isinstance(obj, Texture2D):
            assert np.array_equal(np.asarray(kept.objects[oid].raw), np.asarray(obj.raw)), oid


def test_cube_shadow_gs_appends_inside_its_loops():
    """Appendix 7's GS (lesson 4.4) loops over the 6 cube faces and the 3 vertices: 18 Appends
    and 6 RestartStrips per triangle, each vertex tagged with its face (SV_RenderTargetArrayIndex)."""
    les = tut.lesson("4.4")
    cap = capture(lambda: les.render(width=64, height=48))
    ev = next(e.id for e in cap.events if e.call.startswith("draw"))       # the shadow-cube pass
    tr = trace_primitive(cap, ev, 5)
    appends = [s for s in tr.steps if s.kind == "append"]
    assert len(appends) == 18 and sum(s.kind == "restart" for s in tr.steps) == 6
    assert [int(s.value["m_RTIndex"][0]) for s in appends] == [f for f in range(6) for _ in range(3)]
    mt = mesh_table(cap, ev)
    mine = mt.gs.columns["primitive"] == 5
    assert np.array_equal(_bits(tr.outputs["position"]), _bits(mt.gs.columns["out.SV_POSITION"][mine]))
    assert list(mt.gs.columns["out.SV_RenderTargetArrayIndex"][mine]) == [f for f in range(6) for _ in range(3)]


def test_load_footprints_name_the_texel_or_out_of_bounds():
    """22.4.6 ld: one texel at (x, y, mip); outside the resource: no texel, 0; ld2dms: z is the
    sample index."""
    d2 = TextureData.from_array(np.random.default_rng(1).random((8, 8, 4), dtype=np.float32), mips=3)
    ps = hlslpy.compile("""Texture2D t;
        float4 main(float4 p : SV_Position) : SV_Target {
            return t.Load(int3(3, 2, 1)) + t[uint2(1, 1)] + t.Load(int3(99, 0, 0)); }""", profile="ps_5_0")
    tr = trace_run(ps, {"p": np.zeros((4, 4), np.float32)}, quads=True, resources={"t": TextureView(d2)})
    reads = [f.lanes[0] for s in tr.steps for f in s.fetches]
    assert [(t.mip, t.x, t.y) for r in reads for t in r.texels] == [(1, 3, 2), (0, 1, 1)]
    assert [r.out_of_bounds for r in reads] == [False, False, True] and reads[2].result == [0, 0, 0, 0]
    assert reads[0].result == pytest.approx(list(d2.level(0, 1)[2, 3]))
    ms = TextureData("2dms", [[np.arange(4 * 8 * 8 * 4, dtype=np.float32).reshape(4, 8, 8, 4)]])
    ps = hlslpy.compile("""Texture2DMS<float4, 4> t;
        float4 main(float4 p : SV_Position) : SV_Target { return t.Load(int2(3, 2), 2); }""", profile="ps_5_0")
    tr = trace_run(ps, {"p": np.zeros((4, 4), np.float32)}, quads=True, resources={"t": TextureView(ms)})
    (t,) = [f.lanes[0] for s in tr.steps for f in s.fetches][0].texels
    assert (t.x, t.y, t.z) == (3, 2, 2)


def test_a_trace_holds_the_bound_constants_by_cbuffer_member_and_the_bound_resources():
    """2.10's vertex shader reads CBUFFER0 (time0, vpmatrix, wmatrix) as Example5's Map/Unmap
    wrote it (temp[0].x = time0 / 60 = the time in seconds; the world matrix a rotation);
    2.9b's pixel shader has its texture and sampler bound."""
    les = tut.lesson("2.10")
    cap = capture(lambda: les.render(width=64, height=48, time=1.0))
    tr = trace_vertex(cap, _last_draw(cap), 0)
    cb = tr.constants()["CBUFFER0"]
    assert set(cb) == {"time0", "vpmatrix", "wmatrix"}
    assert np.float32(cb["time0"][0]) == np.float32(1.0)
    w = np.asarray(cb["wmatrix"], np.float64)
    assert np.allclose(w[:3, :3] @ w[:3, :3].T, np.eye(3), atol=1e-5) and not np.allclose(w, np.eye(4))
    les = tut.lesson("2.9b")
    cap = capture(lambda: les.render(width=64, height=48))
    pt = trace_pixel(cap, _last_draw(cap), 32, 24)
    res = next(f.trace for f in pt.fragments if f.trace is not None).resources()
    assert set(res) == {"Texture", "SampleType"}
    assert all(v is not None and type(v).__name__ != "_Unbound" for v in res.values())
