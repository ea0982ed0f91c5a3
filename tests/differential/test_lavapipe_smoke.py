"""The reference itself is checked: every scene renders with lavapipe into a non-blank image
whose known pixels have the values the D3D11 rules give (worked out by hand from the scene
files, independently of both renderers).  8-bit values are compared in UNORM codes with +-1
allowed, as docs/scene-format.md says for comparisons between implementations."""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
from scene_files import SCENE_FILES, SCENES

from hlslpy.scene import Scene, load

Check = Callable[[Scene, "object"], None]
CHECKS: dict[str, Check] = {}


def check(fn: Check) -> Check:
    CHECKS[fn.__name__] = fn
    return fn


def codes(img: np.ndarray) -> np.ndarray:
    """Float image -> UNORM8 codes, floor(clamp(v, 0, 1) * 255 + 0.5)."""
    return np.floor(np.clip(img, 0, 1) * 255 + 0.5).astype(np.int32)


def expect(img: np.ndarray, x: int, y: int, rgba, tol: float = 1.0) -> None:
    got = codes(img[y, x])
    want = codes(np.asarray(rgba, np.float64))
    assert np.all(np.abs(got - want) <= tol), f"pixel ({x}, {y}): got {got}, want {want}"


def coverage(w: int, h: int, tri, front_cw: bool = True) -> np.ndarray:
    """Pixels whose centre a triangle covers under the top-left rule (vertices in pixels,
    y down); edges are walked in the winding that makes the triangle's area positive."""
    (x0, y0), (x1, y1), (x2, y2) = tri
    area = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0)
    if area < 0:
        (x1, y1), (x2, y2) = (x2, y2), (x1, y1)
    ys, xs = np.mgrid[0:h, 0:w] + 0.5
    inside = np.ones((h, w), bool)
    for (ax, ay), (bx, by) in (((x0, y0), (x1, y1)), ((x1, y1), (x2, y2)), ((x2, y2), (x0, y0))):
        e = (bx - ax) * (ys - ay) - (by - ay) * (xs - ax)
        # clockwise on screen (y down): a top edge goes right, a left edge goes up
        top_left = (ay == by and bx > ax) or by < ay
        inside &= (e > 0) | ((e == 0) & top_left)
    return inside


def barycentric(p, tri) -> np.ndarray:
    (x0, y0), (x1, y1), (x2, y2) = tri
    det = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0)
    l1 = ((p[0] - x0) * (y2 - y0) - (x2 - x0) * (p[1] - y0)) / det
    l2 = ((x1 - x0) * (p[1] - y0) - (p[0] - x0) * (y1 - y0)) / det
    return np.array([1 - l1 - l2, l1, l2])


# --------------------------------------------------------------------------------------------
# per-scene expectations


@check
def triangle_colors(scene, res) -> None:
    img = res.targets[0]
    tri = [(32, 4), (60, 60), (4, 60)]
    mask = coverage(64, 64, tri)
    assert np.array_equal(np.any(codes(img) != codes(np.array([0.1, 0.1, 0.1, 1])), -1), mask)
    for x, y in ((32, 41), (31, 10), (10, 57), (50, 50), (32, 58)):
        lam = barycentric((x + 0.5, y + 0.5), tri)
        expect(img, x, y, [lam[0], lam[1], lam[2], 1.0])


@check
def quad_indexed(scene, res) -> None:
    img = res.targets[0]
    assert not np.any(img[:8].any(-1)) and not np.any(img[:, 56:].any(-1))
    assert np.all(img[8:56, 8:56, 3] == 1.0)
    corners = {(8, 8): [1, 0, 0], (56, 8): [0, 1, 0], (56, 56): [0, 0, 1], (8, 56): [1, 1, 1]}
    for x, y, tri in ((40, 20, [(8, 8), (56, 8), (56, 56)]), (20, 40, [(8, 8), (56, 56), (8, 56)])):
        lam = barycentric((x + 0.5, y + 0.5), tri)
        rgb = sum(lam[k] * np.array(corners[tri[k]], float) for k in range(3))
        expect(img, x, y, [*rgb, 1.0])


