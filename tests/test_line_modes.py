"""The three line algorithms of D3D11.3, named after the rules they check.

§15.14.1 chooses the algorithm from MultisampleEnable and AntialiasedLineEnable; §3.4.3 aliased
lines are tested in test_raster.py.  §3.4.5 quadrilateral lines are a 1.4-wide rectangle drawn
with the triangle rules (pixel centres, top-left rule); §3.4.4 alpha-antialiased lines a
1.0-wide rectangle whose pixel coverage (here: the exact area, the rule documented in
hlslpy.pipeline.raster._alpha_lines) is multiplied into o0.a.  Expected values are computed
independently (point-in-rectangle at pixel centres, polygon areas by hand).  Pictures go to
``$TMPDIR/hlslpy_test_line_modes``.
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np
import pytest
from test_pipeline2 import color_target, px_to_ndc, vbuffer
from test_raster import covered_set, lane_of, screen_tris

import hlslpy
from hlslpy.pipeline.clip import Viewport
from hlslpy.pipeline.context import create_device
from hlslpy.pipeline.raster import (
    Fragments,
    line_mode,
    rasterize_lines,
    rasterize_triangles,
    rasterize_wireframe,
)
from hlslpy.pipeline.resources import save_png
from hlslpy.pipeline.states import BlendDesc, RasterizerDesc, RenderTargetBlendDesc

F32 = np.float32
OUT = Path(tempfile.gettempdir()) / "hlslpy_test_line_modes"
QUAD = "quadrilateral"
ALPHA = "alpha_antialiased"


def lines_of(*segments, z=(0.5, 0.5), inv_w=(1.0, 1.0)) -> np.ndarray:
    """(L, 2, 4) render-target lines from ((x0, y0), (x1, y1)) pixel positions."""
    out = np.empty((len(segments), 2, 4), F32)
    for i, (p0, p1) in enumerate(segments):
        out[i, 0] = (*p0, z[0], inv_w[0])
        out[i, 1] = (*p1, z[1], inv_w[1])
    return out


def coverage_image(fr: Fragments, w: int, h: int) -> np.ndarray:
    """Per pixel: the summed alpha coverage (alpha lines) or the number of covering lanes."""
    img = np.zeros((h, w))
    c = np.asarray(fr.coverage)
    val = np.ones(c.shape) if fr.alpha is None else np.asarray(fr.alpha, np.float64)
    np.add.at(img, (np.asarray(fr.y)[c], np.asarray(fr.x)[c]), val[c])
    return img


def inside_rectangle(p0, p1, width: float, w: int, h: int) -> np.ndarray:
    """Pixel centres strictly inside the rectangle around p0-p1 (float64), and a margin mask of
    centres within 0.01 of its border (where 16.8 snapping of the corners may decide)."""
    ys, xs = np.mgrid[0:h, 0:w] + 0.5
    d = np.subtract(p1, p0, dtype=np.float64)
    length = np.hypot(*d)
    u = ((xs - p0[0]) * d[0] + (ys - p0[1]) * d[1]) / length
    v = (-(xs - p0[0]) * d[1] + (ys - p0[1]) * d[0]) / length
    dist = np.minimum.reduce([u, length - u, width / 2 - v, width / 2 + v])
    return dist > 0, np.abs(dist) < 0.01


# --------------------------------------------------------------------------------------------
# §15.14.1: which algorithm


def test_15_14_1_line_state_table():
    assert line_mode(False, False) == "aliased"
    assert line_mode(False, True) == ALPHA
    assert line_mode(True, False) == QUAD
    assert line_mode(True, True) == QUAD


def test_unknown_line_mode_is_a_clear_error():
    with pytest.raises(ValueError, match="mode must be one of"):
        rasterize_lines(lines_of(((1, 1), (5, 5))), width=8, height=8, mode="smooth")


# --------------------------------------------------------------------------------------------
# §3.4.5 quadrilateral lines


def test_3_4_5_horizontal_quadrilateral_line_ends_follow_the_top_left_rule():
    # rectangle x in [2.5, 6.5], y in [7.8, 9.2]: the left end (a left edge) includes the centre
    # x = 2.5 on it, the right end excludes x = 6.5; only row 8 has its centre inside.
    fr = rasterize_lines(lines_of(((2.5, 8.5), (6.5, 8.5))), width=16, height=16, mode=QUAD)
    assert covered_set(fr) == {(x, 8) for x in range(2, 6)}
    # through the rows' boundary, 1.4 wide: both rows 7 and 8 (centres 0.5 from the line)
    fr = rasterize_lines(lines_of(((2.0, 8.0), (9.0, 8.0))), width=16, height=16, mode=QUAD)
    assert covered_set(fr) == {(x, y) for x in range(2, 9) for y in (7, 8)}


def test_3_4_5_vertical_quadrilateral_line_top_end_included_bottom_excluded():
    # x in [9.8, 11.2] (column 10), y in [2.5, 7.5]: the top edge is a "top" edge (3.4.2.1)
    fr = rasterize_lines(lines_of(((10.5, 2.5), (10.5, 7.5))), width=16, height=16, mode=QUAD)
    assert covered_set(fr) == {(10, y) for y in range(2, 7)}
    rev = rasterize_lines(lines_of(((10.5, 7.5), (10.5, 2.5))), width=16, height=16, mode=QUAD)
    assert covered_set(rev) == covered_set(fr)           # a rectangle has no direction


def test_3_4_5_diagonal_quadrilateral_line_is_its_rectangle_at_pixel_centres():
    # 45 degrees through pixel centres: the neighbours' centres are 1/sqrt(2) > 0.7 away
    fr = rasterize_lines(lines_of(((2.5, 2.5), (12.5, 12.5))), width=16, height=16, mode=QUAD)
    assert covered_set(fr) == {(i, i) for i in range(2, 12)}
    # any direction: exactly the centres inside the 1.4-wide rectangle (away from its border)
    w, h = 48, 40
    for p0, p1 in (((3.2, 5.7), (44.9, 31.3)), ((40.1, 2.2), (30.4, 37.8)), ((5.0, 30.0), (43.0, 26.0))):
        fr = rasterize_lines(lines_of((p0, p1)), width=w, height=h, mode=QUAD)
        got = coverage_image(fr, w, h)
        inside, margin = inside_rectangle(p0, p1, 1.4, w, h)
        assert got.max() == 1                              # two triangles, no double cover
        assert np.array_equal((got > 0) & ~margin, inside & ~margin), (p0, p1)
        assert inside.sum() > 40


def test_3_4_5_attributes_duplicated_at_the_ends_vary_along_the_length_only():
    """"The attributes at each end of the line are duplicated for the 2 vertices at each end of
    the rectangle": z and the perspective-correct weights depend on the position along the
    line, not across it (rows 7 and 8 of a line along y = 8 agree)."""
    scr = lines_of(((2.0, 8.0), (10.0, 8.0)), z=(0.2, 0.6), inv_w=(1.0, 0.5))
    fr = rasterize_lines(scr, width=16, height=16, mode=QUAD)
    assert fr.bary.shape[1:] == (4, 2) and fr.front_face.all()       # 15.12: lines are front
    for x in range(2, 10):
        t = (x + 0.5 - 2.0) / 8.0
        (qa, la), (qb, lb) = lane_of(fr, x, 7), lane_of(fr, x, 8)
        assert fr.coverage[qa, la] and fr.coverage[qb, lb]
        for arr in (fr.z, fr.w):
            assert arr[qa, la] == arr[qb, lb]
        np.testing.assert_allclose(fr.z[qa, la], 0.2 + 0.4 * t, atol=2e-7)
        np.testing.assert_allclose(fr.bary_screen[qa, la], [1 - t, t], atol=2e-7)
        persp = np.array([(1 - t) * 1.0, t * 0.5]) / ((1 - t) * 1.0 + t * 0.5)
        np.testing.assert_allclose(fr.bary[qa, la], persp, rtol=1e-6)
        np.testing.assert_allclose(fr.w[qa, la], 1 / ((1 - t) * 1.0 + t * 0.5), rtol=1e-6)


def test_3_4_5_quadrilateral_equals_the_two_triangles_drawn_directly():
    # the rectangle's triangles through rasterize_triangles give the same pixels and depths
    p0, p1 = (4.3, 6.1), (27.7, 19.4)
    d = np.subtract(p1, p0)
    n = np.array([-d[1], d[0]]) / np.hypot(*d) * 0.7
    c = [np.add(p0, n), np.subtract(p0, n), np.subtract(p1, n), np.add(p1, n)]
    tris = screen_tris([[c[0], c[1], c[2]], [c[0], c[2], c[3]]], z=0.5)
    tri = rasterize_triangles(tris, width=32, height=32, cull="none")
    line = rasterize_lines(lines_of((p0, p1)), width=32, height=32, mode=QUAD)
    assert covered_set(line) == covered_set(tri) and len(covered_set(tri)) > 30


# --------------------------------------------------------------------------------------------
# §3.4.4 alpha-antialiased lines


def test_3_4_4_horizontal_alpha_line_covers_its_unit_wide_rectangle():
    # y in [8, 9] exactly row 8; x from 2.25 to 9.75: end pixels three quarters covered
    fr = rasterize_lines(lines_of(((2.25, 8.5), (9.75, 8.5))), width=16, height=16, mode=ALPHA)
    img = coverage_image(fr, 16, 16)
    expect = np.zeros((16, 16))
    expect[8, 2:10] = 1.0
    expect[8, 2] = expect[8, 9] = 0.75
    np.testing.assert_allclose(img, expect, atol=1e-6)
    # between two rows: half of each
    fr = rasterize_lines(lines_of(((2.0, 8.0), (6.0, 8.0))), width=16, height=16, mode=ALPHA)
    img = coverage_image(fr, 16, 16)
    expect = np.zeros((16, 16))
    expect[7:9, 2:6] = 0.5
    np.testing.assert_allclose(img, expect, atol=1e-6)


def test_3_4_4_vertical_alpha_line_quarter_offset():
    # x in [10.25, 11.25]: column 10 gets 3/4, column 11 gets 1/4, rows 3..6
    fr = rasterize_lines(lines_of(((10.75, 3.0), (10.75, 7.0))), width=16, height=16, mode=ALPHA)
    img = coverage_image(fr, 16, 16)
    expect = np.zeros((16, 16))
    expect[3:7, 10] = 0.75
    expect[3:7, 11] = 0.25
    np.testing.assert_allclose(img, expect, atol=1e-6)


def test_3_4_4_diagonal_alpha_line_total_coverage_is_its_area():
    """§3.4.4: "The total numerical contribution of a line to an image is virtually equal to
    the visible area of the line, regardless of line orientation" — exactly, with area
    coverage (up to float32 rounding)."""
    w = h = 40
    for p0, p1 in (((3.5, 3.5), (30.5, 30.5)), ((4.2, 33.1), (35.6, 12.9)), ((20.0, 2.0), (17.0, 36.0))):
        fr = rasterize_lines(lines_of((p0, p1)), width=w, height=h, mode=ALPHA)
        img = coverage_image(fr, w, h)
        snapped = np.round(np.array([p0, p1], F32).astype(np.float64) * 256) / 256   # 3.4.1
        length = float(np.hypot(*(snapped[1] - snapped[0])))
        np.testing.assert_allclose(img.sum(), length * 1.0, rtol=1e-5)
        assert img.max() <= 1.0 + 1e-6
    # 45 degrees through centres, the band |y - x| <= 1/sqrt(2): a pixel on the line loses two
    # corner triangles of legs 1 - 1/sqrt(2), its neighbours get one of legs 1/sqrt(2) each
    # (together sqrt(2), the length per pixel step)
    fr = rasterize_lines(lines_of(((3.5, 3.5), (30.5, 30.5))), width=w, height=h, mode=ALPHA)
    img = coverage_image(fr, w, h)
    leg = 1 - 1 / np.sqrt(2)
    np.testing.assert_allclose(img[10, 10], 1 - leg * leg, atol=1e-6)
    np.testing.assert_allclose(img[10, 11], 0.25, atol=1e-6)
    np.testing.assert_allclose(img[11, 10], 0.25, atol=1e-6)
    assert img[10, 12] == 0


def test_3_4_4_long_alpha_lines_from_outside_the_target_cover_only_the_target():
    # a line across a 16x16 target from far outside: the part inside, row 5 fully covered
    fr = rasterize_lines(lines_of(((-3000.0, 5.5), (4000.0, 5.5))), width=16, height=16,
                         mode=ALPHA)
    img = coverage_image(fr, 16, 16)
    expect = np.zeros((16, 16))
    expect[5] = 1.0
    np.testing.assert_array_equal(img, expect)
    assert len(fr) == 8                                   # only the quads of the target


def test_3_4_4_endpoints_end_the_rectangle_and_attributes_vary_along_the_line():
    scr = lines_of(((2.0, 5.5), (6.0, 5.5)), z=(0.0, 0.8))
    fr = rasterize_lines(scr, width=16, height=16, mode=ALPHA)
    assert covered_set(fr) == {(x, 5) for x in range(2, 6)}             # nothing past the ends
    for x in range(2, 6):
        q, lane = lane_of(fr, x, 5)
        np.testing.assert_allclose(fr.z[q, lane], 0.8 * (x + 0.5 - 2.0) / 4.0, atol=2e-7)
        assert fr.alpha[q, lane] == 1.0
    assert (np.asarray(fr.alpha)[~np.asarray(fr.coverage)] == 0).all()  # helpers carry 0


# --------------------------------------------------------------------------------------------
# §15.13 wireframe uses the current line mode; §15.14.2/3 points and triangles ignore it


@pytest.mark.parametrize("mode", [QUAD, ALPHA])
def test_15_13_wireframe_draws_its_edges_with_the_current_line_mode(mode):
    """15.13: "The lines are drawn using line rasterization rules for whatever line mode is
    currently set"; IsFrontFace stays the triangle's."""
    tri = [(4.5, 4.5), (40.25, 10.5), (12.5, 42.75)]
    scr = screen_tris([tri])
    wire = rasterize_wireframe(scr[:, ::-1], width=48, height=48, cull="none", mode=mode)
    edges = lines_of((tri[2], tri[1]), (tri[1], tri[0]), (tri[0], tri[2]))
    lines = rasterize_lines(edges, width=48, height=48, mode=mode)
    np.testing.assert_array_equal(coverage_image(wire, 48, 48), coverage_image(lines, 48, 48))
    assert not wire.front_face.any()                       # counter-clockwise: back facing


