"""Scene files (hlslpy/scene.py): every key and its default, the packed bytes, the generated
textures' pixels, and the key path of every error."""

from __future__ import annotations

import json
import struct
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from PIL import Image

from hlslpy.pipeline.formats import Format
from hlslpy.pipeline.ia import PrimitiveTopology
from hlslpy.pipeline.states import (
    Blend,
    BlendDesc,
    BlendOp,
    ColorWriteEnable,
    ComparisonFunc,
    CullMode,
    DepthWriteMask,
    FillMode,
    Filter,
    RasterizerDesc,
    RenderTargetBlendDesc,
    TextureAddressMode,
)
from hlslpy.scene import CBUFFER_BYTES, SceneError, generate_pattern, load, loads, parse

VS = "float4 main(float3 p : POSITION) : SV_Position { return float4(p, 1); }"
PS = "float4 main() : SV_Target { return 1; }"
POS = [{"semantic": "POSITION", "format": "R32G32B32_FLOAT"}]


def scene(**kw: Any) -> dict[str, Any]:
    """A minimal valid scene (one draw of three SV_VertexID-only vertices) plus ``kw``; a
    None value removes the key."""
    d: dict[str, Any] = {"shaders": {"vs": {"source": VS}}, "vertex_count": 3}
    for k, v in kw.items():
        if v is None:
            d.pop(k, None)
        else:
            d[k] = v
    return d


def one(**kw: Any):
    return parse(scene(**kw)).draws[0]


def fails(data: Any, path: str, *words: str, base: Path | str = ".") -> SceneError:
    with pytest.raises(SceneError) as info:
        parse(data, base)
    err = info.value
    assert err.path == path, f"path {err.path!r} != {path!r} ({err.message})"
    for w in words:
        assert w in err.message, f"{w!r} not in {err.message!r}"
    assert str(err).startswith(f"{path or '(top level)'}: ")
    return err


# --------------------------------------------------------------------------------------------
# defaults


def test_scene_defaults() -> None:
    s = parse(scene())
    assert (s.width, s.height) == (256, 256)
    assert s.render_target.format is Format.R8G8B8A8_UNORM
    assert s.render_target.clear == (0.0, 0.0, 0.0, 0.0)
    assert s.depth_buffer is None and s.description == "" and len(s.draws) == 1


def test_draw_defaults() -> None:
    d = one()
    assert d.vs.entry == "main" and d.vs.profile == "vs_5_0" and d.vs.source == VS
    assert d.vs.path is None and d.ps is None and d.gs is None
    assert d.defines == () and d.nan_clamp is False and d.input_layout == ()
    assert d.vertex_buffer is None and d.index_buffer is None and not d.indexed
    assert d.topology is PrimitiveTopology.TRIANGLELIST
    assert (d.vertex_count, d.instance_count, d.start_vertex, d.start_instance) == (3, 1, 0, 0)
    assert (d.index_count, d.start_index, d.base_vertex) == (0, 0, 0)
    assert dict(d.cbuffers) == {} and dict(d.textures) == {} and dict(d.samplers) == {}
    r = d.rasterizer
    assert r == RasterizerDesc() and d.scissor is None
    assert r.cull_mode is CullMode.BACK and r.fill_mode is FillMode.SOLID
    assert not r.front_counter_clockwise and not r.scissor_enable
    assert r.depth_clip_enable and r.depth_bias == 0
    assert d.depth_stencil.depth_enable is False            # no depth buffer
    assert d.depth_stencil.depth_write_mask is DepthWriteMask.ALL
    assert d.depth_stencil.depth_func is ComparisonFunc.LESS and not d.depth_stencil.stencil_enable
    assert d.blend == BlendDesc() and d.blend_factor == (1, 1, 1, 1)
    assert not d.blend.render_target[0].blend_enable
    assert d.blend.render_target[0].render_target_write_mask is ColorWriteEnable.ALL
    vp = d.viewport
    assert (vp.top_left_x, vp.top_left_y, vp.width, vp.height, vp.min_depth, vp.max_depth) == \
        (0, 0, 256, 256, 0, 1)


def test_depth_buffer_forms_and_depth_default() -> None:
    assert parse(scene(depth_buffer=False)).depth_buffer is None
    s = parse(scene(depth_buffer=True))
    assert s.depth_buffer.format is Format.D32_FLOAT and s.depth_buffer.clear == 1.0
    assert s.draws[0].depth_stencil.depth_enable is True
    s = parse(scene(depth_buffer={"format": "D24_UNORM_S8_UINT", "clear": 0.0}))
    assert s.depth_buffer.format is Format.D24_UNORM_S8_UINT and s.depth_buffer.clear == 0.0
    assert parse(scene(depth_buffer={"format": "DXGI_FORMAT_D16_UNORM"})).depth_buffer.format \
        is Format.D16_UNORM
    d = parse(scene(depth_buffer=True, depth_stencil={"depth_enable": False})).draws[0]
    assert d.depth_stencil.depth_enable is False


def test_render_target_and_clear() -> None:
    s = parse(scene(render_target={"width": 40, "height": 30, "format": "R16G16B16A16_FLOAT"},
                    clear_color=[0.1, 0.2, 0.3, 1.0], description="x"))
    rt = s.render_target
    assert (rt.width, rt.height, rt.format, rt.clear) == (40, 30, Format.R16G16B16A16_FLOAT,
                                                          (0.1, 0.2, 0.3, 1.0))
    assert s.draws[0].viewport.width == 40 and s.description == "x"
    for name in ("R8G8B8A8_UNORM_SRGB", "B8G8R8A8_UNORM", "R32G32B32A32_FLOAT"):
        assert parse(scene(render_target={"format": name})).render_target.format.dxgi_name == name


def test_several_render_targets() -> None:
    s = parse(scene(render_target=[{"width": 8, "height": 8},
                                   {"width": 8, "height": 8, "format": "R32G32B32A32_FLOAT",
                                    "clear": [1, 0, 0, 1]}],
                    clear_color=[0, 0, 1, 1], blend=["opaque", "additive"]))
    assert [t.clear for t in s.render_targets] == [(0, 0, 1, 1), (1, 0, 0, 1)]
    b = s.draws[0].blend
    assert b.independent_blend_enable and b.render_target[1].dest_blend is Blend.ONE
    assert not b.render_target[0].blend_enable
    assert not parse(scene(render_target=[{}, {}], blend="alpha")).draws[0].blend \
        .independent_blend_enable


# --------------------------------------------------------------------------------------------
# shaders and defines


def test_shader_files_resolve_against_the_scene_file(tmp_path: Path) -> None:
    (tmp_path / "sh").mkdir()
    (tmp_path / "sh" / "a.hlsl").write_text(VS)
    (tmp_path / "scene.json").write_text(json.dumps(scene(shaders={
        "vs": {"file": "sh/a.hlsl", "entry": "main", "profile": "vs_4_0"},
        "ps": {"file": "sh/a.hlsl", "entry": "PSMain"},
        "gs": {"source": "x", "entry": "GS"}})))
    s = load(tmp_path / "scene.json")
    d = s.draws[0]
    assert d.vs.path == (tmp_path / "sh" / "a.hlsl").resolve() and d.vs.file == "sh/a.hlsl"
    assert d.vs.source == VS and d.vs.profile == "vs_4_0"
    assert d.ps.entry == "PSMain" and d.ps.profile == "ps_5_0" and d.ps.stage == "ps"
    assert d.gs.profile == "gs_5_0" and [sh.stage for sh in d.shaders] == ["vs", "gs", "ps"]
    assert s.base_dir == tmp_path.resolve() and s.file == tmp_path / "scene.json"


def test_defines_and_nan_clamp() -> None:
    d = one(defines={"A": 1, "B": "x y", "C": True, "D": False, "E": 0.5}, nan_clamp=True)
    assert d.defines == (("A", "1"), ("B", "x y"), ("C", "1"), ("D", "0"), ("E", "0.5"))
    assert d.nan_clamp is True


# --------------------------------------------------------------------------------------------
# input layout and vertex packing