@check
def strip_cut(scene, res) -> None:
    img = res.targets[0]
    expect(img, 32, 16, [1, 0.5, 0, 1])
    expect(img, 32, 48, [0, 0.5, 1, 1])
    assert not img[24:40].any(), "a triangle bridges the strip cut"
    assert img[8:24, 4:60, 3].all() and img[40:56, 4:60, 3].all()


@check
def texture_point_checker(scene, res) -> None:
    y, x = np.mgrid[0:64, 0:64]
    white = ((x // 8 + y // 8) % 2 == 0)[..., None]
    want = np.where(white, [1.0, 1.0, 1.0, 1.0], [0.2, 0.4, 0.8, 1.0])
    assert np.array_equal(codes(res.targets[0]), codes(want))


def _address(i: np.ndarray, mode: str, n: int) -> np.ndarray:
    if mode == "wrap":
        return i % n
    if mode == "mirror":
        m = i % (2 * n)
        return np.where(m >= n, 2 * n - 1 - m, m)
    if mode == "mirror_once":
        return np.clip(np.where(i < 0, -i - 1, i), 0, n - 1)
    return i                                            # border: handled by the caller


@check
def texture_addressing(scene, res) -> None:
    img = res.targets[0]
    n = 8
    texel = np.array([[[(i + 0.5) / n, (j + 0.5) / n, 1 - (i + 0.5) / n, 1.0] for i in range(n)]
                      for j in range(n)])
    texel = np.floor(texel * 255 + 0.5) / 255
    q = np.arange(32) + 0.5
    idx = np.floor((-0.5 + 2 * q / 32) * n).astype(int)          # texel index per pixel
    for (ox, oy), mode in (((0, 0), "wrap"), ((32, 0), "mirror"), ((0, 32), "border"),
                           ((32, 32), "mirror_once")):
        iu, iv = np.meshgrid(_address(idx, mode, n), _address(idx, mode, n))
        if mode == "border":
            out = (iu < 0) | (iu >= n) | (iv < 0) | (iv >= n)
            want = np.where(out[..., None], [1.0, 0, 0, 1],
                            texel[np.clip(iv, 0, n - 1), np.clip(iu, 0, n - 1)])
        else:
            want = texel[iv, iu]
        got = img[oy:oy + 32, ox:ox + 32]
        assert np.array_equal(codes(got), codes(want)), f"address mode {mode}"


@check
def texture_mips_floor(scene, res) -> None:
    img = res.targets[0]
    expect(img, 0, 0, [0.3, 0.5, 0.8, 1])
    far = img[44, 40:88, :3]                       # just below the far edge: the smallest mips
    assert np.all(np.abs(far - 0.5) < 0.1), f"far floor is not grey: {far.min()}..{far.max()}"
    near = img[90, :, 0]
    assert np.mean((near < 0.1) | (near > 0.9)) > 0.7, "near floor is not a sharp checker"
    assert res.depth is not None and res.depth[0, 0] == 1.0 and res.depth[90, 64] < 1.0


@check
def texture_mips_minify(scene, res) -> None:
    y, x = np.mgrid[0:64, 0:64]
    want = np.where(((x + y) % 2 == 0)[..., None], [1.0, 1, 1, 1], [0.0, 0, 0, 1])
    assert np.max(np.abs(codes(res.targets[0]) - codes(want))) <= 1


@check
def depth_test(scene, res) -> None:
    img, depth = res.targets[0], res.depth
    expect(img, 10, 10, [0, 0, 1, 1])
    expect(img, 30, 10, [1, 0, 0, 1])
    expect(img, 30, 30, [1, 0, 0, 1])
    expect(img, 50, 30, [0, 1, 0, 1])
    expect(img, 50, 50, [1, 1, 0, 1])
    expect(img, 62, 62, [0, 0, 0, 0])
    for (x, y), z in (((10, 10), 0.3), ((30, 30), 0.3), ((50, 30), 0.6), ((50, 50), 0.9),
                      ((62, 62), 1.0)):
        assert depth[y, x] == np.float32(z), f"depth at ({x}, {y}): {depth[y, x]} != {z}"


def _cull(res, left, right) -> None:
    img = res.targets[0]
    cw = coverage(64, 64, [(4, 8), (28, 8), (4, 56)])
    ccw = coverage(64, 64, [(36, 8), (36, 56), (60, 8)])
    for mask, colour in ((cw, left), (ccw, right)):
        region = codes(img[mask])
        want = codes(np.asarray(colour or [0, 0, 0, 0], float))
        assert np.all(region == want), f"expected {colour} there"
    assert not img[~(cw | ccw)].any()


@check
def cull_back(scene, res) -> None:
    _cull(res, [0, 1, 0, 1], None)


@check
def cull_front(scene, res) -> None:
    _cull(res, None, [1, 0, 0, 1])


@check
def cull_none_ccw(scene, res) -> None:
    _cull(res, [1, 0, 0, 1], [0, 1, 0, 1])


@check
def blend_alpha(scene, res) -> None:
    img = res.targets[0]
    expect(img, 4, 4, [0, 0, 1, 1])
    expect(img, 12, 12, [0.4, 0, 0.6, 1])
    expect(img, 30, 30, [0.24, 0.4, 0.36, 1])
    expect(img, 50, 50, [0, 0.4, 0.6, 1])


@check
def blend_additive(scene, res) -> None:
    img = res.targets[0]
    expect(img, 8, 8, [0.5, 0, 0, 0.25])
    expect(img, 28, 8, [0.5, 0.5, 0, 0.5])
    expect(img, 28, 28, [0.5, 0.5, 0.5, 0.75])
    expect(img, 14, 48, [0, 0, 0.5, 0.25])
    expect(img, 55, 55, [1, 1, 1, 1])
    expect(img, 1, 62, [0, 0, 0, 0])


@check
def mrt(scene, res) -> None:
    a, b = res.targets
    tri = [(32, 4), (60, 60), (4, 60)]
    mask = coverage(64, 64, tri)
    assert np.all(a[~mask] == [0, 0, 0, 1]) and np.all(b[~mask] == [0.25, 0.25, 0.25, 1])
    for x, y in ((32, 41), (20, 50), (45, 45)):
        lam = barycentric((x + 0.5, y + 0.5), tri)
        np.testing.assert_allclose(a[y, x, :3], lam, atol=0.01)      # sRGB 8-bit round trip
        np.testing.assert_allclose(b[y, x], [*(1 - lam), 0.5], atol=1e-3)   # float16


@check
def scissor(scene, res) -> None:
    img = codes(res.targets[0])
    inside = np.zeros((64, 64), bool)
    inside[8:48, 16:40] = True
    assert np.all(img[inside] == codes(np.array([1, 0.5, 0, 1.0])))
    assert np.all(img[~inside] == codes(np.array([0, 0, 0.2, 1.0])))


@check
def lines(scene, res) -> None:
    img = codes(res.targets[0])
    red = np.zeros((64, 64), bool)
    red[4, 4:40] = True
    green = np.zeros((64, 64), bool)
    green[10:50, 4] = True
    blue = np.zeros((64, 64), bool)
    k = np.arange(30)
    blue[10 + k, 10 + k] = True
    for mask, colour in ((red, [255, 0, 0]), (green, [0, 255, 0]), (blue, [0, 0, 255])):
        hit = np.all(img[..., :3] == colour, -1) & (np.arange(64)[:, None] < 52) \
            & (np.arange(64)[None, :] < 45)
        assert np.array_equal(hit, mask), f"line pixels of colour {colour}"
    assert np.all(img[10, 50, :3] == [255, 255, 0])             # strip starts at its first vertex
    assert np.all(img[58, 20] == 0)                             # and ends before its last


@check
def points(scene, res) -> None:
    img = res.targets[0]
    lit = img.any(-1)
    want = np.zeros((64, 64), bool)
    for j in range(7):
        for i in range(7):
            want[4 + 9 * j, 4 + 9 * i] = True
            expect(img, 4 + 9 * i, 4 + 9 * j, [i / 6, j / 6, 1 - i / 6, 1])
    assert np.array_equal(lit, want)


@check
def vertex_id(scene, res) -> None:
    y, x = np.mgrid[0:48, 0:64]
    want = np.stack([(x + 0.5) / 64, (y + 0.5) / 48, np.full(x.shape, 0.25), np.ones(x.shape)], -1)
    assert np.max(np.abs(codes(res.targets[0]) - codes(want))) <= 1


@check
def viewport_depth(scene, res) -> None:
    img, depth = res.targets[0], res.depth
    inside = np.zeros((64, 64), bool)
    inside[16:48, 16:48] = True
    assert np.all(img[inside][:, 3] == 1.0) and not img[~inside].any()
    assert np.all(np.abs(depth[inside] - 0.75) <= 1 / 65535)
    assert np.all(depth[~inside] == 1.0)


@check
def wireframe(scene, res) -> None:
    img = res.targets[0]
    for x, y in ((30, 8), (8, 30), (30, 30), (56, 30), (30, 56), (8, 8)):
        expect(img, x, y, [1, 1, 1, 1])
    for x, y in ((30, 20), (20, 30), (4, 4), (60, 60)):
        expect(img, x, y, [0, 0, 0, 0])


@check
def lit_sphere(scene, res) -> None:
    img, depth = res.targets[0], res.depth
    for x, y in ((0, 0), (95, 0), (0, 95), (95, 95)):
        expect(img, x, y, [0.05, 0.05, 0.08, 1])
    # the front point (0, 0, -1) of the unit sphere, seen from (0, 0, -3), lit from (-2, 2.5, -3)
    n = np.array([0.0, 0.0, -1.0])
    p = n.copy()                                  # the surface point is its own normal
    light = np.array([-2.0, 2.5, -3.0]) - p
    light /= np.linalg.norm(light)
    view = np.array([0.0, 0.0, -3.0]) - p
    view /= np.linalg.norm(view)
    half = (light + view) / np.linalg.norm(light + view)
    rgb = (0.1 + max(n @ light, 0) * np.array([0.5, 0.2, 0.7])
           + max(half @ n, 0) ** 32 * 0.5)
    np.testing.assert_allclose(img[48, 48, :3], np.minimum(rgb, 1), atol=0.02)
    q = 10 / 9.5
    assert abs(depth[48, 48] - q * (2 - 0.5) / 2) < 2e-3
    assert depth[0, 0] == 1.0
    # back faces culled, depth-tested front faces: the lit side is up-left
    assert img[30, 30, :3].sum() > img[66, 66, :3].sum()
    assert math.isclose(float(img[48, 48, 3]), 1.0)


# part 2


@check
def gs_thick_lines(scene, res) -> None:
    img = res.targets[0]
    expect(img, 0, 63, [0.05, 0.05, 0.1, 1])
    # the centre of the red -> yellow line is NDC (0, 0): both triangles of its quad share the
    # diagonal through it, where the colour is the mean of the ends (the gradient is ~2.6
    # steps per pixel along the line)
    expect(img, 32, 31, [1, 0.55, 0.2, 1], tol=4)
    # the near-vertical purple line at NDC y ~ 0: half way between its end colours
    expect(img, 47, 32, [0.6, 0.35, 1, 1], tol=4)


@check
def gs_point_sprites(scene, res) -> None:
    img = res.targets[0]
    # the sprite centred at (40.5, 20.25): pixel (40, 20) is 0.25 px from its centre
    expect(img, 40, 20, [0.3, 0.5, 1, 1])
    # (43, 43) is in the corner of the (50, 50) sprite's square, outside its disc: cleared
    expect(img, 43, 43, [0, 0, 0, 1])
    # (15, 14) is in the discs of the sprites at (12, 12) (depth 0.9) and (20, 16) (0.8): the
    # nearer green one, shaded by r^2 = (4.5^2 + 1.5^2) / 7^2
    r2 = (4.5 ** 2 + 1.5 ** 2) / 49
    expect(img, 15, 14, [0.3 * (1 - r2 / 2), 1 - r2 / 2, 0.3 * (1 - r2 / 2), 1])


@check
def gs_adjacency(scene, res) -> None:
    img = res.targets[0]
    c = [v["COLOR"] for v in _json("gs_adjacency")["draws"][0]["vertices"]]
    # each corner takes the colour of the adjacent vertex after it: triangle (0, 1, 2) the
    # colours of vertices 3, 4, 5, triangle (1, 3, 2) those of 6, 7, 0
    for (x, y), tri, cols in (((14, 14), [(6, 6), (42, 4), (8, 40)], (3, 4, 5)),
                              ((36, 30), [(42, 4), (46, 38), (8, 40)], (6, 7, 0))):
        lam = barycentric((x + 0.5, y + 0.5), tri)
        expect(img, x, y, lam @ np.array([c[k] for k in cols]))
    # the first segment (6.5, 50.5) -> (30.5, 57.5): red at its start, green at its end (the
    # adjacent vertices), linear along it
    t = ((18.5 - 6.5) * 24 + (53.5 - 50.5) * 7) / (24 ** 2 + 7 ** 2)
    expect(img, 18, 53, [1 - 0.8 * t, 0.2 + 0.8 * t, 0.2, 1], tol=2)


@check
def array_targets(scene, res) -> None:
    # slice s holds the triangle moved by (0.3 s - 0.3, 0.2 s - 0.2) in NDC and tinted by
    # (1 - 0.3 s, 0.5 + 0.25 s, 1); target 1 has the colour's bgr doubled, alpha 1
    verts = [(-0.5, 0.6), (0.7, 0.4), (0.1, -0.6)]
    cols = np.array([[1, 0.2, 0.2], [0.2, 1, 0.2], [0.2, 0.2, 1]])
    first, second = res.outputs["first"], res.outputs["second"]
    assert first.shape == second.shape == (3, 16, 16, 4)
    for s in range(3):
        tri = [((x + 0.3 * s - 0.3 + 1) * 8, (1 - y - 0.2 * s + 0.2) * 8) for x, y in verts]
        cx, cy = (int(sum(p[k] for p in tri) / 3) for k in (0, 1))
        rgb = barycentric((cx + 0.5, cy + 0.5), tri) @ cols * [1 - 0.3 * s, 0.5 + 0.25 * s, 1]
        expect(first[s], cx, cy, [*rgb, 1])
        np.testing.assert_allclose(second[s, cy, cx], [*(rgb[::-1] * 2), 1], atol=2e-3)
        expect(first[s], 0, 15, [0.1, 0.1, 0.3, 1])                   # the clear colour
    # the window: slice k of target 0 at the top, slice 1 of target 1 halved below
    np.testing.assert_array_equal(codes(res.targets[0][:16, 16:32]), codes(first[1]))
    assert np.abs(codes(res.targets[0][16:, :16]) - codes(second[1] * 0.5)).max() <= 1


def _json(stem: str) -> dict:
    import json

    return json.loads((SCENES / f"{stem}.json").read_text())


@check
def stencil_mask(scene, res) -> None:
    img = res.targets[0]
    a = coverage(64, 64, [(4, 4), (56, 10), (10, 50)])
    b = coverage(64, 64, [(30, 20), (24, 62), (62, 58)])
    stencil = a.astype(int) + b                     # REPLACE 1 on A, then INCR_SAT on B
    right = coverage(64, 64, [(32, 0), (64, 0), (32, 64)]) | \
        coverage(64, 64, [(64, 0), (64, 64), (32, 64)])
    want = np.zeros((64, 64, 4))
    want[..., 3] = 1
    want[stencil == 1] = [1, 0.2, 0.2, 1]
    want[stencil == 2] = [0.2, 1, 0.2, 1]
    # the right half failed the depth test at 0.3: where (s & 2) == 0 the stencil was
    # INVERTed (0 -> 255, 1 -> 254), and (s & 254) == 254 draws blue there
    want[right & (stencil != 2)] = [0.2, 0.3, 1, 1]
    assert np.abs(codes(img) - codes(want)).max() <= 1


_CUBE_CORNERS = {(0, 1): [1, 0.2, 0.2], (0, -1): [0.2, 1, 1], (1, 1): [0.2, 1, 0.2],
                 (1, -1): [1, 0.2, 1], (2, 1): [0.2, 0.3, 1], (2, -1): [1, 1, 0.2]}


def _cube_dirs(size: int) -> np.ndarray:
    """Texel-centre directions of each face in D3D11's cube layout (+X, -X, +Y, -Y, +Z, -Z;
    u right, v down)."""
    c = (np.arange(size) + 0.5) / size * 2 - 1
    sc, tc = np.meshgrid(c, c)
    one = np.ones_like(sc)
    return np.stack([np.stack(d, -1) for d in (
        (one, -tc, -sc), (-one, -tc, sc), (sc, one, tc), (sc, -one, -tc), (sc, -tc, one),
        (-sc, -tc, -one))])


def _octahedron(d: np.ndarray) -> np.ndarray:
    """The octahedron's colour (RGBA, alpha 0) seen along directions ``d`` (..., 3)."""
    w = np.abs(d) / np.abs(d).sum(-1, keepdims=True)
    out = np.zeros(d.shape[:-1] + (4,))
    for axis in range(3):
        for sign in (1, -1):
            on = np.sign(d[..., axis]) == sign
            out[..., :3] += np.where(on[..., None], w[..., axis, None], 0) * \
                np.asarray(_CUBE_CORNERS[(axis, sign)])
    return out


@check
def cube_target(scene, res) -> None:
    # every face texel sees the octahedron |x|+|y|+|z| = 2 along its direction; perspective-
    # correct interpolation gives the corner colours weighted by |p_i| / 2 there
    want = _octahedron(_cube_dirs(32)) * (0.6 + 0.08 * np.arange(6))[:, None, None, None]
    want[..., 3] = 1
    cube = res.outputs["cube"]
    assert cube.shape == (6, 32, 32, 4)
    assert np.abs(codes(cube) - codes(want)).max() <= 1
    # the unwrapped view at pixel (0, 24): longitude 0.5/96 turns, latitude 24.5/48 of pi from
    # +y, sampled from the +X face (shading 0.6); bilinear between texels: 2 steps
    phi, theta = 0.5 / 96 * 2 * np.pi, 24.5 / 48 * np.pi
    d = np.array([np.sin(theta) * np.cos(phi), np.cos(theta), np.sin(theta) * np.sin(phi)])
    expect(res.targets[0], 0, 24, [*(0.6 * _octahedron(d)[:3]), 1], tol=2)


@check
def shadow_pcf(scene, res) -> None:
    data = _json("shadow_pcf")
    light_vp, camera_vp = (np.array(e["matrix"]) for e in data["cbuffers"]["b0"][:2])

    def pixel(p):
        c = np.append(p, 1.0) @ camera_vp
        return int((c[0] / c[3] + 1) / 2 * 96), int((1 - c[1] / c[3]) / 2 * 72)

    img = res.targets[0]
    expect(img, 0, 0, [0.1, 0.1, 0.15, 1])
    floor = np.array([0.8, 0.8, 0.75])
    # the tilted tile's centre (0.3, 1.2, 0.2) casts along the light direction (2.5, -4, 1.5)
    # onto the floor at (1.05, 0, 0.65): fully shadowed (0.35 of the colour)
    expect(img, *pixel([1.05, 0.0, 0.65]), [*(0.35 * floor), 1], tol=2)
    # the floor in front, nothing between it and the light: fully lit
    expect(img, *pixel([-1.5, 0.0, -2.0]), [*floor, 1], tol=2)
    shadow = res.outputs["shadow"]
    assert shadow.shape == (1, 64, 64, 2) and shadow[..., 0].min() < shadow[..., 0].max() <= 1


@check
def compute_uav(scene, res) -> None:
    y, x = np.mgrid[0:48, 0:64]
    term = (x * 3 + y * 5) & 15
    sums = term.reshape(6, 8, 8, 8).sum(axis=(1, 3))             # per 8x8 group
    group_sum = np.repeat(np.repeat(sums, 8, 0), 8, 1)
    checker = np.where(((x // 8 + y // 8) & 1) == 1, 1.0, 0.25)
    want = np.stack([(x & 7) / 7, (y & 15) / 15, group_sum / 960, checker], -1)
    np.testing.assert_allclose(res.outputs["image"][0], want, atol=1e-6)
    shown = np.concatenate([want[..., :3] * want[..., 3:], np.ones((48, 64, 1))], -1)
    assert np.abs(codes(res.targets[0]) - codes(shown)).max() <= 1


@check
def oit_linked_list(scene, res) -> None:
    # the three quads (pixel rectangles, depth, colour) as the fill pass stores them:
    # colours truncated to 8 bits by packColor
    quads = [((6, 8, 40, 40), 0.5, [0.99, 0.1, 0.1, 0.5]), ((22, 4, 58, 30), 0.3, [0.1, 0.3, 0.99, 0.65]),
             ((16, 20, 50, 58), 0.7, [0.1, 0.99, 0.21, 0.45])]
    ys, xs = np.mgrid[0:64, 0:64] + 0.5
    color = np.zeros((64, 64, 3))
    alpha = np.ones((64, 64, 1))
    any_frag = np.zeros((64, 64), bool)
    for (x0, y0, x1, y1), _z, c in sorted(quads, key=lambda q: -q[1]):     # far to near
        inside = (xs > x0) & (xs < x1) & (ys > y0) & (ys < y1)
        c8 = np.floor(np.float32(c) * np.float32(255)) / 255
        a = np.where(inside[..., None], c8[3], 0.0)
        alpha *= 1 - a
        color = color * (1 - a) + c8[:3] * a
        any_frag |= inside
    clear = np.array([0.2, 0.2, 0.2])
    # colour ONE / SRC_ALPHA over the clear colour; alpha ONE / ZERO: the lists' transmittance
    want = np.where(any_frag[..., None], np.concatenate([color + clear * alpha, alpha], -1),
                    np.append(clear, 1.0))
    assert np.abs(codes(res.targets[0]) - codes(want)).max() <= 1


# --------------------------------------------------------------------------------------------


def test_every_scene_has_checks() -> None:
    assert sorted(CHECKS) == sorted(p.stem for p in SCENE_FILES)


@pytest.mark.parametrize("path", SCENE_FILES, ids=[p.stem for p in SCENE_FILES])
def test_lavapipe_scene(lavapipe, path: Path) -> None:
    scene = load(path)
    res = lavapipe.render_result(scene)
    assert len(res.targets) == len(scene.render_targets)
    img = res.targets[0]
    assert img.shape == (scene.height, scene.width, 4) and img.dtype == np.float32
    assert len(np.unique(codes(img).reshape(-1, 4), axis=0)) > 1, "the image is blank"
    CHECKS[path.stem](scene, res)


def test_scenes_folder() -> None:
    assert len(SCENE_FILES) >= 12 and SCENES.is_dir()
