"""The output merger of the reference pipeline (D3D11.3 functional spec, chapter 17).

Depth/stencil testing and update, blending, write masks and the conversion of pixel-shader
outputs to render-target formats, for a whole draw's fragments at once.

Data layout (one design, used by every function here):

* A render target is a ``ColorTarget``: ``data`` holds the raw texels of the bound RTV,
  ``(H, W, bytes_per_element)`` uint8, exactly the resource's bytes, and ``format`` the view's
  format.  For each fragment the merger reads the destination texel, decodes it to float32
  (``formats.decode``), blends in float32, encodes the result (``formats.encode``) and merges
  the bytes under the write mask, as hardware does: channels the mask excludes keep their bits
  exactly, and UNORM values round-trip bit-exactly.
* A depth-stencil buffer is a ``DepthStencilTarget``: ``depth`` ``(H, W)`` float64 holding the
  depth the buffer stores exactly (``formats.quantize_depth``: ``code / (2^n - 1)`` for UNORM
  formats, the float32 value for float formats), ``stencil`` ``(H, W)`` uint8 or None, the DSV
  format and the DSV's read-only flags; ``from_bytes`` / ``to_bytes`` convert to resource bytes.
* Fragments are ``PixelFragments``: flat ``(F,)`` arrays (pixel x, y, depth, facing, coverage,
  rasterization order) plus the pixel shader's outputs per render-target slot.

Targets are updated in place.  Fragments that hit the same pixel are resolved in rasterization
order by layers: fragments are sorted stably by (pixel, order), each gets its occurrence index at
its pixel, and layer k (at most one fragment per pixel) is one vectorized pass; the result equals
processing the fragments one at a time in order.

Spec rules implemented:

* 17.10 Depth Clamp: z (interpolated, or SV_Depth from the shader, 16.9.2) is clamped with
  ``min(MaxDepth, max(MinDepth, z))`` under the 3.1 min/max rules, so a NaN depth becomes
  MinDepth.
* 17.11 Depth Comparison: the clamped z is converted to the depth buffer's precision (round to
  nearest, ``formats.quantize_depth``; nothing for D32) and then compared ``z DepthFunc stored``.
  No depth buffer bound: the test passes.
* 17.9: DepthEnable false means no depth test and no depth write; a stencil op then sees the depth
  test as passed.  StencilEnable false, or a format without stencil, or no DSV: the stencil test
  passes and nothing is written.  Depth is written only by fragments that pass both tests, when
  DepthWriteMask is ALL and the DSV is not read-only for depth (17.13).
* Stencil (17.8, 17.12): ``(StencilRef & ReadMask) StencilFunc (stored & ReadMask)``; the op is
  StencilFailOp, StencilDepthFailOp or StencilPassOp, from FrontFace or BackFace by the
  fragment's SV_IsFrontFace; the result is merged under StencilWriteMask (and the DSV's stencil
  read-only flag).  StencilRef's low 8 bits are used.
* 17.5 Blending Precision: float32 math honouring the 3.1 rules (float32 denormals flushed to
  sign-preserved zero on input and output of each operation; NaN and signed zero propagate, also
  through 0 weights).  Source colors, SRC1 and BlendFactor are clamped to the target's range
  before blending (UNORM and sRGB [0, 1], SNORM [-1, 1], float formats unclamped, which the
  spec permits for float16/11/10) and the result is clamped to the range after it; SNORM
  intermediates such as 1 - x are not clamped.  The destination is decoded from the target's
  format (components it lacks read as 0, 0, 0, 1; e.g. R11G11B10 alpha is 1, 19.3.4), so sRGB
  targets blend in linear space (17.4) and the result is encoded back with the format's rules
  (UNORM: NaN -> 0, round half up, 0.5 -> 128).
* 17.1: MIN and MAX ignore the blend factors (the min/max instruction semantics: a NaN operand
  gives the other one).  SRC_ALPHA_SAT is (f, f, f, 1) with f = min(As, 1 - Ad).
* 17.6 Dual Source Color Blending: SRC1_* factors read the shader's o1 (``colors[1]``), only
  render target 0 is blended; a target bound at another slot is debug-layer error #377.
* 16.9.1: a slot whose shader output is absent is not modified, whatever the masks; 17.15 write
  masks limit writes only, never what blending reads.
* Integer (UINT/SINT) targets do not blend: enabling it is debug-layer error #376; with
  ``strict=False`` the values are written unblended.  Values convert by the 3.2.3 integer rules
  (clamped to the format's range).
* 17.17 SampleMask / 16.9.4 oMask / 17.18 Alpha-to-coverage, single-sample: bit 0 of SampleMask
  and of SV_Coverage masks the fragment; alpha-to-coverage (off when the shader writes
  SV_Coverage) keeps a fragment when o0.a >= 0.5 (the spec fixes only alpha <= 0 -> no coverage,
  >= 1 -> full, NaN -> none; the 0.5 threshold is hlslpy's choice for one sample).
* 16.12.1 ForceEarlyDepthStencil: ``early_depth_stencil`` runs the depth/stencil part before
  the shader on the interpolated z; SV_Depth written later is ignored (``merge(...,
  depth_stencil_done=True)``).
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from enum import IntFlag
from functools import cache
from typing import Any

import numpy as np

from .errors import PipelineError
from .formats import (
    Format,
    Kind,
    decode,
    encode,
    format_info,
    quantize_depth,
    view_format_supported,
)
from .states import (
    Blend,
    BlendDesc,
    BlendOp,
    ComparisonFunc,
    DepthStencilDesc,
    DepthStencilOpDesc,
    DepthWriteMask,
    RenderTargetBlendDesc,
    StencilOp,
)

__all__ = [
    "ClearFlag",
    "ColorTarget",
    "DepthStencilTarget",
    "MergeResult",
    "OutputMergerState",
    "PixelFragments",
    "alpha_to_coverage",
    "apply_write_mask",
    "blend",
    "blend_range",
    "check_merge_state",
    "clamp_depth",
    "clear_depth_stencil",
    "clear_render_target",
    "depth_test",
    "early_depth_stencil",
    "encode_output",
    "merge",
    "prepare_depth",
    "rasterization_layers",
    "stencil_test",
    "stencil_update",
]

_F32 = np.float32
_FLT_MIN = np.float32(np.finfo(np.float32).tiny)
_MAX_RENDER_TARGETS = 8                  # D3D11_SIMULTANEOUS_RENDER_TARGET_COUNT
_DEPTH_FORMATS = (Format.D16_UNORM, Format.D24_UNORM_S8_UINT, Format.D32_FLOAT,
                  Format.D32_FLOAT_S8X24_UINT)


# --------------------------------------------------------------------------------------------
# Targets, fragments, state, results
# --------------------------------------------------------------------------------------------


@dataclass(eq=False)
class ColorTarget:
    """A bound render target view: raw texels ``data`` (H, W, bytes_per_element) uint8 and the
    view's ``format`` (any RTV-capable format).  The merger writes ``data`` in place."""

    data: np.ndarray
    format: Format

    def __post_init__(self) -> None:
        fmt = Format.parse(self.format)
        info = format_info(fmt)
        if not view_format_supported(fmt, "RTV") or not info.codec:
            raise PipelineError(f"the format {fmt.label} cannot be used with a RenderTarget view")
        self.format = fmt
        d = self.data
        if (not isinstance(d, np.ndarray) or d.dtype != np.uint8 or d.ndim != 3
                or d.shape[2] != info.bytes_per_element):
            got = getattr(d, "shape", None), getattr(d, "dtype", type(d).__name__)
            raise ValueError(f"ColorTarget.data for {fmt.dxgi_name} must be a uint8 array of shape "
                             f"(H, W, {info.bytes_per_element}), got {got}")

    @property
    def height(self) -> int:
        return int(self.data.shape[0])

    @property
    def width(self) -> int:
        return int(self.data.shape[1])

    @classmethod
    def create(cls, format: Format | str | int, width: int, height: int,
               color: Sequence[float] = (0.0, 0.0, 0.0, 0.0)) -> ColorTarget:
        """A new target cleared to ``color`` (ClearRenderTargetView rules)."""
        info = format_info(format)
        t = cls(np.zeros((height, width, info.bytes_per_element), np.uint8), info.format)
        clear_render_target(t, color)
        return t

    def decoded(self) -> np.ndarray:
        """The texels as a shader reads them, (H, W, 4)."""
        return decode(self.format, self.data)


