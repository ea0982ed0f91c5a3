"""Buffer shader resource views (Buffer<T>, StructuredBuffer<S>, ByteAddressBuffer) and
RWByteAddressBuffer / nested structured UAV elements, through the device and context.

Rules: D3D11_BUFFER_SRV / D3D11_BUFFEREX_SRV (typed, structured, raw views), ld_raw /
store_raw (byte offsets, 32-bit words, per-component out-of-bounds 0), ld_structured (an
element index past the view reads 0), the structured-buffer layout (tight packing, matrices
column_major unless declared row_major)."""

from __future__ import annotations

import numpy as np
import pytest

import hlslpy
from hlslpy.pipeline.errors import PipelineError
from hlslpy.pipeline.resources import (
    BufferDesc,
    ShaderResourceViewDesc,
    UnorderedAccessViewDesc,
)
from hlslpy.runtime.structured import element_dtype


def _cs(src: str):
    dev, ctx = hlslpy.create_device()
    cs = dev.create_compute_shader(hlslpy.compile(src, profile="cs_5_0"))
    ctx.cs_set_shader(cs)
    return dev, ctx, cs


def _raw_uav(dev, words: int):
    buf = dev.create_buffer(BufferDesc(4 * words, bind_flags="UNORDERED_ACCESS",
                                       misc_flags="BUFFER_ALLOW_RAW_VIEWS"))
    uav = dev.create_unordered_access_view(
        buf, UnorderedAccessViewDesc("R32_TYPELESS", "BUFFER", num_elements=words, flags="RAW"))
    return buf, uav


def _element_type(cs, name):
    return next(r.type for r in cs.shader.program.resources if r.name == name).element


NESTED = r"""
struct Inner { float2 uv; uint id[2]; };
struct Elem { float4 a; Inner inner[2]; float3x3 m; row_major float2x3 r; };
StructuredBuffer<Elem> sb : register(t0);
RWStructuredBuffer<Elem> copy : register(u1);
RWByteAddressBuffer outb : register(u0);
[numthreads(8, 1, 1)]
void main(uint3 id : SV_DispatchThreadID) {
    Elem e = sb[id.x];
    uint n, stride;
    sb.GetDimensions(n, stride);
    outb.Store4(id.x * 48, asuint(e.a));
    outb.Store2(id.x * 48 + 16, asuint(e.inner[1].uv));
    outb.Store2(id.x * 48 + 24, uint2(e.inner[1].id[1], n * 1000 + stride));
    outb.Store3(id.x * 48 + 32, asuint(float3(e.m[0][1], e.m[1][0], e.r[1][2])));
    e.inner[0].id[0] += 1;
    copy[id.x] = e;
}
"""


# The same reads as members of sb[i] directly (buf[i].f gathers one member: same values).
NESTED_MEMBERS = NESTED.replace("asuint(e.a)", "asuint(sb[id.x].a)").replace(
    "asuint(e.inner[1].uv)", "asuint(sb[id.x].inner[1].uv)").replace(
    "e.inner[1].id[1]", "sb[id.x].inner[1].id[1]").replace(
    "e.m[0][1], e.m[1][0], e.r[1][2]", "sb[id.x].m[0][1], sb[id.x].m[1][0], sb[id.x].r[1][2]")


