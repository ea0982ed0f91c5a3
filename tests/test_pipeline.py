"""End-to-end draws through the reference pipeline, named after the rules they check.

Every picture is compared with an independent reference or with specific pixel values (never
"not black"); the PNGs are kept under ``$TMPDIR/hlslpy_test_pipeline`` for looking at.
Expected values come from the D3D11.3 functional spec: coverage by the top-left rule at pixel
centres (3.4.2.1), attribute interpolation (16.4), UNORM conversion round-half-up (3.2.3.6),
blending (17.1), the depth test (17.11).
"""

from __future__ import annotations

import functools
import tempfile
import warnings
from pathlib import Path

import numpy as np
import pytest

import hlslpy
from hlslpy import xmath as xm
from hlslpy.pipeline.clip import Viewport
from hlslpy.pipeline.context import PipelineWarning, create_device
from hlslpy.pipeline.errors import PipelineError
from hlslpy.pipeline.formats import Format, encode
from hlslpy.pipeline.ia import APPEND_ALIGNED_ELEMENT, InputElementDesc
from hlslpy.pipeline.resources import (
    BufferDesc,
    DepthStencilViewDesc,
    ShaderResourceViewDesc,
    SubresourceData,
    Texture,
    Texture2DDesc,
    save_png,
)
from hlslpy.pipeline.states import (
    BlendDesc,
    DepthStencilDesc,
    RasterizerDesc,
    RenderTargetBlendDesc,
    SamplerDesc,
)

LISTINGS = Path(__file__).resolve().parents[1] / "tutorials" / "book" / "listings"
OUT = Path(tempfile.gettempdir()) / "hlslpy_test_pipeline"
PV = "D3D11_INPUT_PER_VERTEX_DATA"


@functools.cache
def listing(name: str) -> hlslpy.Shader:
    return hlslpy.compile(LISTINGS / name)


def keep(view, name: str) -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    save_png(view, OUT / f"{name}.png")


def unorm8(x: np.ndarray) -> np.ndarray:
    """3.2.3.6 FLOAT -> UNORM: clamp, scale, + 0.5, truncate."""
    return np.floor(np.clip(x, 0.0, 1.0) * 255.0 + 0.5).astype(np.int64)


def bind_targets(dev, ctx, w: int, h: int, fmt: str = "R8G8B8A8_UNORM", depth: str | None = None,
                 clear=(0.0, 0.0, 0.0, 1.0)):
    rt = dev.create_texture2d(Texture2DDesc(w, h, format=fmt, bind_flags="RENDER_TARGET"))
    rtv = dev.create_render_target_view(rt)
    dsv = None
    if depth:
        ds = dev.create_texture2d(Texture2DDesc(w, h, format=depth, bind_flags="DEPTH_STENCIL"))
        dsv = dev.create_depth_stencil_view(ds)
        ctx.clear_depth_stencil_view(dsv, "D3D11_CLEAR_DEPTH|D3D11_CLEAR_STENCIL", 1.0, 0)
    ctx.om_set_render_targets([rtv], dsv)
    ctx.rs_set_viewports([Viewport(0, 0, w, h, 0.0, 1.0)])
    ctx.clear_render_target_view(rtv, clear)
    return rt, rtv, dsv


def book_2d(dev, ctx, verts: np.ndarray, indices=None, topology: str = "TRIANGLELIST"):
    """The 2.5/2.6 set-up of the catalog: VERTEX {XMFLOAT2 pos; XMFLOAT4 color;}, POSITION
    R32G32_FLOAT at 0, COLOR R32G32B32A32_FLOAT APPEND_ALIGNED, a DYNAMIC vertex buffer, an
    R32_UINT index buffer, the pass-through VS and the colour PS, cull none, depth off."""
    vs = dev.create_vertex_shader(listing("ch2_05_vs_passthrough.hlsl"))
    ps = dev.create_pixel_shader(listing("ch2_06_ps_color.hlsl"))
    layout = dev.create_input_layout([
        InputElementDesc("POSITION", 0, "DXGI_FORMAT_R32G32_FLOAT", 0, 0, PV, 0),
        InputElementDesc("COLOR", 0, "DXGI_FORMAT_R32G32B32A32_FLOAT", 0, APPEND_ALIGNED_ELEMENT, PV, 0),
    ], vs)
    verts = np.asarray(verts, np.float32)
    vb = dev.create_buffer(BufferDesc(verts.nbytes, "D3D11_USAGE_DYNAMIC", "D3D11_BIND_VERTEX_BUFFER",
                                      "D3D11_CPU_ACCESS_WRITE"), SubresourceData(verts))
    ctx.ia_set_input_layout(layout)
    ctx.ia_set_vertex_buffers(0, 1, [vb], [24], [0])
    if indices is not None:
        idx = np.asarray(indices, np.uint32)
        ib = dev.create_buffer(BufferDesc(idx.nbytes, "D3D11_USAGE_DEFAULT", "D3D11_BIND_INDEX_BUFFER"),
                               SubresourceData(idx))
        ctx.ia_set_index_buffer(ib, "DXGI_FORMAT_R32_UINT", 0)
    ctx.ia_set_primitive_topology(f"D3D11_PRIMITIVE_TOPOLOGY_{topology}")
    ctx.vs_set_shader(vs)
    ctx.ps_set_shader(ps)
    ctx.rs_set_state(dev.create_rasterizer_state(RasterizerDesc(cull_mode="D3D11_CULL_NONE")))
    ctx.om_set_depth_stencil_state(dev.create_depth_stencil_state(DepthStencilDesc(depth_enable=False)), 0)
    return vb


def to_ndc(px: np.ndarray, w: int, h: int) -> np.ndarray:
    px = np.asarray(px, np.float64)
    return np.stack([px[:, 0] / w * 2 - 1, 1 - px[:, 1] / h * 2], axis=1)


def barycentrics(xs: np.ndarray, ys: np.ndarray, tri: np.ndarray) -> np.ndarray:
    (x0, y0), (x1, y1), (x2, y2) = tri
    area = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0)
    l0 = ((x1 - xs) * (y2 - ys) - (x2 - xs) * (y1 - ys)) / area
    l1 = ((x2 - xs) * (y0 - ys) - (x0 - xs) * (y2 - ys)) / area
    return np.stack([l0, l1, 1 - l0 - l1], axis=-1)


# --------------------------------------------------------------------------------------------
# 2.5 / 2.6: the coloured triangle (Fig. 2.9)