@dataclass(eq=False)
class DepthStencilTarget:
    """A bound depth-stencil view.

    ``depth`` (H, W) float64: the stored depth, exactly (quantized, see module docstring);
    ``stencil`` (H, W) uint8, or None for D16_UNORM / D32_FLOAT; ``format`` the DSV format;
    ``read_only_depth`` / ``read_only_stencil`` the D3D11_DSV_FLAG_READ_ONLY_* flags (17.13).
    Updated in place by the merger.
    """

    depth: np.ndarray
    stencil: np.ndarray | None
    format: Format
    read_only_depth: bool = False
    read_only_stencil: bool = False

    def __post_init__(self) -> None:
        fmt = Format.parse(self.format)
        if fmt not in _DEPTH_FORMATS:
            raise PipelineError(f"the format {fmt.label} cannot be used with a DepthStencil view; "
                                "use D16_UNORM, D24_UNORM_S8_UINT, D32_FLOAT or "
                                "D32_FLOAT_S8X24_UINT")
        self.format = fmt
        d = np.asarray(self.depth)
        if d.ndim != 2:
            raise ValueError(f"DepthStencilTarget.depth must have shape (H, W), got {d.shape}")
        if d.dtype != np.float64:
            d = d.astype(np.float64)
        self.depth = d
        has_stencil = format_info(fmt).has_stencil
        if self.stencil is None:
            if has_stencil:
                self.stencil = np.zeros(d.shape, np.uint8)
        else:
            if not has_stencil:
                raise ValueError(f"{fmt.dxgi_name} has no stencil; pass stencil=None")
            s = np.asarray(self.stencil)
            if s.shape != d.shape:
                raise ValueError(f"stencil shape {s.shape} differs from depth shape {d.shape}")
            if s.dtype != np.uint8:
                s = s.astype(np.uint8)
            self.stencil = s

    @property
    def height(self) -> int:
        return int(self.depth.shape[0])

    @property
    def width(self) -> int:
        return int(self.depth.shape[1])

    @classmethod
    def create(cls, format: Format | str | int, width: int, height: int, depth: float = 1.0,
               stencil: int = 0) -> DepthStencilTarget:
        """A new buffer cleared to ``depth`` / ``stencil``."""
        fmt = Format.parse(format)
        t = cls(np.zeros((height, width)), None, fmt)
        clear_depth_stencil(t, ClearFlag.DEPTH | ClearFlag.STENCIL, depth, stencil)
        return t

    @classmethod
    def from_bytes(cls, format: Format | str | int, raw: np.ndarray, *,
                   read_only_depth: bool = False,
                   read_only_stencil: bool = False) -> DepthStencilTarget:
        """From the resource's bytes (H, W, bytes_per_element)."""
        fmt = Format.parse(format)
        if fmt not in _DEPTH_FORMATS:
            raise PipelineError(f"the format {fmt.label} cannot be used with a DepthStencil view")
        info = format_info(fmt)
        raw = np.asarray(raw, dtype=np.uint8)
        if raw.ndim != 3 or raw.shape[2] != info.bytes_per_element:
            raise ValueError(f"raw bytes for {fmt.dxgi_name} must have shape (H, W, "
                             f"{info.bytes_per_element}), got {raw.shape}")
        word = np.zeros(raw.shape[:2], np.uint64)
        for i in range(info.bytes_per_element):
            word |= raw[..., i].astype(np.uint64) << np.uint64(8 * i)
        dch = info.channels[0]
        code = (word >> np.uint64(dch.offset)) & np.uint64((1 << dch.bits) - 1)
        if dch.kind is Kind.UNORM:
            depth = code.astype(np.float64) / float((1 << dch.bits) - 1)
        else:
            depth = code.astype(np.uint32).view(np.float32).astype(np.float64)
        stencil = None
        if info.has_stencil:
            sch = info.channels[1]
            stencil = ((word >> np.uint64(sch.offset)) & np.uint64(0xFF)).astype(np.uint8)
        return cls(depth, stencil, fmt, read_only_depth, read_only_stencil)

    def to_bytes(self) -> np.ndarray:
        """The resource's bytes (H, W, bytes_per_element); unused bits are 0."""
        info = format_info(self.format)
        dch = info.channels[0]
        if dch.kind is Kind.UNORM:
            code = np.rint(self.depth * float((1 << dch.bits) - 1)).astype(np.uint64)
        else:
            code = self.depth.astype(np.float32).view(np.uint32).astype(np.uint64)
        word = code << np.uint64(dch.offset)
        if info.has_stencil and self.stencil is not None:
            word |= self.stencil.astype(np.uint64) << np.uint64(info.channels[1].offset)
        shifts = np.arange(info.bytes_per_element, dtype=np.uint64) * np.uint64(8)
        return ((word[..., None] >> shifts) & np.uint64(0xFF)).astype(np.uint8)

    def decoded_depth(self) -> np.ndarray:
        """The depth as a shader reading the depth plane sees it (float32)."""
        return self.depth.astype(np.float32)