@pytest.mark.parametrize("src", [NESTED, NESTED_MEMBERS], ids=["whole_element", "members"])
def test_structured_buffer_srv_nested_structs_arrays_and_matrices_follow_the_structured_layout(src):
    assert src.count("sb[id.x]") == (1 if src is NESTED else 7)
    dev, ctx, cs = _cs(src)
    dt = element_dtype(_element_type(cs, "sb"))
    # tight packing: float4 16 + 2 x (float2 8 + uint[2] 8) + float3x3 36 + float2x3 24
    assert dt.itemsize == 16 + 32 + 36 + 24
    n = 6
    rec = np.zeros(n, dt)
    rec["a"] = np.arange(4 * n).reshape(n, 4)
    rec["inner"]["uv"] = np.arange(4 * n).reshape(n, 2, 2) + 100
    rec["inner"]["id"] = np.arange(4 * n).reshape(n, 2, 2) + 200
    m = np.arange(9 * n, dtype=np.float32).reshape(n, 3, 3)   # the matrices' values m[row][col]
    rec["m"] = np.swapaxes(m, 1, 2)                             # column_major: column after column
    r = np.arange(6 * n, dtype=np.float32).reshape(n, 2, 3) + 500
    rec["r"] = r                                                # row_major: row after row
    sbuf = dev.create_buffer(BufferDesc(dt.itemsize * n, bind_flags="SHADER_RESOURCE",
                                        misc_flags="BUFFER_STRUCTURED",
                                        structure_byte_stride=dt.itemsize), rec.tobytes())
    cbuf = dev.create_buffer(BufferDesc(dt.itemsize * 8, bind_flags="UNORDERED_ACCESS",
                                        misc_flags="BUFFER_STRUCTURED",
                                        structure_byte_stride=dt.itemsize))
    out, uav = _raw_uav(dev, 12 * 8)
    ctx.cs_set_shader_resources(0, [dev.create_shader_resource_view(sbuf)])
    ctx.cs_set_unordered_access_views(0, [uav, dev.create_unordered_access_view(cbuf)])
    ctx.dispatch(1)
    w = out.to_numpy(np.uint32).reshape(8, 12)
    f = w.view(np.float32)
    assert f[:n, :4].tolist() == rec["a"].tolist()
    assert f[:n, 4:6].tolist() == rec["inner"]["uv"][:, 1].tolist()
    assert w[:n, 6].tolist() == rec["inner"]["id"][:, 1, 1].tolist()
    assert w[:, 7].tolist() == [n * 1000 + dt.itemsize] * 8
    assert f[:n, 8].tolist() == m[:, 0, 1].tolist() and f[:n, 9].tolist() == m[:, 1, 0].tolist()
    assert f[:n, 10].tolist() == r[:, 1, 2].tolist()
    # ld_structured past the view's last element reads 0 in every member
    assert not w[n:, :7].any() and not f[n:, 8:].any()
    back = cbuf.to_numpy(np.uint8).view(dt)
    expect = rec.copy()
    expect["inner"]["id"][:, 0, 0] += 1
    assert back[:n].tobytes() == expect.tobytes()              # the same bytes, nested layout


def test_byte_address_buffer_load_store_at_byte_offsets_ld_raw_out_of_bounds_per_component():
    dev, ctx, cs = _cs(r"""
        ByteAddressBuffer rb : register(t3);
        RWByteAddressBuffer outb : register(u0);
        [numthreads(4, 1, 1)]
        void main(uint3 id : SV_DispatchThreadID) {
            uint size;
            rb.GetDimensions(size);
            uint4 v = rb.Load4(id.x * 8 + 4);      // the last thread reads past the end
            uint3 v3 = rb.Load3(2);                // low two bits ignored: word 0
            outb.Store4(id.x * 32, v);
            outb.Store4(id.x * 32 + 16, uint4(v3, size));
        }""")
    words = np.arange(10, dtype=np.uint32) + 40
    rbuf = dev.create_buffer(BufferDesc(40, bind_flags="SHADER_RESOURCE",
                                        misc_flags="BUFFER_ALLOW_RAW_VIEWS"), words)
    srv = dev.create_shader_resource_view(rbuf, ShaderResourceViewDesc(
        "R32_TYPELESS", "BUFFEREX", first_element=1, num_elements=8, flags="RAW"))
    out, uav = _raw_uav(dev, 32)
    ctx.cs_set_shader_resources(3, [srv])
    ctx.cs_set_unordered_access_views(0, [uav])
    ctx.dispatch(1)
    w = out.to_numpy(np.uint32).reshape(4, 8)
    view = words[1:9].tolist()
    for t in range(4):
        exp = [view[2 * t + 1 + k] if 2 * t + 1 + k < 8 else 0 for k in range(4)]
        assert w[t, :4].tolist() == exp
    assert w[:, 4:].tolist() == [view[:3] + [32]] * 4


