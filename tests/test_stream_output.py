"""Stream output (D3D11.3 §14): declarations, VS-only and GS stream output, whole-primitive
overflow, SOSetTargets offsets (-1 appends), DrawAuto, and the runtime's SO hazards."""

from __future__ import annotations

import numpy as np
import pytest

import hlslpy
from hlslpy.pipeline.context import PipelineWarning
from hlslpy.pipeline.errors import PipelineError
from hlslpy.pipeline.ia import InputElementDesc
from hlslpy.pipeline.resources import BufferDesc, ShaderResourceViewDesc, Texture2DDesc
from hlslpy.pipeline.stream_output import SO_NO_RASTERIZED_STREAM, SODeclarationEntry

VS = r"""
struct VOut { float4 pos : SV_Position; float2 uv : TEXCOORD1; uint id : VID; };
VOut main(float3 p : POSITION, uint id : SV_VertexID) {
    VOut o;
    o.pos = float4(p * 2, 1);
    o.uv = float2(id, -(float)id);
    o.id = id * 10;
    return o;
}
"""


def _vertices(n):
    return (np.arange(3 * n, dtype=np.float32).reshape(n, 3) / 8 - 0.5)


def _setup(n=5, topology="TRIANGLESTRIP"):
    dev, ctx = hlslpy.create_device()
    vs_sh = hlslpy.compile(VS, profile="vs_5_0")
    vs = dev.create_vertex_shader(vs_sh)
    verts = _vertices(n)
    vb = dev.create_buffer(BufferDesc(verts.nbytes, bind_flags="VERTEX_BUFFER"), verts)
    ctx.ia_set_input_layout(dev.create_input_layout([InputElementDesc("POSITION", 0, "R32G32B32_FLOAT")], vs))
    ctx.ia_set_vertex_buffers(0, [vb], [12], [0])
    ctx.ia_set_primitive_topology(topology)
    ctx.vs_set_shader(vs)
    return dev, ctx, vs_sh, verts


def _so_buffer(dev, nbytes, fill=0xAB, extra="") -> object:
    return dev.create_buffer(BufferDesc(nbytes, bind_flags="STREAM_OUTPUT" + extra),
                             np.full(nbytes, fill, np.uint8))


def test_vs_only_stream_output_writes_declared_components_in_primitive_order_gaps_untouched():
    dev, ctx, vs_sh, verts = _setup()
    decl = [SODeclarationEntry(0, "SV_Position", 0, 0, 4, 0),
            SODeclarationEntry(0, None, 0, 0, 1, 1),                 # a gap: one word skipped
            SODeclarationEntry(0, "TEXCOORD", 1, 1, 1, 1),           # uv.y
            SODeclarationEntry(0, "VID", 0, 0, 1, 1)]
    gs = dev.create_geometry_shader_with_stream_output(vs_sh, decl, [16, 16], SO_NO_RASTERIZED_STREAM)
    b0, b1 = _so_buffer(dev, 16 * 9 + 8), _so_buffer(dev, 16 * 9)
    ctx.gs_set_shader(gs)
    ctx.so_set_targets([b0, b1], [0, 0])
    ctx.draw(5, 0)
    # a 5-vertex strip is 3 triangles, unrolled with the list winding: (0 1 2) (1 3 2) (2 3 4)
    order = [0, 1, 2, 1, 3, 2, 2, 3, 4]
    pos = b0.to_numpy(np.float32)[:36].reshape(9, 4)
    assert pos.tolist() == [list(verts[i] * 2) + [1.0] for i in order]
    assert b0.to_numpy()[144:].tolist() == [0xAB] * 8                 # past the written vertices
    rec = b1.to_numpy(np.uint32).reshape(9, 4)
    assert rec[:, 0].tolist() == [0xABABABAB] * 9                    # the gap keeps its bytes
    assert rec[:, 1].view(np.float32).tolist() == [-float(i) for i in order]
    assert rec[:, 2].tolist() == [10 * i for i in order]
    assert rec[:, 3].tolist() == [0xABABABAB] * 9                    # stride 16 > 12 declared
    assert (ctx.last_draw.so_primitives_written, ctx.last_draw.so_primitives_needed) == (3, 3)
    assert b0.so_filled_size == 144 and b1.so_filled_size == 144


GS = r"""
struct V { float4 pos : SV_Position; uint id : VID; };
struct G { float4 pos : SV_Position; float4 col : COLOR; };
[maxvertexcount(4)]
void main(point V v[1], inout TriangleStream<G> s) {
    for (uint k = 0; k < 4; ++k) {
        G o;
        o.pos = float4(v[0].pos.xy + float2(k & 1, k >> 1) * 0.25, 0.5, 1);
        o.col = float4(v[0].id, k, 0, 1);
        s.Append(o);
    }
}
"""