def test_15_14_points_and_triangles_ignore_the_line_state():
    """15.14.2 / 15.14.3: MultisampleEnable and AntialiasedLineEnable only change lines."""
    w = h = 32
    out = []
    for ms, aa in ((False, False), (True, False), (False, True), (True, True)):
        for topology, pts in (("TRIANGLELIST", [(3.3, 4.1), (28.2, 9.7), (9.4, 29.5)]),
                              ("POINTLIST", [(5.5, 5.5), (20.2, 17.8)])):
            out.append((topology, _draw(pts, topology, RasterizerDesc(
                cull_mode="none", multisample_enable=ms, antialiased_line_enable=aa), w, h)))
    for topology in ("TRIANGLELIST", "POINTLIST"):
        same = [img for t, img in out if t == topology]
        assert all(np.array_equal(same[0], img) for img in same[1:]) and same[0][..., 3].any()


# --------------------------------------------------------------------------------------------
# Through the pipeline: o0.a times coverage, blended (3.4.4), and the pictures

LINE_VS = r"""
struct O { float4 pos : SV_Position; float4 col : COLOR; };
O main(float2 p : POSITION, float4 c : COLOR) { O o; o.pos = float4(p, 0.5, 1); o.col = c; return o; }
"""
LINE_PS = r"""
float4 main(float4 pos : SV_Position, float4 col : COLOR) : SV_Target { return col; }
"""
ALPHA_BLEND = BlendDesc(render_target=[RenderTargetBlendDesc(
    blend_enable=True, src_blend="SRC_ALPHA", dest_blend="INV_SRC_ALPHA", blend_op="ADD",
    src_blend_alpha="ONE", dest_blend_alpha="ZERO", blend_op_alpha="ADD")])