def test_append_aligned_offsets_and_stride() -> None:
    layout = [{"semantic": "COLOR", "format": "R8G8_UNORM"},            # 0..1
              {"semantic": "POSITION", "format": "R32G32B32_FLOAT"},    # aligned to 4
              {"semantic": "TEXCOORD", "index": 3, "format": "R16G16_FLOAT", "name": "uv"},
              {"semantic": "BLEND", "format": "R8G8B8A8_UINT", "offset": 32}]
    vert = {"COLOR": [1, 0], "POSITION": [1, 2, 3], "uv": [0.5, 1], "BLEND": [1, 2, 3, 255]}
    d = one(input_layout=layout, vertices=[vert], vertex_count=None)
    assert [(e.semantic, e.index, e.offset, e.size, e.name) for e in d.input_layout] == [
        ("COLOR", 0, 0, 2, None), ("POSITION", 0, 4, 12, None), ("TEXCOORD", 3, 16, 4, "uv"),
        ("BLEND", 0, 32, 4, None)]
    vb = d.vertex_buffer
    assert vb.stride == 36 and vb.count == 1 and d.vertex_count == 1
    data = vb.data
    assert data[0:2] == bytes([255, 0]) and data[2:4] == bytes(2)
    assert struct.unpack("<3f", data[4:16]) == (1.0, 2.0, 3.0)
    assert struct.unpack("<2e", data[16:20]) == (0.5, 1.0)
    assert data[20:32] == bytes(12) and data[32:36] == bytes([1, 2, 3, 255])


def test_vertex_formats_pack_like_d3d() -> None:
    layout = [{"semantic": "A", "format": "R8G8B8A8_UNORM"},
              {"semantic": "B", "format": "R32_SINT"},
              {"semantic": "C", "format": "R16G16_SNORM"},
              {"semantic": "D", "format": "B8G8R8A8_UNORM"}]
    v = {"A": [0.5, 1, 0, 0.2], "B": -7, "C": [-1, 0.5], "D": [1, 0, 0, 1]}
    data = one(input_layout=layout, vertices=[v], vertex_count=None).vertex_buffer.data
    assert data[0:4] == bytes([128, 255, 0, 51])            # floor(v * 255 + 0.5)
    assert struct.unpack("<i", data[4:8]) == (-7,)
    assert struct.unpack("<2h", data[8:12]) == (-32767, 16384)
    assert data[12:16] == bytes([0, 0, 255, 255])             # blue byte first


def test_attribute_lookup_order() -> None:
    layout = [{"semantic": "COLOR", "index": 0, "format": "R32_FLOAT"},
              {"semantic": "COLOR", "index": 1, "format": "R32_FLOAT"},
              {"semantic": "TEXCOORD", "format": "R32_FLOAT", "name": "uv"}]
    d = one(input_layout=layout, vertices=[{"color": [1], "COLOR1": 2, "uv": 3}],
            vertex_count=None)
    assert struct.unpack("<3f", d.vertex_buffer.data) == (1.0, 2.0, 3.0)
    d = one(input_layout=layout, vertices=[{"COLOR0": 4, "color1": 5, "uv": 6}],
            vertex_count=None)
    assert struct.unpack("<3f", d.vertex_buffer.data) == (4.0, 5.0, 6.0)


def test_input_layout_without_vertices_and_no_layout() -> None:
    d = one(input_layout=POS)
    assert d.vertex_buffer is None and d.input_layout[0].format is Format.R32G32B32_FLOAT


# --------------------------------------------------------------------------------------------
# indices, topology, draw arguments


def test_index_format_rule() -> None:
    verts = [{"POSITION": [0, 0, 0]}] * 3
    d = one(input_layout=POS, vertices=verts, vertex_count=None, indices=[0, 1, 2, 65534])
    ib = d.index_buffer
    assert ib.format is Format.R16_UINT and ib.data == struct.pack("<4H", 0, 1, 2, 65534)
    assert d.indexed and d.index_count == 4 and d.vertex_count == 0 and ib.cut_value == 0xFFFF
    ib = one(indices=[0, 65535], vertex_count=None).index_buffer
    assert ib.format is Format.R32_UINT and ib.data == struct.pack("<2I", 0, 65535)
    ib = one(indices=[0, "cut", 1], vertex_count=None).index_buffer
    assert ib.format is Format.R16_UINT and ib.values == (0, 0xFFFF, 1)
    ib = one(indices=[0, "cut", 70000], vertex_count=None).index_buffer
    assert ib.format is Format.R32_UINT and ib.values == (0, 0xFFFFFFFF, 70000)
    ib = one(indices=[0, 65535], index_format="R16_UINT", vertex_count=None).index_buffer
    assert ib.format is Format.R16_UINT and ib.values == (0, 0xFFFF)
    ib = one(indices=[1], index_format="DXGI_FORMAT_R32_UINT", vertex_count=None).index_buffer
    assert ib.data == struct.pack("<I", 1)


def test_topologies() -> None:
    for text, topo in (("pointlist", "POINTLIST"), ("linelist", "LINELIST"),
                       ("linestrip", "LINESTRIP"), ("trianglestrip", "TRIANGLESTRIP"),
                       ("D3D11_PRIMITIVE_TOPOLOGY_TRIANGLELIST", "TRIANGLELIST"),
                       ("D3D11_PRIMITIVE_TOPOLOGY_LINELIST_ADJ", "LINELIST_ADJ")):
        assert one(topology=text).topology is PrimitiveTopology[topo]


def test_draw_arguments() -> None:
    d = one(vertex_count=6, instance_count=2, start_vertex=3, start_instance=1)
    assert (d.vertex_count, d.instance_count, d.start_vertex, d.start_instance) == (6, 2, 3, 1)
    d = one(vertex_count=None, indices=[0, 1, 2, 3], index_count=3, start_index=1,
            base_vertex=-2)
    assert (d.index_count, d.start_index, d.base_vertex) == (3, 1, -2)


# --------------------------------------------------------------------------------------------
# constant buffers


def regs(data: bytes, n: int, fmt: str = "<4f") -> list[tuple]:
    return [struct.unpack(fmt, data[16 * i:16 * i + 16]) for i in range(n)]


def test_cbuffer_registers() -> None:
    f32 = float(np.float32(0.6))
    d = one(cbuffers={"b0": [[0.6], [1, 2], {"float4": [1, 2, 3, 4]}, {"uint4": [1, 4294967295]},
                             {"int4": [-1, 2, 3]}],
                      "b13": [[5, 6, 7, 8]]})
    cb = d.cbuffers[0]
    assert cb.slot == 0 and cb.registers == 5 and len(cb.data) == CBUFFER_BYTES == 65536
    assert regs(cb.data, 3) == [(f32, 0, 0, 0), (1, 2, 0, 0), (1, 2, 3, 4)]
    assert struct.unpack("<4I", cb.data[48:64]) == (1, 4294967295, 0, 0)
    assert struct.unpack("<4i", cb.data[64:80]) == (-1, 2, 3, 0)
    assert cb.data[80:] == bytes(CBUFFER_BYTES - 80)
    assert list(d.cbuffers) == [0, 13] and regs(d.cbuffers[13].data, 1) == [(5, 6, 7, 8)]


def test_cbuffer_matrix_packing() -> None:
    m = [[1, 2, 3, 4], [5, 6, 7, 8], [9, 10, 11, 12], [13, 14, 15, 16]]
    col = one(cbuffers={"b0": [{"matrix": m}]}).cbuffers[0]
    assert col.registers == 4
    assert regs(col.data, 4) == [(1, 5, 9, 13), (2, 6, 10, 14), (3, 7, 11, 15), (4, 8, 12, 16)]
    assert regs(one(cbuffers={"b0": [{"matrix": m, "packing": "column_major"}]}).cbuffers[0]
                .data, 4) == regs(col.data, 4)
    row = one(cbuffers={"b0": [{"matrix": m, "packing": "row_major"}]}).cbuffers[0]
    assert regs(row.data, 4) == [tuple(map(float, r)) for r in m]
    # a float4x3 (4 rows, 3 columns): column_major uses 3 registers, row_major 4
    m43 = [[1, 2, 3], [4, 5, 6], [7, 8, 9], [10, 11, 12]]
    c43 = one(cbuffers={"b0": [{"matrix": m43}, [99]]}).cbuffers[0]
    assert c43.registers == 4
    assert regs(c43.data, 4) == [(1, 4, 7, 10), (2, 5, 8, 11), (3, 6, 9, 12), (99, 0, 0, 0)]
    r43 = one(cbuffers={"b0": [{"matrix": m43, "packing": "row_major"}]}).cbuffers[0]
    assert regs(r43.data, 4) == [(1, 2, 3, 0), (4, 5, 6, 0), (7, 8, 9, 0), (10, 11, 12, 0)]


def test_cbuffer_float_specials() -> None:
    cb = parse(json.loads('{"shaders": {"vs": {"source": "x"}}, "vertex_count": 1, '
                          '"cbuffers": {"b1": [[NaN, Infinity, -Infinity, -0.0]]}}')).draws[0]
    r = regs(cb.cbuffers[1].data, 1)[0]
    assert np.isnan(r[0]) and r[1] == np.inf and r[2] == -np.inf and np.signbit(r[3])