def test_book_triangle_coverage_top_left_rule_and_interpolated_colours():
    """Catalog ch2_05: (0, 0.8) red, (-0.6, -0.8) green, (0.6, -0.8) blue, DrawIndexed(3, 0, 0)
    at 800x600.  Coverage is exactly the pixel centres inside the triangle (3.4.2.1; no centre
    lies on an edge here), colours the screen-linear mix of the vertex colours (w = 1) within
    one UNORM step, the clear colour elsewhere."""
    w, h = 800, 600
    dev, ctx = create_device()
    rt, rtv, _ = bind_targets(dev, ctx, w, h)
    verts = np.array([[0.0, 0.8, 1, 0, 0, 1], [-0.6, -0.8, 0, 1, 0, 1], [0.6, -0.8, 0, 0, 1, 1]])
    book_2d(dev, ctx, verts, [0, 1, 2])
    ctx.draw_indexed(3, 0, 0)
    keep(rtv, "ch2_05_triangle")
    img = rt.raw.astype(np.int64)

    tri_px = np.array([[400.0, 60.0], [160.0, 540.0], [640.0, 540.0]])   # viewport transform
    ys, xs = np.mgrid[0:h, 0:w] + 0.5
    lam = barycentrics(xs, ys, tri_px)
    assert np.abs(lam).min() > 1e-9                       # no pixel centre on an edge
    inside = (lam > 0).all(axis=-1)
    covered = (img[..., :3] != 0).any(axis=-1)
    assert np.array_equal(covered, inside)
    ref = unorm8(lam @ verts[:, 2:5])
    assert np.abs(img[inside][:, :3] - ref[inside]).max() <= 1
    assert (img[~inside] == [0, 0, 0, 255]).all()
    assert (img[inside][:, 3] == 255).all()

    # the corners: the pixels nearest the vertices are almost pure red, green and blue
    assert img[61, 400].tolist() == [254, 0, 1, 255]
    assert img[539, 161, 1] >= 252 and img[539, 161, [0, 2]].max() <= 2
    assert img[539, 638, 2] >= 252 and img[539, 638, :2].max() <= 2
    # the centroid (400, 380): one third of each colour
    assert np.abs(img[380, 400, :3] - 85).max() <= 1
    assert np.abs(img[380, 400, :3] - ref[380, 400]).max() <= 1
    assert ctx.last_draw.vertices_shaded == 3 and ctx.last_draw.primitives == 1


# --------------------------------------------------------------------------------------------
# 2.10: the rotating cube with depth (Fig. 2.19 / 2.20)

FACES = [((0, 0, 1), (255, 0, 0)), ((-1, 0, 0), (0, 255, 0)), ((0, 0, -1), (255, 255, 0)),
         ((1, 0, 0), (255, 0, 255)), ((0, 1, 0), (0, 0, 255)), ((0, -1, 0), (0, 255, 255))]


def cube_mesh() -> tuple[np.ndarray, np.ndarray]:
    """24 vertices / 36 indices; the +z face is the book's (v0 (0.5, 0.5, 0.5) tex (0, 0) ...,
    indices 0 1 2 2 3 0), the others the same face turned; face colours of the author's
    Example9."""
    vert, idx = [], []
    for f, (n, c) in enumerate(FACES):
        n = np.array(n, float)
        if n[2]:
            u, v = np.array([1.0, 0, 0]) * n[2], np.array([0, 1.0, 0])
        elif n[0]:
            u, v = np.array([0, 0, -1.0]) * n[0], np.array([0, 1.0, 0])
        else:
            u, v = np.array([1.0, 0, 0]), np.array([0, 0, -1.0]) * n[1]
        for a, b, t in ((0.5, 0.5, (0, 0)), (0.5, -0.5, (0, 1)), (-0.5, -0.5, (1, 1)), (-0.5, 0.5, (1, 0))):
            vert.append([*(0.5 * n + a * u + b * v), *(np.array(c) / 255), 1, *t])
        idx += [4 * f, 4 * f + 1, 4 * f + 2, 4 * f + 2, 4 * f + 3, 4 * f]
    return np.array(vert, np.float32), np.array(idx, np.uint32)


def cube_world(time0: float) -> np.ndarray:
    """Sect. 2.10: wy * wx * wz with angles time0/60 * pi/4, /2, /3."""
    a = time0 / 60.0 * xm.XM_PIDIV4
    return xm.XMMatrixMultiply(xm.XMMatrixMultiply(xm.XMMatrixRotationY(a), xm.XMMatrixRotationX(a / 2)),
                               xm.XMMatrixRotationZ(a / 3))


def draw_cube(time0: float, *, depth: bool = True, size: int = 256, hsr: bool = True):
    dev, ctx = create_device()
    ctx.hidden_surface_removal = hsr
    rt, rtv, dsv = bind_targets(dev, ctx, size, size, depth="D24_UNORM_S8_UINT")
    vs = dev.create_vertex_shader(listing("ch2_10_vs_mvp.hlsl"))
    ps = dev.create_pixel_shader(listing("ch2_10_ps_color.hlsl"))
    layout = dev.create_input_layout([
        InputElementDesc("POSITION", 0, "R32G32B32_FLOAT", 0, 0, PV, 0),
        InputElementDesc("COLOR", 0, "R32G32B32A32_FLOAT", 0, APPEND_ALIGNED_ELEMENT, PV, 0),
        InputElementDesc("TEXCOORD", 0, "R32G32_FLOAT", 0, APPEND_ALIGNED_ELEMENT, PV, 0)], vs)
    verts, idx = cube_mesh()
    vb = dev.create_buffer(BufferDesc(verts.nbytes, "DEFAULT", "VERTEX_BUFFER"), SubresourceData(verts))
    ib = dev.create_buffer(BufferDesc(idx.nbytes, "DEFAULT", "INDEX_BUFFER"), SubresourceData(idx))
    cb = dev.create_buffer(BufferDesc(144, "DYNAMIC", "CONSTANT_BUFFER", "WRITE"))
    eye = xm.XMVectorSet(0, 0, 3, 1)
    view = xm.XMMatrixLookAtLH(eye, xm.XMVectorAdd(xm.XMVectorSet(0, 0, -1, 0), eye), xm.XMVectorSet(0, 1, 0, 0))
    vp = xm.XMMatrixMultiply(view, xm.XMMatrixPerspectiveFovLH(xm.XM_PIDIV4, 1.0, 0.1, 100.0))
    world = cube_world(time0)
    # The book copies the XMStoreFloat4x4 matrices as they are (catalog cpu_setup of ch2_10):
    # HLSL's default column_major packing then shows the shader their transposes, so its
    # mul(vpmatrix, wmatrix) and mul(mvp, v) compute the C++ row-vector v * world * view * proj.
    mapped = ctx.map(cb, 0, "D3D11_MAP_WRITE_DISCARD")
    mapped.write(np.concatenate([[time0, 0, 0, 0], vp.ravel(), world.ravel()]).astype(np.float32))
    ctx.unmap(cb, 0)
    ctx.ia_set_input_layout(layout)
    ctx.ia_set_vertex_buffers(0, [vb], [36], [0])
    ctx.ia_set_index_buffer(ib, "R32_UINT", 0)
    ctx.ia_set_primitive_topology("TRIANGLELIST")
    ctx.vs_set_shader(vs)
    ctx.ps_set_shader(ps)
    ctx.vs_set_constant_buffers(0, [cb])
    ctx.rs_set_state(dev.create_rasterizer_state(RasterizerDesc(cull_mode="none")))   # Sect. 2.4
    ctx.om_set_depth_stencil_state(dev.create_depth_stencil_state(DepthStencilDesc(depth_enable=depth)), 0)
    ctx.draw_indexed(36, 0, 0)
    return ctx, rt, dsv, world


def facing_camera(world: np.ndarray) -> list[bool]:
    out = []
    for n, _ in FACES:
        nw = np.asarray(n, float) @ world[:3, :3]
        centre = 0.5 * nw
        out.append(float(np.dot(nw, np.array([0, 0, 3.0]) - centre)) > 0)
    return out