def test_rw_byte_address_buffer_interlocked_in_thread_order_and_stores_past_the_end_dropped():
    dev, ctx, cs = _cs(r"""
        RWByteAddressBuffer b : register(u0);
        [numthreads(64, 1, 1)]
        void main(uint3 id : SV_DispatchThreadID) {
            uint prev;
            b.InterlockedAdd(0, id.x, prev);
            b.Store(16 + id.x * 4, prev);
            b.InterlockedMax(4, id.x * 7 % 50);
            uint old;
            b.InterlockedCompareExchange(8, id.x, id.x + 1, old);
            b.Store2(1000, uint2(1, 2));           // words 250, 251 past the 66-word view
        }""")
    out, uav = _raw_uav(dev, 80)
    view = dev.create_unordered_access_view(out, UnorderedAccessViewDesc(
        "R32_TYPELESS", "BUFFER", num_elements=66, flags="RAW"))
    ctx.cs_set_unordered_access_views(0, [view])
    ctx.dispatch(2)
    w = out.to_numpy(np.uint32)
    ids = range(128)                                # two groups of 64: SV_DispatchThreadID 0..127
    assert w[0] == sum(ids)
    assert w[1] == max(i * 7 % 50 for i in ids)
    assert w[2] == 128                              # 0->1->2 ... chained in thread order
    # each thread's original value is the running sum before it; words past 66 are dropped
    assert w[4:66].tolist() == [sum(range(k)) for k in range(62)]
    assert not w[66:].any()


def test_typed_buffer_srv_decodes_its_format_in_vs_gs_and_ps():
    dev, ctx = hlslpy.create_device()
    vs = dev.create_vertex_shader(hlslpy.compile(r"""
        Buffer<float4> pos : register(t0);
        float4 main(uint id : SV_VertexID) : SV_Position { return pos.Load(id); }""", profile="vs_5_0"))
    gs = dev.create_geometry_shader(hlslpy.compile(r"""
        Buffer<int2> shift : register(t1);
        struct V { float4 p : SV_Position; };
        [maxvertexcount(3)]
        void main(triangle V v[3], inout TriangleStream<V> s) {
            uint n; shift.GetDimensions(n);
            for (int i = 0; i < 3; ++i) { V o = v[i]; o.p.x += shift[0].x * 0.3 + (n - 2); s.Append(o); }
        }""", profile="gs_5_0"))
    ps = dev.create_pixel_shader(hlslpy.compile(r"""
        Buffer<float> colour : register(t2);
        float4 main() : SV_Target { return float4(colour[1], colour[2], colour[7], 1); }""",
                                                profile="ps_5_0"))
    tri = np.array([[-1, -1, 0, 1], [-1, 3, 0, 1], [3, -1, 0, 1]], np.float32)
    pb = dev.create_buffer(BufferDesc(tri.nbytes, bind_flags="SHADER_RESOURCE"), tri)
    sb = dev.create_buffer(BufferDesc(4, bind_flags="SHADER_RESOURCE"), np.array([-2, 0, 0, 0], np.int8))
    cb = dev.create_buffer(BufferDesc(6, bind_flags="SHADER_RESOURCE"),
                           np.array([0, 0x3C00, 0xB800, 0, 0, 0], np.uint16))   # float16 1, -0.5
    ctx.vs_set_shader_resources(0, [dev.create_shader_resource_view(
        pb, ShaderResourceViewDesc("R32G32B32A32_FLOAT", "BUFFER", num_elements=3))])
    ctx.gs_set_shader_resources(1, [dev.create_shader_resource_view(
        sb, ShaderResourceViewDesc("R8G8_SINT", "BUFFER", num_elements=2))])
    ctx.ps_set_shader_resources(2, [dev.create_shader_resource_view(
        cb, ShaderResourceViewDesc("R16_FLOAT", "BUFFER", num_elements=3))])
    rt = dev.create_texture2d(dict(width=8, height=8, format="R32G32B32A32_FLOAT", bind_flags="RENDER_TARGET"))
    ctx.om_set_render_targets([dev.create_render_target_view(rt)], None)
    ctx.rs_set_viewports([(0, 0, 8, 8, 0, 1)])
    ctx.ia_set_primitive_topology("TRIANGLELIST")
    for s, sh in (("vs", vs), ("gs", gs), ("ps", ps)):
        getattr(ctx, f"{s}_set_shader")(sh)
    ctx.draw(3, 0)
    img = rt.to_numpy()
    # the GS moved the triangle left by 0.6 (shift -2 * 0.3, n - 2 = 0): its long edge is
    # x + y = 1.4 in NDC; colour[7] is past the end of the view and reads 0
    c = (np.arange(8) + 0.5) / 4 - 1
    inside = (c[None, :] + -c[:, None]) < 1.4
    assert inside.sum() < 64 and inside.any()
    assert img[inside].tolist() == [[1.0, -0.5, 0.0, 1.0]] * int(inside.sum())
    assert not img[~inside].any()