# --------------------------------------------------------------------------------------------
# textures


def tex(spec: dict[str, Any], base: Path | str = "."):
    return parse(scene(textures={"t0": spec}), base).draws[0].textures[0]


def test_checker_pattern_pixels() -> None:
    t = tex({"pattern": "checker", "size": [6, 4], "cell": 2,
             "colors": [[1, 0, 0, 1], [0, 0, 1]]})
    assert (t.width, t.height, t.mip_levels, t.format) == (6, 4, 1, Format.R8G8B8A8_UNORM)
    raw = np.frombuffer(t.levels[0].data, np.uint8).reshape(4, 6, 4)
    red, blue = [255, 0, 0, 255], [0, 0, 255, 255]
    assert raw[0, 0].tolist() == red and raw[1, 1].tolist() == red
    assert raw[0, 2].tolist() == blue and raw[2, 0].tolist() == blue
    assert raw[2, 2].tolist() == red and raw[3, 5].tolist() == blue
    d = tex({"pattern": "checker"})
    assert (d.width, d.height) == (64, 64)
    raw = np.frombuffer(d.levels[0].data, np.uint8).reshape(64, 64, 4)
    assert raw[7, 7].tolist() == [255] * 4 and raw[0, 8].tolist() == [0, 0, 0, 255]
    assert raw[8, 8].tolist() == [255] * 4


def test_gradient_and_solid_patterns() -> None:
    t = tex({"pattern": "gradient", "size": [4, 2]})
    raw = np.frombuffer(t.levels[0].data, np.uint8).reshape(2, 4, 4)
    want = [[[int(np.floor(v * 255 + 0.5)) for v in ((x + 0.5) / 4, (y + 0.5) / 2,
                                                      1 - (x + 0.5) / 4, 1)]
             for x in range(4)] for y in range(2)]
    assert raw.tolist() == want
    assert raw[0, 0].tolist() == [32, 64, 223, 255]
    f = tex({"pattern": "gradient", "size": [4, 2], "format": "R32G32B32A32_FLOAT"})
    np.testing.assert_array_equal(f.texels(), generate_pattern("gradient", 4, 2)
                                  .astype(np.float32))
    s = tex({"pattern": "solid", "size": [2, 3], "color": [0.25, 0.5, 0.75, 0.5]})
    assert np.frombuffer(s.levels[0].data, np.uint8).reshape(-1, 4).tolist() == \
        [[64, 128, 191, 128]] * 6
    assert tex({"pattern": "solid"}).texels()[0, 0].tolist() == [1, 1, 1, 1]


def test_srgb_texture_stores_encoded_values() -> None:
    t = tex({"pattern": "solid", "size": [1, 1], "color": [0.5, 0.5, 0.5, 0.5],
             "format": "R8G8B8A8_UNORM_SRGB"})
    assert list(t.levels[0].data) == [188, 188, 188, 128]


def test_mip_chain_box_filter() -> None:
    t = tex({"pattern": "checker", "size": [8, 4], "cell": 1, "mip_levels": 0})
    assert [(lv.width, lv.height) for lv in t.levels] == [(8, 4), (4, 2), (2, 1), (1, 1)]
    for k in range(1, 4):
        np.testing.assert_allclose(t.texels(k)[..., :3], 128 / 255)   # 0.5 -> code 128
    t = tex({"pattern": "checker", "size": [4, 4], "cell": 2, "mip_levels": 2})
    assert t.mip_levels == 2 and t.texels(1)[0, 0].tolist() == [1, 1, 1, 1]
    assert t.texels(1)[0, 1].tolist() == [0, 0, 0, 1]


def test_texture_files(tmp_path: Path) -> None:
    img = np.zeros((2, 3, 4), np.uint8)
    img[0, 0] = [10, 20, 30, 40]
    img[1, 2] = [255, 0, 0, 255]
    Image.fromarray(img, "RGBA").save(tmp_path / "a.png")
    Image.fromarray(img[..., :3], "RGB").save(tmp_path / "rgb.png")
    t = tex({"file": "a.png"}, tmp_path)
    assert (t.width, t.height) == (3, 2) and t.levels[0].data == img.tobytes()
    t = tex({"file": "rgb.png", "format": "R32G32B32A32_FLOAT"}, tmp_path)
    np.testing.assert_allclose(t.texels()[0, 0], [10 / 255, 20 / 255, 30 / 255, 1])
    np.save(tmp_path / "f.npy", np.array([[[0.25, 2.0]]], np.float32))
    t = tex({"file": "f.npy", "format": "R32G32B32A32_FLOAT"}, tmp_path)
    assert t.texels()[0, 0].tolist() == [0.25, 2.0, 0, 1]
    np.save(tmp_path / "g.npy", np.array([[7, 200]], np.uint8))
    t = tex({"file": "g.npy"}, tmp_path)
    assert list(t.levels[0].data) == [7, 0, 0, 255, 200, 0, 0, 255]
    assert t.source == "file g.npy"


# --------------------------------------------------------------------------------------------
# samplers


def samp(spec: dict[str, Any]):
    return one(samplers={"s3": spec}).samplers[3].desc


def test_sampler_defaults_are_d3d11s() -> None:
    s = samp({})
    assert s.filter is Filter.MIN_MAG_MIP_LINEAR and s.border_color == (1, 1, 1, 1)
    assert s.address_u is s.address_v is s.address_w is TextureAddressMode.CLAMP
    assert s.max_anisotropy == 1


def test_sampler_keys() -> None:
    assert samp({"filter": "point"}).filter is Filter.MIN_MAG_MIP_POINT
    assert samp({"filter": "linear", "mip_filter": "point"}).filter is \
        Filter.MIN_MAG_LINEAR_MIP_POINT
    assert samp({"min_filter": "point", "mag_filter": "linear", "mip_filter": "point"}).filter \
        is Filter.MIN_POINT_MAG_LINEAR_MIP_POINT
    assert samp({"filter": "MIN_MAG_POINT_MIP_LINEAR"}).filter is Filter.MIN_MAG_POINT_MIP_LINEAR
    a = samp({"filter": "anisotropic", "max_anisotropy": 8})
    assert a.filter is Filter.ANISOTROPIC and a.max_anisotropy == 8
    s = samp({"address": "wrap", "address_v": "mirror_once", "border_color": [1, 0, 0, 1]})
    assert (s.address_u, s.address_v, s.address_w) == (
        TextureAddressMode.WRAP, TextureAddressMode.MIRROR_ONCE, TextureAddressMode.WRAP)
    assert s.border_color == (1, 0, 0, 1)
    assert samp({"address_u": "border", "address_w": "mirror"}).address_w is \
        TextureAddressMode.MIRROR
    c = samp({"filter": "point", "comparison": "LESS_EQUAL"})
    assert c.filter is Filter.COMPARISON_MIN_MAG_MIP_POINT
    assert c.comparison_func is ComparisonFunc.LESS_EQUAL
    b = samp({"mip_lod_bias": -1, "min_lod": 1, "max_lod": 2})
    assert (b.mip_lod_bias, b.min_lod, b.max_lod) == (-1, 1, 2)


# --------------------------------------------------------------------------------------------
# fixed-function state


def test_rasterizer_keys() -> None:
    d = one(rasterizer={"cull": "none", "front_counter_clockwise": True, "fill": "wireframe",
                        "scissor": [4, 5, 10, 20], "depth_bias": 3, "depth_bias_clamp": 0.5,
                        "slope_scaled_depth_bias": 1.5, "depth_clip": False})
    r = d.rasterizer
    assert r.cull_mode is CullMode.NONE and r.front_counter_clockwise
    assert r.fill_mode is FillMode.WIREFRAME and r.scissor_enable and d.scissor == (4, 5, 14, 25)
    assert (r.depth_bias, r.depth_bias_clamp, r.slope_scaled_depth_bias) == (3, 0.5, 1.5)
    assert not r.depth_clip_enable
    assert one(rasterizer={"cull": "FRONT"}).rasterizer.cull_mode is CullMode.FRONT
    d = one(rasterizer={"cull": "D3D11_CULL_BACK", "scissor": None})
    assert d.scissor is None and not d.rasterizer.scissor_enable


def test_depth_stencil_keys() -> None:
    for name in ("NEVER", "LESS", "EQUAL", "LESS_EQUAL", "GREATER", "NOT_EQUAL",
                 "GREATER_EQUAL", "ALWAYS"):
        ds = parse(scene(depth_buffer=True, depth_stencil={"depth_func": name,
                                                           "depth_write": False})).draws[0]
        assert ds.depth_stencil.depth_func is ComparisonFunc[name]
        assert ds.depth_stencil.depth_enable
        assert ds.depth_stencil.depth_write_mask is DepthWriteMask.ZERO