@pytest.mark.parametrize("time0", [0.0, 60.0, 100.0])
def test_rotating_cube_hidden_faces_lose_the_depth_test(time0):
    """17.11 with DepthFunc LESS and CullMode NONE: every face is rasterized, but only the
    faces turned to the camera keep pixels; the depth buffer holds 1.0 where nothing was
    drawn and nearer values under the cube."""
    ctx, rt, dsv, world = draw_cube(time0)
    keep(rt, f"ch2_10_cube_t{int(time0)}")
    img = rt.raw[..., :3].astype(np.int64)
    facing = facing_camera(world)
    counts = [int((img == c).all(axis=-1).sum()) for _, c in FACES]
    for (n, c), f, k in zip(FACES, facing, counts, strict=True):
        if f:
            assert k > 200, (n, c, k)
        else:
            assert k == 0, (n, c, k)
    stats = ctx.last_draw
    assert stats.vertices_shaded == 24                  # shared indices shaded once
    assert stats.pixels_covered > stats.pixels_written  # back faces were rasterized and lost
    depth = dsv.to_numpy()
    background = (img == 0).all(axis=-1)
    assert (depth[background] == 1.0).all()
    assert ((depth[~background] > 0) & (depth[~background] < 1)).all()


def test_cube_without_depth_test_shows_hidden_faces():
    """The same cube with DepthEnable FALSE: later triangles overwrite earlier ones in
    rasterization order (4.2), so some faces turned away show through."""
    _, rt, _, world = draw_cube(60.0, depth=False)
    keep(rt, "ch2_10_cube_no_depth")
    img = rt.raw[..., :3].astype(np.int64)
    hidden = [c for (_, c), f in zip(FACES, facing_camera(world), strict=True) if not f]
    assert sum(int((img == c).all(axis=-1).sum()) for c in hidden) > 200


@pytest.mark.parametrize("depth", [True, False])
def test_hidden_surface_removal_gives_identical_bytes(depth):
    """16.12.2: skipping pixel-shader invocations is only allowed when nothing observable
    changes: render targets and depth buffer are bit-identical with and without it (with the
    depth test: the nearest fragment; without: the last one)."""
    on_ctx, on_rt, on_ds, _ = draw_cube(100.0, hsr=True, depth=depth)
    off_ctx, off_rt, off_ds, _ = draw_cube(100.0, hsr=False, depth=depth)
    assert np.array_equal(on_rt.raw, off_rt.raw)
    assert np.array_equal(on_ds.raw, off_ds.raw)
    assert on_ctx.last_draw.quads_shaded < off_ctx.last_draw.quads_shaded


def test_hidden_surface_removal_keeps_triangles_that_only_share_quads():
    """The strip's two triangles share quads along the diagonal but no pixel: every quad is
    shaded (each lane is its pixel's only fragment) and the bytes equal the unskipped draw."""
    out = []
    for hsr in (True, False):
        dev, ctx = create_device()
        ctx.hidden_surface_removal = hsr
        rt, _, _ = bind_targets(dev, ctx, 64, 48)
        srv = dev.create_shader_resource_view(Texture.from_image(checkerboard(8), mips=0))
        textured_quad(dev, ctx, srv, SamplerDesc(filter="MIN_MAG_MIP_POINT"))
        out.append((rt.raw.copy(), ctx.last_draw))
    (on, s_on), (off, s_off) = out
    assert np.array_equal(on, off)
    assert s_on.quads_shaded == s_off.quads_shaded == s_on.quads > 64 * 48 // 4


# --------------------------------------------------------------------------------------------
# blending


def _half_screen_quad(color):
    return np.array([[-1, 1, *color], [0, 1, *color], [-1, -1, *color], [0, -1, *color]])


@pytest.mark.parametrize("fmt", ["R8G8B8A8_UNORM", "R8G8B8A8_UNORM_SRGB"])
def test_alpha_blending_src_alpha_inv_src_alpha(fmt):
    """17.1: result = src * As + dst * (1 - As) for RGB, alpha ONE/ZERO; on an sRGB target the
    blend happens in linear space and the result is encoded to sRGB (17.4)."""
    dev, ctx = create_device()
    rt, rtv, _ = bind_targets(dev, ctx, 64, 32, fmt=fmt, clear=(0.0, 0.0, 1.0, 1.0))
    book_2d(dev, ctx, _half_screen_quad((1.0, 0.0, 0.0, 0.25)), topology="TRIANGLESTRIP")
    rtb = RenderTargetBlendDesc(blend_enable=True, src_blend="D3D11_BLEND_SRC_ALPHA",
                                dest_blend="D3D11_BLEND_INV_SRC_ALPHA", blend_op="D3D11_BLEND_OP_ADD",
                                src_blend_alpha="ONE", dest_blend_alpha="ZERO", blend_op_alpha="ADD")
    ctx.om_set_blend_state(dev.create_blend_state(BlendDesc(render_target=rtb)), None, 0xFFFFFFFF)
    ctx.draw(4, 0)
    keep(rtv, f"blend_{fmt.lower()}")
    img = rt.raw.astype(np.int64)
    expect = encode(fmt, np.array([0.25, 0.0, 0.75, 0.25], np.float32)).astype(np.int64)
    if fmt == "R8G8B8A8_UNORM":
        assert expect.tolist() == [64, 0, 191, 64]
    assert (img[:, :32] == expect).all()
    assert (img[:, 32:] == encode(fmt, np.array([0, 0, 1, 1], np.float32))).all()


def test_two_triangles_sharing_an_edge_cover_every_pixel_exactly_once():
    """3.4.2.1 top-left rule through the whole pipeline: a quad split along a diagonal that
    passes through pixel centres, drawn with additive blending (ONE/ONE): every pixel of the
    quad is written exactly once (64), none twice (128), none missed."""
    w, h = 64, 128
    dev, ctx = create_device()
    rt, rtv, _ = bind_targets(dev, ctx, w, h, clear=(0, 0, 0, 0))
    quad_px = np.array([[4.75, 7.0], [58.33984375, 13.80078125], [50.25, 98.0], [9.69140625, 110.26953125]])
    ndc = to_ndc(quad_px, w, h)
    color = (0.25, 0.25, 0.25, 0.25)
    book_2d(dev, ctx, np.concatenate([ndc, np.tile(color, (4, 1))], axis=1), [0, 1, 2, 0, 2, 3])
    add = RenderTargetBlendDesc(True, "ONE", "ONE", "ADD", "ONE", "ONE", "ADD")
    ctx.om_set_blend_state(dev.create_blend_state(BlendDesc(render_target=add)))
    ctx.draw_indexed(6, 0, 0)
    keep(rtv, "shared_edge")
    img = rt.raw[..., 0].astype(np.int64)
    ys, xs = np.mgrid[0:h, 0:w] + 0.5
    inside = np.ones((h, w), bool)
    for k in range(4):                                  # the convex quad's outer edges
        (x0, y0), (x1, y1) = quad_px[k], quad_px[(k + 1) % 4]
        e = (x1 - x0) * (ys - y0) - (y1 - y0) * (xs - x0)
        assert np.abs(e).min() > 1e-9                   # no centre on an outer edge
        inside &= e > 0
    diag = np.abs(2 * (xs - 4.5) - (ys - 6.5)) < 1e-12
    assert (diag & inside).sum() >= 40                  # many centres on the shared edge
    assert set(np.unique(img).tolist()) == {0, 64}
    assert np.array_equal(img == 64, inside)


# --------------------------------------------------------------------------------------------
# textures