def _draw(pts, topology: str, rs: RasterizerDesc, w: int, h: int, blend: BlendDesc | None = None,
          colors=None, clear=(0, 0, 0, 0)) -> np.ndarray:
    """Draw ``pts`` (pixel coordinates) with the given topology; the (h, w, 4) UNORM8 target."""
    dev, ctx = create_device()
    rt, rtv = color_target(dev, ctx, w, h, clear=clear)
    ctx.om_set_render_targets([rtv], None)
    ctx.rs_set_viewports([Viewport(0, 0, w, h)])
    vs = dev.create_vertex_shader(hlslpy.compile(LINE_VS))
    ctx.ia_set_input_layout(dev.create_input_layout(
        [("POSITION", 0, "R32G32_FLOAT", 0, 0), ("COLOR", 0, "R32G32B32A32_FLOAT", 0, 8)], vs))
    if colors is None:
        colors = [(1.0, 1.0, 1.0, 1.0)] * len(pts)
    verts = [list(px_to_ndc(x, y, w, h)) + list(c) for (x, y), c in zip(pts, colors, strict=True)]
    ctx.ia_set_vertex_buffers(0, [vbuffer(dev, verts)], [24], [0])
    ctx.ia_set_primitive_topology(topology)
    ctx.vs_set_shader(vs)
    ctx.ps_set_shader(dev.create_pixel_shader(hlslpy.compile(LINE_PS)))
    ctx.rs_set_state(rs)
    if blend is not None:
        ctx.om_set_blend_state(dev.create_blend_state(blend), None, 0xFFFFFFFF)
    ctx.draw(len(verts), 0)
    return rt.raw.reshape(h, w, 4).astype(np.int64)