def test_blend_presets_and_objects() -> None:
    a = one(blend="alpha").blend.render_target[0]
    assert (a.blend_enable, a.src_blend, a.dest_blend, a.blend_op) == (
        True, Blend.SRC_ALPHA, Blend.INV_SRC_ALPHA, BlendOp.ADD)
    assert (a.src_blend_alpha, a.dest_blend_alpha) == (Blend.ONE, Blend.INV_SRC_ALPHA)
    add = one(blend="additive").blend.render_target[0]
    assert (add.src_blend, add.dest_blend, add.src_blend_alpha, add.dest_blend_alpha) == \
        (Blend.ONE,) * 4
    assert one(blend="opaque").blend == BlendDesc()
    d = one(blend={"src": "BLEND_FACTOR", "dst": "D3D11_BLEND_INV_BLEND_FACTOR",
                   "op": "REV_SUBTRACT", "src_alpha": "ZERO", "dst_alpha": "SRC_ALPHA_SAT",
                   "op_alpha": "MAX", "write_mask": "RGB", "blend_factor": [0.5, 0.5, 0.5, 1]})
    t = d.blend.render_target[0]
    assert t.blend_enable and t.src_blend is Blend.BLEND_FACTOR
    assert t.dest_blend is Blend.INV_BLEND_FACTOR and t.blend_op is BlendOp.REV_SUBTRACT
    assert (t.src_blend_alpha, t.dest_blend_alpha, t.blend_op_alpha) == (
        Blend.ZERO, Blend.SRC_ALPHA_SAT, BlendOp.MAX)
    assert t.render_target_write_mask == 7 and d.blend_factor == (0.5, 0.5, 0.5, 1)
    assert one(blend={"write_mask": "ga"}).blend.render_target[0] == \
        RenderTargetBlendDesc(render_target_write_mask=ColorWriteEnable(10))
    assert one(blend={"write_mask": ""}).blend.render_target[0].render_target_write_mask == 0
    assert one(blend={"write_mask": 5}).blend.render_target[0].render_target_write_mask == 5
    assert not one(blend={"enable": False, "src": "ONE"}).blend.render_target[0].blend_enable
    pm = one(blend="premultiplied").blend.render_target[0]
    assert (pm.src_blend, pm.dest_blend) == (Blend.ONE, Blend.INV_SRC_ALPHA)


def test_viewport_keys() -> None:
    vp = one(viewport={"x": 1, "y": 2, "width": 3, "height": 4, "min_depth": 0.25,
                       "max_depth": 0.5}).viewport
    assert (vp.top_left_x, vp.top_left_y, vp.width, vp.height, vp.min_depth, vp.max_depth) == \
        (1, 2, 3, 4, 0.25, 0.5)
    vp = one(viewport={"x": 10}).viewport
    assert (vp.top_left_x, vp.width, vp.height) == (10, 256, 256)


# --------------------------------------------------------------------------------------------
# top-level defaults and draws


def test_top_level_keys_are_defaults_for_draws() -> None:
    s = parse({
        "shaders": {"vs": {"source": VS}, "ps": {"source": PS}},
        "topology": "linelist", "vertex_count": 2,
        "cbuffers": {"b0": [[1]], "b1": [[2]]},
        "defines": {"A": 1},
        "draws": [
            {},
            {"topology": "pointlist", "cbuffers": {"b1": [[3]], "b0": None},
             "shaders": {"ps": None, "gs": {"source": "g"}}, "defines": {"B": 2}},
        ]})
    d0, d1 = s.draws
    assert d0.topology is PrimitiveTopology.LINELIST and d0.ps is not None
    assert list(d0.cbuffers) == [0, 1] and d0.defines == (("A", "1"),)
    assert d1.topology is PrimitiveTopology.POINTLIST and d1.vertex_count == 2
    assert list(d1.cbuffers) == [1] and regs(d1.cbuffers[1].data, 1) == [(3, 0, 0, 0)]
    assert d1.ps is None and d1.gs is not None and d1.vs.source == VS
    assert d1.defines == (("A", "1"), ("B", "2"))


def test_empty_draw_list_only_clears() -> None:
    assert parse({"draws": [], "clear_color": [1, 1, 1, 1]}).draws == ()


def test_scene_files_of_the_differential_suite_load() -> None:
    folder = Path(__file__).parent / "differential" / "scenes"
    files = sorted(folder.glob("*.json"))
    assert len(files) >= 12
    for f in files:
        assert load(f).draws


# --------------------------------------------------------------------------------------------
# errors: the key path, what is wrong, the fix


def test_errors_top_level() -> None:
    fails([], "", "expected a JSON object")
    fails(scene(render_targett={}), "render_targett", "unknown key", "did you mean 'render_target'")
    fails(scene(draws={}), "draws", "expected a list")
    fails(scene(draws=[{"render_target": {}}]), "draws[0].render_target",
          "belongs to the whole scene", "top level")
    fails(scene(draws=[{"blend": "alpha"}, {"blend": {"src": "SRC_ALHPA"}}]),
          "draws[1].blend.src", "did you mean 'SRC_ALPHA'")
    fails(scene(draws=[5]), "draws[0]", "expected a draw object")
    fails(scene(description=3), "description", "expected a string")
    fails(scene(clear_color=[0, 0, 0]), "clear_color", "expected 4 numbers, got 3")
    fails(scene(clear_color=[0, "a", 0, 0]), "clear_color[1]", "expected a number")


def test_errors_render_target_and_depth() -> None:
    fails(scene(render_target={"width": 0}), "render_target.width", "out of range", "1..16384")
    fails(scene(render_target={"height": 1.5}), "render_target.height", "expected an integer")
    fails(scene(render_target={"format": "R8G8B8A8_UNORMM"}), "render_target.format",
          "not a render-target format", "did you mean 'R8G8B8A8_UNORM'")
    fails(scene(render_target={"format": "R8_UNORM"}), "render_target.format", "use one of")
    fails(scene(render_target=[{"width": 8}, {"width": 9}]), "render_target[1]",
          "one size", "8x256")
    fails(scene(render_target=[]), "render_target", "1 to 8")
    fails(scene(render_target=[{}, {"size": 1}]), "render_target[1].size", "unknown key")
    fails(scene(depth_buffer="yes"), "depth_buffer", "true, false or an object")
    fails(scene(depth_buffer={"format": "D32_FLOAT_S8X24_UINT"}), "depth_buffer.format",
          "D32_FLOAT, D16_UNORM, D24_UNORM_S8_UINT")
    fails(scene(depth_buffer={"clear": 2}), "depth_buffer.clear", "outside the depth range")
    fails(scene(depth_stencil={"depth_enable": True}), "depth_stencil.depth_enable",
          "needs a depth buffer", "\"depth_buffer\": true")
    fails(scene(depth_buffer=True, depth_stencil={"depth_func": "LES"}),
          "depth_stencil.depth_func", "did you mean 'LESS'")
    fails(scene(depth_stencil={"stencil_enable": True}), "depth_stencil.stencil_enable",
          "D24_UNORM_S8_UINT", "no depth buffer")


def test_errors_shaders(tmp_path: Path) -> None:
    fails({"vertex_count": 3}, "shaders", "missing", "vertex shader")
    fails(scene(shaders={"ps": {"source": PS}}), "shaders.vs", "missing")
    fails(scene(shaders={"vs": {"source": VS}, "hs": {}}), "shaders.hs", "unknown shader stage")
    fails(scene(shaders={"vs": "a.hlsl"}), "shaders.vs", "expected an object like")
    fails(scene(shaders={"vs": {}}), "shaders.vs", "exactly one of \"file\"")
    fails(scene(shaders={"vs": {"source": VS, "profile": "ps_5_0"}}), "shaders.vs.profile",
          "is a ps profile", "use vs_5_0")
    fails(scene(shaders={"vs": {"source": VS, "profile": "vs_6_0"}}), "shaders.vs.profile",
          "not a shader profile")
    fails(scene(shaders={"vs": {"source": VS, "entry": "1x"}}), "shaders.vs.entry",
          "not a function name")
    err = fails(scene(shaders={"vs": {"file": "nope.hlsl"}}), "shaders.vs.file", "no such file",
                base=tmp_path)
    assert str(tmp_path.resolve() / "nope.hlsl") in err.message
    fails(scene(shaders={"vs": {"source": VS, "entrypoint": "x"}}), "shaders.vs.entrypoint",
          "did you mean 'entry'")
    fails(scene(defines={"1A": 1}), "defines.1A", "not a macro name")
    fails(scene(defines={"A": [1]}), "defines.A", "string, number or boolean")
    fails(scene(nan_clamp=1), "nan_clamp", "expected true or false")