def textured_quad(dev, ctx, srv, sampler: SamplerDesc, ps_shader: hlslpy.Shader | None = None):
    """Example4's rectangle (catalog ch2_09) as a full-target strip, tex (0,0) top-left; the
    book's texture shader unless ``ps_shader`` is given."""
    vs = dev.create_vertex_shader(listing("ch2_09_vs_tex_full.hlsl"))
    ps = dev.create_pixel_shader(ps_shader or listing("ch2_09_ps_texture.hlsl"))
    layout = dev.create_input_layout([
        InputElementDesc("POSITION", 0, "R32G32_FLOAT", 0, 0, PV, 0),
        InputElementDesc("COLOR", 0, "R32G32B32A32_FLOAT", 0, APPEND_ALIGNED_ELEMENT, PV, 0),
        InputElementDesc("TEXCOORD", 0, "R32G32_FLOAT", 0, APPEND_ALIGNED_ELEMENT, PV, 0)], vs)
    verts = np.array([[-1, 1, 1, 0, 0, 1, 0, 0], [-1, -1, 0, 1, 0, 1, 0, 1],
                      [1, 1, 0, 0, 1, 1, 1, 0], [1, -1, 1, 1, 0, 1, 1, 1]], np.float32)
    vb = dev.create_buffer(BufferDesc(verts.nbytes, "IMMUTABLE", "VERTEX_BUFFER"), SubresourceData(verts))
    cb = dev.create_buffer(BufferDesc(16, "DEFAULT", "CONSTANT_BUFFER"), SubresourceData(bytes(16)))
    ctx.ia_set_input_layout(layout)
    ctx.ia_set_vertex_buffers(0, [vb], [32], [0])
    ctx.ia_set_primitive_topology("TRIANGLESTRIP")
    ctx.vs_set_shader(vs)
    ctx.ps_set_shader(ps)
    ctx.vs_set_constant_buffers(0, [cb])
    ctx.ps_set_shader_resources(0, [srv])
    ctx.ps_set_samplers(0, [dev.create_sampler_state(sampler)])
    ctx.rs_set_state(dev.create_rasterizer_state(RasterizerDesc(cull_mode="none")))
    ctx.draw(4, 0)


def checkerboard(n: int) -> np.ndarray:
    yy, xx = np.mgrid[0:n, 0:n]
    c = ((xx + yy) % 2 * 255).astype(np.uint8)
    return np.stack([c, c, c, np.full_like(c, 255)], axis=-1)


def test_texture_one_to_one_point_sampling_returns_the_texels():
    """7.18: pixel centre (x + 0.5) / 32 addresses texel x of a 32x32 texture exactly, so a
    point-sampled full-target quad reproduces the image (alpha forced to 1 by the 2.9 PS)."""
    dev, ctx = create_device()
    rt, rtv, _ = bind_targets(dev, ctx, 32, 32)
    img = np.random.default_rng(7).integers(0, 256, (32, 32, 4), dtype=np.uint8)
    tex = Texture.from_image(img, mips=1)
    textured_quad(dev, ctx, dev.create_shader_resource_view(tex), SamplerDesc(filter="point"))
    keep(rtv, "texture_1to1")
    out = rt.raw
    assert np.array_equal(out[..., :3], img[..., :3])
    assert (out[..., 3] == 255).all()


@pytest.mark.parametrize("generate", ["from_image", "GenerateMips"])
def test_texture_minification_selects_the_mip_level(generate):
    """7.18.10/7.18.11: a 64x64 one-texel checkerboard drawn at 16x16 has LOD log2(64/16) = 2,
    so MIN_MAG_MIP_POINT reads mip 2, whose box-filtered texels are exactly 0.5 grey (128);
    with only mip 0 the same draw aliases to pure black and white."""
    board = checkerboard(64)
    dev, ctx = create_device()
    if generate == "from_image":
        tex = Texture.from_image(board, mips=0)
        srv = dev.create_shader_resource_view(tex)
    else:
        tex = dev.create_texture2d(Texture2DDesc(64, 64, 0, 1, "R8G8B8A8_UNORM",
                                                 bind_flags="SHADER_RESOURCE|RENDER_TARGET",
                                                 misc_flags="D3D11_RESOURCE_MISC_GENERATE_MIPS"))
        ctx.update_subresource(tex, 0, None, board, 64 * 4, 0)
        srv = dev.create_shader_resource_view(tex)
        ctx.generate_mips(srv)
    assert tex.mip_levels == 7
    rt, rtv, _ = bind_targets(dev, ctx, 16, 16)
    textured_quad(dev, ctx, srv, SamplerDesc(filter="MIN_MAG_MIP_POINT", address_u="wrap", address_v="wrap"))
    keep(rtv, f"texture_mips_{generate}")
    assert (rt.raw == [128, 128, 128, 255]).all()

    mip0 = dev.create_shader_resource_view(tex, ShaderResourceViewDesc(mip_levels=1))
    rt2, rtv2, _ = bind_targets(dev, ctx, 16, 16)
    textured_quad(dev, ctx, mip0, SamplerDesc(filter="MIN_MAG_MIP_POINT"))
    assert set(np.unique(rt2.raw[..., 0]).tolist()) <= {0, 255}


def test_srv_decodes_srgb_to_linear():
    """5.1 / 3.2.3.7: an R8G8B8A8_UNORM_SRGB texture is sampled as linear values."""
    img = np.full((4, 4, 4), [188, 128, 0, 255], np.uint8)
    tex = Texture.from_image(img, format="R8G8B8A8_UNORM_SRGB", mips=1)
    data = tex.subresources[0]
    assert data[0, 0].tolist() == [188, 128, 0, 255]                 # stored as the file's codes
    lin = tex.to_numpy()[0, 0]
    assert abs(lin[0] - 0.5029) < 1e-3 and abs(lin[1] - 0.2158) < 1e-3 and lin[3] == 1.0


# --------------------------------------------------------------------------------------------
# constant buffers through Map(WRITE_DISCARD)


def test_map_write_discard_updates_the_cbuffer_between_draws():
    """The 2.8/2.9 vertex shader colours vertices with cos(time0.x + ...): mapping the
    DYNAMIC constant buffer with WRITE_DISCARD between two draws changes the picture; a
    WRITE_DISCARD map that writes nothing leaves zeros (the old contents are gone)."""
    dev, ctx = create_device()
    rt, rtv, _ = bind_targets(dev, ctx, 16, 16)
    vs = dev.create_vertex_shader(listing("ch2_09_vs_tex_full.hlsl"))
    ps = dev.create_pixel_shader(listing("ch2_06_ps_color.hlsl"))
    layout = dev.create_input_layout([
        InputElementDesc("POSITION", 0, "R32G32_FLOAT", 0, 0, PV, 0),
        InputElementDesc("COLOR", 0, "R32G32B32A32_FLOAT", 0, APPEND_ALIGNED_ELEMENT, PV, 0),
        InputElementDesc("TEXCOORD", 0, "R32G32_FLOAT", 0, APPEND_ALIGNED_ELEMENT, PV, 0)], vs)
    red = [1, 0, 0, 1]
    verts = np.array([[-1, 1, *red, 0, 0], [-1, -1, *red, 0, 1], [1, 1, *red, 1, 0], [1, -1, *red, 1, 1]],
                     np.float32)
    vb = dev.create_buffer(BufferDesc(verts.nbytes, "DEFAULT", "VERTEX_BUFFER"), SubresourceData(verts))
    cb = dev.create_buffer(BufferDesc(16, "DYNAMIC", "CONSTANT_BUFFER", "WRITE"))
    ctx.ia_set_input_layout(layout)
    ctx.ia_set_vertex_buffers(0, [vb], [32], [0])
    ctx.ia_set_primitive_topology("TRIANGLESTRIP")
    ctx.vs_set_shader(vs)
    ctx.ps_set_shader(ps)
    ctx.vs_set_constant_buffers(0, [cb])
    ctx.rs_set_state(dev.create_rasterizer_state(RasterizerDesc(cull_mode="none")))

    def expected(t: float) -> list[int]:
        t32 = np.float32(t)
        rgb = [np.cos(t32 + np.float32(3.14)), np.cos(np.float32(0.5) * t32), np.cos(np.float32(0.25) * t32)]
        return unorm8(np.array(rgb, np.float32) * np.float32(0.5) + np.float32(0.5)).tolist() + [255]

    pictures = []
    for t in (0.0, np.pi, None):
        m = ctx.map(cb, 0, "WRITE_DISCARD")
        if t is not None:
            m.write(np.array([t, 0, 0, 0], np.float32))
        ctx.unmap(cb, 0)
        ctx.draw(4, 0)
        pictures.append(rt.raw.astype(np.int64).copy())
    keep(rtv, "map_write_discard")
    for pic, t in zip(pictures, (0.0, np.pi, 0.0), strict=True):
        assert (np.abs(pic - expected(t)) <= 1).all(), (t, pic[0, 0], expected(t))
    assert pictures[0][0, 0, 1] == 255 and pictures[1][0, 0, 0] == 255