def test_buffer_srv_creation_rules_raw_structured_typed():
    dev, _ = hlslpy.create_device()
    plain = dev.create_buffer(BufferDesc(64, bind_flags="SHADER_RESOURCE"))
    with pytest.raises(PipelineError, match="D3D11_RESOURCE_MISC_BUFFER_ALLOW_RAW_VIEWS"):
        dev.create_shader_resource_view(plain, ShaderResourceViewDesc(
            "R32_TYPELESS", "BUFFEREX", num_elements=16, flags="RAW"))
    with pytest.raises(PipelineError, match="needs ViewDimension D3D11_SRV_DIMENSION_BUFFEREX"):
        dev.create_shader_resource_view(plain, ShaderResourceViewDesc(
            "R32_TYPELESS", "BUFFER", num_elements=16, flags="RAW"))
    with pytest.raises(PipelineError, match="fully typed Format"):
        dev.create_shader_resource_view(plain, ShaderResourceViewDesc("R32_TYPELESS", "BUFFER", num_elements=16))
    with pytest.raises(PipelineError, match=r"element range \[10, 18\).*16 elements of 4 bytes"):
        dev.create_shader_resource_view(plain, ShaderResourceViewDesc("R32_FLOAT", "BUFFER", 0, -1, 0, -1, 10, 8))
    st = dev.create_buffer(BufferDesc(64, bind_flags="SHADER_RESOURCE", misc_flags="BUFFER_STRUCTURED",
                                      structure_byte_stride=16))
    with pytest.raises(PipelineError, match="structured Buffer must use Format UNKNOWN"):
        dev.create_shader_resource_view(st, ShaderResourceViewDesc("R32_FLOAT", "BUFFER", num_elements=4))
    v = dev.create_shader_resource_view(st)                        # NULL desc: the whole buffer
    assert (v.num_elements, v.element_stride, v.structured) == (4, 16, True)