@dataclass(eq=False)
class PixelFragments:
    """The fragments of a draw reaching the output merger, as flat (F,) arrays.

    x, y:          int pixel coordinates.
    z:             float32 depth after interpolation and depth bias (SV_Position.z).
    front_face:    bool SV_IsFrontFace (default all True: lines and points are front facing).
    covered:       bool; False for helper lanes and discarded fragments (default all True).
    order:         int64 rasterization-order key, increasing in the order the fragments were
                   generated (primitive, then fragment); default 0..F-1.
    colors:        per render-target slot, the shader's SV_TargetN (F, k) with k = 1..4 (missing
                   components read 0) or None when the shader does not write that slot.  Float
                   outputs for float/UNORM/SNORM/sRGB targets; uint32/int32 outputs for
                   UINT/SINT targets (a mismatched type is reinterpreted bit for bit, the
                   output registers being untyped).
    depth_out:     SV_Depth (F,) float32 or None; replaces z (16.9.2).
    coverage_out:  SV_Coverage (F,) uint32 or None; bit 0 masks the fragment (16.9.4).
    """

    x: np.ndarray
    y: np.ndarray
    z: np.ndarray
    front_face: np.ndarray | None = None
    covered: np.ndarray | None = None
    order: np.ndarray | None = None
    colors: Sequence[np.ndarray | None] = ()
    depth_out: np.ndarray | None = None
    coverage_out: np.ndarray | None = None

    def __post_init__(self) -> None:
        self.x = np.asarray(self.x).astype(np.int64, copy=False).reshape(-1)
        n = self.x.shape[0]

        def flat(name: str, value: Any, dtype: Any, default: Any) -> np.ndarray:
            a = np.full(n, default, dtype) if value is None else np.asarray(value)
            if a.shape != (n,):
                raise ValueError(f"PixelFragments.{name} must have shape ({n},), got {a.shape}")
            return a.astype(dtype, copy=False)

        self.y = flat("y", self.y, np.int64, 0)
        self.z = flat("z", self.z, np.float32, 0.0)
        self.front_face = flat("front_face", self.front_face, np.bool_, True)
        self.covered = flat("covered", self.covered, np.bool_, True)
        self.order = (np.arange(n, dtype=np.int64) if self.order is None
                      else flat("order", self.order, np.int64, 0))
        if self.depth_out is not None:
            self.depth_out = flat("depth_out", self.depth_out, np.float32, 0.0)
        if self.coverage_out is not None:
            self.coverage_out = flat("coverage_out", self.coverage_out, np.uint32, 0)
        colors = list(self.colors)
        if len(colors) > _MAX_RENDER_TARGETS:
            raise ValueError(f"at most {_MAX_RENDER_TARGETS} color outputs, got {len(colors)}")
        for i, c in enumerate(colors):
            if c is None:
                continue
            a = np.asarray(c)
            if a.ndim == 1:
                a = a[:, None]
            if a.ndim != 2 or a.shape[0] != n or not 1 <= a.shape[1] <= 4:
                raise ValueError(f"PixelFragments.colors[{i}] must have shape ({n}, 1..4), "
                                 f"got {a.shape}")
            colors[i] = a
        self.colors = tuple(colors)

    def __len__(self) -> int:
        return int(self.x.shape[0])

    def color(self, slot: int) -> np.ndarray | None:
        """SV_Target<slot>, or None when the shader does not write it."""
        return self.colors[slot] if slot < len(self.colors) else None

    @classmethod
    def from_quads(cls, quads: Any, colors: Sequence[np.ndarray | None] = (), *,
                   covered: np.ndarray | None = None, depth_out: np.ndarray | None = None,
                   coverage_out: np.ndarray | None = None,
                   order_offset: int = 0) -> PixelFragments:
        """From the rasterizer's 2x2 quads (``raster.Fragments``, lanes 4q + i), with the pixel
        shader's per-lane outputs.  ``covered`` (4N,) overrides the rasterizer coverage (e.g.
        to remove discarded lanes); ``order_offset`` shifts the order keys (for later chunks of
        the same draw).  The rasterizer emits quads in rasterization order, so lane position is
        the order key."""
        x = np.asarray(quads.x).reshape(-1)
        n = x.shape[0]
        cov = np.asarray(quads.coverage).reshape(-1) if covered is None else covered
        return cls(x=x, y=np.asarray(quads.y).reshape(-1), z=np.asarray(quads.z).reshape(-1),
                   front_face=np.repeat(np.asarray(quads.front_face), 4), covered=cov,
                   order=np.arange(n, dtype=np.int64) + order_offset, colors=colors,
                   depth_out=depth_out, coverage_out=coverage_out)