# --------------------------------------------------------------------------------------------
# interpolation, system values, instancing


INTERP_VS = """
struct VSIn { float4 pos : POSITION; float4 col : COLOR0; };
struct VSOut {
    float4 pos : SV_Position;
    float4 flat : COLOR0;
    float4 np : COLOR1;
    float4 lin : COLOR2;
};
VSOut main(VSIn i) { VSOut o; o.pos = i.pos; o.flat = i.col; o.np = i.col; o.lin = i.col; return o; }
"""
INTERP_PS = """
struct PSIn {
    float4 pos : SV_Position;
    nointerpolation float4 flat : COLOR0;
    noperspective float4 np : COLOR1;
    float4 lin : COLOR2;
    bool front : SV_IsFrontFace;
    uint pid : SV_PrimitiveID;
};
struct PSOut { float4 a : SV_Target0; float4 b : SV_Target1; float4 c : SV_Target2; float4 d : SV_Target3; };
PSOut main(PSIn i) {
    PSOut o;
    o.a = i.pos; o.b = i.flat; o.c = float4(i.np.xy, i.lin.xy); o.d = float4(i.front ? 1 : 0, i.pid, 0, 0);
    return o;
}
"""


def test_interpolation_modes_and_system_values():
    """16.3 SV_Position = (x + 0.5, y + 0.5, z, 1 / interpolated 1/w); 16.4 nointerpolation
    takes the leading vertex (8.14), noperspective is screen-linear, linear is perspective
    correct; 15.12 SV_IsFrontFace; 8.17 SV_PrimitiveID; four render targets (17.14)."""
    w, h = 64, 64
    dev, ctx = create_device()
    vs = dev.create_vertex_shader(hlslpy.compile(INTERP_VS, profile="vs_5_0"))
    ps = dev.create_pixel_shader(hlslpy.compile(INTERP_PS, profile="ps_5_0"))
    layout = dev.create_input_layout([InputElementDesc("POSITION", 0, "R32G32B32A32_FLOAT", 0, 0),
                                      InputElementDesc("COLOR", 0, "R32G32B32A32_FLOAT", 0, APPEND_ALIGNED_ELEMENT)], vs)
    rts = [dev.create_texture2d(Texture2DDesc(w, h, format="R32G32B32A32_FLOAT", bind_flags="RENDER_TARGET"))
           for _ in range(4)]
    rtvs = [dev.create_render_target_view(t) for t in rts]
    ctx.om_set_render_targets(4, rtvs, None)
    ctx.rs_set_viewports(1, [Viewport(0, 0, w, h)])
    for v in rtvs:
        ctx.clear_render_target_view(v, (-1, -1, -1, -1))
    # triangle 0 clockwise on screen (front), with w = 1, 2, 4; triangle 1 counter-clockwise
    tri0_px = np.array([[4.0, 4.0], [60.0, 4.0], [4.0, 60.0]])
    tri1_px = np.array([[62.0, 8.0], [62.0, 62.0], [8.0, 62.0]])[[0, 2, 1]]
    ws = np.array([1.0, 2.0, 4.0])
    rows = []
    for tri, wv, z in ((tri0_px, ws, 0.25), (tri1_px, np.ones(3), 0.5)):
        ndc = to_ndc(tri, w, h)
        for k in range(3):
            col = [k == 0, k == 1, k == 2, 1.0]
            rows.append([ndc[k, 0] * wv[k], ndc[k, 1] * wv[k], z * wv[k], wv[k], *col])
    verts = np.array(rows, np.float32)
    vb = dev.create_buffer(BufferDesc(verts.nbytes, "DEFAULT", "VERTEX_BUFFER"), SubresourceData(verts))
    ctx.ia_set_input_layout(layout)
    ctx.ia_set_vertex_buffers(0, [vb], [32], [0])
    ctx.ia_set_primitive_topology("TRIANGLELIST")
    ctx.vs_set_shader(vs)
    ctx.ps_set_shader(ps)
    ctx.rs_set_state(dev.create_rasterizer_state(RasterizerDesc(cull_mode="none")))
    ctx.draw(6, 0)
    a, b, c, d = (r.to_numpy() for r in rts)
    keep(rtvs[2], "interpolation_noperspective_linear")

    ys, xs = np.mgrid[0:h, 0:w] + 0.5
    lam0 = barycentrics(xs, ys, tri0_px)
    in0 = (lam0 > 1e-6).all(-1)
    lam1 = barycentrics(xs, ys, tri1_px)
    in1 = (lam1 > 1e-6).all(-1) & ~in0
    assert in0.sum() > 1000 and in1.sum() > 500
    # SV_Position
    assert np.array_equal(a[in0][:, :2], np.stack([xs[in0], ys[in0]], -1))
    assert np.allclose(a[in1][:, 2], 0.5) and np.allclose(a[in1][:, 3], 1.0)
    inv_w = lam0 @ (1 / ws)
    assert np.allclose(a[in0][:, 3], 1 / inv_w[in0], rtol=1e-5)
    assert np.allclose(a[in0][:, 2], 0.25, atol=1e-6)             # z/w = 0.25 at every vertex
    # nointerpolation: the leading vertex (vertex 0 of each triangle) is red
    assert (b[in0] == [1, 0, 0, 1]).all() and (b[in1] == [1, 0, 0, 1]).all()
    # noperspective = screen barycentrics; linear = perspective-correct ones
    assert np.allclose(c[in0][:, :2], lam0[in0][:, :2], atol=2e-6)
    persp = lam0 / ws
    persp /= persp.sum(-1, keepdims=True)
    assert np.allclose(c[in0][:, 2:], persp[in0][:, :2], atol=2e-6)
    assert not np.allclose(c[in0][:, 2:], c[in0][:, :2], atol=1e-2)
    # facing and primitive id
    assert (d[in0][:, :2] == [1, 0]).all() and (d[in1][:, :2] == [0, 1]).all()
    assert (a[~(in0 | in1) & ((lam0 < -1e-6).any(-1)) & ((lam1 < -1e-6).any(-1))] == -1).all()