def test_gs_stream_output_of_strips_with_the_rasterized_stream_still_drawn():
    dev, ctx, _, _ = _setup(n=3, topology="POINTLIST")
    gs = dev.create_geometry_shader_with_stream_output(
        hlslpy.compile(GS, profile="gs_5_0"),
        [(0, "COLOR", 0, 0, 2, 0)], None, 0)           # NumStrides 0: the packed size, 8 bytes
    ps = dev.create_pixel_shader(hlslpy.compile(
        "float4 main(float4 p : SV_Position, float4 c : COLOR) : SV_Target { return c; }", profile="ps_5_0"))
    out = _so_buffer(dev, 8 * 6 * 3)
    rt = dev.create_texture2d(Texture2DDesc(16, 16, format="R32G32B32A32_FLOAT", bind_flags="RENDER_TARGET"))
    ctx.om_set_render_targets([dev.create_render_target_view(rt)], None)
    ctx.rs_set_viewports([(0, 0, 16, 16, 0, 1)])
    ctx.rs_set_state(dev.create_rasterizer_state(hlslpy.pipeline.states.RasterizerDesc(cull_mode="NONE")))
    ctx.gs_set_shader(gs)
    ctx.ps_set_shader(ps)
    ctx.so_set_targets(1, [out], [0])
    ctx.draw(3, 0)
    rec = out.to_numpy(np.float32).reshape(-1, 2)
    # per input point (in input order), the 4-vertex strip as two triangles (0 1 2) (1 3 2)
    exp = [[10 * p, k] for p in range(3) for k in (0, 1, 2, 1, 3, 2)]
    assert rec.tolist() == exp
    assert rt.to_numpy()[..., 3].any()                              # stream 0 was rasterized


def test_overflow_stops_at_a_whole_primitive_and_minus_one_appends():
    dev, ctx, vs_sh, verts = _setup(n=6, topology="TRIANGLELIST")   # 2 triangles per draw
    gs = dev.create_geometry_shader_with_stream_output(
        vs_sh, [SODeclarationEntry(0, "VID", 0, 0, 1, 0)], [4], SO_NO_RASTERIZED_STREAM)
    big = _so_buffer(dev, 4 * 3 * 3 + 8)               # room for 3 triangles and two words more
    ctx.gs_set_shader(gs)
    ctx.so_set_targets([big], [0])
    ctx.draw(6, 0)
    ctx.so_set_targets([big], [-1])                    # append after the first draw's 6 vertices
    ctx.draw(6, 0)
    st = ctx.last_draw
    assert (st.so_primitives_written, st.so_primitives_needed) == (1, 2)
    got = big.to_numpy(np.uint32)
    assert got[:9].tolist() == [0, 10, 20, 30, 40, 50, 0, 10, 20]
    assert got[9:].tolist() == [0xABABABAB] * 2         # the second triangle did not fit: not begun
    assert big.so_filled_size == 36
    ctx.so_set_targets([big], [4])                     # an explicit offset starts there
    ctx.draw(3, 0)
    assert big.to_numpy(np.uint32)[:5].tolist() == [0, 0, 10, 20, 40]


def test_unbound_declared_slot_is_discarded_and_does_not_limit_the_others():
    dev, ctx, vs_sh, _ = _setup(n=3, topology="TRIANGLELIST")
    gs = dev.create_geometry_shader_with_stream_output(
        vs_sh, [(0, "VID", 0, 0, 1, 0), (0, "TEXCOORD", 1, 0, 2, 2)], None, SO_NO_RASTERIZED_STREAM)
    b = _so_buffer(dev, 12)
    ctx.gs_set_shader(gs)
    ctx.so_set_targets([b], [0])                       # slot 2 stays NULL
    ctx.draw(3, 0)
    assert b.to_numpy(np.uint32).tolist() == [0, 10, 20]


def test_draw_auto_draws_what_stream_output_wrote():
    dev, ctx, vs_sh, _ = _setup(n=4, topology="TRIANGLESTRIP")
    gs = dev.create_geometry_shader_with_stream_output(
        vs_sh, [(0, "SV_Position", 0, 0, 4, 0)], [16], SO_NO_RASTERIZED_STREAM)
    buf = _so_buffer(dev, 16 * 12, 0, " | VERTEX_BUFFER")
    ctx.gs_set_shader(gs)
    ctx.so_set_targets([buf], [0])
    ctx.draw(4, 0)                                      # 2 triangles -> 6 vertices streamed
    ctx.so_set_targets([None], [0])
    passthrough = hlslpy.compile("float4 main(float4 p : POSITION) : SV_Position { return p; }",
                                 profile="vs_5_0")
    ctx.ia_set_input_layout(dev.create_input_layout([InputElementDesc("POSITION", 0, "R32G32B32A32_FLOAT")],
                                                    passthrough))
    ctx.vs_set_shader(dev.create_vertex_shader(passthrough))
    ctx.gs_set_shader(None)
    ctx.ia_set_vertex_buffers(0, [buf], [16], [0])
    ctx.ia_set_primitive_topology("TRIANGLELIST")
    ctx.draw_auto()
    assert ctx.last_draw.primitives == 2 and ctx.last_draw.vertices_shaded == 6