def test_draw_time_mismatches_stride_raw_and_typed_name_the_slot():
    dev, ctx, cs = _cs(r"""
        StructuredBuffer<float3> s : register(t0);
        RWByteAddressBuffer o : register(u0);
        [numthreads(1, 1, 1)] void main() { o.Store3(0, asuint(s[0])); }""")
    _, uav = _raw_uav(dev, 4)
    ctx.cs_set_unordered_access_views(0, [uav])
    st = dev.create_buffer(BufferDesc(64, bind_flags="SHADER_RESOURCE", misc_flags="BUFFER_STRUCTURED",
                                      structure_byte_stride=16))
    ctx.cs_set_shader_resources(0, [dev.create_shader_resource_view(st)])
    with pytest.raises(PipelineError, match=r"slot t0 .*structure stride of 12 bytes.*StructureByteStride 16"
                                            r".*STRUCTURE_STRIDE_MISMATCH"):
        ctx.dispatch(1)
    typed = dev.create_buffer(BufferDesc(64, bind_flags="SHADER_RESOURCE"))
    ctx.cs_set_shader_resources(0, [dev.create_shader_resource_view(
        typed, ShaderResourceViewDesc("R32_FLOAT", "BUFFER", num_elements=16))])
    with pytest.raises(PipelineError, match="a structured BUFFER.*BUFFER_TYPE_MISMATCH"):
        ctx.dispatch(1)


def test_unbound_buffer_srvs_read_zero_when_not_strict():
    dev, ctx = hlslpy.create_device(strict=False)
    cs = dev.create_compute_shader(hlslpy.compile(r"""
        ByteAddressBuffer r : register(t0);
        StructuredBuffer<uint2> s : register(t1);
        Buffer<uint> b : register(t2);
        RWByteAddressBuffer o : register(u0);
        [numthreads(1, 1, 1)] void main() { o.Store4(0, uint4(r.Load(0), s[0], b[0]) + 1); }""",
                                                  profile="cs_5_0"))
    ctx.cs_set_shader(cs)
    out, uav = _raw_uav(dev, 4)
    ctx.cs_set_unordered_access_views(0, [uav])
    with pytest.warns(UserWarning, match="SHADERRESOURCEVIEW_NOT_SET"):
        ctx.dispatch(1)
    assert out.to_numpy(np.uint32).tolist() == [1, 1, 1, 1]


def test_append_structured_buffer_of_nested_structs_and_interlocked_on_a_member():
    dev, ctx, cs = _cs(r"""
        struct Hit { uint id; float3 p[2]; };
        struct Node { Hit hit; row_major float2x2 m; uint count; };
        AppendStructuredBuffer<Node> hits : register(u0);
        RWStructuredBuffer<Node> tally : register(u1);
        [numthreads(16, 1, 1)]
        void main(uint3 id : SV_DispatchThreadID) {
            if (id.x % 3 == 0) {
                Node n;
                n.hit.id = id.x;
                n.hit.p[0] = float3(id.x, 0, 1);
                n.hit.p[1] = float3(0, id.x, 2);
                n.m = float2x2(1, 2, 3, id.x);
                n.count = 0;
                hits.Append(n);
            }
            InterlockedAdd(tally[0].count, 1);
        }""")
    dt = element_dtype(_element_type(cs, "hits"))
    assert dt.itemsize == 4 + 24 + 16 + 4
    mk = dict(bind_flags="UNORDERED_ACCESS", misc_flags="BUFFER_STRUCTURED", structure_byte_stride=dt.itemsize)
    hb = dev.create_buffer(BufferDesc(dt.itemsize * 8, **mk))
    tb = dev.create_buffer(BufferDesc(dt.itemsize, **mk))
    hu = dev.create_unordered_access_view(hb, UnorderedAccessViewDesc(num_elements=8, flags="APPEND"))
    ctx.cs_set_unordered_access_views(0, [hu, dev.create_unordered_access_view(tb)], [0, 0])
    ctx.dispatch(1)
    got = hb.to_numpy().view(dt)[:hu.counter]
    ids = [i for i in range(16) if i % 3 == 0]
    assert hu.counter == len(ids) and got["hit"]["id"].tolist() == ids         # lane order
    assert got["hit"]["p"][:, 1, 1].tolist() == ids and got["hit"]["p"][:, 0, 2].tolist() == [1] * len(ids)
    assert got["m"].tolist() == [[[1, 2], [3, i]] for i in ids]                 # row_major: rows
    assert tb.to_numpy().view(dt)["count"].tolist() == [16]