INSTANCE_VS = """
struct VSIn { float2 pos : POSITION; float2 offset : OFFSET; uint iid : SV_InstanceID; };
struct VSOut { float4 pos : SV_Position; nointerpolation float4 col : COLOR0; };
VSOut main(VSIn i) {
    VSOut o;
    o.pos = float4(i.pos + i.offset, 0, 1);
    o.col = float4(i.iid == 0 ? 1 : 0, i.iid == 1 ? 1 : 0, 0, 1);
    return o;
}
"""
INSTANCE_PS = """
struct PSIn { float4 pos : SV_Position; nointerpolation float4 col : COLOR0; };
float4 main(PSIn i) : SV_Target { return i.col; }
"""


def test_draw_instanced_per_instance_data_and_sv_instanceid():
    """8.4.1: per-instance elements step once per instance (step rate 1); SV_InstanceID
    counts instances (8.18)."""
    dev, ctx = create_device()
    rt, rtv, _ = bind_targets(dev, ctx, 64, 32)
    vs = dev.create_vertex_shader(hlslpy.compile(INSTANCE_VS, profile="vs_5_0"))
    ps = dev.create_pixel_shader(hlslpy.compile(INSTANCE_PS, profile="ps_5_0"))
    layout = dev.create_input_layout([
        InputElementDesc("POSITION", 0, "R32G32_FLOAT", 0, 0, "D3D11_INPUT_PER_VERTEX_DATA", 0),
        InputElementDesc("OFFSET", 0, "R32G32_FLOAT", 1, 0, "D3D11_INPUT_PER_INSTANCE_DATA", 1)], vs)
    tri = np.array([[-0.4, 0.8], [0.4, -0.8], [-0.4, -0.8]], np.float32)
    offsets = np.array([[-0.5, 0.0], [0.5, 0.0]], np.float32)
    vb0 = dev.create_buffer(BufferDesc(tri.nbytes, "DEFAULT", "VERTEX_BUFFER"), SubresourceData(tri))
    vb1 = dev.create_buffer(BufferDesc(offsets.nbytes, "DEFAULT", "VERTEX_BUFFER"), SubresourceData(offsets))
    ctx.ia_set_input_layout(layout)
    ctx.ia_set_vertex_buffers(0, 2, [vb0, vb1], [8, 8], [0, 0])
    ctx.ia_set_primitive_topology("TRIANGLELIST")
    ctx.vs_set_shader(vs)
    ctx.ps_set_shader(ps)
    ctx.rs_set_state(dev.create_rasterizer_state(RasterizerDesc(cull_mode="none")))
    ctx.draw_instanced(3, 2, 0, 0)
    keep(rtv, "instanced")
    img = rt.raw.astype(np.int64)
    left, right = img[:, :32], img[:, 32:]
    red = (left == [255, 0, 0, 255]).all(-1).sum()
    green = (right == [0, 255, 0, 255]).all(-1).sum()
    assert red > 100 and red == green
    assert not (left == [0, 255, 0, 255]).all(-1).any() and not (right == [255, 0, 0, 255]).all(-1).any()
    assert ctx.last_draw.vertices_shaded == 6


# --------------------------------------------------------------------------------------------
# misuse, worded like the debug layer


def test_unbound_constant_buffer_the_shader_reads_is_an_error():
    """#350 DEVICE_DRAW_CONSTANT_BUFFER_NOT_SET: D3D11 reads zeros and warns; hlslpy stops
    (strict) unless create_device(strict=False), which warns and reads zeros."""
    ctx, rt, _, _ = draw_cube(0.0)                     # a working set-up, then unbind b0
    ctx.vs_set_constant_buffers(0, [None])
    with pytest.raises(PipelineError, match=r"Constant Buffer to be bound to slot 0.*#350"):
        ctx.draw_indexed(36, 0, 0)

    dev, lax = create_device(strict=False)
    lax.state = ctx.state
    lax.clear_render_target_view(ctx.state.render_targets[0], (0, 0, 0, 1))
    with pytest.warns(PipelineWarning, match="#350"):
        lax.draw_indexed(36, 0, 0)
    assert (rt.raw[..., :3] == 0).all()                # every vertex at the origin: nothing drawn


def test_input_layout_missing_a_vertex_shader_input_is_an_error():
    """CreateInputLayout #163 MISSINGELEMENT: the 2.5 VS reads COLOR0, the layout has only
    POSITION."""
    dev, _ = create_device()
    vs = dev.create_vertex_shader(listing("ch2_05_vs_passthrough.hlsl"))
    with pytest.raises(PipelineError, match=r"'COLOR'/0.*#163: CREATEINPUTLAYOUT_MISSINGELEMENT"):
        dev.create_input_layout([InputElementDesc("POSITION", 0, "R32G32_FLOAT", 0, 0, PV, 0)], vs)


def test_vertex_buffer_too_small_warns_and_reads_zero():
    """8.19.2: a vertex past the end of the buffer reads 0 in every component its format has,
    with the debug layer's warning #356.  The third vertex becomes (0, 0) with colour
    (0, 0, 0, 0): the triangle's bottom-right corner is pulled to the centre, black."""
    dev, ctx = create_device()
    rt, rtv, _ = bind_targets(dev, ctx, 80, 60, clear=(0, 0, 1, 1))
    verts = np.array([[0.0, 0.8, 1, 0, 0, 1], [-0.6, -0.8, 0, 1, 0, 1]])
    book_2d(dev, ctx, verts, [0, 1, 2])
    with pytest.warns(PipelineWarning, match=r"#356: DEVICE_DRAW_VERTEX_BUFFER_TOO_SMALL"):
        ctx.draw_indexed(3, 0, 0)
    keep(rtv, "vertex_buffer_too_small")
    img = rt.raw.astype(np.int64)
    tri_px = np.array([[40.0, 6.0], [16.0, 54.0], [40.0, 30.0]])      # v2 read as (0, 0)
    ys, xs = np.mgrid[0:60, 0:80] + 0.5
    lam = barycentrics(xs, ys, tri_px)
    inside, outside = (lam > 1e-9).all(-1), (lam < -1e-9).any(-1)
    colours = np.array([[1, 0, 0, 1], [0, 1, 0, 1], [0, 0, 0, 0]], float)   # v2 colour 0 too
    ref = unorm8(lam @ colours)
    assert inside.sum() > 200
    assert np.abs(img[inside] - ref[inside]).max() <= 1
    assert (img[outside] == [0, 0, 255, 255]).all()     # also where v2 used to be (64, 54)


def test_draw_without_vertex_shader_and_unbound_srv_are_errors():
    dev, ctx = create_device()
    bind_targets(dev, ctx, 8, 8)
    with pytest.raises(PipelineError, match="#341: DEVICE_DRAW_VERTEX_SHADER_NOT_SET"):
        ctx.draw(3, 0)
    img = checkerboard(8)
    srv = dev.create_shader_resource_view(Texture.from_image(img, mips=1))
    textured_quad(dev, ctx, srv, SamplerDesc())
    ctx.ps_set_shader_resources(0, [None])
    with pytest.raises(PipelineError, match="Shader Resource View at Slot 0.*#353"):
        ctx.draw(4, 0)