def test_errors_input_layout_and_vertices() -> None:
    fails(scene(input_layout={}), "input_layout", "expected a list")
    fails(scene(input_layout=[{"format": "R32_FLOAT"}]), "input_layout[0]", "missing \"semantic\"")
    fails(scene(input_layout=[{"semantic": "P"}]), "input_layout[0]", "missing \"format\"")
    fails(scene(input_layout=[{"semantic": "COLOR1", "format": "R32_FLOAT"}]),
          "input_layout[0].semantic", "\"semantic\": \"COLOR\", \"index\": 1")
    fails(scene(input_layout=[{"semantic": "SV_VertexID", "format": "R32_UINT"}]),
          "input_layout[0].semantic", "generated by the input assembler")
    fails(scene(input_layout=[{"semantic": "P", "format": "R32G32B32_FLOT"}]),
          "input_layout[0].format", "did you mean 'R32G32B32_FLOAT'")
    fails(scene(input_layout=[{"semantic": "P", "format": "R32_FLOAT", "offset": 2}]),
          "input_layout[0].offset", "not a multiple of 4")
    fails(scene(input_layout=[{"semantic": "P", "format": "R32G32_FLOAT"},
                              {"semantic": "Q", "format": "R32_FLOAT", "offset": 4}]),
          "input_layout[1]", "overlap element 0")
    fails(scene(input_layout=[{"semantic": "P", "format": "R32_FLOAT"},
                              {"semantic": "p", "format": "R32_FLOAT"}]),
          "input_layout[1]", "already element 0")
    fails(scene(input_layout=[{"semantic": "P", "format": "R32_FLOAT", "name": "a"},
                              {"semantic": "Q", "format": "R32_FLOAT", "name": "a"}]),
          "input_layout[1].name", "used by another element")
    fails(scene(vertices=[{"POSITION": [0, 0, 0]}]), "vertices", "need an input layout")
    fails(scene(input_layout=POS, vertices=[{"POSITION": [0, 0]}]), "vertices[0].POSITION",
          "takes 3 values, got 2")
    fails(scene(input_layout=POS, vertices=[{"POSITION": [0, 0, 0]}, {}]), "vertices[1]",
          "no value for input element 0 (POSITION0)", "\"POSITION\": [...]")
    fails(scene(input_layout=POS, vertices=[{"POSITION": [0, 0, 0], "NORMAL": [1]}]),
          "vertices[0].NORMAL", "no input element reads this attribute")
    fails(scene(input_layout=POS, vertices=[{"POSITION": [0, "x", 0]}]),
          "vertices[0].POSITION[1]", "expected a number")
    fails(scene(input_layout=POS, vertices=[{"POSITION": [0, 0, 0], "position": [0, 0, 0]}]),
          "vertices[0].position", "name the same attribute")
    fails(scene(input_layout=[{"semantic": "C", "format": "R8G8B8A8_UNORM"}],
                vertices=[{"C": [0, 0, 1.5, 0]}]), "vertices[0].C[2]", "outside 0..1")
    fails(scene(input_layout=[{"semantic": "C", "format": "R8G8B8A8_UINT"}],
                vertices=[{"C": [0, 0, 256, 0]}]), "vertices[0].C[2]", "0..255")
    fails(scene(input_layout=[{"semantic": "C", "format": "R32_SINT"}],
                vertices=[{"C": 0.5}]), "vertices[0].C[0]", "expected an integer")
    fails(scene(input_layout=POS, vertices=[[0, 0, 0]]), "vertices[0]",
          "expected a vertex object")


def test_errors_indices_and_counts() -> None:
    fails(scene(indices=[0, -1]), "indices[1]", "out of range")
    fails(scene(indices=[0, "x"]), "indices[1]", "\"cut\"")
    fails(scene(vertex_count=None, indices=[70000], index_format="R16_UINT"), "indices[0]",
          "does not fit R16_UINT", "R32_UINT")
    fails(scene(index_format="R16_UINT"), "index_format", "without indices")
    fails(scene(vertex_count=None, indices=[0], index_format="R8_UINT"), "index_format",
          "R16_UINT, R32_UINT")
    fails(scene(indices=[0, 1, 2]), "vertex_count", "use index_count")
    fails(scene(vertex_count=None, indices=[0], start_vertex=1), "start_vertex",
          "use start_index")
    fails(scene(index_count=3), "index_count", "no \"indices\"")
    fails(scene(base_vertex=1), "base_vertex", "no \"indices\"")
    fails(scene(vertex_count=None), "", "nothing to draw")
    fails(scene(draws=[{}], vertex_count=None), "draws[0]", "nothing to draw")
    fails(scene(instance_count=-1), "instance_count", "out of range")
    fails(scene(topology="trianglefan"), "topology", "not a primitive topology")
    fails(scene(topology="trianglelistt"), "topology", "did you mean 'trianglelist'")
    fails(scene(topology=4), "topology", "expected a topology name")


def test_errors_cbuffers() -> None:
    fails(scene(cbuffers={"b14": []}), "cbuffers.b14", "does not exist", "b0..b13")
    fails(scene(cbuffers={"c0": []}), "cbuffers.c0", "register names are b0..b13")
    fails(scene(cbuffers={"b0": {}}), "cbuffers.b0", "expected a list of registers")
    fails(scene(cbuffers={"b0": [0.6]}), "cbuffers.b0[0]", "whole 16-byte registers")
    fails(scene(cbuffers={"b0": [[1, 2, 3, 4, 5]]}), "cbuffers.b0[0]", "1 to 4 numbers")
    fails(scene(cbuffers={"b0": [{"float3": [1]}]}), "cbuffers.b0[0]", "exactly one of")
    fails(scene(cbuffers={"b0": [{"uint4": [-1]}]}), "cbuffers.b0[0].uint4[0]", "out of range")
    fails(scene(cbuffers={"b0": [{"int4": [1.5]}]}), "cbuffers.b0[0].int4[0]",
          "expected an integer")
    fails(scene(cbuffers={"b0": [{"matrix": [[1, 0], [0]]}]}), "cbuffers.b0[0].matrix[1]",
          "expected 2 numbers, got 1")
    fails(scene(cbuffers={"b0": [{"matrix": [[1]], "packing": "colum_major"}]}),
          "cbuffers.b0[0].packing", "did you mean 'column_major'")
    fails(scene(cbuffers={"b0": [{"matrix": [[1]], "transpose": True}]}),
          "cbuffers.b0[0].transpose", "unknown key")
    fails(scene(cbuffers={"b0": [[0]] * 4097}), "cbuffers.b0", "do not fit", "4096")


def test_errors_textures(tmp_path: Path) -> None:
    fails(scene(textures={"t128": {}}), "textures.t128", "t0..t127")
    fails(scene(textures={"t0": {}}), "textures.t0", "exactly one of \"file\"")
    fails(scene(textures={"t0": {"pattern": "noise"}}), "textures.t0.pattern", "unknown pattern")
    fails(scene(textures={"t0": {"pattern": "checkr"}}), "textures.t0.pattern",
          "did you mean 'checker'")
    fails(scene(textures={"t0": {"pattern": "gradient", "cell": 2}}), "textures.t0.cell",
          "unknown key")
    fails(scene(textures={"t0": {"pattern": "checker", "size": [4]}}), "textures.t0.size",
          "[width, height]")
    fails(scene(textures={"t0": {"pattern": "checker", "colors": [[1, 1, 1]]}}),
          "textures.t0.colors", "two colours")
    fails(scene(textures={"t0": {"pattern": "solid", "color": [1, 1]}}), "textures.t0.color",
          "3 to 4 numbers")
    fails(scene(textures={"t0": {"pattern": "solid", "format": "BC1_UNORM"}}),
          "textures.t0.format", "not a texture format")
    fails(scene(textures={"t0": {"pattern": "solid", "size": [4, 4], "mip_levels": 4}}),
          "textures.t0.mip_levels", "0..3")
    fails(scene(textures={"t0": {"file": "x.png"}}), "textures.t0.file", "no such file",
          base=tmp_path)
    (tmp_path / "x.jpg").write_bytes(b"")
    fails(scene(textures={"t0": {"file": "x.jpg"}}), "textures.t0.file", ".png or .npy",
          base=tmp_path)
    (tmp_path / "bad.png").write_bytes(b"not a png")
    fails(scene(textures={"t0": {"file": "bad.png"}}), "textures.t0.file", "cannot read",
          base=tmp_path)
    np.save(tmp_path / "s.npy", np.zeros((2, 2, 5)))
    fails(scene(textures={"t0": {"file": "s.npy"}}), "textures.t0.file", "got shape (2, 2, 5)",
          base=tmp_path)
    np.save(tmp_path / "i.npy", np.zeros((2, 2), np.int64))
    fails(scene(textures={"t0": {"file": "i.npy"}}), "textures.t0.file", "dtype int64",
          base=tmp_path)
    fails(scene(textures={"t0": {"file": "i.npy", "size": [2, 2]}}), "textures.t0.size",
          "unknown key", base=tmp_path)


