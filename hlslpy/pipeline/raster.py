"""Rasterization of the reference pipeline: triangles, lines and points into 2x2 quads.

D3D11.3 functional spec rules implemented here:

* §3.4.1 / §15.16 coordinate snapping: render-target x, y are converted to 16.8 fixed point with
  round-to-nearest-even (§3.2.4.1), clamped to the 16.8 range; culling, coverage and attribute
  set-up all use the snapped positions.
* §3.3.1 pixel centres at (x + 0.5, y + 0.5); in 1/256 units a centre is (256 x + 128, ...), an
  integer, so every coverage decision is exact integer arithmetic (int64 edge functions).
* §3.4.2.1 top-left rule: a centre exactly on an edge is inside only for a "top" edge (exactly
  horizontal, above the other edges) or a "left" edge (not horizontal, on the left side).
* §15.11 culling after snapping; FrontCounterClockwise picks the front winding (clockwise in
  y-down render-target space is front by default); §15.11.1 zero-area triangles are back facing
  and, covering no sample, produce nothing.
* §15.12 IsFrontFace per primitive; lines and points are always front facing.
* §15.13 wireframe: triangles culled as triangles, drawn as their edges with the line rules.
* §3.4.3 aliased lines (the diamond-exit rule), §3.4.4 alpha-antialiased lines (pixel coverage
  of a 1-wide rectangle, multiplied into o0.a), §3.4.5 quadrilateral lines (a 1.4-wide
  rectangle drawn as two triangles), chosen by MultisampleEnable/AntialiasedLineEnable
  (§15.14.1, line_mode); §3.4.6 points (a 1x1 square made of two triangles, so exactly one
  pixel under the top-left rule).
* §15.6 / §15.7 implicit viewport scissor, scissor rectangle and render-target bounds: pixels
  outside them are never covered, but the quad that holds them still runs (helper lanes).
* §3.5.7 / §16.2 the pixel shader runs in 2x2 quads: every quad with at least one covered lane
  is emitted with all four lanes; uncovered lanes are helpers whose attributes are evaluated
  (extrapolated) at their own pixel centres, as the hardware does.
* §16.3 SV_Position: xy the pixel centre, z interpolated linearly in screen space (the value the
  depth test uses, §15.16.2), w "the reciprocal of the linearly interpolated 1/w value".
* §15.10 depth bias: see depth_bias() and max_depth_slope().

Results are ordered by primitive, then quad row, then quad column: rasterization order (§4.2).
Everything is vectorized: triangles are walked as exact per-row spans (integer edge-function
bounds), candidate quads enumerated raggedly with numpy, and large draws are cut into chunks of
bounded size (rasterize_triangles_chunks) so memory stays bounded.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass, fields

import numpy as np

__all__ = [
    "SUBPIXEL_BITS",
    "Fragments",
    "LINE_MODES",
    "depth_bias",
    "line_mode",
    "max_depth_slope",
    "rasterize_lines",
    "rasterize_points",
    "rasterize_triangles",
    "rasterize_triangles_chunks",
    "rasterize_wireframe",
    "snap_to_fixed",
]

SUBPIXEL_BITS = 8                     # D3D11_SUBPIXEL_FRACTIONAL_BIT_COUNT
_ONE = 1 << SUBPIXEL_BITS             # one pixel in fixed-point units (256)
_HALF = _ONE // 2                     # the pixel-centre offset 0.5 (128)
_FIXED_MIN = -(1 << 23)               # FixedMin * 2^f for 16.8 (§3.2.4.1)
_FIXED_MAX = (1 << 23) - 1            # FixedMax * 2^f for 16.8
_MAX_QUADS_PER_CHUNK = 1 << 19        # ~2M lanes of temporaries per chunk
_CULL_MODES = ("none", "front", "back")

_F32 = np.float32
_I64 = np.int64

Rect = tuple[int, int, int, int]


@dataclass(frozen=True)
class Fragments:
    """Rasterizer output as 2x2 quads; N quads, lanes in the order TL, TR, BL, BR.

    prim:        (N,) int64    index of the primitive (row of the rasterizer's input).
    quad_x:      (N,) int32    x of the quad's top-left pixel (even).
    quad_y:      (N,) int32    y of the quad's top-left pixel (even).
    x, y:        (N, 4) int32  pixel coordinates of each lane.
    coverage:    (N, 4) bool   covered lanes; False lanes are helper lanes (derivatives only).
    front_face:  (N,) bool     SV_IsFrontFace of the quad's primitive.
    bary:        (N, 4, V) float32  perspective-correct barycentrics (``linear`` attributes).
    bary_screen: (N, 4, V) float32  screen-space barycentrics (``noperspective`` attributes).
    z:           (N, 4) float32     SV_Position.z: screen-space interpolated z (with depth bias).
    w:           (N, 4) float32     SV_Position.w = 1 / (interpolated 1/w).
    alpha:       (N, 4) float32 or None  alpha-antialiased lines only (§3.4.4): the coverage of
                 each lane's pixel, multiplied into the pixel shader's o0.a.

    V is 3 for triangles, 2 for lines, 1 for points.  Helper lanes carry extrapolated values.
    The arrays are read-only and may be strided views (the rasterizer computes lane-major);
    use np.ascontiguousarray where C order matters.
    """

    prim: np.ndarray
    quad_x: np.ndarray
    quad_y: np.ndarray
    x: np.ndarray
    y: np.ndarray
    coverage: np.ndarray
    front_face: np.ndarray
    bary: np.ndarray
    bary_screen: np.ndarray
    z: np.ndarray
    w: np.ndarray
    alpha: np.ndarray | None = None

    def __post_init__(self) -> None:
        for f in fields(self):
            a = getattr(self, f.name)
            if a is None and f.name == "alpha":
                continue
            if not isinstance(a, np.ndarray):
                raise ValueError(f"Fragments.{f.name} must be a numpy array, got {type(a).__name__}")
            if a.flags.writeable:
                a = a.view()
                a.flags.writeable = False
                object.__setattr__(self, f.name, a)

    def __len__(self) -> int:
        return int(self.prim.shape[0])

    @property
    def num_quads(self) -> int:
        return int(self.prim.shape[0])

    @property
    def num_covered(self) -> int:
        return int(np.count_nonzero(self.coverage))

    def take(self, quads: np.ndarray | slice) -> Fragments:
        """The quads ``quads`` (indices, a boolean mask or a slice), in that order."""
        return Fragments(**{f.name: None if (a := getattr(self, f.name)) is None else a[quads]
                            for f in fields(Fragments)})

    @staticmethod
    def empty(vertices: int) -> Fragments:
        """An output with no quads, for primitives of ``vertices`` vertices."""
        return Fragments(
            prim=np.zeros(0, _I64), quad_x=np.zeros(0, np.int32), quad_y=np.zeros(0, np.int32),
            x=np.zeros((0, 4), np.int32), y=np.zeros((0, 4), np.int32),
            coverage=np.zeros((0, 4), bool), front_face=np.zeros(0, bool),
            bary=np.zeros((0, 4, vertices), _F32), bary_screen=np.zeros((0, 4, vertices), _F32),
            z=np.zeros((0, 4), _F32), w=np.zeros((0, 4), _F32))

    @staticmethod
    def concatenate(parts: Sequence[Fragments], vertices: int) -> Fragments:
        """Join chunks in order (the order of ``parts`` is rasterization order)."""
        parts = [p for p in parts if len(p)]
        if not parts:
            return Fragments.empty(vertices)
        if len(parts) == 1:
            return parts[0]
        return Fragments(**{f.name: None if getattr(parts[0], f.name) is None
                            else np.concatenate([getattr(p, f.name) for p in parts])
                            for f in fields(Fragments)})


# --------------------------------------------------------------------------------------------
# Argument checking and shared helpers
# --------------------------------------------------------------------------------------------

def snap_to_fixed(v: np.ndarray) -> np.ndarray:
    """float32 render-target coordinates to 16.8 fixed point (int64, units of 1/256 pixel).

    §15.16: exactly 8 fractional bits, round-to-nearest-even (§3.2.4.1), values beyond the range
    (and +-INF) clamp to FixedMin/FixedMax; NaN gives 0 (primitives with NaN are discarded
    before this is reached).
    """
    s = np.asarray(v, dtype=_F32).astype(np.float64) * float(_ONE)   # exact: power-of-two scale
    s = np.nan_to_num(s, nan=0.0, posinf=_FIXED_MAX, neginf=_FIXED_MIN)
    return np.rint(np.clip(s, _FIXED_MIN, _FIXED_MAX)).astype(_I64)


def _check_screen(screen: object, verts: int, what: str) -> np.ndarray:
    arr = np.asarray(screen)
    if verts == 1 and arr.ndim == 2:
        arr = arr[:, None, :]
    if arr.ndim != 3 or arr.shape[1:] != (verts, 4):
        shape = "(Q, 4) or (Q, 1, 4)" if verts == 1 else f"(Q, {verts}, 4)"
        raise ValueError(f"{what} screen positions must have shape {shape}, got {arr.shape}")
    if not (np.issubdtype(arr.dtype, np.floating) or np.issubdtype(arr.dtype, np.integer)):
        raise ValueError(f"{what} screen positions must be numeric, got dtype {arr.dtype}")
    return np.ascontiguousarray(arr, dtype=_F32)


def _check_rect(rect: object, name: str) -> Rect | None:
    if rect is None:
        return None
    try:
        vals = tuple(int(v) for v in rect)  # type: ignore[union-attr]
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a tuple (x0, y0, x1, y1) of integers, got {rect!r}") from None
    if len(vals) != 4:
        raise ValueError(f"{name} must be a tuple (x0, y0, x1, y1) of integers, got {rect!r}")
    return vals  # type: ignore[return-value]


def _clip_rect(width: int, height: int, scissor: object, viewport_rect: object) -> Rect:
    """Intersection of the render target, the viewport's implicit scissor and the scissor."""
    for name, v in (("width", width), ("height", height)):
        if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v <= 0:
            raise ValueError(f"render-target {name} must be a positive integer, got {v!r}")
    x0, y0, x1, y1 = 0, 0, int(width), int(height)
    for rect in (_check_rect(scissor, "scissor"), _check_rect(viewport_rect, "viewport_rect")):
        if rect is not None:
            x0, y0 = max(x0, rect[0]), max(y0, rect[1])
            x1, y1 = min(x1, rect[2]), min(y1, rect[3])
    return (x0, y0, max(x0, x1), max(y0, y1))


def _ceil_div(a: np.ndarray, b: np.ndarray | int) -> np.ndarray:
    return -((-a) // b)


def _lanes_xy(quad_x: np.ndarray, quad_y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per-lane pixel coordinates (N, 4) in TL, TR, BL, BR order (lane-major views)."""
    dx = np.array([0, 1, 0, 1], dtype=np.int32)[:, None]
    dy = np.array([0, 0, 1, 1], dtype=np.int32)[:, None]
    return (quad_x[None, :] + dx).T, (quad_y[None, :] + dy).T


def _readonly(a: np.ndarray) -> np.ndarray:
    a.flags.writeable = False
    return a


def _interpolate(s32: np.ndarray, zv: np.ndarray, w0: np.ndarray, ratio: np.ndarray,
                 flat_w: np.ndarray | bool, flat_z: np.ndarray | bool):
    """Per-lane outputs from lane-major float32 screen barycentrics ``s32`` (V, 4, N).

    Per quad: ``zv`` (V, N) float32 vertex z, ``w0`` (N,) float32 w of vertex 0, ``ratio``
    (V-1, N) float32 r_k = w_0 / w_k; ``flat_w`` / ``flat_z`` ((N,) or one bool for all) mark
    quads whose primitive has the same 1/w / z at every vertex.

    Perspective correction per §16.4 "linear": b_k = s_k (1/w_k) / sum_j s_j (1/w_j), computed
    as b_k = s_k r_k / sum_j s_j r_j; SV_Position.w = 1 / (interpolated 1/w) (§16.3).  z is linear
    in screen space, z = sum_k s_k z_k: exact at a vertex (where s is exactly one-hot).  A
    primitive with constant 1/w gets b = s and a constant w, one with constant z that z,
    exactly, whatever else is drawn with it.  Returns (bary, bary_screen, z, w), read-only
    (N, 4, V) and (N, 4) float32 views of lane-major memory.
    """
    v, _, n = s32.shape
    bary_screen = _readonly(s32.transpose(2, 1, 0))
    if v == 1 or (isinstance(flat_z, bool) and flat_z):
        z = np.broadcast_to(zv[0], (4, n))
    else:
        z = np.multiply(s32[0], zv[0])
        tmp = np.empty_like(z)
        for k in range(1, v):
            z += np.multiply(s32[k], zv[k], out=tmp)
        if not isinstance(flat_z, bool):
            np.copyto(z, np.broadcast_to(zv[0], (4, n)), where=flat_z[None, :])
    if v == 1 or (isinstance(flat_w, bool) and flat_w):
        bary = bary_screen
        w = np.broadcast_to(w0, (4, n))
    else:
        with np.errstate(all="ignore"):
            t = np.empty_like(s32)
            t[0] = s32[0]
            np.multiply(s32[1:], ratio[:, None, :], out=t[1:])
            rcp = t[0] + t[1]
            for k in range(2, v):
                rcp += t[k]
            np.divide(_F32(1.0), rcp, out=rcp)
            t *= rcp
            rcp *= w0
        if not isinstance(flat_w, bool):
            np.copyto(t, s32, where=flat_w[None, None, :])
            np.copyto(rcp, np.broadcast_to(w0, (4, n)), where=flat_w[None, :])
        bary = _readonly(t.transpose(2, 1, 0))
        w = rcp
    return bary, bary_screen, _readonly(z.T), _readonly(w.T)


def _vertex_terms(inv_w: np.ndarray, z: np.ndarray):
    """Per-primitive inputs of _interpolate from (V, P) float64 1/w and z: z32 (V, P),
    w0 (P,), ratio (V-1, P) and the flags uniform 1/w (P,), uniform z (P,)."""
    with np.errstate(all="ignore"):
        w0 = (1.0 / inv_w[0]).astype(_F32)
        ratio = (inv_w[1:] / inv_w[0]).astype(_F32)
    return (z.astype(_F32), w0, ratio, (inv_w == inv_w[:1]).all(axis=0),
            (z == z[:1]).all(axis=0))


# --------------------------------------------------------------------------------------------
# Triangles
# --------------------------------------------------------------------------------------------

@dataclass
class _TriSetup:
    """Per-triangle set-up after snapping and culling (T surviving triangles)."""

    prim: np.ndarray      # (T,) input index
    a: np.ndarray         # (T, 3) int64 edge coefficient on X (oriented: inside >= 0)
    b: np.ndarray         # (T, 3) int64 edge coefficient on Y
    c: np.ndarray         # (T, 3) int64 constant, top-left bias folded in (test: >= 0)
    bias: np.ndarray      # (T, 3) int64 the folded bias (1 for non top-left edges, else 0)
    area: np.ndarray      # (T,) int64 |2 * signed area| in fixed-point units squared
    front: np.ndarray     # (T,) bool
    z32: np.ndarray       # (3, T) float32 z of the vertices (depth bias included)
    w0: np.ndarray        # (T,) float32 w of vertex 0
    ratio: np.ndarray     # (2, T) float32 w_0 / w_k of vertices 1, 2
    a_f: np.ndarray       # (2, T) float64 copy of a of edges 1 and 2, lane-major
    area_32: np.ndarray   # (T,) float32 area
    uniform_w: np.ndarray  # (T,) bool all three 1/w equal: perspective correction is a no-op
    uniform_z: np.ndarray  # (T,) bool all three z equal
    px_lo: np.ndarray     # (T,) pixel bounding box, clamped to the clip rectangle
    px_hi: np.ndarray
    py_lo: np.ndarray
    py_hi: np.ndarray


def _facing(scr: np.ndarray, cull: str, front_ccw: bool
            ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Snapped x, y, twice the signed area, IsFrontFace and "not culled" per triangle: the one
    facing decision solid and wireframe fill share (§15.11, §15.12, §15.11.1 zero-area
    triangles are back facing; §15.16.1 NaN x, y or z discards the primitive)."""
    x = snap_to_fixed(scr[:, :, 0])
    y = snap_to_fixed(scr[:, :, 1])
    area2 = (x[:, 1] - x[:, 0]) * (y[:, 2] - y[:, 0]) - (x[:, 2] - x[:, 0]) * (y[:, 1] - y[:, 0])
    # area2 > 0 is clockwise in y-down render-target space (§15.11).
    clockwise = area2 > 0
    front = (~clockwise if front_ccw else clockwise) & (area2 != 0)
    keep = ~np.isnan(scr[:, :, :3]).any(axis=(1, 2))
    if cull == "back":
        keep &= front
    elif cull == "front":
        keep &= ~front
    return x, y, area2, front, keep


def _triangle_setup(scr: np.ndarray, cull: str, front_ccw: bool, rect: Rect,
                    bias: np.ndarray | None) -> _TriSetup:
    x, y, area2, front, kept = _facing(scr, cull, front_ccw)
    zf = scr[:, :, 2]
    if bias is not None:
        # §15.10: the same bias is added to each vertex's z before interpolator set-up.
        zf = zf + bias[:, None]
    finite = ~np.isnan(zf).any(axis=1)
    keep = kept & finite & (area2 != 0)    # §15.11.1 zero area covers nothing

    sgn = np.sign(area2)[:, None]
    i1, i2 = np.array([1, 2, 0]), np.array([2, 0, 1])       # edge k runs from vertex k+1 to k+2
    ex = (x[:, i2] - x[:, i1]) * sgn
    ey = (y[:, i2] - y[:, i1]) * sgn
    # E_k(P) = ex (Py - y1) - ey (Px - x1): inside > 0 after orientation, E_k(vertex k) = |area2|.
    a = -ey
    b = ex
    c = ey * x[:, i1] - ex * y[:, i1]
    # §3.4.2.1: with the interior on the positive side (y down), a top edge has ey == 0 and
    # ex > 0 (interior below it); a left edge has ey < 0 (interior to its right).
    top_left = (a > 0) | ((a == 0) & (b > 0))
    edge_bias = (~top_left).astype(_I64)

    # Pixel bounding box: centres 256 p + 128 within [min, max] of the vertices, then clamp.
    cx0, cy0, cx1, cy1 = rect
    px_lo = np.maximum(_ceil_div(x.min(axis=1) - _HALF, _ONE), cx0)
    px_hi = np.minimum((x.max(axis=1) - _HALF) // _ONE, cx1 - 1)
    py_lo = np.maximum(_ceil_div(y.min(axis=1) - _HALF, _ONE), cy0)
    py_hi = np.minimum((y.max(axis=1) - _HALF) // _ONE, cy1 - 1)
    keep &= (px_lo <= px_hi) & (py_lo <= py_hi)

    t = np.flatnonzero(keep)
    with np.errstate(all="ignore"):
        inv_w = scr[t, :, 3].astype(np.float64)
    area = np.abs(area2[t])
    z32, w0, ratio, uniform_w, uniform_z = _vertex_terms(
        np.ascontiguousarray(inv_w.T), np.ascontiguousarray(zf[t].T.astype(np.float64)))
    return _TriSetup(
        prim=t.astype(_I64), a=a[t], b=b[t], c=c[t] - edge_bias[t], bias=edge_bias[t],
        area=area, front=front[t], z32=z32, w0=w0, ratio=ratio,
        a_f=np.ascontiguousarray(a[t][:, 1:].T.astype(np.float64)), area_32=area.astype(_F32),
        uniform_w=uniform_w, uniform_z=uniform_z,
        px_lo=px_lo[t], px_hi=px_hi[t], py_lo=py_lo[t], py_hi=py_hi[t])


def _row_spans(s: _TriSetup, rows_tri: np.ndarray, qy: np.ndarray):
    """Exact covered pixel spans of each quad row's two pixel rows.

    For every edge, a_k X + (b_k Y + c_k) >= 0 bounds X from one side (a_k > 0: below, a_k < 0:
    above) or, for a horizontal edge, accepts or rejects the whole pixel row.  Integer floor and
    ceiling divisions make the spans exact, so coverage needs no per-lane edge evaluation.
    Returns lo, hi (R, 2) pixel bounds, ok (R, 2), and the unbiased row constants (R, 2, 3).
    """
    py = 2 * qy[:, None] + np.arange(2)[None, :]                       # (R, 2)
    ok = (py >= s.py_lo[rows_tri, None]) & (py <= s.py_hi[rows_tri, None])
    yy = (_ONE * py + _HALF)[:, :, None]                                # (R, 2, 1)
    a = s.a[rows_tri][:, None, :]                                       # (R, 1, 3)
    val = s.b[rows_tri][:, None, :] * yy + s.c[rows_tri][:, None, :]   # (R, 2, 3)
    pos, neg = a > 0, a < 0
    safe = np.where(a == 0, 1, a)
    # a > 0: X >= ceil(-val / a);  a < 0: X <= floor(val / -a).  Then X = 256 p + 128.
    lo_k = np.where(pos, _ceil_div(_ceil_div(-val, safe) - _HALF, _ONE), np.iinfo(_I64).min)
    hi_k = np.where(neg, ((val // -safe) - _HALF) // _ONE, np.iinfo(_I64).max)
    ok &= ~((a == 0) & (val < 0)).any(axis=-1)
    lo = np.maximum(lo_k.max(axis=-1), s.px_lo[rows_tri, None])
    hi = np.minimum(hi_k.min(axis=-1), s.px_hi[rows_tri, None])
    ok &= lo <= hi
    val_unbiased = val + s.bias[rows_tri][:, None, :]
    return lo, hi, ok, val_unbiased


@dataclass
class _Rows:
    """Quad rows of the triangles of a draw, in rasterization order (R rows)."""

    tri: np.ndarray       # (R,) index into _TriSetup
    qy: np.ndarray        # (R,) quad row
    lo: np.ndarray        # (2, R) int32 first covered pixel of each of the two pixel rows
    hi: np.ndarray        # (2, R) int32 last covered pixel (lo > hi: the pixel row is empty)
    val: np.ndarray       # (4, R) float64 unbiased edge functions of edges 1, 2 at X = 0,
                          # by (edge, pixel row)
    qlo: np.ndarray       # (R,) first quad column
    nq: np.ndarray        # (R,) number of candidate quads


def _rows_of(s: _TriSetup) -> _Rows:
    q_lo, q_hi = s.py_lo >> 1, s.py_hi >> 1
    nrows = q_hi - q_lo + 1
    rows_tri = np.repeat(np.arange(s.prim.size), nrows)
    row_start = np.cumsum(nrows) - nrows
    qy = q_lo[rows_tri] + (np.arange(rows_tri.size) - row_start[rows_tri])
    lo, hi, ok, val = _row_spans(s, rows_tri, qy)
    big = np.iinfo(_I64).max
    qlo = np.where(ok, lo, big).min(axis=1) >> 1
    qhi = np.where(ok, hi, -1).max(axis=1) >> 1
    nq = np.where(ok[:, 0] | ok[:, 1], qhi - qlo + 1, 0)
    lo = np.where(ok, lo, 0)
    hi = np.where(ok, hi, -1)
    return _Rows(tri=rows_tri, qy=qy, lo=np.ascontiguousarray(lo.T, dtype=np.int32),
                 hi=np.ascontiguousarray(hi.T, dtype=np.int32),
                 val=np.ascontiguousarray(
                     val[:, :, 1:].astype(np.float64).transpose(2, 1, 0).reshape(4, -1)),
                 qlo=np.where(nq > 0, qlo, 0), nq=nq)


def _raster_rows(s: _TriSetup, r: _Rows, r0: int, r1: int, uniform_w: bool,
                 uniform_z: bool) -> Fragments:
    """Quads of rows r0:r1, in row order then by x.

    Per-lane work is done lane-major ((..., 4, N) arrays, the long axis innermost) and handed
    out as transposed views: numpy is far faster that way than with small trailing axes.
    """
    nq = r.nq[r0:r1]
    total = int(nq.sum())
    if total == 0:
        return Fragments.empty(3)
    row = np.repeat(np.arange(r0, r1), nq)
    start = np.cumsum(nq) - nq
    qx = np.take(r.qlo, row).astype(np.int32)
    qx += (np.arange(total) - np.repeat(start, nq)).astype(np.int32)

    # Coverage straight from the exact spans (triangle, top-left rule, clip rectangle):
    # lane (dy, dx) of quad n is covered when lo[dy] <= 2 qx + dx <= hi[dy].
    px0 = 2 * qx
    lo_q = np.take(r.lo, row, axis=1) - px0                            # (2, N)
    hi_q = np.take(r.hi, row, axis=1) - px0
    cov = np.empty((2, 2, total), dtype=bool)
    np.less_equal(lo_q, 0, out=cov[:, 0])
    cov[:, 0] &= hi_q >= 0
    np.less_equal(lo_q, 1, out=cov[:, 1])
    cov[:, 1] &= hi_q >= 1
    cov = cov.reshape(4, total)
    keep = cov[0] | cov[1] | cov[2] | cov[3]
    if not keep.all():
        row, qx, px0, cov = row[keep], qx[keep], px0[keep], cov[:, keep]
    n = row.size
    tri = np.take(r.tri, row)

    # Edge functions of edges 1 and 2 at every lane, exact in float64 (integers below 2^50):
    # e[k, dy, dx] = val[k, dy] + a_k (256 (2 qx + dx) + 128).  s_k = e_k / area is then taken
    # in float32 and s_0 = 1 - s_1 - s_2, so a lane on vertex k gets s_k = 1 and the others 0
    # exactly (e_k and the area round to the same float32 there).
    a_t = np.take(s.a_f, tri, axis=1)                                   # (2, N) edges 1, 2
    xx = (_ONE * px0 + _HALF).astype(np.float64)
    e = np.empty((2, 2, 2, n))
    lanes0 = e[:, :, 0]
    np.multiply(a_t[:, None, :], xx, out=lanes0)
    lanes0 += np.take(r.val, row, axis=1).reshape(2, 2, n)
    np.add(lanes0, (float(_ONE) * a_t)[:, None, :], out=e[:, :, 1])
    s32 = np.empty((3, 4, n), dtype=_F32)
    np.copyto(s32[1:], e.reshape(2, 4, n), casting="same_kind")
    s32[1:] /= np.take(s.area_32, tri)
    np.subtract(_F32(1.0), s32[1], out=s32[0])
    s32[0] -= s32[2]
    flat_z: np.ndarray | bool = uniform_z or np.take(s.uniform_z, tri)
    flat_w: np.ndarray | bool = uniform_w or np.take(s.uniform_w, tri)
    ratio = s.ratio if uniform_w else np.take(s.ratio, tri, axis=1)
    bary, bary_screen, z, w = _interpolate(s32, np.take(s.z32, tri, axis=1), np.take(s.w0, tri),
                                           ratio, flat_w, flat_z)

    quad_x = px0
    quad_y = (2 * np.take(r.qy, row)).astype(np.int32)
    lx, ly = _lanes_xy(quad_x, quad_y)
    return Fragments(prim=_readonly(np.take(s.prim, tri)), quad_x=_readonly(quad_x),
                     quad_y=_readonly(quad_y), x=_readonly(lx), y=_readonly(ly),
                     coverage=_readonly(cov.T), front_face=_readonly(np.take(s.front, tri)),
                     bary=bary, bary_screen=bary_screen, z=z, w=w)


def rasterize_triangles_chunks(
    screen: np.ndarray, *, width: int, height: int, cull: str = "back",
    front_counter_clockwise: bool = False, scissor: Rect | None = None,
    viewport_rect: Rect | None = None, bias: np.ndarray | None = None,
    max_quads: int = _MAX_QUADS_PER_CHUNK,
) -> Iterator[Fragments]:
    """rasterize_triangles as a stream of chunks of at most ``max_quads`` quads each (a single
    quad row longer than that is one chunk).

    Chunks come in rasterization order, so a consumer (pixel shader, output merger) can work
    chunk by chunk with bounded memory.
    """
    scr = _check_screen(screen, 3, "triangle")
    if cull not in _CULL_MODES:
        raise ValueError(f"cull must be one of {_CULL_MODES}, got {cull!r}")
    if isinstance(max_quads, bool) or not isinstance(max_quads, (int, np.integer)) or max_quads < 1:
        raise ValueError(f"max_quads must be a positive integer, got {max_quads!r}")
    rect = _clip_rect(width, height, scissor, viewport_rect)
    if bias is not None:
        bias = np.asarray(bias, dtype=_F32)
        if bias.shape != (scr.shape[0],):
            raise ValueError(f"bias must have shape ({scr.shape[0]},), got {bias.shape}")
    if rect[0] >= rect[2] or rect[1] >= rect[3] or scr.shape[0] == 0:
        return
    s = _triangle_setup(scr, cull, bool(front_counter_clockwise), rect, bias)
    if s.prim.size == 0:
        return
    r = _rows_of(s)
    cum = np.cumsum(r.nq)
    first, nrows = 0, r.nq.size
    while first < nrows:
        base = cum[first - 1] if first else 0
        last = max(int(np.searchsorted(cum, base + max_quads, side="right")), first + 1)
        tris = r.tri[first:last]
        part = _raster_rows(s, r, first, last, bool(s.uniform_w[tris].all()),
                            bool(s.uniform_z[tris].all()))
        if len(part):
            yield part
        first = last


def rasterize_triangles(
    screen: np.ndarray, *, width: int, height: int, cull: str = "back",
    front_counter_clockwise: bool = False, scissor: Rect | None = None,
    viewport_rect: Rect | None = None, bias: np.ndarray | None = None,
) -> Fragments:
    """Rasterize triangles given in render-target space (Q, 3, 4) = [x, y, z, 1/w] float32.

    ``cull`` is D3D11_CULL_MODE ("none", "front", "back"), ``front_counter_clockwise`` the
    rasterizer state of the same name.  ``scissor`` (x0, y0, x1, y1), end exclusive, is the
    scissor rectangle when ScissorEnable is TRUE; ``viewport_rect`` the viewport's implicit
    scissor (Viewport.scissor_rect()); both intersect the (width, height) render target.
    ``bias`` (Q,) float32 is the per-triangle depth bias from depth_bias(), added to each
    vertex z before interpolation (§15.10); the clamp of z to [MinDepth, MaxDepth] happens later,
    in the output merger (§15.6), so SV_Position.z here is unclamped (§16.3.1).
    """
    parts = list(rasterize_triangles_chunks(
        screen, width=width, height=height, cull=cull,
        front_counter_clockwise=front_counter_clockwise, scissor=scissor,
        viewport_rect=viewport_rect, bias=bias))
    return Fragments.concatenate(parts, 3)


# --------------------------------------------------------------------------------------------
# Depth bias (§15.10)
# --------------------------------------------------------------------------------------------

def max_depth_slope(screen: np.ndarray) -> np.ndarray:
    """MaxDepthSlope = max(|dz/dx|, |dz/dy|) per triangle (Q,), float32, from snapped x, y.

    The plane of z over the snapped vertex positions (§3.4.1: set-up uses snapped positions);
    zero-area triangles get 0 (they are culled anyway).
    """
    scr = _check_screen(screen, 3, "triangle")
    x = (snap_to_fixed(scr[:, :, 0]).astype(_F32) / _F32(_ONE))
    y = (snap_to_fixed(scr[:, :, 1]).astype(_F32) / _F32(_ONE))
    z = scr[:, :, 2]
    x10, x20 = x[:, 1] - x[:, 0], x[:, 2] - x[:, 0]
    y10, y20 = y[:, 1] - y[:, 0], y[:, 2] - y[:, 0]
    z10, z20 = z[:, 1] - z[:, 0], z[:, 2] - z[:, 0]
    det = x10 * y20 - x20 * y10
    with np.errstate(all="ignore"):
        dzdx = (z10 * y20 - z20 * y10) / det
        dzdy = (z20 * x10 - z10 * x20) / det
        slope = np.maximum(np.abs(dzdx), np.abs(dzdy))
    return np.where(det == 0, _F32(0), slope).astype(_F32)


def _float_exponent(v: np.ndarray) -> np.ndarray:
    """Unbiased IEEE exponent field of float32 values (zero and denormals give -127)."""
    bits = np.asarray(v, dtype=_F32).view(np.uint32)
    return ((bits >> 23) & 0xFF).astype(np.int32) - 127


def depth_bias(
    z: np.ndarray, slope: np.ndarray, *, depth_bias: int, slope_scaled: float, clamp: float,
    depth_format_kind: str, unorm_bits: int = 24,
    max_exponent_of_primitive: np.ndarray | None = None,
) -> np.ndarray:
    """Per-triangle depth bias (Q,) float32, D3D11.3 §15.10, in float32 arithmetic.

    ``z`` (Q, 3) are the vertices' render-target z (used for the float format's exponent),
    ``slope`` (Q,) MaxDepthSlope (max_depth_slope()).  ``depth_format_kind`` is "unorm" (also
    for no depth buffer) or "float".

        UNORM:  Bias = DepthBias * r + SlopeScaledDepthBias * MaxDepthSlope, where r is "the
                minimum representable value > 0 in the depth buffer format, converted to
                float32": 1 / (2^n - 1) for an n-bit UNORM (D16: n = 16, D24: n = 24).
        FLOAT:  Bias = DepthBias * 2^(exponent(max abs(z) in primitive) - 23)
                       + SlopeScaledDepthBias * MaxDepthSlope.
        Clamp:  DepthBiasClamp > 0: min(clamp, Bias); < 0: max(clamp, Bias); 0: none.

    The slope term is only evaluated when SlopeScaledDepthBias != 0 (no 0 * INF = NaN), and the
    bias is exactly 0 when DepthBias and SlopeScaledDepthBias are both 0.  The result is added
    to z of each vertex before interpolation (rasterize_triangles(bias=...)); the output merger
    then clamps z to the viewport's [MinDepth, MaxDepth] before the depth test (§15.6).  Depth
    bias applies to triangles only (not to points or lines, §15.10).
    """
    if depth_format_kind not in ("unorm", "float"):
        raise ValueError(f"depth_format_kind must be 'unorm' or 'float', got {depth_format_kind!r}")
    if isinstance(depth_bias, bool) or not isinstance(depth_bias, (int, np.integer)):
        raise ValueError(f"depth_bias must be an integer (INT DepthBias), got {depth_bias!r}")
    if depth_format_kind == "unorm" and (not isinstance(unorm_bits, (int, np.integer))
                                         or not 1 <= unorm_bits <= 32):
        raise ValueError(f"unorm_bits must be an integer in 1..32, got {unorm_bits!r}")
    slope_arr = np.asarray(slope, dtype=_F32)
    if slope_arr.ndim != 1:
        raise ValueError(f"slope must have shape (Q,), got {slope_arr.shape}")
    zq = np.asarray(z, dtype=_F32)
    if zq.ndim == 1:
        zq = zq[:, None]
    if zq.ndim != 2 or zq.shape[0] != slope_arr.shape[0]:
        raise ValueError(f"z must have shape (Q, 3) matching slope (Q,), got {zq.shape}")
    q = slope_arr.shape[0]
    ss = _F32(slope_scaled)
    if depth_bias == 0 and ss == 0:
        return np.zeros(q, _F32)
    if depth_format_kind == "unorm":
        r = _F32(1.0 / (2.0**unorm_bits - 1.0))
        const = np.full(q, _F32(depth_bias) * r, dtype=_F32)
    else:
        if max_exponent_of_primitive is None:
            exp = _float_exponent(np.abs(zq).max(axis=1))
        else:
            exp = np.asarray(max_exponent_of_primitive, dtype=np.int32)
        scale = np.ldexp(np.ones(q, dtype=np.float64), exp - 23).astype(_F32)
        const = (_F32(depth_bias) * scale).astype(_F32)
    with np.errstate(all="ignore"):
        b = const + ss * slope_arr if ss != 0 else const
        c = _F32(clamp)
        if c > 0:
            b = np.minimum(c, b)
        elif c < 0:
            b = np.maximum(c, b)
    return np.asarray(b, dtype=_F32)


# --------------------------------------------------------------------------------------------
# Lines (§3.4.3 aliased, §3.4.4 alpha-antialiased, §3.4.5 quadrilateral)
# --------------------------------------------------------------------------------------------

def _in_diamond(px: np.ndarray, py: np.ndarray, x: np.ndarray, y: np.ndarray,
                y_major: np.ndarray) -> np.ndarray:
    """Is the fixed-point point (x, y) inside the diamond test area of pixel (px, py)?

    The diamond |u| + |v| < 1/2 around the centre includes its lower-left and lower-right edges
    and bottom corner (y down), excludes the upper edges and the top, left and right corners;
    for y-major lines the right corner is included too.
    """
    u = x - (_ONE * px + _HALF)
    v = y - (_ONE * py + _HALF)
    d = np.abs(u) + np.abs(v)
    edge = d == _HALF
    return (d < _HALF) | (edge & (v > 0)) | (edge & y_major & (u == _HALF) & (v == 0))


def _lines_candidates(x0, y0, x1, y1, ymaj, rect: Rect):
    """Candidate pixels: per column (x-major) or row (y-major) of the clip rectangle the pixel
    whose diamond diagonal the line crosses, plus the pixels whose diamond may hold the start
    point."""
    n = x0.size
    # Work in the line's major axis: (m0, m1) major coordinates, (n0, n1) minor.
    m0, m1 = np.where(ymaj, y0, x0), np.where(ymaj, y1, x1)
    n0, n1 = np.where(ymaj, x0, y0), np.where(ymaj, x1, y1)
    lo = np.maximum(_ceil_div(np.minimum(m0, m1) - _HALF, _ONE), np.where(ymaj, rect[1], rect[0]))
    hi = np.minimum((np.maximum(m0, m1) - _HALF) // _ONE, np.where(ymaj, rect[3], rect[2]) - 1)
    cnt = np.maximum(hi - lo + 1, 0)
    line = np.repeat(np.arange(n), cnt)
    start = np.cumsum(cnt) - cnt
    major = lo[line] + (np.arange(line.size) - start[line])
    c = _ONE * major + _HALF
    dm = (m1 - m0)[line]
    dn = (n1 - n0)[line]
    num = n0[line] * dm + (c - m0[line]) * dn          # minor coordinate on the line = num / dm
    neg = dm < 0
    num, den = np.where(neg, -num, num), np.abs(dm)
    minor = _ceil_div(num, _ONE * den) - 1              # centre within [value - 128, value + 128)
    ym = ymaj[line]
    cand_px = np.where(ym, minor, major)
    cand_py = np.where(ym, major, minor)
    # Start-point pixels: the pixel holding it, and the neighbours whose included bottom corner
    # (above) or right corner (left, y-major) it may sit on.
    fx, fy = x0 // _ONE, y0 // _ONE
    sp_line = np.repeat(np.arange(n), 3)
    sp_px = np.stack([fx, fx - 1, fx], axis=1).reshape(-1)
    sp_py = np.stack([fy, fy, fy - 1], axis=1).reshape(-1)
    return (np.concatenate([line, sp_line]), np.concatenate([cand_px, sp_px]),
            np.concatenate([cand_py, sp_py]))


def _diagonal_hit(px, py, x0, y0, x1, y1, ymaj):
    """Does the segment cross the diamond's diagonal across the major axis, within (-1/2, 1/2]?

    For an x-major line (|slope| <= 1) the line meets the diamond exactly when it crosses the
    vertical diagonal there; the bottom corner (+1/2) is included, the top one excluded.  For
    y-major lines the horizontal diagonal, the right corner (+1/2) included.
    """
    cx, cy = _ONE * px + _HALF, _ONE * py + _HALF
    m0, m1 = np.where(ymaj, y0, x0), np.where(ymaj, y1, x1)
    n0 = np.where(ymaj, x0, y0)
    dm = m1 - m0
    dn = np.where(ymaj, x1 - x0, y1 - y0)
    cm, cn = np.where(ymaj, cy, cx), np.where(ymaj, cx, cy)
    # offset of the line from the centre along the minor axis, times dm
    off = (n0 - cn) * dm + (cm - m0) * dn
    off = np.where(dm < 0, -off, off)
    den = np.abs(dm)
    within = (np.minimum(m0, m1) <= cm) & (cm <= np.maximum(m0, m1))
    return within & (-_HALF * den < off) & (off <= _HALF * den)


def _group_quads(prim_of_px: np.ndarray, px: np.ndarray, py: np.ndarray, rect: Rect):
    """Group covered pixels of primitives into quads ordered by (primitive, qy, qx)."""
    x0, y0, x1, y1 = rect
    qw = ((x1 + 1) >> 1) + 1
    qh = ((y1 + 1) >> 1) + 1
    qkey = (prim_of_px * qh + (py >> 1)) * qw + (px >> 1)
    keys, inv = np.unique(qkey, return_inverse=True)
    cov = np.zeros((keys.size, 4), dtype=bool)
    cov[inv, (py & 1) * 2 + (px & 1)] = True
    quad_x = ((keys % qw) * 2).astype(np.int32)
    quad_y = (((keys // qw) % qh) * 2).astype(np.int32)
    prim = keys // (qw * qh)
    return prim, quad_x, quad_y, cov, inv


LINE_MODES = ("aliased", "alpha_antialiased", "quadrilateral")
QUADRILATERAL_LINE_WIDTH = 1.4        # D3D11_MULTISAMPLE_ANTIALIAS_LINE_WIDTH (§3.4.5)
ALPHA_LINE_WIDTH = 1.0                # §3.4.4: "in D3D11 width is only 1.0f"


def line_mode(multisample_enable: bool, antialiased_line_enable: bool) -> str:
    """The line algorithm the rasterizer state selects (§15.14.1): MultisampleEnable TRUE gives
    quadrilateral lines whatever AntialiasedLineEnable says; otherwise AntialiasedLineEnable
    chooses alpha-antialiased over aliased lines."""
    if multisample_enable:
        return "quadrilateral"
    return "alpha_antialiased" if antialiased_line_enable else "aliased"


def rasterize_lines(screen: np.ndarray, *, width: int, height: int, scissor: Rect | None = None,
                    viewport_rect: Rect | None = None, mode: str = "aliased") -> Fragments:
    """Rasterize lines (Q, 2, 4) = [x, y, z, 1/w] with the algorithm ``mode`` (see
    ``line_mode``; sample count 1):

    * "aliased" (§3.4.3), the diamond-exit rule: "A line covers a pixel if the line exits the
      pixel's diamond test area when traveling along the line from the start towards the end":
      the segment meets the diamond and the end point is not inside it.  Endpoints are snapped
      to 16.8 first (§3.4.1); zero-length lines draw nothing.
    * "quadrilateral" (§3.4.5): a rectangle 1.4 wide with the endpoints at the middle of its
      ends, "drawn with triangles" — see ``_quadrilateral_pixels``; a quad the diagonal
      crosses is one quad of the line (the rectangle is one primitive).
    * "alpha_antialiased" (§3.4.4): a rectangle 1.0 wide; each pixel's coverage goes to
      ``Fragments.alpha`` — see ``_alpha_lines``.

    Lines run in 2x2 quads (§3.5.7).  Attributes vary along the line only, constant across it
    (§15.14.1; §3.4.5 duplicates each end's attributes at its two corners): in every mode the
    screen-space parameter of a lane is the projection of its pixel centre on the snapped
    segment.  IsFrontFace is TRUE (§15.12); depth bias does not apply to lines (§15.10).
    """
    if mode not in LINE_MODES:
        raise ValueError(f"mode must be one of {LINE_MODES}, got {mode!r}")
    scr = _check_screen(screen, 2, "line")
    rect = _clip_rect(width, height, scissor, viewport_rect)
    if rect[0] >= rect[2] or rect[1] >= rect[3] or scr.shape[0] == 0:
        return Fragments.empty(2)
    xs, ys = snap_to_fixed(scr[:, :, 0]), snap_to_fixed(scr[:, :, 1])
    finite = ~np.isnan(scr[:, :, :3]).any(axis=(1, 2))
    dx, dy = xs[:, 1] - xs[:, 0], ys[:, 1] - ys[:, 0]
    keep = np.flatnonzero(finite & ((dx != 0) | (dy != 0)))
    if keep.size == 0:
        return Fragments.empty(2)
    x0, y0, x1, y1 = xs[keep, 0], ys[keep, 0], xs[keep, 1], ys[keep, 1]
    ymaj = np.abs(dy[keep]) > np.abs(dx[keep])      # x-major: -1 <= slope <= 1
    if mode == "alpha_antialiased":
        line, px, py, alpha = _alpha_lines(x0, y0, x1, y1, ymaj, rect)
    elif mode == "quadrilateral":
        line, px, py = _quadrilateral_pixels(scr[keep], width, height, scissor, viewport_rect)
        alpha = None
    else:
        line, px, py = _lines_candidates(x0, y0, x1, y1, ymaj, rect)
        cx0, cy0, cx1, cy1 = rect
        inside = (px >= cx0) & (px < cx1) & (py >= cy0) & (py < cy1)
        line, px, py = line[inside], px[inside], py[inside]
        a0, b0, a1, b1, ym = x0[line], y0[line], x1[line], y1[line], ymaj[line]
        lit = ~_in_diamond(px, py, a1, b1, ym) & (
            _in_diamond(px, py, a0, b0, ym) | _diagonal_hit(px, py, a0, b0, a1, b1, ym))
        line, px, py, alpha = line[lit], px[lit], py[lit], None
    if line.size == 0:
        return Fragments.empty(2)
    # Candidates may repeat (a start-point pixel is often also a diagonal one); quads dedupe.
    li, quad_x, quad_y, cov, inv = _group_quads(line, px, py, rect)
    lane_alpha = None
    if alpha is not None:                          # alpha-line pixels are unique per line
        lane_alpha = np.zeros((li.size, 4), _F32)
        lane_alpha[inv, (py & 1) * 2 + (px & 1)] = alpha

    lx, ly = _lanes_xy(quad_x, quad_y)
    cxf = _ONE * lx.T.astype(_I64) + _HALF                              # (4, N) lane-major
    cyf = _ONE * ly.T.astype(_I64) + _HALF
    a0, b0, a1, b1 = x0[li], y0[li], x1[li], y1[li]
    ddx, ddy = a1 - a0, b1 - b0
    length2 = (ddx * ddx + ddy * ddy).astype(np.float64)
    t1 = ((cxf - a0) * ddx + (cyf - b0) * ddy) / length2
    t0 = ((a1 - cxf) * ddx + (b1 - cyf) * ddy) / length2
    sb = np.stack([t0, t1])                                             # (2, 4, N)
    src = keep[li]
    z32, w0, ratio, uniform_w, uniform_z = _vertex_terms(
        np.ascontiguousarray(scr[src, :, 3].T.astype(np.float64)),
        np.ascontiguousarray(scr[src, :, 2].T.astype(np.float64)))
    bary, bary_screen, z, w = _interpolate(sb.astype(_F32), z32, w0, ratio, uniform_w, uniform_z)
    cov = _readonly(cov)
    return Fragments(prim=src.astype(_I64), quad_x=quad_x, quad_y=quad_y, x=lx, y=ly,
                     coverage=cov, front_face=np.ones(src.size, dtype=bool), bary=bary,
                     bary_screen=bary_screen, z=z, w=w, alpha=lane_alpha)


# Rectangle corners of a quadrilateral line: (end, side) of c0..c3 = p0 + h, p0 - h, p1 - h,
# p1 + h (h the half-width normal), and the two triangles c0 c1 c2, c0 c2 c3 over them.
_QUAD_END = np.array([0, 0, 1, 1])
_QUAD_SIDE = np.array([1.0, -1.0, -1.0, 1.0])
_QUAD_TRIS = np.array([[0, 1, 2], [0, 2, 3]])


def _quadrilateral_pixels(scr: np.ndarray, width: int, height: int, scissor: Rect | None,
                          viewport_rect: Rect | None):
    """§3.4.5 quadrilateral lines: "take 2 endpoints and turn them into a simple rectangle with
    width 1.4, drawn with triangles."  The corners are computed from the unsnapped float32
    endpoints (float64 arithmetic, rounded to float32) and snapped like any triangle vertex
    (§3.4.1: snapping follows primitive expansion); the triangles c0 c1 c2 and c0 c2 c3 follow
    the triangle rules, top-left rule included (§3.4.2), so together they cover each pixel
    centre inside the rectangle once.  Returns (line, px, py) of the covered pixels."""
    p = scr[:, :, :2].astype(np.float64)
    d = p[:, 1] - p[:, 0]
    half = (0.5 * QUADRILATERAL_LINE_WIDTH / np.hypot(d[:, 0], d[:, 1]))[:, None] \
        * np.stack([-d[:, 1], d[:, 0]], 1)
    corners = np.zeros((scr.shape[0], 4, 4), _F32)
    corners[:, :, :2] = p[:, _QUAD_END] + _QUAD_SIDE[None, :, None] * half[:, None, :]
    corners[:, :, 2:] = (0.5, 1.0)                     # coverage only: z and w do not matter
    fr = rasterize_triangles(corners[:, _QUAD_TRIS].reshape(-1, 3, 4), width=width,
                             height=height, cull="none", scissor=scissor,
                             viewport_rect=viewport_rect)
    cov = np.asarray(fr.coverage)
    line = np.broadcast_to((np.asarray(fr.prim) // 2)[:, None], cov.shape)[cov]
    return line, np.asarray(fr.x)[cov].astype(_I64), np.asarray(fr.y)[cov].astype(_I64)


def _alpha_lines(x0, y0, x1, y1, ymaj, rect: Rect):
    """§3.4.4 alpha-antialiased lines: "a rectangle, with the line's two vertices centered on
    two opposite 'ends' of the rectangle, and the other two edges separated by a width (in
    D3D11 width is only 1.0f)"; the coverage of each pixel by it is "estimated by some
    algorithm" the spec leaves to the implementation.  The rule chosen here: the coverage is
    the exact area of the pixel's unit square inside the rectangle (a box filter, so a line's
    total contribution equals its area whatever its direction — one of the properties §3.4.4
    asks for), built on the snapped endpoints, computed in float64 and rounded to float32;
    pixels with coverage 0 are not drawn.  The reference kernel of the spec is wider (3x3),
    so lines here look sharper than the diagram's.

    Returns (line, px, py, coverage) for the covered pixels inside ``rect``, unique per line."""
    f = float(_ONE)
    ax, ay, bx, by = x0 / f, y0 / f, x1 / f, y1 / f
    # Candidates: per column (x-major) or row (y-major) touched by the rectangle, the pixels
    # within 2 of the line there: within one column the rectangle lies within
    # |slope| / 2 + (width / 2) / cos <= 1/2 + 1/sqrt(2) of the line's value at its centre.
    m0, m1 = np.where(ymaj, ay, ax), np.where(ymaj, by, bx)
    n0, n1 = np.where(ymaj, ax, ay), np.where(ymaj, bx, by)
    reach = 0.5 * ALPHA_LINE_WIDTH
    lo = np.maximum(np.floor(np.minimum(m0, m1) - reach).astype(_I64),
                    np.where(ymaj, rect[1], rect[0]))
    hi = np.minimum(np.floor(np.maximum(m0, m1) + reach).astype(_I64),
                    np.where(ymaj, rect[3], rect[2]) - 1)
    cnt = np.maximum(hi - lo + 1, 0)
    line = np.repeat(np.arange(x0.size), cnt)
    major = lo[line] + (np.arange(line.size) - np.repeat(np.cumsum(cnt) - cnt, cnt))
    slope = ((n1 - n0) / (m1 - m0))[line]
    centre = n0[line] + (major + 0.5 - m0[line]) * slope
    minor = np.floor(centre).astype(_I64)[:, None] + np.arange(-2, 3)
    line = np.repeat(line, 5)
    major = np.repeat(major, 5)
    minor = minor.reshape(-1)
    ym = ymaj[line]
    px, py = np.where(ym, minor, major), np.where(ym, major, minor)
    cx0, cy0, cx1, cy1 = rect
    inside = (px >= cx0) & (px < cx1) & (py >= cy0) & (py < cy1)
    line, px, py = line[inside], px[inside], py[inside]
    cover = _rectangle_coverage(px, py, ax[line], ay[line], bx[line], by[line],
                                ALPHA_LINE_WIDTH).astype(_F32)
    hit = cover > 0
    return line[hit], px[hit], py[hit], cover[hit]


def _rectangle_coverage(px: np.ndarray, py: np.ndarray, ax: np.ndarray, ay: np.ndarray,
                        bx: np.ndarray, by: np.ndarray, width: float) -> np.ndarray:
    """Area of the unit square [px, px+1] x [py, py+1] inside the rectangle of ``width`` whose
    centre line runs from (ax, ay) to (bx, by) (float64, pixel units; length > 0): the square,
    in the line's frame (u along, v across, a rotation, so areas are kept), clipped to
    0 <= u <= length and |v| <= width / 2 (Sutherland-Hodgman, all candidates at once), then
    the shoelace formula."""
    dx, dy = bx - ax, by - ay
    length = np.hypot(dx, dy)
    cs, sn = dx / length, dy / length
    sx = px[:, None] + np.array([0.0, 1.0, 1.0, 0.0]) - ax[:, None]      # (M, 4) corners
    sy = py[:, None] + np.array([0.0, 0.0, 1.0, 1.0]) - ay[:, None]
    poly = np.stack([sx * cs[:, None] + sy * sn[:, None],
                     -sx * sn[:, None] + sy * cs[:, None]], axis=2)      # (M, 4, 2) in (u, v)
    count = np.full(px.size, 4)
    h = 0.5 * width
    with np.errstate(all="ignore"):            # slots past a polygon's count hold junk
        for axis, sign, limit in ((0, -1.0, np.zeros_like(length)), (0, 1.0, length),
                                  (1, -1.0, np.full_like(length, h)),
                                  (1, 1.0, np.full_like(length, h))):
            poly, count = _clip_half_plane(poly, count, axis, sign, limit)
        nxt = np.roll(poly, -1, axis=1)
        valid = np.arange(poly.shape[1])[None, :] < count[:, None]
        # close each polygon: the last valid vertex pairs with vertex 0
        nxt[np.arange(px.size), np.maximum(count - 1, 0)] = poly[:, 0]
        cross = poly[:, :, 0] * nxt[:, :, 1] - nxt[:, :, 0] * poly[:, :, 1]
    return np.clip(0.5 * np.abs(np.where(valid, cross, 0.0).sum(axis=1)), 0.0, 1.0)


def _clip_half_plane(poly: np.ndarray, count: np.ndarray, axis: int, sign: float,
                     limit: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Clip convex polygons (M, V, 2) with ``count`` vertices each to sign * p[axis] <= limit
    (limit (M,); for sign -1 that is p[axis] >= -limit).  Returns (M, 2V, 2) and the counts."""
    m, v = poly.shape[:2]
    idx = np.arange(v)
    valid = idx[None, :] < count[:, None]
    nxt_i = np.where(idx[None, :] + 1 < count[:, None], idx[None, :] + 1, 0)
    nxt = np.take_along_axis(poly, nxt_i[:, :, None], axis=1)
    d = sign * poly[:, :, axis] - limit[:, None]
    dn = sign * nxt[:, :, axis] - limit[:, None]
    keep = valid & (d <= 0)
    cross = valid & ((d < 0) & (dn > 0) | (d > 0) & (dn < 0))
    t = d / (d - dn)
    inter = poly + t[:, :, None] * (nxt - poly)
    out = np.stack([poly, inter], axis=2).reshape(m, 2 * v, 2)
    ok = np.stack([keep, cross], axis=2).reshape(m, 2 * v)
    order = np.argsort(~ok, axis=1, kind="stable")                      # valid vertices first
    counts = ok.sum(axis=1)
    size = max(int(counts.max(initial=0)), 1)
    return np.take_along_axis(out, order[:, :size, None], axis=1), counts


# --------------------------------------------------------------------------------------------
# Wireframe triangles (§15.1 FillMode = D3D11_FILL_WIREFRAME)
# --------------------------------------------------------------------------------------------

_EDGES = np.array([[0, 1], [1, 2], [2, 0]])


def rasterize_wireframe(screen: np.ndarray, *, width: int, height: int, cull: str = "back",
                        front_counter_clockwise: bool = False, scissor: Rect | None = None,
                        viewport_rect: Rect | None = None, bias: np.ndarray | None = None,
                        skip_edges: np.ndarray | None = None, mode: str = "aliased") -> Fragments:
    """Rasterize triangles (Q, 3, 4) = [x, y, z, 1/w] in wireframe fill mode (§15.13).

    Culling and IsFrontFace are decided on the triangle as in solid mode (§15.11, §15.12: the
    snapped winding; §15.11.1 zero-area triangles are back facing, so drawn unless culled).  Each surviving triangle is then
    drawn as its three edges v0->v1, v1->v2, v2->v0 with the rules of the line ``mode``
    (rasterize_lines; §15.13: "using line rasterization rules for whatever line mode is
    currently set"), in that order, so an edge shared by two triangles is drawn by both.  A
    lane's barycentrics are the line's, mapped onto the triangle's two edge vertices (the third weighs 0), so
    attributes, z (with the triangle's depth bias, §15.10) and w vary along the edge only.
    ``skip_edges`` (Q, 3) bool marks edges v0v1, v1v2, v2v0 not to draw (those the clipper made).
    Fragments.prim is the triangle's index; quads are ordered by triangle, edge, then row/col.
    """
    scr = _check_screen(screen, 3, "triangle")
    if cull not in _CULL_MODES:
        raise ValueError(f"cull must be one of {_CULL_MODES}, got {cull!r}")
    rect = _clip_rect(width, height, scissor, viewport_rect)
    if rect[0] >= rect[2] or rect[1] >= rect[3] or scr.shape[0] == 0:
        return Fragments.empty(3)
    _, _, _, front, keep = _facing(scr, cull, front_counter_clockwise)
    tri = np.flatnonzero(keep)
    if tri.size == 0:
        return Fragments.empty(3)
    sub = scr[tri]
    if bias is not None:
        sub = sub.copy()
        sub[:, :, 2] += np.asarray(bias, _F32)[tri, None]
    lines = sub[:, _EDGES].reshape(-1, 2, 4)                        # (3T, 2, 4)
    edge_id = np.tile(np.arange(3), tri.size)
    tri_of_line = np.repeat(tri, 3)
    if skip_edges is not None:
        draw = ~np.asarray(skip_edges, bool)[tri].reshape(-1)
        lines, edge_id, tri_of_line = lines[draw], edge_id[draw], tri_of_line[draw]
    fr = rasterize_lines(lines, width=width, height=height, scissor=scissor,
                         viewport_rect=viewport_rect, mode=mode)
    n = len(fr)
    if n == 0:
        return Fragments.empty(3)
    li = np.asarray(fr.prim)
    e = _EDGES[edge_id[li]]                                         # (N, 2) triangle vertices
    rows = np.arange(n)

    def widen(b2: np.ndarray) -> np.ndarray:
        out = np.zeros((n, 4, 3), _F32)
        out[rows, :, e[:, 0]] = b2[:, :, 0]
        out[rows, :, e[:, 1]] = b2[:, :, 1]
        return out

    prim = tri_of_line[li].astype(_I64)
    return Fragments(prim=prim, quad_x=fr.quad_x, quad_y=fr.quad_y, x=fr.x, y=fr.y,
                     coverage=fr.coverage, front_face=front[prim], bary=widen(np.asarray(fr.bary)),
                     bary_screen=widen(np.asarray(fr.bary_screen)), z=fr.z, w=fr.w,
                     alpha=fr.alpha)


# --------------------------------------------------------------------------------------------
# Points (§3.4.6)
# --------------------------------------------------------------------------------------------

def rasterize_points(screen: np.ndarray, *, width: int, height: int, scissor: Rect | None = None,
                     viewport_rect: Rect | None = None) -> Fragments:
    """Rasterize points (Q, 4) or (Q, 1, 4) = [x, y, z, 1/w].

    §3.4.6: a point is a 1x1 square centred on its (snapped) vertex, covered like two triangles
    under the top-left rule: its left and top edges are in, right and bottom out, so exactly the
    one pixel whose centre lies in [x - 1/2, x + 1/2) x [y - 1/2, y + 1/2) is lit.  Attributes
    are the vertex's own; the pixel's quad is emitted with three helper lanes.  No culling,
    IsFrontFace TRUE (§15.12), no depth bias (§15.10).
    """
    scr = _check_screen(screen, 1, "point")
    rect = _clip_rect(width, height, scissor, viewport_rect)
    if rect[0] >= rect[2] or rect[1] >= rect[3] or scr.shape[0] == 0:
        return Fragments.empty(1)
    xs, ys = snap_to_fixed(scr[:, 0, 0]), snap_to_fixed(scr[:, 0, 1])
    px = _ceil_div(xs, _ONE) - 1      # 256 p + 128 in [X - 128, X + 128)
    py = _ceil_div(ys, _ONE) - 1
    cx0, cy0, cx1, cy1 = rect
    ok = ~np.isnan(scr[:, 0, :3]).any(axis=1) & (px >= cx0) & (px < cx1) & (py >= cy0) & (py < cy1)
    src = np.flatnonzero(ok)
    px, py = px[src], py[src]
    if src.size == 0:
        return Fragments.empty(1)
    quad_x = (px & ~1).astype(np.int32)
    quad_y = (py & ~1).astype(np.int32)
    cov = np.zeros((src.size, 4), dtype=bool)
    cov[np.arange(src.size), (py & 1) * 2 + (px & 1)] = True
    lx, ly = _lanes_xy(quad_x, quad_y)
    ones = np.ones((src.size, 4, 1), dtype=_F32)
    with np.errstate(all="ignore"):
        w = (_F32(1.0) / scr[src, 0, 3]).astype(_F32)
    return Fragments(prim=src.astype(_I64), quad_x=quad_x, quad_y=quad_y, x=lx, y=ly,
                     coverage=cov, front_face=np.ones(src.size, dtype=bool), bary=ones,
                     bary_screen=ones.copy(), z=np.repeat(scr[src, 0, 2][:, None], 4, axis=1),
                     w=np.repeat(w[:, None], 4, axis=1))