def test_map_rules_of_d3d11_usage():
    """Map on a DEFAULT buffer, MAP_WRITE on a DYNAMIC one, double maps and unmapped unmaps
    are the debug layer's RESOURCE_MANIPULATION errors; drawing with a mapped buffer bound is
    #364."""
    dev, ctx = create_device()
    dflt = dev.create_buffer(BufferDesc(16, "DEFAULT", "CONSTANT_BUFFER"))
    dyn = dev.create_buffer(BufferDesc(16, "DYNAMIC", "CONSTANT_BUFFER", "WRITE"))
    with pytest.raises(PipelineError, match="not created as D3D11_USAGE_DYNAMIC.*#2097210"):
        ctx.map(dflt, 0, "WRITE_DISCARD")
    with pytest.raises(PipelineError, match="MAP_WRITE access.*#2097210"):
        ctx.map(dyn, 0, "WRITE")
    ctx.map(dyn, 0, "WRITE_DISCARD")
    with pytest.raises(PipelineError, match="#2097213"):
        ctx.map(dyn, 0, "WRITE_DISCARD")
    ctx.unmap(dyn, 0)
    with pytest.raises(PipelineError, match="#2097218"):
        ctx.unmap(dyn, 0)
    with pytest.raises(PipelineError, match="#66: CREATEBUFFER_INVALIDDIMENSIONS"):
        dev.create_buffer(BufferDesc(20, "DEFAULT", "CONSTANT_BUFFER"))
    with pytest.raises(PipelineError, match="#65: CREATEBUFFER_INVALIDINITIALDATA"):
        dev.create_buffer(BufferDesc(16, "IMMUTABLE", "VERTEX_BUFFER"))


def test_srv_format_casting_and_depth_textures():
    """A depth buffer is sampled through a typeless resource: R24G8_TYPELESS with a
    D24_UNORM_S8_UINT DSV and an R24_UNORM_X8_TYPELESS SRV; viewing a typed resource in
    another format is #127."""
    dev, ctx = create_device()
    tex = dev.create_texture2d(Texture2DDesc(8, 8, format="R24G8_TYPELESS",
                                             bind_flags="DEPTH_STENCIL|SHADER_RESOURCE"))
    dsv = dev.create_depth_stencil_view(tex, DepthStencilViewDesc(format="D24_UNORM_S8_UINT"))
    ctx.clear_depth_stencil_view(dsv, "DEPTH", 0.25, 0)
    srv = dev.create_shader_resource_view(tex, ShaderResourceViewDesc(format="R24_UNORM_X8_TYPELESS"))
    data = srv.texture_data()
    assert data.kind == "unorm" and data.bits == 24
    assert np.allclose(data.level(0, 0)[..., 0], round(0.25 * (2**24 - 1)) / (2**24 - 1))
    rgba = dev.create_texture2d(Texture2DDesc(4, 4, format="R8G8B8A8_UNORM"))
    with pytest.raises(PipelineError, match="#127"):
        dev.create_shader_resource_view(rgba, ShaderResourceViewDesc(format="R8G8B8A8_UNORM_SRGB"))


def test_save_png_writes_what_the_target_holds(tmp_path):
    dev, ctx = create_device()
    rt, rtv, _ = bind_targets(dev, ctx, 8, 4, clear=(0.25, 0.5, 1.0, 1.0))
    save_png(rtv, tmp_path / "clear.png")
    from PIL import Image

    with Image.open(tmp_path / "clear.png") as im:
        px = np.asarray(im)
    assert px.shape == (4, 8, 3) and (px == [64, 128, 255]).all()
    t = Texture.from_image(tmp_path / "clear.png", mips=0)
    assert t.mip_levels == 4 and (t.raw[..., :3] == [64, 128, 255]).all()


def test_warnings_are_collected_on_the_device():
    dev, ctx = create_device()
    rt, rtv, _ = bind_targets(dev, ctx, 16, 16)
    vb = book_2d(dev, ctx, np.zeros((1, 6)), [0, 1, 2])
    assert vb.byte_width == 24
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", PipelineWarning)
        ctx.draw_indexed(3, 0, 0)
    assert any("#356" in m for m in dev.messages)
    assert Format.R8G8B8A8_UNORM is rt.format


# --------------------------------------------------------------------------------------------
# rasterizer state through the pipeline


def test_scissor_rect_limits_the_triangle():
    """15.7: with ScissorEnable only pixels inside RSSetScissorRects' rectangle are drawn;
    without ScissorEnable the rectangle is ignored."""
    w, h = 80, 60
    dev, ctx = create_device()
    rt, rtv, _ = bind_targets(dev, ctx, w, h)
    verts = np.array([[0.0, 0.8, 1, 0, 0, 1], [-0.6, -0.8, 0, 1, 0, 1], [0.6, -0.8, 0, 0, 1, 1]])
    book_2d(dev, ctx, verts, [0, 1, 2])
    ctx.rs_set_scissor_rects(1, [(30, 20, 50, 45)])
    ctx.draw_indexed(3, 0, 0)
    full = (rt.raw[..., :3] != 0).any(-1)
    ctx.clear_render_target_view(rtv, (0, 0, 0, 1))
    ctx.rs_set_state(dev.create_rasterizer_state(RasterizerDesc(cull_mode="none", scissor_enable=True)))
    ctx.draw_indexed(3, 0, 0)
    keep(rtv, "scissor")
    cut = (rt.raw[..., :3] != 0).any(-1)
    rect = np.zeros((h, w), bool)
    rect[20:45, 30:50] = True
    assert full.sum() > cut.sum() > 100
    assert np.array_equal(cut, full & rect)


def _flat_quad(x0: float, x1: float, z: float, color) -> np.ndarray:
    return np.array([[x0, 1, z, *color], [x1, 1, z, *color], [x0, -1, z, *color], [x1, -1, z, *color]],
                    np.float32)


FLAT_VS = """
struct VSIn { float3 pos : POSITION; float4 col : COLOR0; };
struct VSOut { float4 pos : SV_Position; float4 col : COLOR0; };
VSOut main(VSIn i) { VSOut o; o.pos = float4(i.pos, 1); o.col = i.col; return o; }
"""


def _flat_setup(dev, ctx):
    vs = dev.create_vertex_shader(hlslpy.compile(FLAT_VS, profile="vs_5_0"))
    ps = dev.create_pixel_shader(listing("ch2_06_ps_color.hlsl"))
    layout = dev.create_input_layout([InputElementDesc("POSITION", 0, "R32G32B32_FLOAT", 0, 0),
                                      InputElementDesc("COLOR", 0, "R32G32B32A32_FLOAT", 0, APPEND_ALIGNED_ELEMENT)], vs)
    ctx.ia_set_input_layout(layout)
    ctx.ia_set_primitive_topology("TRIANGLESTRIP")
    ctx.vs_set_shader(vs)
    ctx.ps_set_shader(ps)

    def draw(verts: np.ndarray) -> None:
        vb = dev.create_buffer(BufferDesc(verts.nbytes, "DEFAULT", "VERTEX_BUFFER"), SubresourceData(verts))
        ctx.ia_set_vertex_buffers(0, [vb], [28], [0])
        ctx.draw(4, 0)

    return draw