def test_so_targets_and_vertex_buffers_hazards_force_the_input_to_null():
    dev, ctx, _, _ = _setup()
    buf = _so_buffer(dev, 64, 0, " | VERTEX_BUFFER")
    ctx.ia_set_vertex_buffers(1, [buf], [16], [0])
    with pytest.warns(PipelineWarning, match="IA vertex buffer slot 1.*DEVICE_SOSETTARGETS_HAZARD"):
        ctx.so_set_targets([buf], [0])
    assert ctx.state.vertex_buffers[1] is None
    with pytest.warns(PipelineWarning, match="DEVICE_IASETVERTEXBUFFERS_HAZARD"):
        ctx.ia_set_vertex_buffers(1, [buf], [16], [0])
    assert ctx.state.vertex_buffers[1] is None
    both = dev.create_buffer(BufferDesc(64, bind_flags="STREAM_OUTPUT | SHADER_RESOURCE"))
    srv = dev.create_shader_resource_view(both, ShaderResourceViewDesc("R32_FLOAT", "BUFFER", num_elements=16))
    ctx.vs_set_shader_resources(0, [srv])
    with pytest.warns(PipelineWarning, match="SO buffer is still bound on input .VS slot 0"):
        ctx.so_set_targets([both], [0])
    with pytest.warns(PipelineWarning, match="still bound on output! Forcing to NULL"):
        ctx.vs_set_shader_resources(0, [srv])
    assert ctx.state.stages["vs"].shader_resources[0] is None
    plain = dev.create_buffer(BufferDesc(64, bind_flags="VERTEX_BUFFER"))
    with pytest.raises(PipelineError, match="D3D11_BIND_STREAM_OUTPUT"):
        ctx.so_set_targets([plain], [0])
    with pytest.raises(PipelineError, match="DrawAuto needs a Buffer"):
        ctx.ia_set_vertex_buffers(0, [plain], [16], [0])
        ctx.draw_auto()


@pytest.mark.parametrize("entries, strides, message", [
    ([(0, "NORMAL", 0, 0, 3, 0)], None, "#186: CREATEGEOMETRYSHADERWITHSTREAMOUTPUT_MISSINGSEMANTIC"),
    ([(1, "VID", 0, 0, 1, 0)], None, "stream 1 has no VID"),
    ([(0, "TEXCOORD", 1, 0, 3, 0)], None, "MASKMISMATCH"),
    ([(0, "VID", 0, 0, 1, 4)], None, "#179: .*INVALIDOUTPUTSLOT"),
    ([(0, "VID", 0, 0, 5, 0)], None, "INVALIDCOMPONENTCOUNT"),
    ([(0, "SV_Position", 0, 2, 3, 0)], None, "INVALIDSTARTCOMPONENTANDCOMPONENTCOUNT"),
    ([(0, "SV_Position", 0, 0, 2, 0), (0, "SV_Position", 0, 1, 2, 1)], None, "component y .*REPEATEDOUTPUT"),
    ([(0, "VID", 0, 0, 1, 0), (0, None, 0, 0, 2, 1)], None, "gaps only.*CANTHAVEONLYGAPS"),
    ([(0, "VID", 0, 0, 1, 0), (1, "VID", 0, 0, 1, 0)], None, "ONLYONEELEMENTPERSLOT"),
    ([(0, "SV_Position", 0, 0, 4, 0)], [12], "at least the 16 bytes.*INVALIDOUTPUTSTREAMSTRIDE"),
    ([(0, "SV_Position", 0, 0, 4, 0)], [16, 16], "no entry uses OutputSlot 1.*STRIDEUNUSED"),
    ([], None, "INVALIDNUMENTRIES"),
])
def test_so_declaration_rules_are_the_debug_layers(entries, strides, message):
    dev, _ = hlslpy.create_device()
    with pytest.raises(PipelineError, match=message):
        dev.create_geometry_shader_with_stream_output(hlslpy.compile(VS, profile="vs_5_0"), entries, strides, 0)


def test_stream_output_calls_are_captured_and_replay_bit_identically(tmp_path):
    from hlslpy.debug.capture import Capture, replay

    def scene():
        dev, ctx, vs_sh, _ = _setup(n=6, topology="TRIANGLELIST")
        gs = dev.create_geometry_shader_with_stream_output(
            vs_sh, [SODeclarationEntry(0, "SV_Position", 0, 0, 2, 0)], [8], SO_NO_RASTERIZED_STREAM)
        b = _so_buffer(dev, 8 * 9)
        ctx.gs_set_shader(gs)
        ctx.so_set_targets([b], [0])
        ctx.draw(6, 0)
        ctx.so_set_targets([b], [-1])
        ctx.draw(3, 0)
        return b

    with Capture() as cap:
        live = scene()
    cap.save(tmp_path / "so.hlslcap")
    rep = replay(Capture.load(tmp_path / "so.hlslcap"))
    again = next(o for o in rep.objects.values() if getattr(o, "so_filled_size", 0))
    assert again.so_filled_size == live.so_filled_size == 72
    assert again.to_numpy().tobytes() == live.to_numpy().tobytes()
