"""Shader-visible resource objects: what a ``Texture2D`` or ``SamplerState`` variable holds.

Generated code calls resource methods as ``obj.hlsl_<Method>(c, m, *args)`` (the method
names come from the checker's table, never from shader text).  These classes connect them to
the sampling engine: a :class:`TextureView` wraps decoded texture data (an SRV), a
:class:`Sampler` a sampler state.  ``Sample`` takes its derivatives from the 2x2 quad the lane
belongs to, as a pixel shader does; outside a quad it is an error that says what to do.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..pipeline.states import SamplerDesc
from . import sampling
from .errors import RuntimeShaderError
from .sampling import TextureData
from .uav import RWStructuredBufferView


class Sampler:
    """A bound sampler state (``SamplerState`` / ``SamplerComparisonState`` variable)."""

    def __init__(self, desc: SamplerDesc | None = None):
        self.desc = desc or SamplerDesc()

    def __repr__(self) -> str:
        return f"<Sampler {self.desc.filter.name}>"


def _desc(s: Any) -> SamplerDesc:
    if isinstance(s, Sampler):
        return s.desc
    if isinstance(s, SamplerDesc):
        return s
    raise RuntimeShaderError(f"a sampler argument is not bound to a sampler state (got {type(s).__name__})")


def _err(e: ValueError) -> RuntimeShaderError:
    return RuntimeShaderError(str(e))


class TextureView:
    """A shader resource view of a texture: Sample*, Load, GetDimensions, Gather, ``t[i]``."""

    def __init__(self, data: TextureData, *, name: str = "texture"):
        self.data = data
        self.name = name

    def __repr__(self) -> str:
        return f"<TextureView {self.name} {self.data.dimension}>"

    # -- helpers
    def _coord_count(self) -> int:
        d = self.data.dimension
        base = {"1d": 1, "2d": 2, "cube": 3, "3d": 3, "2dms": 2}[d]
        return base + (1 if self.data.is_array else 0)

    def _derivatives(self, c: Any, coords: Any, what: str) -> tuple[Any, Any]:
        x = np.asarray(coords)
        rank = 0 if self._coord_count() == 1 else 1
        if x.ndim == rank:  # uniform coordinates: no change across the quad
            return np.zeros_like(x), np.zeros_like(x)
        if not c.quads:
            raise RuntimeShaderError(
                f"{what} needs screen derivatives of its coordinates, which only 2x2 pixel quads "
                "have; run the pixel shader through the pipeline (or Shader.run(..., quads=True) "
                "with lanes in quads), or use SampleLevel / SampleGrad")
        return sampling.quad_derivatives(x)

    @staticmethod
    def _only_ps_coords(coords: Any) -> Any:
        return coords

    def _split_array(self, coords: Any) -> tuple[Any, Any]:
        return coords, None

    # -- sampling (22.4.15-22.4.18)
    def hlsl_Sample(self, c: Any, m: Any, s: Any, coords: Any, offset: Any = None, clamp: Any = None) -> Any:
        ddx, ddy = self._derivatives(c, coords, "Sample")
        try:
            return sampling.sample(self.data, _desc(s), coords, ddx=ddx, ddy=ddy, offset=offset, min_lod_clamp=clamp)
        except ValueError as e:
            raise _err(e) from None

    def hlsl_SampleBias(self, c: Any, m: Any, s: Any, coords: Any, bias: Any, offset: Any = None, clamp: Any = None) -> Any:
        ddx, ddy = self._derivatives(c, coords, "SampleBias")
        try:
            return sampling.sample(self.data, _desc(s), coords, ddx=ddx, ddy=ddy, bias=bias, offset=offset,
                                   min_lod_clamp=clamp)
        except ValueError as e:
            raise _err(e) from None

    def hlsl_SampleGrad(self, c: Any, m: Any, s: Any, coords: Any, ddx: Any, ddy: Any, offset: Any = None,
                        clamp: Any = None) -> Any:
        try:
            return sampling.sample(self.data, _desc(s), coords, ddx=ddx, ddy=ddy, offset=offset, min_lod_clamp=clamp)
        except ValueError as e:
            raise _err(e) from None

    def hlsl_SampleLevel(self, c: Any, m: Any, s: Any, coords: Any, lod: Any, offset: Any = None) -> Any:
        try:
            return sampling.sample(self.data, _desc(s), coords, lod=lod, offset=offset)
        except ValueError as e:
            raise _err(e) from None

    def hlsl_SampleCmp(self, c: Any, m: Any, s: Any, coords: Any, ref: Any, offset: Any = None, clamp: Any = None) -> Any:
        ddx, ddy = self._derivatives(c, coords, "SampleCmp")
        try:
            return sampling.sample_cmp(self.data, _desc(s), coords, ref, level_zero=False, ddx=ddx, ddy=ddy,
                                       offset=offset, min_lod_clamp=clamp)
        except ValueError as e:
            raise _err(e) from None

    def hlsl_SampleCmpLevelZero(self, c: Any, m: Any, s: Any, coords: Any, ref: Any, offset: Any = None) -> Any:
        try:
            return sampling.sample_cmp(self.data, _desc(s), coords, ref, level_zero=True, offset=offset)
        except ValueError as e:
            raise _err(e) from None

    def hlsl_CalculateLevelOfDetail(self, c: Any, m: Any, s: Any, coords: Any) -> Any:
        ddx, ddy = self._derivatives(c, coords, "CalculateLevelOfDetail")
        return sampling.calculate_lod(self.data, _desc(s), coords, ddx=ddx, ddy=ddy, clamped=True)

    def hlsl_CalculateLevelOfDetailUnclamped(self, c: Any, m: Any, s: Any, coords: Any) -> Any:
        ddx, ddy = self._derivatives(c, coords, "CalculateLevelOfDetailUnclamped")
        return sampling.calculate_lod(self.data, _desc(s), coords, ddx=ddx, ddy=ddy, clamped=False)

    def _gather(self, s: Any, coords: Any, channel: int, offset: Any) -> Any:
        try:
            return sampling.gather(self.data, _desc(s), coords, channel, offset=offset)
        except ValueError as e:
            raise _err(e) from None

    def hlsl_Gather(self, c: Any, m: Any, s: Any, coords: Any, offset: Any = None) -> Any:
        return self._gather(s, coords, 0, offset)

    def hlsl_GatherRed(self, c: Any, m: Any, s: Any, coords: Any, offset: Any = None) -> Any:
        return self._gather(s, coords, 0, offset)

    def hlsl_GatherGreen(self, c: Any, m: Any, s: Any, coords: Any, offset: Any = None) -> Any:
        return self._gather(s, coords, 1, offset)

    def hlsl_GatherBlue(self, c: Any, m: Any, s: Any, coords: Any, offset: Any = None) -> Any:
        return self._gather(s, coords, 2, offset)

    def hlsl_GatherAlpha(self, c: Any, m: Any, s: Any, coords: Any, offset: Any = None) -> Any:
        return self._gather(s, coords, 3, offset)

    # -- loads (22.4.6)
    def hlsl_Load(self, c: Any, m: Any, location: Any, offset_or_sample: Any = None, offset: Any = None) -> Any:
        loc = np.asarray(location)
        d = self.data.dimension
        try:
            if d == "2dms":
                return sampling.load(self.data, loc, 0, sample=offset_or_sample, offset=offset)
            return sampling.load(self.data, loc[..., :-1], loc[..., -1], offset=offset_or_sample)
        except ValueError as e:
            raise _err(e) from None

    def hlsl_load(self, c: Any, m: Any, index: Any) -> Any:
        """``tex[uint2]``: mip 0 texel (out of range reads 0)."""
        try:
            return sampling.load(self.data, np.asarray(index).astype(np.int32), 0)
        except ValueError as e:
            raise _err(e) from None

    def hlsl_GetDimensions(self, c: Any, m: Any, *args: Any) -> tuple:
        mip = args[0] if args else 0
        w, h, d, levels = sampling.get_dimensions(self.data, mip)
        dim = self.data.dimension
        arr = self.data.is_array
        if dim == "1d":
            vals = [w] + ([d] if arr else [])
        elif dim in ("3d",):
            vals = [w, h, d]
        else:
            vals = [w, h] + ([d] if arr else [])
        if args:
            vals.append(levels)
        return (None, *vals)


def texel(x: Any, k: int) -> Any:
    """The first ``k`` components of a 4-component texel (``Texture2D<float2>`` etc.)."""
    a = np.asarray(x)
    if k == 1:
        return a[..., 0]
    return a[..., :k]


class StructuredBufferView(RWStructuredBufferView):
    """A ``StructuredBuffer<T>`` over element columns: ``fields`` maps each member (runtime
    key ``m_<name>``, or ``""`` for a non-struct element type) to an array with the element
    index first.  The same reader the pipeline binds for structured SRVs (reads past the end
    return 0, D3D11.3 5.3.3), over a copy of the columns."""

    def __init__(self, fields: dict[str, np.ndarray], count: int, *, name: str = "buffer"):
        cols = {k: np.asarray(v)[:count] for k, v in fields.items()}
        if list(cols) == [""]:
            data = np.ascontiguousarray(cols[""])
        else:
            dtype = np.dtype([(k[2:] if k.startswith("m_") else k, a.dtype, a.shape[1:])
                              for k, a in cols.items()])
            data = np.zeros(int(count), dtype)
            for k, a in cols.items():
                data[k[2:] if k.startswith("m_") else k] = a
        super().__init__(data, name=name, writable=False)