def test_depth_bias_resolves_coplanar_surfaces():
    """15.10: a second quad at the same depth fails DepthFunc LESS; with DepthBias -16 (in
    units of 1/(2^24 - 1) for D24) it is nearer and wins."""
    dev, ctx = create_device()
    rt, rtv, dsv = bind_targets(dev, ctx, 16, 16, depth="D24_UNORM_S8_UINT")
    draw = _flat_setup(dev, ctx)
    ctx.rs_set_state(dev.create_rasterizer_state(RasterizerDesc(cull_mode="none")))
    draw(_flat_quad(-1, 1, 0.5, (1, 0, 0, 1)))
    draw(_flat_quad(-1, 1, 0.5, (0, 1, 0, 1)))
    assert (rt.raw == [255, 0, 0, 255]).all()
    ctx.rs_set_state(dev.create_rasterizer_state(RasterizerDesc(cull_mode="none", depth_bias=-16)))
    draw(_flat_quad(-1, 0, 0.5, (0, 1, 0, 1)))
    keep(rtv, "depth_bias")
    assert (rt.raw[:, :8] == [0, 255, 0, 255]).all() and (rt.raw[:, 8:] == [255, 0, 0, 255]).all()
    d = dsv.to_numpy()
    assert np.allclose(d[:, :8], (round(0.5 * (2**24 - 1)) - 16) / (2**24 - 1))


def test_depth_clip_disabled_clamps_to_the_viewport_depth_range():
    """15.4 / 17.10: with DepthClipEnable FALSE a quad beyond the far plane (z = 1.5) is still
    drawn, its depth clamped to MaxDepth; with depth clip on it is clipped away."""
    dev, ctx = create_device()
    rt, rtv, dsv = bind_targets(dev, ctx, 8, 8, depth="D32_FLOAT")
    ctx.clear_depth_stencil_view(dsv, "DEPTH", 1.0, 0)
    ctx.om_set_depth_stencil_state(dev.create_depth_stencil_state(DepthStencilDesc(depth_func="LESS_EQUAL")), 0)
    draw = _flat_setup(dev, ctx)
    ctx.rs_set_state(dev.create_rasterizer_state(RasterizerDesc(cull_mode="none")))
    draw(_flat_quad(-1, 1, 1.5, (1, 1, 0, 1)))
    assert (rt.raw[..., :3] == 0).all()
    ctx.rs_set_state(dev.create_rasterizer_state(RasterizerDesc(cull_mode="none", depth_clip_enable=False)))
    draw(_flat_quad(-1, 1, 1.5, (1, 1, 0, 1)))
    assert (rt.raw == [255, 255, 0, 255]).all() and (dsv.to_numpy() == 1.0).all()


def test_back_face_culling_is_the_default_state():
    """D3D11's default rasterizer state culls back faces; front faces are clockwise on the
    render target unless FrontCounterClockwise."""
    dev, ctx = create_device()
    rt, rtv, _ = bind_targets(dev, ctx, 32, 32)
    verts = np.array([[0.0, 0.8, 1, 1, 1, 1], [-0.6, -0.8, 1, 1, 1, 1], [0.6, -0.8, 1, 1, 1, 1]])
    book_2d(dev, ctx, verts, [0, 1, 2])                 # (top, bottom-left, bottom-right): CCW
    ctx.rs_set_state(None)
    ctx.draw_indexed(3, 0, 0)
    assert (rt.raw[..., 0] == 0).all()
    ctx.rs_set_state(dev.create_rasterizer_state(RasterizerDesc(front_counter_clockwise=True)))
    ctx.draw_indexed(3, 0, 0)
    assert (rt.raw[..., 0] == 255).sum() > 100


def test_points_and_lines_through_the_pipeline():
    """3.4.6: a point lights the one pixel whose centre lies in the 1x1 square around it;
    3.4.3: a horizontal line lights the pixels its diamond-exit rule selects, end excluded."""
    w, h = 16, 8
    dev, ctx = create_device()
    rt, rtv, _ = bind_targets(dev, ctx, w, h)
    pts_px = np.array([[3.5, 2.5], [10.2, 5.9]])
    ndc = to_ndc(pts_px, w, h)
    book_2d(dev, ctx, np.concatenate([ndc, [[1, 0, 0, 1], [0, 1, 0, 1]]], axis=1), topology="POINTLIST")
    ctx.draw(2, 0)
    lit = np.argwhere((rt.raw[..., :3] != 0).any(-1))
    assert lit.tolist() == [[2, 3], [5, 10]]
    assert rt.raw[2, 3].tolist() == [255, 0, 0, 255] and rt.raw[5, 10].tolist() == [0, 255, 0, 255]

    ctx.clear_render_target_view(rtv, (0, 0, 0, 1))
    line_px = np.array([[1.5, 4.5], [12.5, 4.5]])
    book_2d(dev, ctx, np.concatenate([to_ndc(line_px, w, h), [[1, 1, 1, 1], [1, 1, 1, 1]]], axis=1),
            topology="LINELIST")
    ctx.draw(2, 0)
    keep(rtv, "line")
    lit = np.argwhere((rt.raw[..., :3] != 0).any(-1))
    assert lit.tolist() == [[4, x] for x in range(1, 12)]


def test_unsupported_stages_are_clear_errors():
    """A line-input geometry shader under a triangle-list topology is the debug layer's #360 (13.10)."""
    dev, ctx = create_device()
    bind_targets(dev, ctx, 8, 8)
    verts = np.array([[0.0, 0.8, 1, 0, 0, 1], [-0.6, -0.8, 0, 1, 0, 1], [0.6, -0.8, 0, 0, 1, 1]])
    book_2d(dev, ctx, verts, [0, 1, 2])
    gs = dev.create_geometry_shader(listing("ch2_07_gs_thick_line.hlsl"))
    ctx.gs_set_shader(gs)
    assert ctx.state.gs is gs
    with pytest.raises(PipelineError, match="#360: DEVICE_DRAW_GS_INPUT_PRIMITIVE_MISMATCH"):
        ctx.draw_indexed(3, 0, 0)
    with pytest.raises(PipelineError, match="#193"):
        dev.create_pixel_shader(listing("ch2_05_vs_passthrough.hlsl"))


def test_strip_cut_index_restarts_the_strip():
    """8.12: in an indexed draw the cut value 0xFFFFFFFF (R32_UINT) ends the strip, so two
    separate quads are drawn and the gap between them stays empty; DrawIndexedInstanced with
    one instance draws the same."""
    w, h = 32, 8
    dev, ctx = create_device()
    rt, rtv, _ = bind_targets(dev, ctx, w, h)
    quads = []
    for x0, x1 in ((2, 12), (20, 30)):
        quads += [[x0, 0], [x1, 0], [x0, 8], [x1, 8]]
    ndc = to_ndc(np.array(quads, float), w, h)
    book_2d(dev, ctx, np.concatenate([ndc, np.tile([1, 1, 1, 1], (8, 1))], axis=1),
            [0, 1, 2, 3, 0xFFFFFFFF, 4, 5, 6, 7], topology="TRIANGLESTRIP")
    ctx.draw_indexed(9, 0, 0)
    lit = (rt.raw[..., 0] == 255)
    expect = np.zeros((h, w), bool)
    expect[:, 2:12] = expect[:, 20:30] = True
    assert np.array_equal(lit, expect)
    assert ctx.last_draw.primitives == 4 and ctx.last_draw.vertices_shaded == 8
    ctx.clear_render_target_view(rtv, (0, 0, 0, 1))
    ctx.draw_indexed_instanced(9, 1, 0, 0, 0)
    assert np.array_equal(rt.raw[..., 0] == 255, expect)