def test_3_4_4_coverage_is_multiplied_into_o0_alpha_before_blending():
    """"The Coverage values are multiplied into the Pixel Shader output o0.a value before the
    Output Merger Stage": without blending the stored alpha is the coverage (UNORM8, 3.2.3.6),
    with SRC_ALPHA / INV_SRC_ALPHA white over black the colour is too."""
    w, h = 16, 16
    pts = [(2.0, 8.0), (10.0, 8.0), (12.75, 2.0), (12.75, 14.0)]   # half rows 7/8; 3/4 | 1/4
    aa = RasterizerDesc(cull_mode="none", antialiased_line_enable=True)
    plain = _draw(pts, "LINELIST", aa, w, h)
    assert (plain[7:9, 2:10, 3] == 128).all() and (plain[7:9, 2:10, :3] == 255).all()
    assert (plain[2:14, 12, 3] == 191).all() and (plain[2:14, 13, 3] == 64).all()
    blended = _draw(pts, "LINELIST", aa, w, h, blend=ALPHA_BLEND, clear=(0, 0, 0, 1))
    assert (blended[7:9, 2:10, :3] == 128).all()
    assert (blended[2:14, 12, :3] == 191).all() and (blended[2:14, 13, :3] == 64).all()
    assert (blended[[0, 1, 14, 15]][..., :3] == 0).all()