@dataclass(frozen=True)
class OutputMergerState:
    """The output-merger state of a draw: OMSetDepthStencilState (desc, StencilRef),
    OMSetBlendState (desc, BlendFactor, SampleMask) and the viewport's MinDepth/MaxDepth.
    Which slots have RTVs is the ``targets`` list given to ``merge`` (None = no RTV).
    Defaults are the device's initial state (blend factor 1, sample mask 0xffffffff)."""

    depth_stencil: DepthStencilDesc = field(default_factory=DepthStencilDesc)
    stencil_ref: int = 0
    blend: BlendDesc = field(default_factory=BlendDesc)
    blend_factor: tuple[float, float, float, float] = (1.0, 1.0, 1.0, 1.0)
    sample_mask: int = 0xFFFFFFFF
    min_depth: float = 0.0
    max_depth: float = 1.0

    def __post_init__(self) -> None:
        if not isinstance(self.depth_stencil, DepthStencilDesc):
            raise TypeError("depth_stencil must be a DepthStencilDesc")
        if not isinstance(self.blend, BlendDesc):
            raise TypeError("blend must be a BlendDesc")
        for name in ("stencil_ref", "sample_mask"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or not 0 <= v < 2**32:
                raise ValueError(f"{name} must be a UINT (0..0xffffffff), got {v!r}")
        bf = tuple(float(_F32(c)) for c in self.blend_factor)
        if len(bf) != 4:
            raise ValueError(f"blend_factor must be 4 floats (R, G, B, A), got {self.blend_factor!r}")
        object.__setattr__(self, "blend_factor", bf)
        object.__setattr__(self, "min_depth", float(_F32(self.min_depth)))
        object.__setattr__(self, "max_depth", float(_F32(self.max_depth)))


@dataclass(eq=False)
class MergeResult:
    """Per-fragment outcomes of ``merge`` / ``early_depth_stencil`` (what pixel history shows).

    tested:          (F,) the fragment reached the output merger (covered, not masked by
                     SampleMask, SV_Coverage or alpha-to-coverage).
    depth_passed:    (F,) passed the depth test (True when depth is off or no DSV); False for
                     untested fragments.  With ``depth_stencil_done`` True for every tested one.
    stencil_passed:  (F,) likewise for the stencil test.
    passed:          (F,) tested and both tests passed: the fragment went on to blending.
    depth_written:   (F,) the fragment stored its depth.
    stencil_written: (F,) the fragment's stencil op was stored (the masks and DSV allow it).
    color_written:   (F, S) the fragment updated render target slot s (S = len(targets)).
    written:         (F,) it updated at least one render target.
    layer:           (F,) int32 its occurrence index at its pixel (-1 untested).
    With ``record=True`` also the values at the fragment's pixel just before and after it:
    depth_before/after (F,) float64 (NaN where not recorded), stencil_before/after (F,) int16
    (-1), color_before/after: per slot (F, 4) float64 decoded texels (NaN), or None for slots
    without a target.
    """

    tested: np.ndarray
    depth_passed: np.ndarray
    stencil_passed: np.ndarray
    passed: np.ndarray
    depth_written: np.ndarray
    stencil_written: np.ndarray
    color_written: np.ndarray
    written: np.ndarray
    layer: np.ndarray
    depth_before: np.ndarray | None = None
    depth_after: np.ndarray | None = None
    stencil_before: np.ndarray | None = None
    stencil_after: np.ndarray | None = None
    color_before: list[np.ndarray | None] | None = None
    color_after: list[np.ndarray | None] | None = None

    @classmethod
    def _empty(cls, n: int, slots: int, record: bool,
               targets: Sequence[ColorTarget | None] = ()) -> MergeResult:
        z = np.zeros(n, np.bool_)
        r = cls(z, z.copy(), z.copy(), z.copy(), z.copy(), z.copy(),
                np.zeros((n, slots), np.bool_), z.copy(), np.full(n, -1, np.int32))
        if record:
            r.depth_before = np.full(n, np.nan)
            r.depth_after = np.full(n, np.nan)
            r.stencil_before = np.full(n, -1, np.int16)
            r.stencil_after = np.full(n, -1, np.int16)
            r.color_before = [None if t is None else np.full((n, 4), np.nan) for t in targets]
            r.color_after = [None if t is None else np.full((n, 4), np.nan) for t in targets]
        return r


class ClearFlag(IntFlag):
    """D3D11_CLEAR_FLAG for ClearDepthStencilView."""

    DEPTH = 1
    STENCIL = 2

    D3D11_CLEAR_DEPTH = 1
    D3D11_CLEAR_STENCIL = 2


# --------------------------------------------------------------------------------------------
# Depth and stencil (17.9 - 17.12)
# --------------------------------------------------------------------------------------------


def clamp_depth(z: Any, min_depth: float = 0.0, max_depth: float = 1.0) -> np.ndarray:
    """17.10 Depth Clamp: ``min(MaxDepth, max(MinDepth, z))`` in float32 with the 3.1 min/max
    rules (NaN operand -> the other), so NaN depth becomes MinDepth and +-INF the bounds."""
    with np.errstate(all="ignore"):
        return np.fmin(_F32(max_depth), np.fmax(_F32(min_depth), np.asarray(z, _F32)))


def prepare_depth(z: Any, format: Format | str | int | None = None, min_depth: float = 0.0,
                  max_depth: float = 1.0) -> np.ndarray:
    """The value a fragment's depth is compared and written as (float64): clamped (17.10), then
    converted to the depth buffer's precision with round to nearest (17.11; none for float
    formats, and none when ``format`` is None)."""
    zc = clamp_depth(z, min_depth, max_depth)
    if format is None:
        return zc.astype(np.float64)
    return quantize_depth(format, zc)


def depth_test(func: ComparisonFunc | str | int, z_frag: Any, z_buffer: Any, *,
               format: Format | str | int | None = None, min_depth: float = 0.0,
               max_depth: float = 1.0) -> np.ndarray:
    """17.11 Depth Comparison: ``prepare_depth(z_frag) DepthFunc z_buffer`` elementwise.

    ``z_buffer`` holds stored depth (quantized, as DepthStencilTarget.depth).  IEEE comparison:
    with a NaN stored value every function fails except NOT_EQUAL (and ALWAYS)."""
    f = ComparisonFunc.parse(func)
    zq = prepare_depth(z_frag, format, min_depth, max_depth)
    return f.apply(zq, np.asarray(z_buffer, np.float64))


def _compare_codes(funcs: Any, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``a funcs b`` where ``funcs`` is one ComparisonFunc or an array of their codes."""
    if isinstance(funcs, np.ndarray) and funcs.ndim == 0:
        funcs = funcs.item()
    if isinstance(funcs, (ComparisonFunc, str, int, np.integer)):
        return ComparisonFunc.parse(funcs).apply(a, b)
    codes = np.asarray(funcs)
    shape = np.broadcast_shapes(codes.shape, np.shape(a), np.shape(b))
    out = np.zeros(shape, np.bool_)
    codes_b = np.broadcast_to(codes, shape)
    for code in np.unique(codes):
        sel = codes_b == code
        out[sel] = np.broadcast_to(ComparisonFunc(int(code)).apply(a, b), shape)[sel]
    return out


def stencil_test(func: Any, ref: Any, stencil: Any, read_mask: int = 0xFF) -> np.ndarray:
    """17.8 stencil test: ``(StencilRef & ReadMask) func (stored & ReadMask)``.

    ``func`` is a ComparisonFunc (or name) or an array of codes (one per fragment, e.g. chosen
    by facing); ``ref`` uses its low 8 bits."""
    rm = int(read_mask) & 0xFF
    r = np.asarray(ref, np.int64) & 0xFF & rm
    s = np.asarray(stencil, np.int64) & rm
    return _compare_codes(func, r, s)


def stencil_update(op: Any, stencil: Any, ref: Any, write_mask: int = 0xFF) -> np.ndarray:
    """Apply a D3D11_STENCIL_OP to stored stencil values and merge under StencilWriteMask:
    ``(old & ~mask) | (op(old) & mask)`` as uint8.

    KEEP, ZERO, REPLACE (StencilRef's low 8 bits), INCR_SAT / DECR_SAT (clamp to 0..255),
    INVERT, INCR / DECR (wrap around).  ``op`` is a StencilOp (or name) or an array of codes."""
    s = np.asarray(stencil).astype(np.int64)
    r = np.asarray(ref, np.int64) & 0xFF
    if isinstance(op, np.ndarray) and op.ndim == 0:
        op = op.item()
    if isinstance(op, (StencilOp, str, int, np.integer)):
        codes = np.asarray(int(StencilOp.parse(op)))
    else:
        codes = np.asarray(op, np.int64)
        bad = ~np.isin(codes, np.arange(1, 9))
        if bad.any():
            raise ValueError(f"stencil op codes must be 1..8, got {np.unique(codes[bad])}")
    results = {
        StencilOp.KEEP: s,
        StencilOp.ZERO: np.zeros_like(s),
        StencilOp.REPLACE: np.broadcast_to(r, s.shape) if s.ndim else r,
        StencilOp.INCR_SAT: np.minimum(s + 1, 255),
        StencilOp.DECR_SAT: np.maximum(s - 1, 0),
        StencilOp.INVERT: ~s & 0xFF,
        StencilOp.INCR: (s + 1) & 0xFF,
        StencilOp.DECR: (s - 1) & 0xFF,
    }
    new = np.select([codes == int(k) for k in results], list(results.values()), s)
    wm = int(write_mask) & 0xFF
    return ((s & ~wm) | (new & wm)).astype(np.uint8)


def _op_codes(face: DepthStencilOpDesc, sp: np.ndarray, dp: np.ndarray) -> np.ndarray:
    return np.where(~sp, int(face.stencil_fail_op),
                    np.where(~dp, int(face.stencil_depth_fail_op), int(face.stencil_pass_op)))


# --------------------------------------------------------------------------------------------
# Blending (17.1 - 17.6)
# --------------------------------------------------------------------------------------------


def _ftz(a: np.ndarray) -> np.ndarray:
    """3.1: float32 denormals flush to sign-preserved zero on input/output of arithmetic."""
    a = np.asarray(a, _F32)
    return np.where(np.abs(a) < _FLT_MIN, np.copysign(_F32(0), a), a).astype(_F32)


@cache
def blend_range(format: Format) -> tuple[float, float]:
    """17.5: the range values entering and leaving the blender are clamped to for a target
    format: [0, 1] for UNORM and sRGB, [-1, 1] for SNORM, unclamped for float formats.  One
    range for all four components ("components not present in the format are clamped to the
    minimum range of all the components that are present")."""
    info = format_info(format)
    lo, hi = -np.inf, np.inf
    for ch in info.channels:
        if ch.component is None:
            continue
        if ch.kind in (Kind.UNORM, Kind.SRGB):
            lo, hi = max(lo, 0.0), min(hi, 1.0)
        elif ch.kind is Kind.SNORM:
            lo, hi = max(lo, -1.0), min(hi, 1.0)
    return lo, hi


def _rgba(name: str, value: Any) -> np.ndarray:
    a = np.asarray(value, _F32)
    if a.ndim != 2 or a.shape[1] != 4:
        raise ValueError(f"{name} must have shape (F, 4), got {a.shape}")
    return a


def _factor(b: Blend, s: np.ndarray, d: np.ndarray, s1: np.ndarray | None,
            bf: np.ndarray) -> np.ndarray:
    """One D3D11_BLEND factor for every fragment, (F, 4) float32 (17.1)."""
    n = s.shape[0]
    one = _F32(1)

    def splat(v: np.ndarray) -> np.ndarray:
        return np.repeat(v[:, None], 4, axis=1)

    if b is Blend.ZERO:
        return np.zeros((n, 4), _F32)
    if b is Blend.ONE:
        return np.ones((n, 4), _F32)
    if b is Blend.SRC_COLOR:
        return s
    if b is Blend.INV_SRC_COLOR:
        return _ftz(one - s)
    if b is Blend.SRC_ALPHA:
        return splat(s[:, 3])
    if b is Blend.INV_SRC_ALPHA:
        return splat(_ftz(one - s[:, 3]))
    if b is Blend.DEST_ALPHA:
        return splat(d[:, 3])
    if b is Blend.INV_DEST_ALPHA:
        return splat(_ftz(one - d[:, 3]))
    if b is Blend.DEST_COLOR:
        return d
    if b is Blend.INV_DEST_COLOR:
        return _ftz(one - d)
    if b is Blend.SRC_ALPHA_SAT:
        f = np.fmin(s[:, 3], _ftz(one - d[:, 3]))
        out = splat(f)
        out[:, 3] = one
        return out
    if b is Blend.BLEND_FACTOR:
        return np.broadcast_to(bf, (n, 4))
    if b is Blend.INV_BLEND_FACTOR:
        return np.broadcast_to(_ftz(one - bf), (n, 4))
    if s1 is None:
        raise ValueError(f"blend factor {b.name} reads the shader's second output (SV_Target1, "
                         "dual-source blending, 17.6): pass src1")
    if b is Blend.SRC1_COLOR:
        return s1
    if b is Blend.INV_SRC1_COLOR:
        return _ftz(one - s1)
    if b is Blend.SRC1_ALPHA:
        return splat(s1[:, 3])
    return splat(_ftz(one - s1[:, 3]))            # INV_SRC1_ALPHA


def _combine(op: BlendOp, s: np.ndarray, d: np.ndarray, fs: np.ndarray,
             fd: np.ndarray) -> np.ndarray:
    """One D3D11_BLEND_OP; MIN/MAX ignore the factors (17.1)."""
    if op is BlendOp.MIN:
        return np.fmin(s, d)
    if op is BlendOp.MAX:
        return np.fmax(s, d)
    ps, pd = _ftz(s * fs), _ftz(d * fd)
    if op is BlendOp.ADD:
        return _ftz(ps + pd)
    if op is BlendOp.SUBTRACT:
        return _ftz(ps - pd)
    return _ftz(pd - ps)                          # REV_SUBTRACT


def blend(src: Any, dst: Any, desc: RenderTargetBlendDesc,
          blend_factor: Sequence[float] | np.ndarray = (1.0, 1.0, 1.0, 1.0),
          src1: Any = None, *, format: Format | str | int | None = None) -> np.ndarray:
    """The blender: ``src * SrcBlend (BlendOp) dst * DestBlend`` for RGB and the alpha factors
    and BlendOpAlpha for A, in float32 (17.1, 17.5).

    ``src`` (F, 4) the shader's SV_TargetN, ``dst`` (F, 4) the decoded destination texels,
    ``src1`` (F, 4) SV_Target1 for SRC1_* factors (17.6).  For the alpha channel a factor's
    alpha component is used (SRC_ALPHA_SAT is 1 there).  With ``format`` the 17.5 range clamps
    of that target format apply to src, src1, the blend factor and the result (see
    blend_range); without it the math is unclamped.  ``desc.blend_enable`` False returns src.
    """
    s = _rgba("src", src)
    d = _rgba("dst", dst)
    if d.shape != s.shape:
        raise ValueError(f"src {s.shape} and dst {d.shape} must have the same shape")
    bf = np.asarray(blend_factor, _F32).reshape(-1)
    if bf.shape != (4,):
        raise ValueError(f"blend_factor must have 4 components, got {np.shape(blend_factor)}")
    s1 = None if src1 is None else _rgba("src1", src1)
    if s1 is not None and s1.shape != s.shape:
        raise ValueError(f"src1 {s1.shape} must have the shape of src {s.shape}")
    lo = hi = None
    if format is not None:
        lo, hi = blend_range(Format.parse(format))
    with np.errstate(all="ignore"):
        if lo is not None:
            s = np.clip(s, lo, hi).astype(_F32)
            bf = np.clip(bf, lo, hi).astype(_F32)
            if s1 is not None:
                s1 = np.clip(s1, lo, hi).astype(_F32)
        if not desc.blend_enable:
            return s.copy()
        s, d, bf = _ftz(s), _ftz(d), _ftz(bf)
        s1 = None if s1 is None else _ftz(s1)
        out = np.empty_like(s)
        out[:, :3] = _combine(desc.blend_op, s[:, :3], d[:, :3],
                              _factor(desc.src_blend, s, d, s1, bf)[:, :3],
                              _factor(desc.dest_blend, s, d, s1, bf)[:, :3])
        out[:, 3] = _combine(desc.blend_op_alpha, s[:, 3], d[:, 3],
                             _factor(desc.src_blend_alpha, s, d, s1, bf)[:, 3],
                             _factor(desc.dest_blend_alpha, s, d, s1, bf)[:, 3])
        if lo is not None:
            out = np.clip(out, lo, hi).astype(_F32)
    return out


# --------------------------------------------------------------------------------------------
# Conversion to the target format and write masks (17.15)
# --------------------------------------------------------------------------------------------


def _register_values(values: Any, shader_type: str | None) -> np.ndarray:
    """Shader outputs (F, k) as the 4-component register the target's type reads: float32 for
    float-read formats, uint32 / int32 for UINT / SINT; a mismatched type is reinterpreted bit
    for bit; missing components are 0."""
    v = np.asarray(values)
    if v.ndim == 1:
        v = v[:, None]
    if v.ndim != 2 or not 1 <= v.shape[1] <= 4:
        raise ValueError(f"shader outputs must have shape (F, 1..4), got {v.shape}")
    kind = v.dtype.kind
    if shader_type == "uint":
        if kind == "f":
            r = v.astype(_F32).view(np.uint32)
        elif kind == "i":
            r = v.astype(np.int32).view(np.uint32)
        else:
            r = v.astype(np.uint32)
    elif shader_type == "int":
        if kind == "f":
            r = v.astype(_F32).view(np.int32)
        elif kind == "u":
            r = v.astype(np.uint32).view(np.int32)
        else:
            r = v.astype(np.int32)
    else:
        if kind == "i":
            r = v.astype(np.int32).view(_F32)
        elif kind == "u":
            r = v.astype(np.uint32).view(_F32)
        else:
            r = v.astype(_F32, copy=False)                 # read only: no copy needed
    if r.shape[1] < 4:
        r = np.concatenate([r, np.zeros((r.shape[0], 4 - r.shape[1]), r.dtype)], axis=1)
    return r


def encode_output(format: Format | str | int, values: Any) -> np.ndarray:
    """Pixel-shader outputs (F, 1..4) -> texel bytes (F, bytes_per_element) of a render target
    format, with the 3.2 conversion rules of formats.encode (UNORM: NaN -> 0, clamp, round half
    up; sRGB: linear -> sRGB; float16/11/10: round to zero; integers clamp)."""
    info = format_info(format)
    return encode(info.format, _register_values(values, info.shader_type))


@cache
def _mask_bytes(format: Format, mask: int) -> np.ndarray:
    """Bit mask (bytes_per_element,) uint8 of the channels a write mask lets through."""
    info = format_info(format)
    bits = 0
    for ch in info.channels:
        if ch.component is not None and (mask >> ch.component) & 1:
            bits |= ((1 << ch.bits) - 1) << ch.offset
    out = np.array([(bits >> (8 * i)) & 0xFF for i in range(info.bytes_per_element)], np.uint8)
    out.flags.writeable = False
    return out


def apply_write_mask(old: np.ndarray, new: np.ndarray, format: Format | str | int,
                     mask: int) -> np.ndarray:
    """17.15: merge texel bytes, taking the bits of the channels in RenderTargetWriteMask from
    ``new`` and every other bit (other channels, X padding) from ``old``, bit-exactly."""
    m = _mask_bytes(Format.parse(format), int(mask) & 0xF)
    return (np.asarray(old, np.uint8) & ~m) | (np.asarray(new, np.uint8) & m)


def alpha_to_coverage(alpha: Any) -> np.ndarray:
    """17.18 for a single-sample target: a fragment keeps its sample when alpha >= 0.5 (alpha
    <= 0 and NaN give no coverage, >= 1 full coverage, as the spec requires)."""
    with np.errstate(invalid="ignore"):
        return np.asarray(alpha, _F32) >= _F32(0.5)


# --------------------------------------------------------------------------------------------
# Clears (ClearRenderTargetView, ClearDepthStencilView)
# --------------------------------------------------------------------------------------------


def clear_render_target(target: ColorTarget, color: Sequence[float]) -> ColorTarget:
    """ClearRenderTargetView: every texel set to ``color`` (4 floats) converted to the format,
    ignoring viewport and scissor.  Float32 denormals are flushed (the runtime warns with
    CLEARRENDERTARGETVIEW_DENORMFLUSH); sRGB formats take a linear color; UINT/SINT formats
    take the float value truncated toward zero (NaN -> 0) and clamped to the format's range."""
    c = np.asarray(color, _F32).reshape(-1)
    if c.shape != (4,):
        raise ValueError(f"color must be 4 floats (R, G, B, A), got {np.shape(color)}")
    c = _ftz(c)
    info = format_info(target.format)
    if info.shader_type in ("uint", "int"):
        t = np.trunc(np.nan_to_num(c.astype(np.float64), nan=0.0, posinf=2.0**40, neginf=-2.0**40))
        vals: np.ndarray = t.astype(np.int64)[None, :]
    else:
        vals = c[None, :]
    texel = np.ascontiguousarray(encode(target.format, vals)[0])
    if target.data.flags.c_contiguous and texel.size in _TEXEL_WORDS:
        words = _texel_view(target.data)               # one word per texel: a fast fill
        words[...] = texel.view(words.dtype)[0]
    else:
        target.data[...] = texel
    return target


def clear_depth_stencil(ds: DepthStencilTarget, flags: ClearFlag | int, depth: float = 1.0,
                        stencil: int = 0) -> DepthStencilTarget:
    """ClearDepthStencilView: D3D11_CLEAR_DEPTH stores ``depth`` (which must be in [0, 1];
    quantized to the format), D3D11_CLEAR_STENCIL stores ``stencil`` (UINT8).  The DSV's
    read-only flags do not block clears."""
    flags = ClearFlag(int(flags))
    if flags & ClearFlag.DEPTH:
        d = float(_ftz(np.asarray(depth, _F32)))
        if not 0.0 <= d <= 1.0:
            raise PipelineError(f"ID3D11DeviceContext::ClearDepthStencilView: Depth is {depth}, "
                                "but it must be between 0.0 and 1.0 (inclusive). "
                                "[ EXECUTION ERROR #263: CLEARDEPTHSTENCILVIEW_INVALID ]")
        ds.depth[...] = float(quantize_depth(ds.format, np.float32(d)))
    if flags & ClearFlag.STENCIL and ds.stencil is not None:
        if isinstance(stencil, bool) or not isinstance(stencil, (int, np.integer)):
            raise ValueError(f"stencil must be an integer (UINT8), got {stencil!r}")
        ds.stencil[...] = int(stencil) & 0xFF
    return ds


# --------------------------------------------------------------------------------------------
# Rasterization-order layers
# --------------------------------------------------------------------------------------------


def rasterization_layers(x: np.ndarray, y: np.ndarray, order: np.ndarray, mask: np.ndarray,
                         width: int) -> Iterator[np.ndarray]:
    """Split the fragments selected by ``mask`` into layers of indices with at most one fragment
    per pixel each: layer k holds every pixel's k-th fragment in (order, input position) order.
    Processing the layers one after another, each in one vectorized pass, equals processing the
    fragments one at a time in rasterization order."""
    idx = np.flatnonzero(mask)
    if idx.size == 0:
        return
    pix = np.asarray(y)[idx].astype(np.int64) * int(width) + np.asarray(x)[idx]
    for layer, _ in _layers(idx, pix, order):
        yield layer


def one_per_pixel(pix: np.ndarray, size: int | None = None) -> bool:
    """Whether the pixel indices ``pix`` (>= 0, below ``size`` when given) are all different
    (a scatter into a mask is cheaper than counting with bincount)."""
    if pix.size == 0:
        return True
    seen = np.zeros(int(pix.max()) + 1 if size is None else size, np.bool_)
    seen[pix] = True
    return int(np.count_nonzero(seen)) == pix.size


def _layers(idx: np.ndarray, pix: np.ndarray,
            order: np.ndarray) -> Iterator[tuple[np.ndarray, np.ndarray]]:
    """``rasterization_layers`` of the fragments ``idx`` at pixels ``pix`` (y * width + x,
    int64, >= 0), as (indices, their pixels) per layer.  Unique pixels: one layer, no sort."""
    if idx.size == 0:
        return
    if one_per_pixel(pix):                                 # one fragment per pixel: one layer
        yield idx, pix
        return
    perm = np.lexsort((np.asarray(order)[idx], pix))       # stable: ties keep input order
    idx, pix = idx[perm], pix[perm]
    pos = np.arange(idx.size)
    start = np.ones(idx.size, np.bool_)
    start[1:] = pix[1:] != pix[:-1]
    occurrence = pos - np.maximum.accumulate(np.where(start, pos, 0))
    by_layer = np.argsort(occurrence, kind="stable")
    counts = np.bincount(occurrence)
    bounds = np.concatenate([[0], np.cumsum(counts)])
    ordered, ordered_pix = idx[by_layer], pix[by_layer]
    for k in range(counts.size):
        yield ordered[bounds[k]:bounds[k + 1]], ordered_pix[bounds[k]:bounds[k + 1]]


# --------------------------------------------------------------------------------------------
# The merger
# --------------------------------------------------------------------------------------------


def check_merge_state(targets: Sequence[ColorTarget | None], state: OutputMergerState) -> list[str]:
    """The draw-time debug-layer errors of this output-merger configuration (empty when fine):
    blending enabled on a target whose format cannot blend (#376), and dual-source blending
    with a render target bound above slot 0 (#377)."""
    out: list[str] = []
    dual = state.blend.uses_dual_source
    for slot, t in enumerate(targets):
        if t is None:
            continue
        info = format_info(t.format)
        if state.blend.for_slot(slot).blend_enable and info.shader_type != "float":
            out.append(f"ID3D11DeviceContext::Draw: The render target format at slot {slot} is "
                       f"format {info.format.label}. This format does not support blending. "
                       "[ EXECUTION ERROR #376: DEVICE_DRAW_OM_RENDER_TARGET_DOES_NOT_SUPPORT_"
                       "BLENDING ]")
        if dual and slot > 0:
            out.append(f"ID3D11DeviceContext::Draw: Dual-source color blending is enabled, so "
                       f"only render target slot 0 may be bound, but slot {slot} has a "
                       "RenderTargetView. [ EXECUTION ERROR #377: "
                       "DEVICE_DRAW_OM_DUAL_SOURCE_BLENDING_CAN_ONLY_HAVE_RENDER_TARGET_0 ]")
    return out


def _check_targets(targets: Sequence[ColorTarget | None]) -> list[ColorTarget | None]:
    ts = list(targets)
    if len(ts) > _MAX_RENDER_TARGETS:
        raise PipelineError(f"at most {_MAX_RENDER_TARGETS} render targets can be bound, got "
                            f"{len(ts)}")
    for i, t in enumerate(ts):
        if t is not None and not isinstance(t, ColorTarget):
            raise TypeError(f"targets[{i}] must be a ColorTarget or None, not {type(t).__name__}")
    return ts


def _frame_size(targets: Sequence[ColorTarget | None], ds: DepthStencilTarget | None,
                fr: PixelFragments) -> tuple[int, int] | None:
    """The common (H, W) of the bound views (17.14, 17.16: they must agree), None if none."""
    sizes = {(t.height, t.width) for t in targets if t is not None}
    if ds is not None:
        sizes.add((ds.height, ds.width))
    if len(sizes) > 1:
        raise PipelineError("the bound RenderTargetViews and DepthStencilView must have the same "
                            f"dimensions (17.14, 17.16), got {sorted(sizes)}")
    return next(iter(sizes)) if sizes else None


def _coverage(fr: PixelFragments, state: OutputMergerState, after_shader: bool) -> np.ndarray:
    """Fragments that reach the merger: raster coverage (minus helpers/discards) masked by
    SampleMask bit 0 and, after the shader, SV_Coverage bit 0 or alpha-to-coverage."""
    cov = fr.covered.copy()
    if not state.sample_mask & 1:
        cov[:] = False
    if after_shader:
        if fr.coverage_out is not None:
            cov &= (fr.coverage_out & 1) != 0
        elif state.blend.alpha_to_coverage_enable and fr.color(0) is not None:
            o0 = _register_values(fr.color(0), "float")
            cov &= alpha_to_coverage(o0[:, 3])
    return cov


class _DepthStencilStage:
    """The depth/stencil part of the merger for one draw, run layer by layer."""

    def __init__(self, ds: DepthStencilTarget | None, fr: PixelFragments,
                 state: OutputMergerState, use_depth_out: bool, result: MergeResult,
                 record: bool) -> None:
        desc = state.depth_stencil
        self.ds, self.fr, self.desc, self.res, self.record = ds, fr, desc, result, record
        self.depth_on = ds is not None and desc.depth_enable
        self.stencil_on = ds is not None and desc.stencil_enable and ds.stencil is not None
        self.depth_write = (self.depth_on and desc.depth_write_mask is DepthWriteMask.ALL
                            and not ds.read_only_depth)
        self.stencil_write = (self.stencil_on and not ds.read_only_stencil
                              and desc.stencil_write_mask != 0)
        self.ref = int(state.stencil_ref) & 0xFF
        self.zq: np.ndarray | None = None
        if self.depth_on:
            z = fr.depth_out if (use_depth_out and fr.depth_out is not None) else fr.z
            self.zq = prepare_depth(z, ds.format, state.min_depth, state.max_depth)
        # Fast path (no stencil test, nothing recorded): the depth plane read and written
        # through flat pixel indices.
        self.flat_depth: np.ndarray | None = None
        if (ds is not None and not self.stencil_on and not record
                and ds.depth.flags.c_contiguous):
            self.flat_depth = ds.depth.reshape(-1)

    def run(self, idx: np.ndarray, pix: np.ndarray | None = None) -> np.ndarray:
        """Test (and update) the fragments ``idx`` of one layer, at pixels ``pix`` (y * width
        + x, optional); returns which passed both tests."""
        if pix is not None and self.flat_depth is not None:
            return self._run_flat(idx, pix)
        fr, ds, desc, res = self.fr, self.ds, self.desc, self.res
        n = idx.size
        dp = np.ones(n, np.bool_)
        sp = np.ones(n, np.bool_)
        if ds is None:
            res.depth_passed[idx] = True
            res.stencil_passed[idx] = True
            return dp
        y, x = fr.y[idx], fr.x[idx]
        if self.record:
            res.depth_before[idx] = ds.depth[y, x]
            if ds.stencil is not None:
                res.stencil_before[idx] = ds.stencil[y, x]
        if self.depth_on:
            dp = desc.depth_func.apply(self.zq[idx], ds.depth[y, x])
        if self.stencil_on:
            s = ds.stencil[y, x]
            front = fr.front_face[idx]
            ff, bf = desc.front_face, desc.back_face
            funcs = np.where(front, int(ff.stencil_func), int(bf.stencil_func))
            sp = stencil_test(funcs, self.ref, s, desc.stencil_read_mask)
            ops = np.where(front, _op_codes(ff, sp, dp), _op_codes(bf, sp, dp))
            if self.stencil_write:
                ds.stencil[y, x] = stencil_update(ops, s, self.ref, desc.stencil_write_mask)
                res.stencil_written[idx] = True
        passed = dp & sp
        if self.depth_write:
            w = idx[passed]
            ds.depth[fr.y[w], fr.x[w]] = self.zq[w]
            res.depth_written[w] = True
        res.depth_passed[idx] = dp
        res.stencil_passed[idx] = sp
        if self.record:
            res.depth_after[idx] = ds.depth[y, x]
            if ds.stencil is not None:
                res.stencil_after[idx] = ds.stencil[y, x]
        return passed

    def _run_flat(self, idx: np.ndarray, pix: np.ndarray) -> np.ndarray:
        """``run`` without stencil test and recording: the stencil test passes, so a fragment
        passes when its depth test does (always with depth off)."""
        res, depth = self.res, self.flat_depth
        res.stencil_passed[idx] = True
        if not self.depth_on:
            res.depth_passed[idx] = True
            return np.ones(idx.size, np.bool_)
        dp = self.desc.depth_func.apply(self.zq[idx], depth[pix])
        res.depth_passed[idx] = dp
        if self.depth_write:
            w = idx[dp]
            depth[pix[dp]] = self.zq[w]              # pixels are unique within a layer
            res.depth_written[w] = True
        return dp


class _ColorStage:
    """Blending and writing of one render target slot, run layer by layer."""

    def __init__(self, slot: int, target: ColorTarget, fr: PixelFragments, src: np.ndarray,
                 src1: np.ndarray | None, rtd: RenderTargetBlendDesc, state: OutputMergerState,
                 result: MergeResult, record: bool) -> None:
        info = format_info(target.format)
        self.y, self.x = fr.y, fr.x
        self.slot, self.target, self.rtd, self.res, self.record = slot, target, rtd, result, record
        self.format = info.format
        self.blending = rtd.blend_enable and info.shader_type == "float"
        self.src = _register_values(src, info.shader_type)
        self.src1 = None
        if self.blending and src1 is not None:
            self.src1 = _register_values(src1, "float")
        elif self.blending and rtd.uses_dual_source:
            # 17.6: o1 must be written for dual-source blending; an absent o1 reads as 0 here.
            self.src1 = np.zeros_like(self.src)
        self.mask = int(rtd.render_target_write_mask)
        self.factor = np.asarray(state.blend_factor, _F32)
        # Fast path: no blending, every bit of the texel written, nothing recorded: the
        # destination is neither read nor decoded, the encoded bytes are stored directly.
        self.overwrite = (not self.blending and not record
                          and bool((_mask_bytes(self.format, self.mask & 0xF) == 0xFF).all()))

    def run(self, idx: np.ndarray, pix: np.ndarray | None = None) -> None:
        """Blend and write the fragments ``idx`` of one layer, at pixels ``pix`` (y * width
        + x, optional)."""
        if idx.size == 0:
            return
        t = self.target
        texels = _texel_view(t.data)                       # row gathers of (H, W, bpe) are slow
        if pix is None:
            pix = self.y[idx] * t.width + self.x[idx]
        if self.overwrite:                                 # apply_write_mask would take all of new
            n = self.src.shape[0]
            if 2 * idx.size >= n:      # most lanes: encode them all, gather the texel words
                new = np.ascontiguousarray(encode(self.format, self.src), np.uint8)
                words = new.view(texels.dtype).reshape(-1)
                texels[pix] = words if idx.size == n else words.take(idx)
            else:
                new = np.ascontiguousarray(encode(self.format, _rows(self.src, idx)), np.uint8)
                texels[pix] = new.view(texels.dtype).reshape(-1)
            self.res.color_written[_every(idx, n), self.slot] = True
            return
        p = pix
        old = texels[p].view(np.uint8).reshape(idx.size, -1)
        if self.blending:
            dst = decode(self.format, old)
            out = blend(self.src[idx], dst, self.rtd, self.factor,
                        None if self.src1 is None else self.src1[idx], format=self.format)
        else:
            out = self.src[idx]
        merged = apply_write_mask(old, encode(self.format, out), self.format, self.mask)
        texels[p] = np.ascontiguousarray(merged).view(texels.dtype).reshape(-1)
        self.res.color_written[idx, self.slot] = True
        if self.record:
            self.res.color_before[self.slot][idx] = decode(self.format, old)
            self.res.color_after[self.slot][idx] = decode(self.format, merged)


def _every(idx: np.ndarray, n: int) -> np.ndarray | slice:
    """``idx`` or, when it holds all ``n`` fragments, the slice that indexes them without a
    gather.  The index arrays of ``_run`` are sorted (flatnonzero, a single layer, boolean
    selections of those) whenever they can be that long: a layer of several has fewer."""
    return slice(None) if idx.size == n else idx


def _rows(a: np.ndarray, idx: np.ndarray) -> np.ndarray:
    """``a[idx]`` for a 2-D ``a``; shader outputs are often column-major (F-contiguous), whose
    rows gather faster column by column (the result is then F-ordered, same values)."""
    if a.ndim == 2 and a.flags.f_contiguous and not a.flags.c_contiguous:
        return np.take(a.T, idx, axis=1).T
    return a[idx]


_TEXEL_WORDS = {1: np.uint8, 2: np.uint16, 4: np.uint32, 8: np.uint64}


def _texel_view(data: np.ndarray) -> np.ndarray:
    """(H * W,) view of (H, W, bpe) texels with one bpe-byte element each: an unsigned integer
    word for 1, 2, 4 and 8 bytes (fancy indexing of those is much faster than of void
    elements; the bytes are only moved, never interpreted), else a void element.  Raises if
    ``data`` is not C-contiguous (a view could not write through)."""
    if not data.flags.c_contiguous:
        raise ValueError("ColorTarget.data must be C-contiguous")
    bpe = data.shape[2]
    word = _TEXEL_WORDS.get(bpe, np.dtype((np.void, bpe)))
    return data.reshape(-1, bpe).view(word).reshape(-1)


def _run(targets: Sequence[ColorTarget | None], depth_stencil: DepthStencilTarget | None,
         fragments: PixelFragments, state: OutputMergerState, *, color: bool,
         depth_stencil_stage: bool, use_depth_out: bool, record: bool,
         strict: bool) -> MergeResult:
    if not isinstance(fragments, PixelFragments):
        raise TypeError(f"fragments must be PixelFragments, not {type(fragments).__name__}")
    if depth_stencil is not None and not isinstance(depth_stencil, DepthStencilTarget):
        raise TypeError("depth_stencil must be a DepthStencilTarget or None")
    ts = _check_targets(targets) if color else []
    fr = fragments
    n = len(fr)
    size = _frame_size(ts, depth_stencil, fr)
    if color:
        problems = check_merge_state(ts, state)
        if problems and strict:
            raise PipelineError("\n".join(problems))
    res = MergeResult._empty(n, len(ts), record, ts)
    tested = _coverage(fr, state, after_shader=color)
    idx = np.flatnonzero(tested)
    every = _every(idx, n)
    sel_x, sel_y = np.asarray(fr.x)[every], np.asarray(fr.y)[every]
    if size is None:
        height, width = (int(fr.y.max()) + 1, int(fr.x.max()) + 1) if n else (1, 1)
    else:
        height, width = size
        if sel_x.size and (sel_x.min() < 0 or sel_y.min() < 0 or sel_x.max() >= width
                           or sel_y.max() >= height):
            raise ValueError(f"fragments lie outside the {width}x{height} render target")
    res.tested[:] = tested
    pix = sel_y.astype(np.int64) * int(width) + sel_x            # y * width + x per fragment

    ds_stage = None
    if depth_stencil_stage:
        ds_stage = _DepthStencilStage(depth_stencil, fr, state, use_depth_out, res, record)
    stages: list[_ColorStage] = []
    if color:
        dual = state.blend.uses_dual_source
        for slot, t in enumerate(ts):
            src = fr.color(slot)
            if t is None or src is None or (dual and slot > 0):
                continue                                   # 16.9.1 / 17.6
            rtd = state.blend.for_slot(slot)
            if int(rtd.render_target_write_mask) == 0:
                continue
            stages.append(_ColorStage(slot, t, fr, src, fr.color(1) if dual else None, rtd,
                                      state, res, record))

    for k, (lidx, lpix) in enumerate(_layers(idx, pix, fr.order)):
        # one layer of every tested fragment: the flags are the tested mask (no scatters)
        whole = tested if lidx is idx else None
        if whole is not None:
            np.copyto(res.layer, k, where=whole)
        else:
            res.layer[lidx] = k
        if ds_stage is not None:
            ok = ds_stage.run(lidx, lpix)
            good, gpix = lidx[ok], lpix[ok]
            res.passed[good] = True
        else:
            for flags in (res.depth_passed, res.stencil_passed, res.passed):
                if whole is not None:
                    flags |= whole
                else:
                    flags[lidx] = True
            good, gpix = lidx, lpix
        for stage in stages:
            stage.run(good, gpix)
    res.written[:] = res.color_written.any(axis=1)
    return res


def merge(targets: Sequence[ColorTarget | None], depth_stencil: DepthStencilTarget | None,
          fragments: PixelFragments, state: OutputMergerState | None = None, *,
          depth_stencil_done: bool = False, record: bool = False,
          strict: bool = True) -> MergeResult:
    """Run the output merger for a draw's fragments, updating ``targets`` (render target slots,
    None where no RTV is bound) and ``depth_stencil`` (or None) in place.

    Fragments are resolved in rasterization order (``fragments.order``): the result equals
    processing them one at a time.  ``depth_stencil_done`` means the depth/stencil part already
    ran before the shader (``early_depth_stencil``, 16.12.1): it is skipped here, SV_Depth is
    ignored, and ``fragments.covered`` should hold the early outcome minus discards.
    ``record`` fills the before/after values of MergeResult.  ``strict`` raises PipelineError
    for the draw-time debug-layer errors of check_merge_state; with False the draw proceeds
    (integer targets written unblended, slots above 0 not written under dual-source blending).
    """
    state = OutputMergerState() if state is None else state
    return _run(targets, depth_stencil, fragments, state, color=True,
                depth_stencil_stage=not depth_stencil_done, use_depth_out=True, record=record,
                strict=strict)


def early_depth_stencil(depth_stencil: DepthStencilTarget | None, fragments: PixelFragments,
                        state: OutputMergerState | None = None, *,
                        record: bool = False) -> MergeResult:
    """The depth/stencil part alone, before the pixel shader (``[earlydepthstencil]``, 16.12.1):
    tests and updates ``depth_stencil`` in place with the interpolated z, in rasterization
    order.  ``passed`` says which fragments the shader then runs for (others only as helpers);
    after the shader, call ``merge(..., depth_stencil_done=True)`` with ``covered`` set to
    ``passed`` minus discarded lanes.  SampleMask applies here; SV_Coverage and
    alpha-to-coverage, known only after the shader, do not."""
    state = OutputMergerState() if state is None else state
    return _run((), depth_stencil, fragments, state, color=False, depth_stencil_stage=True,
                use_depth_out=False, record=record, strict=True)