def test_errors_samplers() -> None:
    fails(scene(samplers={"s16": {}}), "samplers.s16", "s0..s15")
    fails(scene(samplers={"s0": {"filter": "nearest"}}), "samplers.s0.filter", "not a filter")
    fails(scene(samplers={"s0": {"filter": "COMPARISON_MIN_MAG_MIP_POINT"}}),
          "samplers.s0.filter", "\"comparison\"")
    fails(scene(samplers={"s0": {"min_filter": "linaer"}}), "samplers.s0.min_filter",
          "did you mean 'linear'")
    fails(scene(samplers={"s0": {"filter": "anisotropic", "mip_filter": "point"}}),
          "samplers.s0.mip_filter", "anisotropic")
    fails(scene(samplers={"s0": {"address": "repeat"}}), "samplers.s0.address",
          "wrap, clamp, mirror, border, mirror_once")
    fails(scene(samplers={"s0": {"address_v": "mirro"}}), "samplers.s0.address_v",
          "did you mean 'mirror'")
    fails(scene(samplers={"s0": {"border_color": [1, 1, 1]}}), "samplers.s0.border_color",
          "expected 4 numbers")
    fails(scene(samplers={"s0": {"max_anisotropy": 17}}), "samplers.s0.max_anisotropy", "1..16")
    fails(scene(samplers={"s0": {"mip_lod_bias": 20}}), "samplers.s0.mip_lod_bias", "-16..15.99")
    fails(scene(samplers={"s0": {"comparison": "LOWER"}}), "samplers.s0.comparison",
          "not a comparison function")
    fails(scene(samplers={"s0": {"adress": "wrap"}}), "samplers.s0.adress",
          "did you mean 'address'")


def test_errors_rasterizer_blend_viewport() -> None:
    fails(scene(rasterizer={"cull": "backface"}), "rasterizer.cull", "NONE, FRONT, BACK")
    fails(scene(rasterizer={"fill": 1}), "rasterizer.fill", "expected one of WIREFRAME, SOLID")
    fails(scene(rasterizer={"scissor": [0, 0, -1, 4]}), "rasterizer.scissor[2]", "out of range")
    fails(scene(rasterizer={"scissor": [0, 0, 4]}), "rasterizer.scissor", "[x, y, width, height]")
    fails(scene(rasterizer={"front_ccw": True}), "rasterizer.front_ccw", "unknown key")
    fails(scene(blend="alpah"), "blend", "unknown blend preset", "did you mean 'alpha'")
    fails(scene(blend={"dst_alpha": "INV_SRC_COLOR"}), "blend.dst_alpha", "use INV_SRC_ALPHA")
    fails(scene(blend={"op": "MUL"}), "blend.op", "ADD, SUBTRACT, REV_SUBTRACT, MIN, MAX")
    fails(scene(blend={"src": "SRC1_COLOR"}), "blend.src", "is not one of")
    fails(scene(blend={"write_mask": "RGBX"}), "blend.write_mask", "\"RGBA\"")
    fails(scene(blend={"blend_factor": [1]}), "blend.blend_factor", "expected 4 numbers")
    fails(scene(blend=["alpha", "alpha"]), "blend", "1 expected, got 2")
    fails(scene(render_target=[{}, {}],
                blend=[{"blend_factor": [1, 1, 1, 1]}, {"blend_factor": [0, 0, 0, 0]}]),
          "blend[1].blend_factor", "one blend factor per draw")
    fails(scene(blend=3), "blend", "a preset name")
    fails(scene(viewport={"width": -1}), "viewport.width", "negative")
    fails(scene(viewport={"max_depth": 2}), "viewport.max_depth", "outside 0..1")
    fails(scene(viewport={"min_depth": 0.6, "max_depth": 0.5}), "viewport.min_depth",
          "above max_depth")
    fails(scene(viewport={"x": 40000}), "viewport", "outside")
    fails(scene(viewport={"w": 1}), "viewport.w", "unknown key")


def test_errors_point_at_where_a_default_was_written() -> None:
    fails({"shaders": {"vs": {"source": VS}}, "blend": {"src": "NOPE"},
           "draws": [{"vertex_count": 3}]}, "blend.src")
    fails({"shaders": {"vs": {"source": VS}}, "cbuffers": {"b0": [7]},
           "draws": [{"vertex_count": 3, "cbuffers": {"b1": [[1]]}}]}, "cbuffers.b0[0]")
    fails({"shaders": {"vs": {"source": VS}}, "cbuffers": {"b0": [[1]]},
           "draws": [{"vertex_count": 3, "cbuffers": {"b1": [7]}}]}, "draws[0].cbuffers.b1[0]")
    fails({"shaders": {"vs": {"source": VS}}, "draws": [{"vertex_count": 3, "shaders": []}]},
          "draws[0].shaders", "expected an object")


def test_duplicate_keys_and_json_errors(tmp_path: Path) -> None:
    with pytest.raises(SceneError) as info:
        loads('{"shaders": {"vs": {"source": "x", "source": "y"}}, "vertex_count": 1}')
    assert info.value.path == "shaders.vs.source" and "given twice" in info.value.message
    bad = tmp_path / "bad.json"
    bad.write_text('{"vertex_count": 1,\n "shaders": }')
    with pytest.raises(SceneError) as info:
        load(bad)
    assert "not valid JSON" in str(info.value) and "line 2" in str(info.value)
    assert str(info.value).startswith(str(bad))
    with pytest.raises(SceneError) as info:
        load(tmp_path / "missing.json")
    assert "cannot read the scene file" in str(info.value)
    wrong = tmp_path / "wrong.json"
    wrong.write_text(json.dumps(scene(blend="nope")))
    with pytest.raises(SceneError) as info:
        load(wrong)
    assert str(info.value).startswith(f"{wrong}: blend: unknown blend preset")
    assert isinstance(info.value, ValueError)


def test_errors_remaining_limits() -> None:
    fails(scene(input_layout=[{"semantic": "P", "format": "R32G32_FLOAT", "offset": 2044}]),
          "input_layout[0]", "past byte 2048")
    fails(scene(input_layout=[{"semantic": "P", "format": "R32_FLOAT", "offset": 4096}]),
          "input_layout[0].offset", "0..2047")
    fails(scene(blend={"write_mask": 16}), "blend.write_mask", "0..15")
    fails(scene(defines={"A": float("inf")}), "defines.A", "finite")
    fails({"shaders": {"vs": {"source": VS}}, "vertex_count": 3, "cbuffers": [],
           "draws": [{"cbuffers": {"b0": [[1]]}}]}, "cbuffers", "expected an object")
    fails(scene(textures={"t0": {"pattern": "solid", "size": [0, 4]}}), "textures.t0.size[0]",
          "1..16384")
    fails(scene(rasterizer={"depth_bias": 0.5}), "rasterizer.depth_bias", "expected an integer")


# --------------------------------------------------------------------------------------------
# part 2: stencil, named resources and their views, UAVs, dispatch steps, outputs

D24 = {"format": "D24_UNORM_S8_UINT", "clear": 1.0, "clear_stencil": 3}
CS = "RWTexture2D<float4> o : register(u0); [numthreads(8, 8, 1)] void main(uint3 i : SV_DispatchThreadID) { o[i.xy] = 1; }"