def test_line_modes_pictures():
    """A fan of lines in each mode (the PNGs are for looking at): the quadrilateral lines are
    wider than the aliased ones and cover whole pixels; the alpha lines are smooth."""
    w, h = 96, 96
    pts, cols = [], []
    for k in range(12):
        a = np.pi * 2 * k / 12 + 0.1
        pts += [(48.0, 48.0), (48.0 + 42 * np.cos(a), 48.0 + 42 * np.sin(a))]
        c = (0.5 + 0.5 * np.cos(a), 0.5 + 0.5 * np.sin(a), 1.0 - 0.5 * abs(np.cos(a)), 1.0)
        cols += [(1.0, 1.0, 1.0, 1.0), c]
    OUT.mkdir(parents=True, exist_ok=True)
    lit = {}
    for name, rs, blend in (("aliased", RasterizerDesc(cull_mode="none"), None),
                            ("quadrilateral", RasterizerDesc(cull_mode="none", multisample_enable=True), None),
                            ("alpha_antialiased", RasterizerDesc(cull_mode="none", antialiased_line_enable=True),
                             ALPHA_BLEND)):
        img = _draw(pts, "LINELIST", rs, w, h, blend=blend, colors=cols, clear=(0, 0, 0, 1))
        save_png(img / 255.0, OUT / f"lines_{name}.png")           # values in [0, 1]
        lit[name] = img[..., :3].max(axis=2) > 0
    assert lit["quadrilateral"].sum() > 1.2 * lit["aliased"].sum() > 0
    assert lit["alpha_antialiased"].sum() > lit["aliased"].sum()