def test_stencil_state_follows_d3d11_depth_stencil_desc() -> None:
    from hlslpy.pipeline.states import StencilOp

    s = parse(scene(depth_buffer=D24, stencil_ref=7, depth_stencil={
        "stencil_enable": True, "stencil_read_mask": 0x0F, "stencil_write_mask": 0xF0,
        "front_face": {"stencil_fail_op": "ZERO", "stencil_depth_fail_op": "D3D11_STENCIL_OP_INVERT",
                       "stencil_pass_op": "incr_sat", "stencil_func": "NOT_EQUAL"},
        "back_face": {"stencil_pass_op": "DECR"}}))
    assert s.depth_buffer.clear_stencil == 3
    d = s.draws[0]
    ds = d.depth_stencil
    assert ds.stencil_enable and (ds.stencil_read_mask, ds.stencil_write_mask) == (0x0F, 0xF0)
    f, b = ds.front_face, ds.back_face
    assert (f.stencil_fail_op, f.stencil_depth_fail_op, f.stencil_pass_op, f.stencil_func) == (
        StencilOp.ZERO, StencilOp.INVERT, StencilOp.INCR_SAT, ComparisonFunc.NOT_EQUAL)
    # keys not given keep CD3D11_DEPTH_STENCIL_DESC's KEEP / KEEP / KEEP / ALWAYS
    assert (b.stencil_fail_op, b.stencil_pass_op, b.stencil_func) == (
        StencilOp.KEEP, StencilOp.DECR, ComparisonFunc.ALWAYS)
    assert d.stencil_ref == 7 and d.frame_depth and d.depth_view is None
    assert one().stencil_ref == 0 and not one().depth_stencil.stencil_enable


def test_errors_stencil() -> None:
    base = {"depth_buffer": D24}
    fails(scene(**base, depth_stencil={"front_face": {"stencil_pass_op": "REPLAC"}}),
          "depth_stencil.front_face.stencil_pass_op", "did you mean 'REPLACE'")
    fails(scene(**base, depth_stencil={"back_face": {"stencil_func": "EQUALS"}}),
          "depth_stencil.back_face.stencil_func", "did you mean 'EQUAL'")
    fails(scene(**base, depth_stencil={"front_face": {"pass_op": "KEEP"}}),
          "depth_stencil.front_face.pass_op", "unknown key", "stencil_pass_op")
    fails(scene(**base, depth_stencil={"stencil_read_mask": 256}),
          "depth_stencil.stencil_read_mask", "0..255")
    fails(scene(**base, stencil_ref=300), "stencil_ref", "0..255")
    fails(scene(depth_buffer=True, depth_stencil={"stencil_enable": True}),
          "depth_stencil.stencil_enable", "D24_UNORM_S8_UINT", "D32_FLOAT")
    fails(scene(depth_buffer={"clear_stencil": 1}), "depth_buffer.clear_stencil", "no stencil")
    fails(scene(depth_buffer={**D24, "clear_stencil": -1}), "depth_buffer.clear_stencil",
          "out of range")


def _cube_scene(**draw: Any) -> dict[str, Any]:
    """A cube render target filled by one draw, then sampled by a second."""
    return {
        "resources": {"cube": {"type": "texture2d", "width": 8, "height": 8, "cube": True,
                               "format": "R16G16B16A16_FLOAT", "clear": [0, 0, 1]},
                      "depth": {"type": "texture2d", "width": 8, "height": 8, "array_size": 6,
                                "format": "D32_FLOAT", "clear": 0.5}},
        "outputs": ["cube"],
        "shaders": {"vs": {"source": VS}, "ps": {"source": PS}},
        "vertex_count": 3,
        "draws": [{"render_targets": ["cube"], "depth_stencil_view": "depth", **draw},
                  {"textures": {"t0": {"resource": "cube"}}}],
    }


def test_resources_views_and_bind_flags() -> None:
    s = parse(_cube_scene())
    cube, depth = s.resources["cube"], s.resources["depth"]
    assert (cube.array_size, cube.cube, cube.clear) == (6, True, (0.0, 0.0, 1.0, 0.0))
    assert cube.bind == {"render_target", "shader_resource"} and depth.bind == {"depth_stencil"}
    d0, d1 = s.draws
    assert [v.dimension for v in d0.render_target_views] == ["TEXTURE2DARRAY"]
    assert (d0.depth_view.dimension, d0.depth_view.array_size) == ("TEXTURE2DARRAY", 6)
    assert not d0.frame_depth and d0.viewport.width == 8          # the bound targets' size
    assert d1.render_target_views is None and d1.viewport.width == 256
    assert d1.resource_views[0].dimension == "TEXTURECUBE" and not d1.textures
    assert s.outputs == ("cube",)
    # a depth texture read by a shader is created typeless, with a depth and a colour view
    only_depth = {"depth": _cube_scene()["resources"]["depth"]}
    sd = parse({**_cube_scene(), "resources": only_depth, "outputs": [], "draws": [
        {"render_targets": [], "depth_stencil_view": "depth"},
        {"textures": {"t0": {"resource": "depth", "dimension": "TEXTURE2DARRAY"}}}]})
    r = sd.resources["depth"]
    assert r.texture_format is Format.R32_TYPELESS
    assert r.view_format("shader_resource") is Format.R32_FLOAT
    assert r.view_format("depth_stencil") is Format.D32_FLOAT
    # initial contents: the clear value in the format's bytes, per slice
    assert r.initial_slice() == np.full(64, 0.5, "<f4").tobytes()
    head = parse({"resources": {"h": {"type": "texture2d", "width": 2, "height": 1,
                                      "format": "R32_UINT", "clear": [0xFFFFFFFF]}},
                  **scene(shaders={"vs": {"source": VS}, "ps": {"source": PS}},
                          uavs={"u1": "h"})}).resources["h"]
    assert head.initial_slice() == b"\xff" * 8
    slices = parse({**_cube_scene(), "draws": [{"render_targets": [
        {"resource": "cube", "first_slice": 2, "array_size": 1}],
        "depth_stencil_view": {"resource": "depth", "first_slice": 5, "array_size": 1}}]}).draws[0]
    view = slices.render_target_views[0]
    assert view == view.__class__("cube", "TEXTURE2DARRAY", 2, 1)    # TEXTURE2D views are slice 0
    assert slices.depth_view.dimension == "TEXTURE2DARRAY"


def test_uavs_and_counters() -> None:
    s = parse({"resources": {"nodes": {"type": "structured_buffer", "stride": 12, "count": 4,
                                       "counter": True, "clear": 7}},
               "shaders": {"vs": {"source": VS}, "ps": {"source": PS}}, "vertex_count": 3,
               "uavs": {"u1": "nodes"},
               "draws": [{}, {}, {"uavs": {"u1": {"resource": "nodes", "initial_count": 2}}}]})
    counts = [d.uavs[1].initial_count for d in s.draws]
    assert counts == [0, -1, 2]              # reset at the first binding, then kept
    nodes = s.resources["nodes"]
    assert nodes.initial_slice() == np.full(12, 7, "<u4").tobytes()
    assert s.draws[0].uavs[1].view.dimension == "BUFFER" and nodes.bind == {"unordered_access"}


def test_dispatch_steps() -> None:
    s = parse({"resources": {"img": {"type": "texture2d", "width": 16, "height": 16,
                                     "format": "R32G32B32A32_FLOAT"}},
               "outputs": ["img"],
               "draws": [{"dispatch": [2, 2], "shaders": {"cs": {"source": CS}},
                          "uavs": {"u0": "img"}}]})
    d = s.draws[0]
    assert d.groups == (2, 2, 1) and d.cs.profile == "cs_5_0" and d.shaders == (d.cs,)
    from hlslpy.scene import render

    out = render(s).outputs["img"]
    assert out.shape == (1, 16, 16, 4) and np.all(out == 1.0)


def test_dispatch_fills_a_structured_buffer_output() -> None:
    cs = ("RWStructuredBuffer<uint> b : register(u0); [numthreads(64, 1, 1)] "
          "void main(uint3 i : SV_DispatchThreadID) { b[b.IncrementCounter()] = i.x * 3; }")
    s = parse({"resources": {"b": {"type": "structured_buffer", "count": 128, "counter": True}},
               "outputs": ["b"],
               "draws": [{"dispatch": [2], "shaders": {"cs": {"source": cs}}, "uavs": {"u0": "b"}}]})
    from hlslpy.scene import render

    out = render(s).outputs["b"]
    assert out.shape == (128, 1) and sorted(out[:, 0].tolist()) == [3 * i for i in range(128)]


def test_errors_resources_and_views() -> None:
    def with_res(res: dict[str, Any], **draw: Any) -> dict[str, Any]:
        return {"resources": res, "shaders": {"vs": {"source": VS}, "ps": {"source": PS}},
                "vertex_count": 3, "draws": [draw]}

    tex = {"type": "texture2d", "width": 8, "height": 8}
    fails(with_res({"t": {"type": "texture3d"}}), "resources.t.type", "texture2d")
    fails(with_res({"t": {**tex, "cube": True, "height": 4}}), "resources.t.cube", "square")
    fails(with_res({"t": {**tex, "format": "R8_UNORM"}}), "resources.t.format", "resource format")
    fails(with_res({"t": {**tex, "mips": 2}}), "resources.t.mips", "unknown key")
    fails(with_res({"t": {**tex, "clear_stencil": 1}}), "resources.t.clear_stencil", "no stencil")
    fails(with_res({"b": {"type": "structured_buffer", "stride": 6}}), "resources.b.stride",
          "multiple of 4")
    fails(with_res({"t": tex}, render_targets=["tt"]), "draws[0].render_targets[0]",
          "no resource named 'tt'", "did you mean 't'")
    fails(with_res({"t": {**tex, "format": "D32_FLOAT"}}, render_targets=["t"]),
          "draws[0].render_targets[0]", "depth texture")
    fails(with_res({"t": tex}, render_targets=[], depth_stencil_view="t"),
          "draws[0].depth_stencil_view", "needs a depth format")
    fails(with_res({"t": tex}, render_targets=[{"resource": "t", "first_slice": 1}]),
          "draws[0].render_targets[0].first_slice", "0..0")
    fails(with_res({"t": {**tex, "array_size": 2}},
                   render_targets=[{"resource": "t", "dimension": "TEXTURECUBE"}]),
          "draws[0].render_targets[0].dimension", "TEXTURE2DARRAY")
    fails(with_res({"t": {**tex, "array_size": 2}}, textures={"t0": {"resource": "t",
                                                                    "dimension": "TEXTURECUBE"}}),
          "draws[0].textures.t0", "TEXTURECUBE view is the 6 faces")
    fails(with_res({"t": {**tex, "array_size": 2}}, textures={"t0": {
        "resource": "t", "first_slice": 1, "dimension": "TEXTURE2D"}}),
          "draws[0].textures.t0", "no FirstArraySlice", "TEXTURE2DARRAY")
    fails(with_res({"t": tex, "u": {**tex, "width": 4}}, render_targets=["t", "u"]),
          "draws[0].render_targets", "one size")
    fails(with_res({"b": {"type": "structured_buffer"}}, textures={"t0": {"resource": "b"}}),
          "draws[0].textures.t0.resource", "structured buffer")
    fails(with_res({"t": tex}, render_targets=["t"], textures={"t0": {"resource": "t"}}),
          "draws[0]", "still bound on input")
    fails(with_res({"t": tex, "u": tex}, render_targets=["t"]), "resources.u", "never bound")
    fails(with_res({"t": tex}, uavs={"u0": "t"}), "draws[0].uavs.u0", "render target 0",
          "use u1")
    fails(with_res({"t": tex}, uavs={"u8": "t"}), "draws[0].uavs.u8", "u0..u7")
    fails(with_res({"b": {"type": "structured_buffer"}},
                   uavs={"u1": {"resource": "b", "initial_count": 0}}),
          "draws[0].uavs.u1.initial_count", "no hidden counter")
    fails({**with_res({"t": tex}, render_targets=["t"]), "outputs": ["x"]}, "outputs[0]",
          "not a resource")
    fails({**with_res({"t": tex}, render_targets=["t"]), "depth_buffer": True,
           "draws": [{"depth_stencil_view": None}]}, "resources.t", "never bound")


def test_errors_dispatch() -> None:
    res = {"img": {"type": "texture2d", "width": 8, "height": 8, "format": "R32G32B32A32_FLOAT"}}

    def step(**kw: Any) -> dict[str, Any]:
        return {"resources": res, "draws": [{"dispatch": [1], "shaders": {"cs": {"source": CS}},
                                             "uavs": {"u0": "img"}, **kw}]}

    fails(step(dispatch=[1, 2, 3, 4]), "draws[0].dispatch", "1 to 3")
    fails(step(dispatch=[70000]), "draws[0].dispatch[0]", "0..65535")
    fails(step(vertices=[]), "draws[0].vertices", "unknown key")
    fails(step(shaders={"ps": {"source": PS}}), "draws[0].shaders.ps", "unknown key")
    fails(step(shaders={"cs": {"source": CS, "profile": "ps_5_0"}}), "draws[0].shaders.cs.profile",
          "cs_5_0")
    fails({"resources": res, "draws": [{"dispatch": [1], "uavs": {"u0": "img"}}]},
          "draws[0].shaders", "compute shader")
    fails({**scene(shaders={"vs": {"source": VS}}, uavs={"u1": "img"}), "resources": res},
          "uavs", "pixel shader")


def test_a_pixel_shaders_uav_is_read_by_the_next_draw() -> None:
    """Draw 0's pixel shader writes a UAV texture (u1, after its one render target); draw 1,
    without UAVs, reads it through an SRV: the output merger's UAVs are unbound first, so the
    SRV is not forced to NULL."""
    from hlslpy.scene import render

    fs = ("float4 v(uint i : SV_VertexID) : SV_Position { float2 t = float2((i << 1) & 2, i & 2);"
          " return float4(t.x * 2 - 1, 1 - t.y * 2, 0.5, 1); }")
    write = ("RWTexture2D<float4> u : register(u1); float4 main(float4 p : SV_Position) : SV_Target"
             " { u[uint2(p.xy)] = float4(p.x / 8, p.y / 8, 0.25, 1); return 0; }")
    read = ("Texture2D t : register(t0); float4 main(float4 p : SV_Position) : SV_Target"
            " { return t.Load(int3(p.xy, 0)); }")
    s = parse({"render_target": {"width": 8, "height": 8, "format": "R32G32B32A32_FLOAT"},
               "resources": {"img": {"type": "texture2d", "width": 8, "height": 8,
                                     "format": "R32G32B32A32_FLOAT"}},
               "vertex_count": 3,
               "draws": [{"shaders": {"vs": {"source": fs, "entry": "v"}, "ps": {"source": write}},
                          "uavs": {"u1": "img"}},
                         {"shaders": {"vs": {"source": fs, "entry": "v"}, "ps": {"source": read}},
                          "textures": {"t0": {"resource": "img"}}}]})
    img = render(s, strict=True).targets[0]
    y, x = np.mgrid[0:8, 0:8] + 0.5
    np.testing.assert_array_equal(img[..., 0], (x / 8).astype(np.float32))
    np.testing.assert_array_equal(img[..., 2], 0.25)


def test_a_single_draw_names_its_own_path() -> None:
    tex = {"type": "texture2d", "width": 8, "height": 8}
    fails({"resources": {"t": tex}, "shaders": {"vs": {"source": VS}, "ps": {"source": PS}},
           "vertex_count": 3, "render_targets": ["t"], "textures": {"t0": {"resource": "t"}}},
          "", "still bound on input")
    fails({"resources": {"t": {**tex, "format": "D32_FLOAT"}}, "shaders": {"vs": {"source": VS}},
           "vertex_count": 3, "depth_stencil_view": "t"}, "depth_stencil_view",
          "give \"render_targets\" too")


@pytest.mark.parametrize("ref, drawn", [(5, True), (4, False)])
def test_stencil_clears_reach_the_stencil_test(ref: int, drawn: bool) -> None:
    """The frame's depth buffer and a depth-stencil resource start with their clear_stencil:
    a stencil test EQUAL against it passes only with that StencilRef."""
    from hlslpy.scene import render

    fs = ("float4 main(uint i : SV_VertexID) : SV_Position { float2 t = float2((i << 1) & 2, i & 2);"
          " return float4(t.x * 2 - 1, 1 - t.y * 2, 0.25, 1); }")
    ds = {"stencil_enable": True, "front_face": {"stencil_func": "EQUAL",
                                                 "stencil_pass_op": "INCR"}}
    s = parse({"render_target": {"width": 4, "height": 4},
               "depth_buffer": {"format": "D24_UNORM_S8_UINT", "clear_stencil": 5},
               "resources": {"rt": {"type": "texture2d", "width": 2, "height": 2},
                             "ds": {"type": "texture2d", "width": 2, "height": 2,
                                    "format": "D24_UNORM_S8_UINT", "clear": 0.5,
                                    "clear_stencil": 5}},
               "outputs": ["rt", "ds"],
               "shaders": {"vs": {"source": fs}, "ps": {"source": PS}}, "vertex_count": 3,
               "depth_stencil": ds, "stencil_ref": ref,
               "draws": [{}, {"render_targets": ["rt"], "depth_stencil_view": "ds"}]})
    r = render(s, strict=True)
    assert np.all(r.targets[0][..., 0] == (1.0 if drawn else 0.0))
    assert np.all(r.outputs["rt"][0, ..., 0] == (1.0 if drawn else 0.0))
    depth_stencil = r.outputs["ds"][0]
    assert np.all(depth_stencil[..., 1] == (6 if drawn else 5))        # INCR where it passed
    np.testing.assert_allclose(depth_stencil[..., 0], 0.25 if drawn else 0.5, atol=1e-6)
