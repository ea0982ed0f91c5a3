"""Resources and views of the reference pipeline: buffers, textures, SRV/RTV/DSV/UAV.

A resource holds its bytes exactly as the GPU would, in its DXGI format (D3D11.3 §5.1: the
format decides how bits become values, not the resource): a ``Buffer`` is ``byte_width`` bytes,
a texture a list of subresources, each a ``uint8`` array ``(W, bpe)`` (1D), ``(H, W, bpe)``
(2D) or ``(D, H, W, bpe)`` (3D), ``bpe`` the format's bytes per element (per 4x4 block for the
BC formats).  Subresources are numbered like ``D3D11CalcSubresource``: ``mip + slice * mips``.

Views select part of a resource and say how to read it.  Creation checks what
``ID3D11Device::Create*View`` checks (bind flags, format castability through
``formats.check_view_format``, mip and array ranges), with the debug layer's wording.  A shader
resource view turns its subresources into a runtime ``TextureView`` (values decoded with
``formats.decode``: sRGB to linear, UNORM/SNORM to floats, depth planes to their float depth,
§5.1 and §3.2), cached until the resource changes; that is what shaders sample.

Everything here is independent of a device, so a test can build a texture without one; the
``Device`` in ``context.py`` validates descriptions and calls these constructors.
"""

from __future__ import annotations

import os
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field, replace
from enum import IntEnum, IntFlag
from itertools import count
from typing import Any, TypeVar

import numpy as np

from ..runtime import sampling
from ..runtime.resources import TextureView
from .errors import PipelineError
from .formats import (
    Format,
    FormatInfo,
    Kind,
    check_view_format,
    decode,
    decode_depth,
    encode,
    format_info,
    view_format_supported,
)
from .states import _parse_enum

__all__ = [
    "Usage", "BindFlag", "CpuAccessFlag", "ResourceMiscFlag", "MapType", "MapFlag",
    "DsvFlag", "BufferUavFlag", "BufferExSrvFlag", "SrvDimension", "RtvDimension", "DsvDimension", "UavDimension",
    "SampleDesc", "SubresourceData", "Box", "MappedSubresource",
    "BufferDesc", "Texture1DDesc", "Texture2DDesc", "Texture3DDesc",
    "ShaderResourceViewDesc", "RenderTargetViewDesc", "DepthStencilViewDesc",
    "UnorderedAccessViewDesc",
    "Resource", "Buffer", "Texture", "Texture1D", "Texture2D", "Texture3D",
    "View", "ShaderResourceView", "RenderTargetView", "DepthStencilView", "UnorderedAccessView",
    "calc_subresource", "dsv_hazard", "generate_mips", "save_png", "update_subresource",
    "REQ_TEXTURE2D_U_OR_V_DIMENSION", "REQ_CONSTANT_BUFFER_BYTES",
]

REQ_TEXTURE1D_U_DIMENSION = 16384        # D3D11_REQ_TEXTURE1D_U_DIMENSION
REQ_TEXTURE2D_U_OR_V_DIMENSION = 16384   # D3D11_REQ_TEXTURE2D_U_OR_V_DIMENSION
REQ_TEXTURE3D_U_V_OR_W_DIMENSION = 2048  # D3D11_REQ_TEXTURE3D_U_V_OR_W_DIMENSION
REQ_TEXTURE2D_ARRAY_AXIS_DIMENSION = 2048
REQ_TEXTURECUBE_DIMENSION = 16384
REQ_CONSTANT_BUFFER_BYTES = 4096 * 16    # D3D11_REQ_CONSTANT_BUFFER_ELEMENT_COUNT float4s

_U32 = 0xFFFFFFFF
_E = TypeVar("_E", bound=IntEnum)
_FL = TypeVar("_FL", bound=IntFlag)


# --------------------------------------------------------------------------------------------
# enums (every member also under its d3d11.h name)


class Usage(IntEnum):
    """D3D11_USAGE: who reads and writes the resource (GPU only, never, CPU write, copy)."""

    DEFAULT = 0
    IMMUTABLE = 1
    DYNAMIC = 2
    STAGING = 3

    D3D11_USAGE_DEFAULT = 0
    D3D11_USAGE_IMMUTABLE = 1
    D3D11_USAGE_DYNAMIC = 2
    D3D11_USAGE_STAGING = 3

    @classmethod
    def parse(cls, value: Any) -> Usage:
        return _enum(cls, value, ("D3D11_USAGE_",), "Usage")


class BindFlag(IntFlag):
    """D3D11_BIND_FLAG: the pipeline stages a resource may be bound to."""

    NONE = 0
    VERTEX_BUFFER = 0x1
    INDEX_BUFFER = 0x2
    CONSTANT_BUFFER = 0x4
    SHADER_RESOURCE = 0x8
    STREAM_OUTPUT = 0x10
    RENDER_TARGET = 0x20
    DEPTH_STENCIL = 0x40
    UNORDERED_ACCESS = 0x80

    D3D11_BIND_VERTEX_BUFFER = 0x1
    D3D11_BIND_INDEX_BUFFER = 0x2
    D3D11_BIND_CONSTANT_BUFFER = 0x4
    D3D11_BIND_SHADER_RESOURCE = 0x8
    D3D11_BIND_STREAM_OUTPUT = 0x10
    D3D11_BIND_RENDER_TARGET = 0x20
    D3D11_BIND_DEPTH_STENCIL = 0x40
    D3D11_BIND_UNORDERED_ACCESS = 0x80

    @classmethod
    def parse(cls, value: Any) -> BindFlag:
        return _flags(cls, value, ("D3D11_BIND_",), "BindFlags")


class CpuAccessFlag(IntFlag):
    """D3D11_CPU_ACCESS_FLAG."""

    NONE = 0
    WRITE = 0x10000
    READ = 0x20000

    D3D11_CPU_ACCESS_WRITE = 0x10000
    D3D11_CPU_ACCESS_READ = 0x20000

    @classmethod
    def parse(cls, value: Any) -> CpuAccessFlag:
        return _flags(cls, value, ("D3D11_CPU_ACCESS_",), "CPUAccessFlags")


class ResourceMiscFlag(IntFlag):
    """D3D11_RESOURCE_MISC_FLAG (the ones of D3D11.0)."""

    NONE = 0
    GENERATE_MIPS = 0x1
    SHARED = 0x2
    TEXTURECUBE = 0x4
    DRAWINDIRECT_ARGS = 0x10
    BUFFER_ALLOW_RAW_VIEWS = 0x20
    BUFFER_STRUCTURED = 0x40
    RESOURCE_CLAMP = 0x80
    SHARED_KEYEDMUTEX = 0x100
    GDI_COMPATIBLE = 0x200

    D3D11_RESOURCE_MISC_GENERATE_MIPS = 0x1
    D3D11_RESOURCE_MISC_SHARED = 0x2
    D3D11_RESOURCE_MISC_TEXTURECUBE = 0x4
    D3D11_RESOURCE_MISC_DRAWINDIRECT_ARGS = 0x10
    D3D11_RESOURCE_MISC_BUFFER_ALLOW_RAW_VIEWS = 0x20
    D3D11_RESOURCE_MISC_BUFFER_STRUCTURED = 0x40
    D3D11_RESOURCE_MISC_RESOURCE_CLAMP = 0x80
    D3D11_RESOURCE_MISC_SHARED_KEYEDMUTEX = 0x100
    D3D11_RESOURCE_MISC_GDI_COMPATIBLE = 0x200

    @classmethod
    def parse(cls, value: Any) -> ResourceMiscFlag:
        return _flags(cls, value, ("D3D11_RESOURCE_MISC_",), "MiscFlags")


class MapType(IntEnum):
    """D3D11_MAP: what the CPU intends to do with a mapped subresource."""

    READ = 1
    WRITE = 2
    READ_WRITE = 3
    WRITE_DISCARD = 4
    WRITE_NO_OVERWRITE = 5

    D3D11_MAP_READ = 1
    D3D11_MAP_WRITE = 2
    D3D11_MAP_READ_WRITE = 3
    D3D11_MAP_WRITE_DISCARD = 4
    D3D11_MAP_WRITE_NO_OVERWRITE = 5

    @classmethod
    def parse(cls, value: Any) -> MapType:
        return _enum(cls, value, ("D3D11_MAP_",), "MapType")


class MapFlag(IntFlag):
    """D3D11_MAP_FLAG."""

    NONE = 0
    DO_NOT_WAIT = 0x100000
    D3D11_MAP_FLAG_DO_NOT_WAIT = 0x100000


class DsvFlag(IntFlag):
    """D3D11_DSV_FLAG: read-only depth and/or stencil views (§17.13)."""

    NONE = 0
    READ_ONLY_DEPTH = 0x1
    READ_ONLY_STENCIL = 0x2
    D3D11_DSV_READ_ONLY_DEPTH = 0x1
    D3D11_DSV_READ_ONLY_STENCIL = 0x2

    @classmethod
    def parse(cls, value: Any) -> DsvFlag:
        return _flags(cls, value, ("D3D11_DSV_",), "Flags")


class BufferUavFlag(IntFlag):
    """D3D11_BUFFER_UAV_FLAG: raw (ByteAddressBuffer) views and structured views with a hidden
    counter (Append/Consume, IncrementCounter/DecrementCounter)."""

    NONE = 0
    RAW = 0x1
    APPEND = 0x2
    COUNTER = 0x4
    D3D11_BUFFER_UAV_FLAG_RAW = 0x1
    D3D11_BUFFER_UAV_FLAG_APPEND = 0x2
    D3D11_BUFFER_UAV_FLAG_COUNTER = 0x4

    @classmethod
    def parse(cls, value: Any) -> BufferUavFlag:
        return _flags(cls, value, ("D3D11_BUFFER_UAV_FLAG_",), "Flags")


class BufferExSrvFlag(IntFlag):
    """D3D11_BUFFEREX_SRV_FLAG: a raw (ByteAddressBuffer) shader resource view."""

    NONE = 0
    RAW = 0x1
    D3D11_BUFFEREX_SRV_FLAG_RAW = 0x1

    @classmethod
    def parse(cls, value: Any) -> BufferExSrvFlag:
        return _flags(cls, value, ("D3D11_BUFFEREX_SRV_FLAG_",), "Flags")


class SrvDimension(IntEnum):
    """D3D11_SRV_DIMENSION (D3D_SRV_DIMENSION)."""

    UNKNOWN = 0
    BUFFER = 1
    TEXTURE1D = 2
    TEXTURE1DARRAY = 3
    TEXTURE2D = 4
    TEXTURE2DARRAY = 5
    TEXTURE2DMS = 6
    TEXTURE2DMSARRAY = 7
    TEXTURE3D = 8
    TEXTURECUBE = 9
    TEXTURECUBEARRAY = 10
    BUFFEREX = 11

    D3D11_SRV_DIMENSION_UNKNOWN = 0
    D3D11_SRV_DIMENSION_BUFFER = 1
    D3D11_SRV_DIMENSION_TEXTURE1D = 2
    D3D11_SRV_DIMENSION_TEXTURE1DARRAY = 3
    D3D11_SRV_DIMENSION_TEXTURE2D = 4
    D3D11_SRV_DIMENSION_TEXTURE2DARRAY = 5
    D3D11_SRV_DIMENSION_TEXTURE2DMS = 6
    D3D11_SRV_DIMENSION_TEXTURE2DMSARRAY = 7
    D3D11_SRV_DIMENSION_TEXTURE3D = 8
    D3D11_SRV_DIMENSION_TEXTURECUBE = 9
    D3D11_SRV_DIMENSION_TEXTURECUBEARRAY = 10
    D3D11_SRV_DIMENSION_BUFFEREX = 11

    @classmethod
    def parse(cls, value: Any) -> SrvDimension:
        return _enum(cls, value, ("D3D11_SRV_DIMENSION_", "D3D_SRV_DIMENSION_"), "ViewDimension")


class RtvDimension(IntEnum):
    """D3D11_RTV_DIMENSION."""

    UNKNOWN = 0
    BUFFER = 1
    TEXTURE1D = 2
    TEXTURE1DARRAY = 3
    TEXTURE2D = 4
    TEXTURE2DARRAY = 5
    TEXTURE2DMS = 6
    TEXTURE2DMSARRAY = 7
    TEXTURE3D = 8

    D3D11_RTV_DIMENSION_UNKNOWN = 0
    D3D11_RTV_DIMENSION_BUFFER = 1
    D3D11_RTV_DIMENSION_TEXTURE1D = 2
    D3D11_RTV_DIMENSION_TEXTURE1DARRAY = 3
    D3D11_RTV_DIMENSION_TEXTURE2D = 4
    D3D11_RTV_DIMENSION_TEXTURE2DARRAY = 5
    D3D11_RTV_DIMENSION_TEXTURE2DMS = 6
    D3D11_RTV_DIMENSION_TEXTURE2DMSARRAY = 7
    D3D11_RTV_DIMENSION_TEXTURE3D = 8

    @classmethod
    def parse(cls, value: Any) -> RtvDimension:
        return _enum(cls, value, ("D3D11_RTV_DIMENSION_",), "ViewDimension")


class DsvDimension(IntEnum):
    """D3D11_DSV_DIMENSION."""

    UNKNOWN = 0
    TEXTURE1D = 1
    TEXTURE1DARRAY = 2
    TEXTURE2D = 3
    TEXTURE2DARRAY = 4
    TEXTURE2DMS = 5
    TEXTURE2DMSARRAY = 6

    D3D11_DSV_DIMENSION_UNKNOWN = 0
    D3D11_DSV_DIMENSION_TEXTURE1D = 1
    D3D11_DSV_DIMENSION_TEXTURE1DARRAY = 2
    D3D11_DSV_DIMENSION_TEXTURE2D = 3
    D3D11_DSV_DIMENSION_TEXTURE2DARRAY = 4
    D3D11_DSV_DIMENSION_TEXTURE2DMS = 5
    D3D11_DSV_DIMENSION_TEXTURE2DMSARRAY = 6

    @classmethod
    def parse(cls, value: Any) -> DsvDimension:
        return _enum(cls, value, ("D3D11_DSV_DIMENSION_",), "ViewDimension")


class UavDimension(IntEnum):
    """D3D11_UAV_DIMENSION."""

    UNKNOWN = 0
    BUFFER = 1
    TEXTURE1D = 2
    TEXTURE1DARRAY = 3
    TEXTURE2D = 4
    TEXTURE2DARRAY = 5
    TEXTURE3D = 8

    D3D11_UAV_DIMENSION_UNKNOWN = 0
    D3D11_UAV_DIMENSION_BUFFER = 1
    D3D11_UAV_DIMENSION_TEXTURE1D = 2
    D3D11_UAV_DIMENSION_TEXTURE1DARRAY = 3
    D3D11_UAV_DIMENSION_TEXTURE2D = 4
    D3D11_UAV_DIMENSION_TEXTURE2DARRAY = 5
    D3D11_UAV_DIMENSION_TEXTURE3D = 8

    @classmethod
    def parse(cls, value: Any) -> UavDimension:
        return _enum(cls, value, ("D3D11_UAV_DIMENSION_",), "ViewDimension")


def _enum(cls: type[_E], value: Any, prefixes: tuple[str, ...], what: str) -> _E:
    try:
        return _parse_enum(cls, value, prefixes)
    except ValueError:
        names = ", ".join(m.name for m in cls if not m.name.startswith("D3D"))
        raise PipelineError(f"{what} {value!r} is not a valid {cls.__name__} (one of {names})") from None


def _flags(cls: type[_FL], value: Any, prefixes: tuple[str, ...], what: str) -> _FL:
    """A flag set from a member, an int, ``"A | B"`` or an iterable of names/members."""
    if isinstance(value, cls):
        return value
    if value is None:
        return cls(0)
    if isinstance(value, bool):
        raise PipelineError(f"{what} must be {cls.__name__} flags, not a bool")
    if isinstance(value, int | np.integer):
        known = 0
        for m in cls:
            known |= int(m)
        if int(value) & ~known:
            raise PipelineError(f"{what} 0x{int(value):x} has bits that are not {cls.__name__} "
                                f"flags (unrecognized: 0x{int(value) & ~known:x})")
        return cls(int(value))
    parts: Iterable[Any]
    if isinstance(value, str):
        parts = [p for p in value.replace(",", "|").split("|") if p.strip()]
    elif isinstance(value, Iterable):
        parts = list(value)
    else:
        raise PipelineError(f"{what} must be {cls.__name__} flags, not {type(value).__name__}")
    out = 0
    for p in parts:
        if isinstance(p, int | np.integer) and not isinstance(p, bool):
            out |= int(_flags(cls, int(p), prefixes, what))
            continue
        key = str(p).strip().upper().replace("-", "_").replace(" ", "_")
        for pre in prefixes:
            if key.startswith(pre):
                key = key[len(pre):]
        member = cls.__members__.get(key)
        if member is None:
            names = ", ".join(m for m in cls.__members__ if not m.startswith("D3D") and m != "NONE")
            raise PipelineError(f"{what}: {p!r} is not a {cls.__name__} (one of {names})")
        out |= int(member)
    return cls(out)


def _uint(v: Any, what: str, *, allow_all: bool = False) -> int:
    """A UINT field; ``allow_all`` accepts -1 for ``(UINT)-1`` ("all the rest")."""
    if isinstance(v, bool) or not isinstance(v, int | np.integer):
        raise PipelineError(f"{what} must be a UINT, got {v!r}")
    v = int(v)
    if allow_all and v == -1:
        return _U32
    if not 0 <= v <= _U32:
        raise PipelineError(f"{what} must be a UINT (0..0xFFFFFFFF), got {v}")
    return v


def _format(v: Any, what: str) -> Format:
    try:
        return Format.parse(v)
    except (ValueError, TypeError) as e:
        raise PipelineError(f"{what}: {e}") from None


def _msg(api: str, text: str, kind: str, msg_id: int | None, name: str | None) -> str:
    tag = f" [ {kind} #{msg_id}: {name} ]" if msg_id is not None and name else ""
    return f"{api}: {text}{tag}"


def _err(api: str, text: str, msg_id: int | None = None, name: str | None = None,
         kind: str = "STATE_CREATION ERROR") -> PipelineError:
    return PipelineError(_msg(api, text, kind, msg_id, name))


# --------------------------------------------------------------------------------------------
# small descriptions


@dataclass(frozen=True)
class SampleDesc:
    """DXGI_SAMPLE_DESC.  Only Count = 1 is modeled (no multisampling)."""

    count: int = 1
    quality: int = 0


@dataclass(frozen=True)
class SubresourceData:
    """D3D11_SUBRESOURCE_DATA: ``sys_mem`` (bytes-like or a numpy array, read in C order),
    ``sys_mem_pitch`` bytes from one row to the next (0 = tightly packed) and
    ``sys_mem_slice_pitch`` from one depth slice to the next (3D textures)."""

    sys_mem: Any
    sys_mem_pitch: int = 0
    sys_mem_slice_pitch: int = 0


@dataclass(frozen=True)
class Box:
    """D3D11_BOX: [left, right) x [top, bottom) x [front, back) in texels (bytes for buffers)."""

    left: int
    top: int
    front: int
    right: int
    bottom: int
    back: int


@dataclass
class MappedSubresource:
    """D3D11_MAPPED_SUBRESOURCE.  ``data`` is a flat ``uint8`` view of the subresource's bytes
    (the ``pData`` the CPU writes through); ``row_pitch``/``depth_pitch`` as in D3D11 (tightly
    packed here).  ``write`` and ``as_array`` save the pointer arithmetic."""

    data: np.ndarray
    row_pitch: int
    depth_pitch: int

    def write(self, values: Any, offset: int = 0) -> None:
        """Copy bytes (or any numpy array's bytes) to ``offset``, like ``memcpy(pData + offset,
        ...)``; writing past the end is an error instead of memory corruption."""
        src = _as_byte_array(values)
        if offset < 0 or offset + src.size > self.data.size:
            raise PipelineError(f"MappedSubresource.write: {src.size} bytes at offset {offset} do "
                                f"not fit the {self.data.size} mapped bytes")
        self.data[offset:offset + src.size] = src

    def as_array(self, dtype: Any = np.float32) -> np.ndarray:
        """The mapped bytes viewed as ``dtype`` (writes go to the resource)."""
        return self.data.view(dtype)


def _as_byte_array(values: Any) -> np.ndarray:
    if isinstance(values, np.ndarray):
        return np.ascontiguousarray(values).reshape(-1).view(np.uint8)
    if isinstance(values, bytes | bytearray | memoryview):
        return np.frombuffer(values, dtype=np.uint8)
    return np.ascontiguousarray(np.asarray(values)).reshape(-1).view(np.uint8)


# --------------------------------------------------------------------------------------------
# resource descriptions


@dataclass(frozen=True)
class BufferDesc:
    """D3D11_BUFFER_DESC (fields in the header's order); enum fields take names too."""

    byte_width: int
    usage: Usage | str | int = Usage.DEFAULT
    bind_flags: BindFlag | str | int = BindFlag.NONE
    cpu_access_flags: CpuAccessFlag | str | int = CpuAccessFlag.NONE
    misc_flags: ResourceMiscFlag | str | int = ResourceMiscFlag.NONE
    structure_byte_stride: int = 0

    def __post_init__(self) -> None:
        object.__setattr__(self, "byte_width", _uint(self.byte_width, "ByteWidth"))
        object.__setattr__(self, "usage", Usage.parse(self.usage))
        object.__setattr__(self, "bind_flags", BindFlag.parse(self.bind_flags))
        object.__setattr__(self, "cpu_access_flags", CpuAccessFlag.parse(self.cpu_access_flags))
        object.__setattr__(self, "misc_flags", ResourceMiscFlag.parse(self.misc_flags))
        object.__setattr__(self, "structure_byte_stride",
                           _uint(self.structure_byte_stride, "StructureByteStride"))


@dataclass(frozen=True)
class _TextureDesc:
    def _normalize(self) -> None:
        object.__setattr__(self, "format", _format(self.format, "Format"))  # type: ignore[attr-defined]
        object.__setattr__(self, "usage", Usage.parse(self.usage))  # type: ignore[attr-defined]
        object.__setattr__(self, "bind_flags", BindFlag.parse(self.bind_flags))  # type: ignore[attr-defined]
        object.__setattr__(self, "cpu_access_flags", CpuAccessFlag.parse(self.cpu_access_flags))  # type: ignore[attr-defined]
        object.__setattr__(self, "misc_flags", ResourceMiscFlag.parse(self.misc_flags))  # type: ignore[attr-defined]
        for name in ("width", "height", "depth", "mip_levels", "array_size"):
            if hasattr(self, name):
                object.__setattr__(self, name, _uint(getattr(self, name), name))


@dataclass(frozen=True)
class Texture1DDesc(_TextureDesc):
    """D3D11_TEXTURE1D_DESC."""

    width: int
    mip_levels: int = 1
    array_size: int = 1
    format: Format | str | int = Format.R8G8B8A8_UNORM
    usage: Usage | str | int = Usage.DEFAULT
    bind_flags: BindFlag | str | int = BindFlag.SHADER_RESOURCE
    cpu_access_flags: CpuAccessFlag | str | int = CpuAccessFlag.NONE
    misc_flags: ResourceMiscFlag | str | int = ResourceMiscFlag.NONE

    def __post_init__(self) -> None:
        self._normalize()


@dataclass(frozen=True)
class Texture2DDesc(_TextureDesc):
    """D3D11_TEXTURE2D_DESC.  ``mip_levels`` 0 asks for the full chain (§5.3.5); defaults are
    one mip, one slice, R8G8B8A8_UNORM, DEFAULT usage, bindable as a shader resource."""

    width: int
    height: int
    mip_levels: int = 1
    array_size: int = 1
    format: Format | str | int = Format.R8G8B8A8_UNORM
    sample_desc: SampleDesc = field(default_factory=SampleDesc)
    usage: Usage | str | int = Usage.DEFAULT
    bind_flags: BindFlag | str | int = BindFlag.SHADER_RESOURCE
    cpu_access_flags: CpuAccessFlag | str | int = CpuAccessFlag.NONE
    misc_flags: ResourceMiscFlag | str | int = ResourceMiscFlag.NONE

    def __post_init__(self) -> None:
        self._normalize()
        if isinstance(self.sample_desc, tuple):
            object.__setattr__(self, "sample_desc", SampleDesc(*self.sample_desc))


@dataclass(frozen=True)
class Texture3DDesc(_TextureDesc):
    """D3D11_TEXTURE3D_DESC."""

    width: int
    height: int
    depth: int
    mip_levels: int = 1
    format: Format | str | int = Format.R8G8B8A8_UNORM
    usage: Usage | str | int = Usage.DEFAULT
    bind_flags: BindFlag | str | int = BindFlag.SHADER_RESOURCE
    cpu_access_flags: CpuAccessFlag | str | int = CpuAccessFlag.NONE
    misc_flags: ResourceMiscFlag | str | int = ResourceMiscFlag.NONE

    def __post_init__(self) -> None:
        self._normalize()


# --------------------------------------------------------------------------------------------
# resources

_versions = count(1)


def calc_subresource(mip_slice: int, array_slice: int, mip_levels: int) -> int:
    """D3D11CalcSubresource."""
    return mip_slice + array_slice * mip_levels


class Resource:
    """Base of buffers and textures.  ``version`` changes on every write, so views can cache
    what they derived from the bytes (decoded texels) until the bytes change."""

    dimension: str = "unknown"
    usage: Usage
    bind_flags: BindFlag
    cpu_access_flags: CpuAccessFlag
    misc_flags: ResourceMiscFlag

    def __init__(self) -> None:
        self.version = next(_versions)
        self.mapped: set[int] = set()
        self.name = ""

    def touch(self) -> None:
        """Note that the bytes changed (invalidates cached decodes)."""
        self.version = next(_versions)


class Buffer(Resource):
    """ID3D11Buffer: ``byte_width`` bytes in ``data`` (uint8)."""

    dimension = "buffer"

    def __init__(self, desc: BufferDesc, initial_data: SubresourceData | Any = None):
        super().__init__()
        api = "ID3D11Device::CreateBuffer"
        d = desc if isinstance(desc, BufferDesc) else BufferDesc(**desc)
        _validate_usage(api, d.usage, d.bind_flags, d.cpu_access_flags, initial_data is not None,
                        (63, 64, 65, "CREATEBUFFER"))
        if d.byte_width == 0:
            raise _err(api, "The Dimensions are invalid. ByteWidth must be nonzero.", 66,
                       "CREATEBUFFER_INVALIDDIMENSIONS")
        if d.bind_flags & BindFlag.CONSTANT_BUFFER:
            if d.byte_width % 16 or d.byte_width > REQ_CONSTANT_BUFFER_BYTES:
                raise _err(api, f"The Dimensions are invalid. For ConstantBuffers, marked with the "
                           f"D3D11_BIND_CONSTANT_BUFFER BindFlag, the ByteWidth ({d.byte_width}) must "
                           f"be a multiple of 16, and be less than or equal to "
                           f"{REQ_CONSTANT_BUFFER_BYTES}.", 66, "CREATEBUFFER_INVALIDDIMENSIONS")
            if d.bind_flags != BindFlag.CONSTANT_BUFFER:
                raise _err(api, "Constant Buffers cannot be bound to other pipeline stages: "
                           "D3D11_BIND_CONSTANT_BUFFER cannot be combined with other BindFlags.",
                           72, "CREATEBUFFER_INVALIDCONSTANTBUFFERBINDINGS")
        if d.misc_flags & ResourceMiscFlag.TEXTURECUBE or d.misc_flags & ResourceMiscFlag.GENERATE_MIPS:
            raise _err(api, f"MiscFlags {d.misc_flags!r} are not valid for a Buffer.", 68,
                       "CREATEBUFFER_INVALIDMISCFLAGS")
        if d.misc_flags & ResourceMiscFlag.BUFFER_STRUCTURED:
            s = d.structure_byte_stride
            if s == 0 or s % 4 or s > 2048 or d.byte_width % s:
                raise _err(api, f"StructureByteStride ({s}) must be a nonzero multiple of 4, at "
                           f"most 2048, that divides ByteWidth ({d.byte_width}) for a structured "
                           "buffer.", 2097339, "CREATEBUFFER_INVALIDSTRUCTURESTRIDE")
        self.desc = d
        self.usage, self.bind_flags = d.usage, d.bind_flags
        self.cpu_access_flags, self.misc_flags = d.cpu_access_flags, d.misc_flags
        self.data = np.zeros(d.byte_width, dtype=np.uint8)
        #: BufferFilledSize: where stream output appends next (SOSetTargets offset -1) and
        #: what DrawAuto draws (14.4)
        self.so_filled_size = 0
        if initial_data is not None:
            init = initial_data if isinstance(initial_data, SubresourceData) else SubresourceData(initial_data)
            src = _as_byte_array(init.sys_mem)
            if src.size < d.byte_width:
                raise _err(api, f"pInitialData->pSysMem holds {src.size} bytes but ByteWidth is "
                           f"{d.byte_width}; the runtime would read past the end of the "
                           "application's memory.", 65, "CREATEBUFFER_INVALIDINITIALDATA")
            self.data[:] = src[:d.byte_width]

    @property
    def byte_width(self) -> int:
        return self.desc.byte_width

    @property
    def raw(self) -> np.ndarray:
        """The bytes (read-only view; write with map or update_subresource)."""
        v = self.data.view()
        v.flags.writeable = False
        return v

    def to_numpy(self, dtype: Any = np.uint8) -> np.ndarray:
        """A copy of the contents viewed as ``dtype`` (e.g. np.float32 for vertex data)."""
        return self.data.copy().view(dtype)

    def subresource_bytes(self, subresource: int) -> tuple[np.ndarray, int, int]:
        if subresource != 0:
            raise PipelineError(f"a Buffer has one subresource (0), not {subresource}")
        return self.data, self.byte_width, self.byte_width

    def __repr__(self) -> str:
        return f"<Buffer {self.byte_width} bytes {self.usage.name} {self.bind_flags!r}>"


def _validate_usage(api: str, usage: Usage, bind: BindFlag, cpu: CpuAccessFlag, has_init: bool,
                    ids: tuple[int, int, int, str]) -> None:
    """The Usage/CPUAccessFlags/BindFlags rules of D3D11_USAGE."""
    cpu_id, bind_id, init_id, prefix = ids
    if usage is Usage.IMMUTABLE:
        if cpu:
            raise _err(api, "CPUAccessFlags must be 0 for D3D11_USAGE_IMMUTABLE Resources, since "
                       "the CPU cannot read from or write to such a Resource.", cpu_id,
                       f"{prefix}_INVALIDCPUACCESSFLAGS")
        if not has_init:
            raise _err(api, "A D3D11_USAGE_IMMUTABLE Resource must have initial data: "
                       "pInitialData must not be NULL.", init_id, f"{prefix}_INVALIDINITIALDATA")
        if bind & (BindFlag.RENDER_TARGET | BindFlag.DEPTH_STENCIL | BindFlag.UNORDERED_ACCESS
                   | BindFlag.STREAM_OUTPUT):
            raise _err(api, f"A D3D11_USAGE_IMMUTABLE Resource cannot be written by the GPU, so "
                       f"BindFlags {bind!r} are invalid.", bind_id, f"{prefix}_INVALIDBINDFLAGS")
    elif usage is Usage.DYNAMIC:
        if cpu != CpuAccessFlag.WRITE:
            raise _err(api, "A D3D11_USAGE_DYNAMIC Resource must have CPUAccessFlags set to "
                       "D3D11_CPU_ACCESS_WRITE.", cpu_id, f"{prefix}_INVALIDCPUACCESSFLAGS")
        if bind & (BindFlag.RENDER_TARGET | BindFlag.DEPTH_STENCIL | BindFlag.UNORDERED_ACCESS
                   | BindFlag.STREAM_OUTPUT):
            raise _err(api, f"A D3D11_USAGE_DYNAMIC Resource cannot be written by the GPU, so "
                       f"BindFlags {bind!r} are invalid.", bind_id, f"{prefix}_INVALIDBINDFLAGS")
    elif usage is Usage.STAGING:
        if bind:
            raise _err(api, "A D3D11_USAGE_STAGING Resource cannot be bound to any pipeline "
                       "stage, so BindFlags must be 0.", bind_id, f"{prefix}_INVALIDBINDFLAGS")
        if not cpu:
            raise _err(api, "A D3D11_USAGE_STAGING Resource must have at least one "
                       "CPUAccessFlag set.", cpu_id, f"{prefix}_INVALIDCPUACCESSFLAGS")
    else:  # DEFAULT
        if cpu:
            raise _err(api, "CPUAccessFlags must be 0 for D3D11_USAGE_DEFAULT Resources (use "
                       "D3D11_USAGE_DYNAMIC to write or D3D11_USAGE_STAGING to read from the "
                       "CPU).", cpu_id, f"{prefix}_INVALIDCPUACCESSFLAGS")


def _full_chain(*sizes: int) -> int:
    return max(sizes).bit_length()


def _mip_extent(size: int, mip: int) -> int:
    return max(1, size >> mip)


class Texture(Resource):
    """Base of Texture1D/2D/3D: ``mip_levels`` x ``array_size`` subresources in ``format``.

    ``Texture.from_image`` loads a picture (the usual way to get a texture into a test)."""

    format: Format
    mip_levels: int
    array_size: int

    def __init__(self) -> None:
        super().__init__()
        self._subresources: list[np.ndarray] = []
        self._pending: dict[int, Any] = {}

    @property
    def subresources(self) -> list[np.ndarray]:
        """The subresources' bytes, current (deferred writes are applied first)."""
        if self._pending:
            self._sync()
        return self._subresources

    @subresources.setter
    def subresources(self, value: list[np.ndarray]) -> None:
        self._pending.clear()
        self._subresources = value

    def defer_write(self, index: int, write: Any) -> None:
        """Let a writer that keeps the bytes in another form (the output merger's exact depth
        planes) bring subresource ``index`` up to date only when someone reads the bytes; a
        newer deferral for the same subresource replaces the older one."""
        self._pending[index] = write

    def storage(self, index: int) -> np.ndarray:
        """Subresource ``index``'s array, without applying deferred writes (for their writer)."""
        return self._subresources[index]

    def _sync(self) -> None:
        pending, self._pending = self._pending, {}
        for write in pending.values():
            write()

    # -- geometry
    @property
    def info(self) -> FormatInfo:
        return format_info(self.format)

    def mip_size(self, mip: int) -> tuple[int, int, int]:
        """(width, height, depth) of mip level ``mip``."""
        raise NotImplementedError

    def subresource_index(self, mip: int = 0, array_slice: int = 0) -> int:
        return calc_subresource(mip, array_slice, self.mip_levels)

    def subresource_count(self) -> int:
        return self.mip_levels * self.array_size

    def _shape(self, mip: int) -> tuple[int, ...]:
        raise NotImplementedError

    def _adopt(self, desc: Any, full: int) -> None:
        self.format = desc.format
        self.mip_levels = desc.mip_levels or full
        self.array_size = getattr(desc, "array_size", 1)
        self.usage, self.bind_flags = desc.usage, desc.bind_flags
        self.cpu_access_flags, self.misc_flags = desc.cpu_access_flags, desc.misc_flags

    def _allocate(self) -> None:
        bpe = self.info.bytes_per_element
        self.subresources = [np.zeros(self._shape(m) + (bpe,), dtype=np.uint8)
                             for _ in range(self.array_size) for m in range(self.mip_levels)]

    def _check_subresource(self, sub: int, api: str) -> np.ndarray:
        if isinstance(sub, bool) or not isinstance(sub, int | np.integer) or not 0 <= sub < len(self.subresources):
            raise PipelineError(f"{api}: Subresource {sub} is invalid; the resource has "
                                f"{len(self.subresources)} subresources ({self.mip_levels} mip(s) x "
                                f"{self.array_size} slice(s)).")
        return self.subresources[int(sub)]

    def subresource_bytes(self, subresource: int) -> tuple[np.ndarray, int, int]:
        """(flat byte view, row pitch, depth pitch) of one subresource (tightly packed)."""
        a = self._check_subresource(subresource, "Map")
        row = a.shape[-2] * a.shape[-1] if a.ndim >= 2 else a.size
        depth = row * (a.shape[-3] if a.ndim >= 3 else 1)
        return a.reshape(-1), row, depth

    def _fill(self, initial_data: Any, api: str, ids: tuple[int, str]) -> None:
        if initial_data is None:
            return
        items: list[Any]
        if isinstance(initial_data, SubresourceData) or not isinstance(initial_data, Sequence) \
                or isinstance(initial_data, bytes | bytearray):
            items = [initial_data]
        else:
            items = list(initial_data)
        if len(items) != len(self.subresources):
            raise _err(api, f"pInitialData must provide one D3D11_SUBRESOURCE_DATA per subresource: "
                       f"{len(self.subresources)} ({self.mip_levels} mip(s) x {self.array_size} "
                       f"slice(s)), got {len(items)}.", ids[0], ids[1])
        for k, item in enumerate(items):
            init = item if isinstance(item, SubresourceData) else SubresourceData(item)
            try:
                _copy_in(self.subresources[k], init.sys_mem, init.sys_mem_pitch,
                         init.sys_mem_slice_pitch, self.info)
            except PipelineError as e:
                raise _err(api, f"pInitialData[{k}]: {e}", ids[0], ids[1]) from None

    # -- reading
    @property
    def raw(self) -> np.ndarray:
        """Subresource 0's bytes (read-only view)."""
        v = self.subresources[0].view()
        v.flags.writeable = False
        return v

    def raw_subresource(self, mip: int = 0, array_slice: int = 0) -> np.ndarray:
        v = self._check_subresource(self.subresource_index(mip, array_slice), "raw_subresource").view()
        v.flags.writeable = False
        return v

    def to_numpy(self, mip: int = 0, array_slice: int = 0, *, format: Format | str | None = None) -> np.ndarray:
        """One subresource decoded to what a shader would read: ``(..., 4)`` (missing components
        0, 0, 0, 1), or the float depth ``(...)`` for depth formats.  A typeless texture needs
        ``format`` (a member of its family) to say how to read it."""
        raw = self.raw_subresource(mip, array_slice)
        fmt = self.format if format is None else _format(format, "format")
        if format is not None and fmt is not self.format:
            try:
                check_view_format(self.format, fmt, "SRV")
            except ValueError as e:
                raise PipelineError(str(e)) from None
        return _decode_raw(fmt, raw)

    def __repr__(self) -> str:
        size = "x".join(str(s) for s in self.mip_size(0)[: {"1d": 1, "2d": 2, "3d": 3}[self.dimension]])
        return (f"<{type(self).__name__} {size} {self.format.dxgi_name} mips={self.mip_levels} "
                f"array={self.array_size} {self.usage.name}>")

    # -- construction from pictures
    @staticmethod
    def from_image(source: str | os.PathLike | np.ndarray, *, format: Format | str = Format.R8G8B8A8_UNORM,
                   mips: int = 0, bind_flags: BindFlag | str | int = BindFlag.SHADER_RESOURCE,
                   usage: Usage | str | int = Usage.DEFAULT) -> Texture2D:
        """A Texture2D from an image file (PNG, JPEG, BMP, TGA, DDS: whatever Pillow opens, read
        as RGBA) or an array ``(H, W[, C])`` (uint8 bytes, or floats as the values to encode).

        ``mips`` counts levels like MipLevels: 0 (default) builds the full chain, 1 only the
        image; extra levels are box-filtered like GenerateMips (in linear space for sRGB formats,
        on the stored values otherwise).
        """
        img = _load_image(source)
        fmt = _format(format, "format")
        info = format_info(fmt)
        h, w = img.shape[:2]
        full = _full_chain(w, h)
        n = full if mips == 0 else int(mips)
        if not 1 <= n <= full:
            raise PipelineError(f"Texture.from_image: mips={mips} is invalid for a {w}x{h} image "
                                f"(0 for the full chain of {full}, or 1..{full})")
        if not info.codec or info.shader_type is None:
            raise PipelineError(f"Texture.from_image: cannot encode texels as {fmt.label}; use a "
                                "color format such as R8G8B8A8_UNORM or R8G8B8A8_UNORM_SRGB")
        levels = _image_levels(img, fmt, n)
        desc = Texture2DDesc(w, h, n, 1, fmt, usage=usage, bind_flags=bind_flags)
        return Texture2D(desc, [SubresourceData(lv) for lv in levels])


def _load_image(source: str | os.PathLike | np.ndarray) -> np.ndarray:
    if isinstance(source, np.ndarray):
        a = source
        if a.ndim == 2:
            a = a[..., None]
        if a.ndim != 3 or not 1 <= a.shape[2] <= 4:
            raise PipelineError(f"Texture.from_image: an array must be (H, W) or (H, W, 1..4), got {a.shape}")
        if a.shape[2] == 1:                       # grey: replicate like a luminance image
            a = np.concatenate([a, a, a], axis=2)
        if a.shape[2] == 3:
            one = np.full(a.shape[:2] + (1,), 255 if a.dtype == np.uint8 else 1, a.dtype)
            a = np.concatenate([a, one], axis=2)
        return a
    try:
        from PIL import Image
    except ImportError as e:  # pragma: no cover - pillow is a dependency
        raise PipelineError("Texture.from_image needs Pillow to read image files") from e
    try:
        with Image.open(os.fspath(source)) as im:
            return np.asarray(im.convert("RGBA"), dtype=np.uint8).copy()
    except (OSError, ValueError) as e:
        raise PipelineError(f"Texture.from_image: cannot read {os.fspath(source)!r}: {e}") from None


def _image_levels(img: np.ndarray, fmt: Format, n: int) -> list[np.ndarray]:
    """Encoded mip levels (each (H, W, bpe) uint8) of an RGBA image."""
    info = format_info(fmt)
    if img.dtype == np.uint8:
        vals = img.astype(np.float32) / np.float32(255.0)
        if info.is_srgb:                         # the file's bytes are sRGB codes
            from .formats import SRGB_TO_FLOAT_TABLE
            vals[..., :3] = SRGB_TO_FLOAT_TABLE[img[..., :3]]
    else:
        vals = np.asarray(img, dtype=np.float32)
    if info.shader_type != "float":
        if n != 1:
            raise PipelineError(f"Texture.from_image: integer format {fmt.label} cannot have "
                                "generated mips (GenerateMips needs a filterable format)")
        vals = np.rint(vals * 255.0) if img.dtype == np.uint8 else vals
        return [encode(fmt, vals.astype(np.int64))]
    chain = sampling.generate_mips(vals, count=n) if n > 1 else [vals]
    return [encode(fmt, lv) for lv in chain]


class Texture1D(Texture):
    """ID3D11Texture1D: subresources ``(W, bpe)``."""

    dimension = "1d"

    def __init__(self, desc: Texture1DDesc, initial_data: Any = None):
        super().__init__()
        api = "ID3D11Device::CreateTexture1D"
        _validate_texture(api, desc, (desc.width,), REQ_TEXTURE1D_U_DIMENSION, "CREATETEXTURE1D",
                          (81, 82, 83, 84, 85, 86), initial_data is not None)
        self.desc = desc
        self._adopt(desc, _full_chain(desc.width))
        self._allocate()
        self._fill(initial_data, api, (83, "CREATETEXTURE1D_INVALIDINITIALDATA"))

    def mip_size(self, mip: int) -> tuple[int, int, int]:
        return (_mip_extent(self.desc.width, mip), 1, 1)

    def _shape(self, mip: int) -> tuple[int, ...]:
        w = self.mip_size(mip)[0]
        return (_blocks(w, self.info),)



class Texture2D(Texture):
    """ID3D11Texture2D: subresources ``(H, W, bpe)``; cube maps are 6 slices per cube."""

    dimension = "2d"

    def __init__(self, desc: Texture2DDesc, initial_data: Any = None):
        super().__init__()
        api = "ID3D11Device::CreateTexture2D"
        if desc.sample_desc.count != 1 or desc.sample_desc.quality != 0:
            raise _err(api, f"SampleDesc ({desc.sample_desc.count}, {desc.sample_desc.quality}) "
                       "is not supported: hlslpy models single-sample textures only (Count 1, "
                       "Quality 0).", 93, "CREATETEXTURE2D_INVALIDSAMPLES")
        limit = REQ_TEXTURE2D_U_OR_V_DIMENSION
        _validate_texture(api, desc, (desc.width, desc.height), limit, "CREATETEXTURE2D",
                          (98, 99, 100, 101, 102, 103), initial_data is not None)
        if desc.misc_flags & ResourceMiscFlag.TEXTURECUBE:
            if desc.width != desc.height or desc.array_size % 6:
                raise _err(api, f"A TextureCube (D3D11_RESOURCE_MISC_TEXTURECUBE) must be square "
                           f"with an ArraySize that is a multiple of 6; got {desc.width}x"
                           f"{desc.height}, ArraySize {desc.array_size}.", 101,
                           "CREATETEXTURE2D_INVALIDDIMENSIONS")
        self.desc = desc
        self._adopt(desc, _full_chain(desc.width, desc.height))
        self._allocate()
        self._fill(initial_data, api, (100, "CREATETEXTURE2D_INVALIDINITIALDATA"))

    @property
    def width(self) -> int:
        return self.desc.width

    @property
    def height(self) -> int:
        return self.desc.height

    @property
    def is_cube(self) -> bool:
        return bool(self.misc_flags & ResourceMiscFlag.TEXTURECUBE)

    def mip_size(self, mip: int) -> tuple[int, int, int]:
        return (_mip_extent(self.desc.width, mip), _mip_extent(self.desc.height, mip), 1)

    def _shape(self, mip: int) -> tuple[int, ...]:
        w, h, _ = self.mip_size(mip)
        return (_blocks(h, self.info), _blocks(w, self.info))


class Texture3D(Texture):
    """ID3D11Texture3D: subresources ``(D, H, W, bpe)``."""

    dimension = "3d"

    def __init__(self, desc: Texture3DDesc, initial_data: Any = None):
        super().__init__()
        api = "ID3D11Device::CreateTexture3D"
        _validate_texture(api, desc, (desc.width, desc.height, desc.depth),
                          REQ_TEXTURE3D_U_V_OR_W_DIMENSION, "CREATETEXTURE3D",
                          (115, 116, 117, 118, 119, 120), initial_data is not None)
        self.desc = desc
        self._adopt(desc, _full_chain(desc.width, desc.height, desc.depth))
        self._allocate()
        self._fill(initial_data, api, (117, "CREATETEXTURE3D_INVALIDINITIALDATA"))

    def mip_size(self, mip: int) -> tuple[int, int, int]:
        return (_mip_extent(self.desc.width, mip), _mip_extent(self.desc.height, mip),
                _mip_extent(self.desc.depth, mip))

    def _shape(self, mip: int) -> tuple[int, ...]:
        w, h, d = self.mip_size(mip)
        return (d, _blocks(h, self.info), _blocks(w, self.info))


def _blocks(n: int, info: FormatInfo) -> int:
    """Elements along an axis: texels, or 4x4 blocks for block-compressed formats."""
    return -(-n // info.block_size) if info.block_size > 1 else n


def _validate_texture(api: str, desc: Any, sizes: tuple[int, ...], limit: int, prefix: str,
                      ids: tuple[int, int, int, int, int, int], has_init: bool) -> None:
    cpu_id, bind_id, init_id, dim_id, mip_id, misc_id = ids
    try:
        info = format_info(desc.format)
    except ValueError as e:
        raise _err(api, str(e), None) from None
    if desc.format is Format.UNKNOWN:
        raise _err(api, "Format UNKNOWN is not valid for a texture.", None)
    _validate_usage(api, desc.usage, desc.bind_flags, desc.cpu_access_flags, has_init,
                    (cpu_id, bind_id, init_id, prefix))
    if any(s == 0 or s > limit for s in sizes):
        raise _err(api, f"The Dimensions are invalid. Each extent must be between 1 and {limit}, "
                   f"got {'x'.join(str(s) for s in sizes)}.", dim_id, f"{prefix}_INVALIDDIMENSIONS")
    arr = getattr(desc, "array_size", 1)
    if not 1 <= arr <= REQ_TEXTURE2D_ARRAY_AXIS_DIMENSION:
        raise _err(api, f"The Dimensions are invalid. ArraySize ({arr}) must be between 1 and "
                   f"{REQ_TEXTURE2D_ARRAY_AXIS_DIMENSION}.", dim_id, f"{prefix}_INVALIDDIMENSIONS")
    full = _full_chain(*sizes)
    if desc.mip_levels > full:
        raise _err(api, f"MipLevels ({desc.mip_levels}) is invalid; a "
                   f"{'x'.join(str(s) for s in sizes)} texture has at most {full} mip levels "
                   "(0 asks for all of them).", mip_id, f"{prefix}_INVALIDMIPLEVELS")
    bind = desc.bind_flags
    if bind & (BindFlag.VERTEX_BUFFER | BindFlag.INDEX_BUFFER | BindFlag.CONSTANT_BUFFER
               | BindFlag.STREAM_OUTPUT):
        raise _err(api, f"BindFlags {bind!r} are invalid for a texture (vertex, index, constant "
                   "and stream-output bindings are for Buffers).", bind_id, f"{prefix}_INVALIDBINDFLAGS")
    if bind & BindFlag.DEPTH_STENCIL and bind & BindFlag.RENDER_TARGET:
        raise _err(api, "A resource cannot be bound both as a RenderTarget and a DepthStencil.",
                   bind_id, f"{prefix}_INVALIDBINDFLAGS")
    if bind & BindFlag.DEPTH_STENCIL and not _family_has(desc.format, "DSV"):
        raise _err(api, f"The format {desc.format.label} cannot be bound as a DepthStencil "
                   "(use D16_UNORM, D24_UNORM_S8_UINT, D32_FLOAT, D32_FLOAT_S8X24_UINT or their "
                   "typeless families).", bind_id, f"{prefix}_INVALIDBINDFLAGS")
    if bind & BindFlag.RENDER_TARGET and not _family_has(desc.format, "RTV"):
        raise _err(api, f"The format {desc.format.label} cannot be bound as a RenderTarget.",
                   bind_id, f"{prefix}_INVALIDBINDFLAGS")
    if bind & BindFlag.SHADER_RESOURCE and info.is_depth:
        raise _err(api, f"The format {desc.format.label} cannot be bound as a ShaderResource; "
                   "create the texture with its typeless format (e.g. R24G8_TYPELESS) and view "
                   "the depth as R24_UNORM_X8_TYPELESS.", bind_id, f"{prefix}_INVALIDBINDFLAGS")
    if info.is_block_compressed and bind & (BindFlag.RENDER_TARGET | BindFlag.DEPTH_STENCIL
                                            | BindFlag.UNORDERED_ACCESS):
        raise _err(api, f"Block-compressed {desc.format.label} can only be bound as a "
                   "ShaderResource.", bind_id, f"{prefix}_INVALIDBINDFLAGS")
    misc = desc.misc_flags
    if misc & ResourceMiscFlag.GENERATE_MIPS and (
            bind & (BindFlag.RENDER_TARGET | BindFlag.SHADER_RESOURCE)
            != (BindFlag.RENDER_TARGET | BindFlag.SHADER_RESOURCE)):
        raise _err(api, "D3D11_RESOURCE_MISC_GENERATE_MIPS requires both D3D11_BIND_RENDER_TARGET "
                   "and D3D11_BIND_SHADER_RESOURCE.", misc_id, f"{prefix}_INVALIDMISCFLAGS")
    if misc & (ResourceMiscFlag.BUFFER_STRUCTURED | ResourceMiscFlag.BUFFER_ALLOW_RAW_VIEWS
               | ResourceMiscFlag.DRAWINDIRECT_ARGS):
        raise _err(api, f"MiscFlags {misc!r} are for Buffers.", misc_id, f"{prefix}_INVALIDMISCFLAGS")
    if misc & ResourceMiscFlag.TEXTURECUBE and prefix != "CREATETEXTURE2D":
        raise _err(api, "D3D11_RESOURCE_MISC_TEXTURECUBE is only valid for a Texture2D.", misc_id,
                   f"{prefix}_INVALIDMISCFLAGS")


def _family_has(fmt: Format, view: str) -> bool:
    """Can some view of this kind be made of a resource in ``fmt``?"""
    from .formats import family_members

    info = format_info(fmt)
    cands = family_members(fmt) if info.is_typeless else (fmt,)
    return any(view_format_supported(f, view) for f in cands if not format_info(f).is_typeless)


def _copy_in(dst: np.ndarray, src: Any, row_pitch: int, slice_pitch: int, info: FormatInfo,
             box: tuple[slice, ...] | None = None) -> None:
    """Copy application memory (rows ``row_pitch`` bytes apart) into a subresource region."""
    region = dst if box is None else dst[box]
    row_bytes = region.shape[-2] * region.shape[-1] if region.ndim >= 2 else region.size
    rows = int(np.prod(region.shape[:-2])) if region.ndim >= 2 else 1
    if region.ndim >= 3:
        per_slice = region.shape[-3]
        slices = int(np.prod(region.shape[:-3]))
    else:
        per_slice, slices = rows, 1
    data = _as_byte_array(src)
    pitch = row_pitch or row_bytes
    spitch = slice_pitch or pitch * per_slice
    if pitch < row_bytes:
        raise PipelineError(f"the row pitch ({pitch}) is smaller than a row ({row_bytes} bytes)")
    need = (slices - 1) * spitch + (per_slice - 1) * pitch + row_bytes
    if data.size < need:
        raise PipelineError(f"the data holds {data.size} bytes; {need} are needed for "
                            f"{slices * per_slice} row(s) of {row_bytes} bytes, pitch {pitch}")
    if pitch == row_bytes and spitch == pitch * per_slice:
        region[...] = data[: rows * row_bytes].reshape(region.shape)
        return
    s = np.arange(slices)[:, None, None] * spitch + np.arange(per_slice)[None, :, None] * pitch
    idx = s + np.arange(row_bytes)[None, None, :]
    region[...] = data[idx].reshape(region.shape)


def _decode_raw(fmt: Format, raw: np.ndarray) -> np.ndarray:
    info = format_info(fmt)
    if info.is_typeless:
        from .formats import family_members
        members = ", ".join(f.dxgi_name for f in family_members(fmt)[1:])
        raise PipelineError(f"{fmt.label} is typeless: say how to read it with format= "
                            f"(one of {members})")
    if info.is_block_compressed:
        raise PipelineError(f"{fmt.label} is block-compressed; hlslpy does not decode BC formats")
    if info.is_depth:
        return decode_depth(fmt, raw)
    try:
        return decode(fmt, raw)
    except ValueError as e:
        raise PipelineError(str(e)) from None


def _write_box(texture: Texture | Buffer, sub: int, box: Box | None, api: str) -> tuple[slice, ...] | None:
    """A D3D11_BOX as index slices of a subresource (texels; bytes for buffers)."""
    if box is None:
        return None
    if isinstance(box, tuple):
        box = Box(*box)
    if isinstance(texture, Buffer):
        if not (0 <= box.left <= box.right <= texture.byte_width):
            raise _err(api, f"pDstBox [{box.left}, {box.right}) is outside the {texture.byte_width}"
                       "-byte buffer.", 288, "UPDATESUBRESOURCE_INVALIDDESTINATIONBOX",
                       "RESOURCE_MANIPULATION ERROR")
        return (slice(box.left, box.right),)
    a = texture.subresources[sub]
    info = texture.info
    bs = info.block_size
    mip = sub % texture.mip_levels
    w, h, d = texture.mip_size(mip)
    ok = 0 <= box.left <= box.right <= w and 0 <= box.top <= box.bottom <= h \
        and 0 <= box.front <= box.back <= d
    if bs > 1:
        ok = ok and box.left % bs == 0 and box.top % bs == 0 \
            and (box.right % bs == 0 or box.right == w) and (box.bottom % bs == 0 or box.bottom == h)
    if not ok:
        raise _err(api, f"pDstBox {box} is outside subresource {sub} ({w}x{h}x{d}) or not aligned "
                   "to the format's blocks.", 288, "UPDATESUBRESOURCE_INVALIDDESTINATIONBOX",
                   "RESOURCE_MANIPULATION ERROR")
    xs = slice(box.left // bs, -(-box.right // bs))
    ys = slice(box.top // bs, -(-box.bottom // bs))
    if a.ndim == 2:
        return (xs,)
    if a.ndim == 3:
        return (ys, xs)
    return (slice(box.front, box.back), ys, xs)


def update_subresource(resource: Resource, subresource: int, box: Box | None, data: Any,
                       row_pitch: int = 0, depth_pitch: int = 0) -> None:
    """ID3D11DeviceContext::UpdateSubresource: copy CPU memory into (part of) a subresource of
    a DEFAULT resource."""
    api = "ID3D11DeviceContext::UpdateSubresource"
    if resource.usage is not Usage.DEFAULT:
        raise _err(api, f"Cannot invoke UpdateSubresource when the destination Resource was "
                   f"created with D3D11_USAGE_{resource.usage.name}; only D3D11_USAGE_DEFAULT "
                   "Resources can be updated this way (use Map for DYNAMIC ones).", 289,
                   "UPDATESUBRESOURCE_INVALIDDESTINATIONSTATE", "RESOURCE_MANIPULATION ERROR")
    if isinstance(resource, Buffer):
        if subresource != 0:
            raise _err(api, f"DstSubresource {subresource} is invalid; a Buffer has only "
                       "subresource 0.", 287, "UPDATESUBRESOURCE_INVALIDDESTINATIONSUBRESOURCE",
                       "RESOURCE_MANIPULATION ERROR")
        if box is not None and resource.bind_flags & BindFlag.CONSTANT_BUFFER:
            raise _err(api, "pDstBox must be NULL for a constant buffer: partial constant buffer "
                       "updates need Direct3D 11.1.", 288, "UPDATESUBRESOURCE_INVALIDDESTINATIONBOX",
                       "RESOURCE_MANIPULATION ERROR")
        sl = _write_box(resource, 0, box, api)
        region = resource.data if sl is None else resource.data[sl]
        src = _as_byte_array(data)
        if src.size < region.size:
            raise _err(api, f"pSrcData holds {src.size} bytes; the destination needs {region.size}.",
                       None)
        region[:] = src[: region.size]
        resource.touch()
        return
    if not isinstance(resource, Texture):
        raise PipelineError(f"{api}: {type(resource).__name__} is not a resource")
    try:
        dst = resource._check_subresource(subresource, api)
    except PipelineError:
        raise _err(api, f"DstSubresource {subresource} is invalid.", 287,
                   "UPDATESUBRESOURCE_INVALIDDESTINATIONSUBRESOURCE",
                   "RESOURCE_MANIPULATION ERROR") from None
    sl = _write_box(resource, int(subresource), box, api)
    try:
        _copy_in(dst, data, row_pitch, depth_pitch, resource.info, sl)
    except PipelineError as e:
        raise PipelineError(f"{api}: pSrcData: {e}") from None
    resource.touch()


# --------------------------------------------------------------------------------------------
# view descriptions


class _ViewDesc:
    """Shared by the four view descriptions: enum fields given by name or number become
    members (``_enums``: field -> its enum type), the format a Format."""

    _enums: dict[str, Any] = {}

    def __post_init__(self) -> None:
        object.__setattr__(self, "format", _format(self.format, "Format"))  # type: ignore[attr-defined]
        for name, enum in self._enums.items():
            object.__setattr__(self, name, enum.parse(getattr(self, name)))


@dataclass(frozen=True)
class ShaderResourceViewDesc(_ViewDesc):
    """D3D11_SHADER_RESOURCE_VIEW_DESC with the union flattened.

    ``view_dimension`` UNKNOWN means "what the resource is" (hlslpy convenience); ``mip_levels``
    -1 means all mips from ``most_detailed_mip`` (D3D11's ``(UINT)-1``); ``array_size`` -1 all
    slices from ``first_array_slice``; for cube arrays ``first_array_slice`` is First2DArrayFace
    and ``array_size`` NumCubes.  Buffers use ``first_element``/``num_elements`` (elements of
    the view's format, of the structure stride, or 4-byte words for raw views) and, with
    BUFFEREX, ``flags`` (D3D11_BUFFEREX_SRV_FLAG_RAW).
    """

    format: Format | str | int = Format.UNKNOWN
    view_dimension: SrvDimension | str | int = SrvDimension.UNKNOWN
    most_detailed_mip: int = 0
    mip_levels: int = -1
    first_array_slice: int = 0
    array_size: int = -1
    first_element: int = 0
    num_elements: int = 0
    flags: BufferExSrvFlag | str | int = BufferExSrvFlag.NONE

    _enums = {"view_dimension": SrvDimension, "flags": BufferExSrvFlag}


@dataclass(frozen=True)
class RenderTargetViewDesc(_ViewDesc):
    """D3D11_RENDER_TARGET_VIEW_DESC, union flattened (``array_size`` -1: all the rest;
    ``first_w_slice``/``w_size`` for 3D)."""

    format: Format | str | int = Format.UNKNOWN
    view_dimension: RtvDimension | str | int = RtvDimension.UNKNOWN
    mip_slice: int = 0
    first_array_slice: int = 0
    array_size: int = -1
    first_element: int = 0
    num_elements: int = 0

    _enums = {"view_dimension": RtvDimension}


@dataclass(frozen=True)
class DepthStencilViewDesc(_ViewDesc):
    """D3D11_DEPTH_STENCIL_VIEW_DESC, union flattened; ``flags`` are D3D11_DSV_FLAGs."""

    format: Format | str | int = Format.UNKNOWN
    view_dimension: DsvDimension | str | int = DsvDimension.UNKNOWN
    flags: DsvFlag | str | int = DsvFlag.NONE
    mip_slice: int = 0
    first_array_slice: int = 0
    array_size: int = -1

    _enums = {"view_dimension": DsvDimension, "flags": DsvFlag}


@dataclass(frozen=True)
class UnorderedAccessViewDesc(_ViewDesc):
    """D3D11_UNORDERED_ACCESS_VIEW_DESC, union flattened: ``first_element``/``num_elements``/
    ``flags`` (D3D11_BUFFER_UAV_FLAGs) for buffers, ``mip_slice``, ``first_array_slice``/
    ``array_size`` (-1: all the rest) for texture arrays, FirstWSlice/WSize for 3D textures."""

    format: Format | str | int = Format.UNKNOWN
    view_dimension: UavDimension | str | int = UavDimension.UNKNOWN
    mip_slice: int = 0
    first_array_slice: int = 0
    array_size: int = -1
    first_element: int = 0
    num_elements: int = 0
    flags: int = 0

    _enums = {"view_dimension": UavDimension}


# --------------------------------------------------------------------------------------------
# views

_SRV_FOR = {
    "1d": (SrvDimension.TEXTURE1D, SrvDimension.TEXTURE1DARRAY),
    "2d": (SrvDimension.TEXTURE2D, SrvDimension.TEXTURE2DARRAY, SrvDimension.TEXTURECUBE,
           SrvDimension.TEXTURECUBEARRAY),
    "3d": (SrvDimension.TEXTURE3D,),
    "buffer": (SrvDimension.BUFFER, SrvDimension.BUFFEREX),
}
_SRV_KIND = {SrvDimension.TEXTURE1D: "1d", SrvDimension.TEXTURE1DARRAY: "1d",
             SrvDimension.TEXTURE2D: "2d", SrvDimension.TEXTURE2DARRAY: "2d",
             SrvDimension.TEXTURE3D: "3d", SrvDimension.TEXTURECUBE: "cube",
             SrvDimension.TEXTURECUBEARRAY: "cube"}
_ARRAYED = {SrvDimension.TEXTURE1DARRAY, SrvDimension.TEXTURE2DARRAY, SrvDimension.TEXTURECUBEARRAY}


class View:
    """Base of the four view types: the resource, the effective format and the selection."""

    resource: Resource
    format: Format
    kind = "view"
    view_dimension: Any
    first_element = num_elements = element_stride = 0
    structured = raw_view = False

    def to_numpy(self) -> np.ndarray:
        """The view's first subresource decoded (see Texture.to_numpy)."""
        tex = self._texture()
        mip, sl = self._first_subresource()
        return tex.to_numpy(mip, sl, format=self.format if self.format is not tex.format else None)

    @property
    def raw(self) -> np.ndarray:
        tex = self._texture()
        mip, sl = self._first_subresource()
        return tex.raw_subresource(mip, sl)

    def buffer_bytes(self) -> np.ndarray:
        """The viewed bytes of a Buffer view (a writable view of the buffer's memory)."""
        assert isinstance(self.resource, Buffer)
        lo = self.first_element * self.element_stride
        return self.resource.data[lo:lo + self.num_elements * self.element_stride]

    def _texture(self) -> Texture:
        if not isinstance(self.resource, Texture):
            raise PipelineError(f"this {self.kind} views a Buffer; use resource.to_numpy()")
        return self.resource

    def _first_subresource(self) -> tuple[int, int]:
        raise NotImplementedError


def _range(api: str, first: int, n: int, total: int, what: str, msg: tuple[int, str]) -> tuple[int, int]:
    """Validate [first, first + n) within [0, total); n = (UINT)-1 means "the rest"."""
    first = _uint(first, f"{what} start")
    n = _uint(n, f"{what} count", allow_all=True)
    if n == _U32:
        n = total - first
    if first >= total or n == 0 or first + n > total:
        raise _err(api, f"The {what} range [{first}, {first + n}) is invalid; the resource has "
                   f"{total}.", msg[0], msg[1])
    return first, n


@dataclass(frozen=True)
class _ViewRules:
    """What ID3D11Device::Create<word>View checks, as data: the bind flag the resource needs,
    the view dimensions each resource dimension allows, and the debug layer's message ids
    (INVALIDRESOURCE, INVALIDDESC, INVALIDFORMAT, INVALIDDIMENSIONS).  The view classes run
    these checks in D3D11's order; every message is worded once, here."""

    word: str                                   # "ShaderResource" -> ShaderResourceView
    kind: str                                   # formats.check_view_format's view kind
    bind: BindFlag
    ids: tuple[int, int, int, int]
    allowed: dict[str, tuple[IntEnum, ...]]     # resource dimension -> view dimensions
    textures_only: bool = False
    raw_flag: str = ""                          # the flag that makes a raw Buffer view
    raw_how: str = ""                           # how a raw view is made, for hints
    desc_fields: str = "Format, FirstElement, NumElements"

    @property
    def api(self) -> str:
        return f"ID3D11Device::Create{self.word}View"

    def err(self, what: str, text: str) -> PipelineError:
        """``what``: resource, desc, format or dimensions (the D3D11 message's suffix)."""
        k = ("resource", "desc", "format", "dimensions").index(what)
        return _err(self.api, text, self.ids[k], f"CREATE{self.word.upper()}VIEW_INVALID{what.upper()}")

    def resource(self, resource: Any) -> None:
        """The resource's type and bind flag."""
        if self.textures_only and not isinstance(resource, Texture):
            raise self.err("resource", f"A {self.word}View of a {type(resource).__name__} is not "
                           "supported.")
        if not isinstance(resource, Resource):
            raise PipelineError(f"{self.api}: pResource must be a Buffer or a texture, not "
                                f"{type(resource).__name__}")
        if not resource.bind_flags & self.bind:
            article = "An" if self.word[0] in "AEIOU" else "A"
            raise self.err("resource", f"{article} {self.word}View cannot be created of a Resource "
                           f"that did not specify the D3D11_BIND_{self.bind.name} BindFlag.")

    def texture_format(self, tex: Texture, fmt: Format) -> Format:
        """The view's format: a typed member of the texture's family (UNKNOWN: the texture's)."""
        if fmt is Format.UNKNOWN and tex.info.is_typeless:
            raise self.err("format", f"The Format (0x0, UNKNOWN) is invalid for a view of the "
                           f"typeless Resource {tex.format.label}; a fully typed member of its "
                           "family is needed.")
        return self.supported(tex.format, fmt)

    def supported(self, resource_format: Format, fmt: Format) -> Format:
        try:
            return check_view_format(resource_format, fmt, self.kind)
        except ValueError as e:
            raise PipelineError(str(e)) from None

    def dimension(self, dim: Any, tex: Texture, default: Any) -> Any:
        """The view dimension (UNKNOWN: ``default``), allowed for the texture's dimension."""
        dim = default if dim.name == "UNKNOWN" else dim
        cube = "CUBE" in dim.name
        if dim not in self.allowed.get(tex.dimension, ()) or (cube and not getattr(tex, "is_cube", False)):
            note = " (not created with D3D11_RESOURCE_MISC_TEXTURECUBE)" if cube else ""
            raise self.err("desc", f"ViewDimension {dim.name} does not match the "
                           f"{type(tex).__name__}{note}.")
        return dim

    def mip_slice(self, value: int, tex: Texture) -> int:
        mip = _uint(value, "MipSlice")
        if mip >= tex.mip_levels:
            raise self.err("dimensions", f"MipSlice ({mip}) is invalid; the resource has "
                           f"{tex.mip_levels} mip level(s).")
        return mip

    def range(self, first: int, n: int, total: int, what: str = "array slice") -> tuple[int, int]:
        """[first, first + n) within ``total`` mips, slices or w slices (n -1: the rest)."""
        return _range(self.api, first, n, total, what,
                      (self.ids[3], f"CREATE{self.word.upper()}VIEW_INVALIDDIMENSIONS"))

    def buffer_layout(self, buf: Buffer, fmt: Format, raw: bool, null_desc: bool,
                      counter: bool = False) -> tuple[Format, int, bool]:
        """(format, element stride, structured) of a raw, structured or typed Buffer view;
        ``counter`` is a UAV's APPEND/COUNTER flag (structured views only)."""
        structured = bool(buf.misc_flags & ResourceMiscFlag.BUFFER_STRUCTURED)
        if null_desc and not structured:
            raise self.err("desc", f"A Buffer {self.word}View needs a description "
                           f"({self.desc_fields}) unless the Buffer is structured.")
        if raw:
            if fmt is not Format.R32_TYPELESS or not buf.misc_flags & ResourceMiscFlag.BUFFER_ALLOW_RAW_VIEWS:
                raise self.err("desc", f"A raw {self.word}View ({self.raw_flag}) needs Format "
                               "DXGI_FORMAT_R32_TYPELESS and a Buffer created with "
                               "D3D11_RESOURCE_MISC_BUFFER_ALLOW_RAW_VIEWS.")
            if counter:
                raise self.err("desc", "A raw view cannot have a hidden counter (APPEND/COUNTER "
                               "flags are for structured Buffers).")
            return Format.R32_TYPELESS, 4, False
        if structured:
            if fmt is not Format.UNKNOWN:
                raise self.err("format", "A view of a structured Buffer must use Format UNKNOWN.")
            return Format.UNKNOWN, buf.desc.structure_byte_stride, True
        if counter:
            raise self.err("desc", "D3D11_BUFFER_UAV_FLAG_APPEND/COUNTER need a structured Buffer "
                           "(D3D11_RESOURCE_MISC_BUFFER_STRUCTURED).")
        if fmt is Format.UNKNOWN:
            raise self.err("format", "A typed Buffer view needs a Format.")
        if format_info(fmt).is_typeless:
            raise self.err("format", f"A typed Buffer view needs a fully typed Format, got "
                           f"{fmt.label} (a raw view is {self.raw_how}).")
        return self.supported(fmt, fmt), format_info(fmt).bytes_per_element, False

    def elements(self, buf: Buffer, first: int, n: int, stride: int, null_desc: bool) -> tuple[int, int]:
        """FirstElement / NumElements (0 with a NULL desc: the rest of the Buffer)."""
        total = buf.byte_width // stride
        first = _uint(first, "FirstElement")
        n = _uint(n, "NumElements") or (total - first if null_desc else 0)
        if n <= 0 or first + n > total:
            raise self.err("dimensions", f"The element range [{first}, {first + n}) is invalid "
                           f"for a Buffer of {total} elements of {stride} bytes.")
        return first, n


_TEXTURE_TARGETS = {"1d": ("TEXTURE1D", "TEXTURE1DARRAY"), "2d": ("TEXTURE2D", "TEXTURE2DARRAY")}
_SRV_RULES = _ViewRules("ShaderResource", "SRV", BindFlag.SHADER_RESOURCE, (129, 126, 127, 128),
                        _SRV_FOR, raw_flag="D3D11_BUFFEREX_SRV_FLAG_RAW",
                        raw_how="BUFFEREX with D3D11_BUFFEREX_SRV_FLAG_RAW")
_RTV_RULES = _ViewRules("RenderTarget", "RTV", BindFlag.RENDER_TARGET, (138, 135, 136, 137),
                        {k: tuple(RtvDimension[n] for n in v) for k, v in _TEXTURE_TARGETS.items()},
                        textures_only=True)
_DSV_RULES = _ViewRules("DepthStencil", "DSV", BindFlag.DEPTH_STENCIL, (146, 143, 144, 145),
                        {k: tuple(DsvDimension[n] for n in v) for k, v in _TEXTURE_TARGETS.items()},
                        textures_only=True)
_UAV_RULES = _ViewRules("UnorderedAccess", "UAV", BindFlag.UNORDERED_ACCESS,
                        (2097341, 2097342, 2097343, 2097344),
                        {"1d": (UavDimension.TEXTURE1D, UavDimension.TEXTURE1DARRAY),
                         "2d": (UavDimension.TEXTURE2D, UavDimension.TEXTURE2DARRAY),
                         "3d": (UavDimension.TEXTURE3D,)},
                        raw_flag="D3D11_BUFFER_UAV_FLAG_RAW",
                        raw_how="R32_TYPELESS with D3D11_BUFFER_UAV_FLAG_RAW",
                        desc_fields="Format, FirstElement, NumElements, Flags")


class ShaderResourceView(View):
    """ID3D11ShaderResourceView.  ``texture_view()`` is the runtime object shaders sample."""

    kind = "ShaderResourceView"

    def __init__(self, resource: Resource, desc: ShaderResourceViewDesc | None = None):
        rules = _SRV_RULES
        rules.resource(resource)
        d = desc or ShaderResourceViewDesc()
        self.resource = resource
        self._cache: tuple[int, TextureView] | None = None
        if isinstance(resource, Buffer):
            self._init_buffer(resource, d, desc is None)
            return
        tex = resource
        assert isinstance(tex, Texture)
        self.format = rules.texture_format(tex, d.format)
        dim = self.view_dimension = rules.dimension(d.view_dimension, tex, _default_srv_dimension(tex))
        self.most_detailed_mip, self.mip_levels = rules.range(d.most_detailed_mip, d.mip_levels,
                                                              tex.mip_levels, "mip")
        if dim in (SrvDimension.TEXTURECUBE, SrvDimension.TEXTURECUBEARRAY):
            if dim is SrvDimension.TEXTURECUBE:
                cubes = 1 if d.array_size == -1 else d.array_size
            else:
                cubes = (tex.array_size - d.first_array_slice) // 6 if d.array_size == -1 else d.array_size
            first, n = rules.range(d.first_array_slice, cubes * 6, tex.array_size)
            if n % 6:
                raise rules.err("dimensions", "A TextureCube view needs 6 faces per cube.")
        elif dim in _ARRAYED:
            first, n = rules.range(d.first_array_slice, d.array_size, tex.array_size)
        else:
            first, n = rules.range(d.first_array_slice, 1 if d.array_size == -1 else d.array_size,
                                   tex.array_size)
            if n != 1:
                raise rules.err("dimensions", f"A {dim.name} view has one array slice, got {n}.")
        self.first_array_slice, self.array_size = first, n
        self.desc = replace(d, format=self.format, view_dimension=dim,
                            most_detailed_mip=self.most_detailed_mip, mip_levels=self.mip_levels,
                            first_array_slice=first, array_size=n)

    def _init_buffer(self, buf: Buffer, d: ShaderResourceViewDesc, null_desc: bool) -> None:
        """D3D11_BUFFER_SRV / D3D11_BUFFEREX_SRV: typed, structured or raw (5.3.4-5.3.5)."""
        rules = _SRV_RULES
        dim = SrvDimension.BUFFER if d.view_dimension is SrvDimension.UNKNOWN else d.view_dimension
        if dim not in _SRV_FOR["buffer"]:
            raise rules.err("desc", f"ViewDimension {dim.name} does not match the Buffer (use "
                            "D3D11_SRV_DIMENSION_BUFFER or D3D11_SRV_DIMENSION_BUFFEREX).")
        flags = BufferExSrvFlag.parse(d.flags)
        if flags and dim is not SrvDimension.BUFFEREX:
            raise rules.err("desc", "D3D11_BUFFEREX_SRV_FLAG_RAW needs ViewDimension "
                            "D3D11_SRV_DIMENSION_BUFFEREX.")
        self.raw_view = bool(flags & BufferExSrvFlag.RAW)
        self.format, stride, self.structured = rules.buffer_layout(buf, d.format, self.raw_view, null_desc)
        first, n = rules.elements(buf, d.first_element, d.num_elements, stride, null_desc)
        self.view_dimension = dim
        self.first_element, self.num_elements, self.element_stride = first, n, stride
        self.desc = replace(d, format=self.format, view_dimension=dim, num_elements=n, flags=flags)

    def shader_view(self, object_type: Any, name: str = "srv") -> Any:
        """The runtime object for a shader variable of ``object_type`` bound to this view: the
        sampled TextureView of a texture, or for a buffer its Buffer<T> / StructuredBuffer<S> /
        ByteAddressBuffer reader (raises ViewBindingError when the view does not fit)."""
        if "Buffer" not in object_type.kind.value:
            return self.texture_view()
        view, _ = _buffer_shader_view(self, object_type, name, writable=False)
        return view

    def _first_subresource(self) -> tuple[int, int]:
        return self.most_detailed_mip, self.first_array_slice

    def texture_view(self) -> TextureView:
        """The runtime TextureView over the decoded subresources (rebuilt after any write)."""
        if isinstance(self.resource, Buffer):
            raise PipelineError("a Buffer view has no texels to sample; shaders read it through "
                                "shader_view (Buffer<T>, StructuredBuffer<T>, ByteAddressBuffer)")
        if self._cache is not None and self._cache[0] == self.resource.version:
            return self._cache[1]
        tv = TextureView(self.texture_data(), name=self.resource.name or "texture")
        self._cache = (self.resource.version, tv)
        return tv

    def texture_data(self) -> sampling.TextureData:
        """The decoded contents of the view as the sampler sees them."""
        tex = self.resource
        assert isinstance(tex, Texture)
        info = format_info(self.format)
        if info.is_block_compressed:
            raise PipelineError(f"sampling block-compressed {self.format.label} textures is not "
                                "supported; decode the image to R8G8B8A8_UNORM (Texture.from_image)")
        levels = []
        for s in range(self.first_array_slice, self.first_array_slice + self.array_size):
            chain = []
            for m in range(self.most_detailed_mip, self.most_detailed_mip + self.mip_levels):
                raw = tex.subresources[tex.subresource_index(m, s)]
                chain.append(_decode_view(self.format, raw))
            levels.append(chain)
        kind, bits = _sample_kind(self.format, tex.format)
        comps = [c.component for c in info.channels if c.component is not None]
        channels = max(comps) + 1 if comps else 4
        return sampling.TextureData(_SRV_KIND[self.view_dimension], levels, kind=kind, bits=bits,
                                    channels=channels, array=self.view_dimension in _ARRAYED)

    def __repr__(self) -> str:
        return f"<ShaderResourceView {self.view_dimension.name} {self.format.dxgi_name} of {self.resource!r}>"


def _default_srv_dimension(tex: Texture) -> SrvDimension:
    if tex.dimension == "1d":
        return SrvDimension.TEXTURE1DARRAY if tex.array_size > 1 else SrvDimension.TEXTURE1D
    if tex.dimension == "3d":
        return SrvDimension.TEXTURE3D
    if getattr(tex, "is_cube", False):
        return SrvDimension.TEXTURECUBEARRAY if tex.array_size > 6 else SrvDimension.TEXTURECUBE
    return SrvDimension.TEXTURE2DARRAY if tex.array_size > 1 else SrvDimension.TEXTURE2D


def _decode_view(fmt: Format, raw: np.ndarray) -> np.ndarray:
    """Subresource bytes -> texel values for sampling (4 channels, D3D11 defaults)."""
    try:
        return decode(fmt, raw)
    except ValueError as e:
        raise PipelineError(f"cannot read {fmt.label} in a shader: {e}") from None


def _sample_kind(view_fmt: Format, res_fmt: Format) -> tuple[str, int | None]:
    info = format_info(view_fmt)
    if info.shader_type == "uint":
        return "uint", None
    if info.shader_type == "int":
        return "sint", None
    kinds = {c.kind for c in info.channels if c.component is not None}
    if kinds <= {Kind.UNORM, Kind.SRGB}:
        bits = None
        if format_info(res_fmt).typeless_family in (Format.R16_TYPELESS, Format.R24G8_TYPELESS) \
                or res_fmt in (Format.D16_UNORM,):
            bits = info.channels[0].bits        # depth read as color: SampleCmp quantizes like the test
        return "unorm", bits
    if kinds == {Kind.SNORM}:
        return "snorm", None
    return "float", None


class _TargetView(View):
    """Shared by RTV and DSV: one mip of one or more array slices of a texture."""

    mip_slice: int
    first_array_slice: int
    array_size: int

    def _first_subresource(self) -> tuple[int, int]:
        return self.mip_slice, self.first_array_slice

    @property
    def width(self) -> int:
        return self._texture().mip_size(self.mip_slice)[0]

    @property
    def height(self) -> int:
        return self._texture().mip_size(self.mip_slice)[1]

    def target(self, array_slice: int = 0) -> np.ndarray:
        """The writable bytes ``(H, W, bpe)`` of one slice of the view (the output merger's
        destination); call ``resource.touch()`` after writing."""
        tex = self._texture()
        return tex.subresources[tex.subresource_index(self.mip_slice, self.first_array_slice + array_slice)]

    def _init_target(self, rules: _ViewRules, resource: Resource, d: Any, dims: type[IntEnum]) -> None:
        rules.resource(resource)
        assert isinstance(resource, Texture)
        self.resource = resource
        self.format = rules.texture_format(resource, d.format)
        if resource.dimension == "3d":
            raise rules.err("desc", f"{rules.word}Views of Texture3D are not supported yet.")
        arrayed = resource.array_size > 1
        base = "TEXTURE1D" if resource.dimension == "1d" else "TEXTURE2D"
        # A NULL desc (dimension UNKNOWN) views mip 0 of the whole resource: every array slice
        # (a Texture2DArray view of an array or cube texture).
        whole = d.view_dimension.name == "UNKNOWN"
        self.view_dimension = rules.dimension(dims.parse(d.view_dimension), resource,
                                              dims[base + ("ARRAY" if arrayed else "")])
        self.mip_slice = rules.mip_slice(d.mip_slice, resource)
        n = d.array_size
        if not (whole or d.view_dimension.name.endswith("ARRAY") or n != -1):
            n = 1
        self.first_array_slice, self.array_size = rules.range(d.first_array_slice, n,
                                                              resource.array_size)


class RenderTargetView(_TargetView):
    """ID3D11RenderTargetView: one mip slice the output merger writes (§17)."""

    kind = "RenderTargetView"

    def __init__(self, resource: Resource, desc: RenderTargetViewDesc | None = None):
        d = desc or RenderTargetViewDesc()
        self._init_target(_RTV_RULES, resource, d, RtvDimension)
        self.desc = replace(d, format=self.format, view_dimension=self.view_dimension,
                            mip_slice=self.mip_slice, first_array_slice=self.first_array_slice,
                            array_size=self.array_size)

    def __repr__(self) -> str:
        return f"<RenderTargetView {self.width}x{self.height} {self.format.dxgi_name}>"


class DepthStencilView(_TargetView):
    """ID3D11DepthStencilView: the depth/stencil buffer of the output merger (§17.8)."""

    kind = "DepthStencilView"

    def __init__(self, resource: Resource, desc: DepthStencilViewDesc | None = None):
        d = desc or DepthStencilViewDesc()
        self._init_target(_DSV_RULES, resource, d, DsvDimension)
        self.flags = DsvFlag.parse(d.flags)
        if self.flags & DsvFlag.READ_ONLY_STENCIL and not format_info(self.format).has_stencil:
            raise _err("ID3D11Device::CreateDepthStencilView",
                       f"D3D11_DSV_READ_ONLY_STENCIL is invalid for {self.format.label}, which has "
                       "no stencil.", 2097153, "CREATEDEPTHSTENCILVIEW_INVALIDFLAGS")
        self.desc = replace(d, format=self.format, view_dimension=self.view_dimension,
                            mip_slice=self.mip_slice, first_array_slice=self.first_array_slice,
                            array_size=self.array_size)

    @property
    def has_stencil(self) -> bool:
        return format_info(self.format).has_stencil

    def to_numpy(self) -> np.ndarray:
        """The depth plane as floats (H, W)."""
        return decode_depth(self.format, self.raw)

    def stencil(self) -> np.ndarray:
        """The stencil plane (H, W) uint32 (formats with stencil)."""
        from .formats import decode_stencil
        return decode_stencil(self.format, self.raw)

    def __repr__(self) -> str:
        return f"<DepthStencilView {self.width}x{self.height} {self.format.dxgi_name}>"


def dsv_hazard(dsv: DepthStencilView, srv: ShaderResourceView) -> bool:
    """Would binding ``srv`` while ``dsv`` is the output merger's depth buffer read what the
    DSV may write?  Only the subresources both views cover count, and only the planes the DSV
    writes: a D3D11_DSV_READ_ONLY_DEPTH view leaves the depth plane (R24_UNORM_X8_TYPELESS,
    R32_FLOAT_X8X24_TYPELESS, R16_UNORM, R32_FLOAT) free to read, READ_ONLY_STENCIL the stencil
    plane (X24_TYPELESS_G8_UINT, X32_TYPELESS_G8X24_UINT) (17.13 read-only depth/stencil)."""
    if dsv.resource is not srv.resource:
        return False
    if not srv.most_detailed_mip <= dsv.mip_slice < srv.most_detailed_mip + srv.mip_levels:
        return False
    lo, hi = dsv.first_array_slice, dsv.first_array_slice + dsv.array_size
    if hi <= srv.first_array_slice or srv.first_array_slice + srv.array_size <= lo:
        return False
    if srv.format.name.startswith("X"):            # the stencil plane
        return dsv.has_stencil and not dsv.flags & DsvFlag.READ_ONLY_STENCIL
    return not dsv.flags & DsvFlag.READ_ONLY_DEPTH


class UnorderedAccessView(View):
    """ID3D11UnorderedAccessView (5.3.9): a buffer (typed, raw, or structured with an optional
    hidden counter) or one mip of a texture's slices, for random reads, writes and atomics from
    pixel and compute shaders.

    ``counter`` is the hidden counter of an APPEND/COUNTER view (IncrementCounter, Append);
    the binding calls' initial counts set it.  ``shader_view`` gives the runtime object a
    shader's ``RW*`` variable holds, aliasing the resource's bytes where the element type allows.
    """

    kind = "UnorderedAccessView"

    def __init__(self, resource: Resource, desc: UnorderedAccessViewDesc | None = None):
        _UAV_RULES.resource(resource)
        d = desc or UnorderedAccessViewDesc()
        self.resource = resource
        self.flags = BufferUavFlag.parse(d.flags)
        self.counter = 0
        self.mip_slice = 0
        self.first_array_slice, self.array_size = 0, 1
        if isinstance(resource, Buffer):
            self._init_buffer(resource, d, desc is None)
        else:
            assert isinstance(resource, Texture)
            self._init_texture(resource, d)

    def _init_buffer(self, buf: Buffer, d: UnorderedAccessViewDesc, null_desc: bool) -> None:
        rules = _UAV_RULES
        if d.view_dimension not in (UavDimension.UNKNOWN, UavDimension.BUFFER):
            raise rules.err("desc", f"ViewDimension {d.view_dimension.name} is invalid for a Buffer "
                            "(D3D11_UAV_DIMENSION_BUFFER).")
        fl = self.flags
        if null_desc and not buf.misc_flags & ResourceMiscFlag.BUFFER_STRUCTURED:
            rules.buffer_layout(buf, d.format, False, null_desc)      # the NULL-desc message
        if fl & BufferUavFlag.APPEND and fl & BufferUavFlag.COUNTER:
            raise rules.err("desc", "D3D11_BUFFER_UAV_FLAG_APPEND and D3D11_BUFFER_UAV_FLAG_COUNTER "
                            "cannot be combined.")
        self.raw_view = bool(fl & BufferUavFlag.RAW)
        self.format, stride, self.structured = rules.buffer_layout(
            buf, d.format, self.raw_view, null_desc, bool(fl & (BufferUavFlag.APPEND | BufferUavFlag.COUNTER)))
        first, n = rules.elements(buf, d.first_element, d.num_elements, stride, null_desc)
        self.view_dimension = UavDimension.BUFFER
        self.first_element, self.num_elements, self.element_stride = first, n, stride
        self.desc = replace(d, format=self.format, view_dimension=UavDimension.BUFFER, num_elements=n)

    def _init_texture(self, tex: Texture, d: UnorderedAccessViewDesc) -> None:
        rules = _UAV_RULES
        if d.format is Format.UNKNOWN and tex.info.is_typeless:
            rules.texture_format(tex, d.format)                       # the typeless message
        if self.flags:
            raise rules.err("desc", "D3D11_BUFFER_UAV_FLAGs are for Buffer views.")
        self.format = rules.texture_format(tex, d.format)
        arrayed = tex.array_size > 1
        default = {"1d": UavDimension.TEXTURE1DARRAY if arrayed else UavDimension.TEXTURE1D,
                   "2d": UavDimension.TEXTURE2DARRAY if arrayed else UavDimension.TEXTURE2D,
                   "3d": UavDimension.TEXTURE3D}[tex.dimension]   # NULL desc: mip 0, everything
        dim = self.view_dimension = rules.dimension(d.view_dimension, tex, default)
        self.mip_slice = rules.mip_slice(d.mip_slice, tex)
        if dim is UavDimension.TEXTURE3D:        # FirstWSlice / WSize
            self.first_array_slice, self.array_size = rules.range(
                d.first_array_slice, d.array_size, tex.mip_size(self.mip_slice)[2], "w slice")
        elif dim.name.endswith("ARRAY"):
            self.first_array_slice, self.array_size = rules.range(d.first_array_slice, d.array_size,
                                                                  tex.array_size)
        else:
            self.first_array_slice, self.array_size = 0, 1
        self.desc = replace(d, format=self.format, view_dimension=dim, mip_slice=self.mip_slice,
                            first_array_slice=self.first_array_slice, array_size=self.array_size)

    @property
    def has_counter(self) -> bool:
        return bool(self.flags & (BufferUavFlag.APPEND | BufferUavFlag.COUNTER))

    def _first_subresource(self) -> tuple[int, int]:
        if self.view_dimension is UavDimension.TEXTURE3D:
            return self.mip_slice, 0
        return self.mip_slice, self.first_array_slice

    def texture_slices(self) -> list[np.ndarray]:
        """The viewed subresources' bytes ``(H, W, bpe)`` / ``(W, bpe)`` / ``(D, H, W, bpe)``."""
        tex = self._texture()
        if self.view_dimension is UavDimension.TEXTURE3D:
            sub = tex.subresources[tex.subresource_index(self.mip_slice, 0)]
            return [sub[self.first_array_slice:self.first_array_slice + self.array_size]]
        return [tex.subresources[tex.subresource_index(self.mip_slice, s)]
                for s in range(self.first_array_slice, self.first_array_slice + self.array_size)]

    def shader_view(self, object_type: Any, name: str = "uav") -> tuple[Any, Any]:
        """The runtime object for a shader variable of ``object_type`` (an ``RW*`` /
        ``Append``/``ConsumeStructuredBuffer`` type from the shader's reflection) bound to this
        view, and a ``finish()`` to call after the shader ran: it writes back what the shader
        changed where the bytes could not be aliased, keeps the hidden counter and marks the
        resource changed."""
        return _uav_shader_view(self, object_type, name)

    def __repr__(self) -> str:
        return f"<UnorderedAccessView {self.view_dimension.name} {self.format.dxgi_name} of {self.resource!r}>"


# Runtime objects for RW* shader variables

_UAV_DIMENSION_OF = {
    "RWTexture1D": (UavDimension.TEXTURE1D, 1), "RWTexture1DArray": (UavDimension.TEXTURE1DARRAY, 2),
    "RWTexture2D": (UavDimension.TEXTURE2D, 2), "RWTexture2DArray": (UavDimension.TEXTURE2DARRAY, 3),
    "RWTexture3D": (UavDimension.TEXTURE3D, 3), "RWBuffer": (UavDimension.BUFFER, 1),
}
_STRUCTURED_KINDS = ("StructuredBuffer", "RWStructuredBuffer", "AppendStructuredBuffer",
                     "ConsumeStructuredBuffer")
_RAW_KINDS = ("ByteAddressBuffer", "RWByteAddressBuffer")
_SHADER_DTYPES = {"f": np.float32, "d": np.float64, "i": np.int32, "u": np.uint32, "b": np.uint32}
_CHANNEL_KIND = {"f": Kind.FLOAT, "u": Kind.UINT, "i": Kind.SINT}


class ViewBindingError(PipelineError):
    """A view that does not fit the shader variable it is bound to (the draw-time check)."""


def _elem_info(t: Any) -> tuple[str, tuple[int, ...]]:
    """(runtime dtype letter, value shape) of a numeric element type."""
    from ..codegen.emit import dt_of
    from ..lang import types as T

    if isinstance(t, T.ScalarType):
        return dt_of(t), ()
    if isinstance(t, T.VectorType):
        return dt_of(t), (t.size,)
    if isinstance(t, T.MatrixType):
        return dt_of(t), (t.rows, t.cols)
    if isinstance(t, T.ArrayType) and t.size:
        dt, sh = _elem_info(t.element)
        return dt, (t.size,) + sh
    raise ViewBindingError(f"{t} cannot be the element of an unordered access view here")


def _view_mismatch(view: View, kind: str, want: str, name: str) -> ViewBindingError:
    """The draw-time error for a buffer view that is not what the shader declares."""
    got = ("a structured BUFFER" if view.structured else "a raw BUFFER" if view.raw_view
           else view.view_dimension.name)
    if isinstance(view, UnorderedAccessView):
        return ViewBindingError(
            f"The Unordered Access View dimension declared in the shader code ({kind}, "
            f"{want}) does not match the view bound for {name} ({got}). "
            "[ EXECUTION ERROR: DEVICE_UNORDEREDACCESSVIEW_DIMENSION_MISMATCH ]")
    return ViewBindingError(
        f"The Shader Resource View declared in the shader code for {name} ({kind}, {want}) does "
        f"not match the view bound ({got}). [ EXECUTION ERROR: "
        "DEVICE_SHADERRESOURCEVIEW_BUFFER_TYPE_MISMATCH ]")


def _buffer_shader_view(view: View, t: Any, name: str, *, writable: bool) -> tuple[Any, Any]:
    """Runtime objects for buffer views: ``[RW]StructuredBuffer`` / ``Append`` / ``Consume``
    (structured views, stride = the element's structured layout, nested structs included),
    ``[RW]ByteAddressBuffer`` (raw views) and ``Buffer<T>`` (typed SRVs, decoded like texels:
    4 components, missing ones 0, 0, 0, 1).  The structured and raw objects alias the bytes."""
    from ..lang.layout import LayoutError
    from ..runtime.buffers import ByteAddressBufferView
    from ..runtime.structured import element_dtype, records
    from ..runtime.uav import RWStructuredBufferView, RWTextureView

    kind = t.kind.value
    res = view.resource
    finish = res.touch if writable else (lambda: None)
    if not isinstance(res, Buffer) or view.view_dimension.name not in ("BUFFER", "BUFFEREX"):
        raise _view_mismatch(view, kind, "BUFFER", name)
    if kind in _RAW_KINDS:
        if not view.raw_view:
            raise _view_mismatch(view, kind, "a raw BUFFER", name)
        return ByteAddressBufferView(view.buffer_bytes(), writable=writable, name=name), finish
    if kind in _STRUCTURED_KINDS:
        if not view.structured:
            raise _view_mismatch(view, kind, "a structured BUFFER", name)
        elem = t.element
        try:
            dtype = element_dtype(elem)
        except LayoutError as e:
            raise ViewBindingError(f"{name}: {e.message}") from None
        if dtype.itemsize != view.element_stride:
            which = "UNORDEREDACCESSVIEW" if writable else "SHADERRESOURCEVIEW"
            raise ViewBindingError(
                f"The shader expects a structure stride of {dtype.itemsize} bytes for {name} "
                f"(sizeof({elem})), but the view's Buffer has StructureByteStride "
                f"{view.element_stride}. [ EXECUTION ERROR: "
                f"DEVICE_{which}_STRUCTURE_STRIDE_MISMATCH ]")
        flags = getattr(view, "flags", 0)
        if kind in ("AppendStructuredBuffer", "ConsumeStructuredBuffer") and not flags & BufferUavFlag.APPEND:
            raise ViewBindingError(f"{name} is an {kind}: its view must be created with "
                                  "D3D11_BUFFER_UAV_FLAG_APPEND.")
        data = records(view.buffer_bytes(), dtype)
        counter = getattr(view, "counter", 0)
        sview = RWStructuredBufferView(data, counter=counter, name=name, element=elem,
                                       writable=writable)
        if not writable:
            return sview, finish

        def finish_structured() -> None:
            view.counter = sview.counter  # type: ignore[attr-defined]
            res.touch()

        return sview, finish_structured
    # Buffer<T>: a typed SRV, read like a 1D texture's texels
    if view.structured or view.raw_view:
        raise _view_mismatch(view, kind, "a typed BUFFER", name)
    dt, shape = _elem_info(t.element if t.element is not None
                           else _float4())
    info = _check_return_type(view, kind, t.element, dt, name)
    texels = decode(view.format, view.buffer_bytes().reshape(view.num_elements, info.bytes_per_element))
    return RWTextureView(texels.astype(_SHADER_DTYPES[dt]), dims=1, name=name), finish


def _check_return_type(view: View, kind: str, elem: Any, dt: str, name: str) -> FormatInfo:
    """The view's format must return the component type the shader declares."""
    info = format_info(view.format)
    wanted = {"f": "float", "u": "uint", "i": "int"}.get(dt)
    if info.shader_type != wanted:
        which = "UNORDEREDACCESSVIEW" if isinstance(view, UnorderedAccessView) else "SHADERRESOURCEVIEW"
        raise ViewBindingError(
            f"{name} is declared {kind}<{elem}> ({wanted} components), but the view's format "
            f"{view.format.label} returns {info.shader_type} values. [ EXECUTION ERROR: "
            f"DEVICE_{which}_RETURN_TYPE_MISMATCH ]")
    return info


def _float4() -> Any:
    from ..lang import types as T
    return T.VectorType(T.ScalarKind.FLOAT, 4)


def _uav_shader_view(uav: UnorderedAccessView, t: Any, name: str) -> tuple[Any, Any]:
    from ..lang import types as T
    from ..runtime.uav import RWTextureView

    kind = t.kind.value
    if kind in _STRUCTURED_KINDS or kind in _RAW_KINDS:
        return _buffer_shader_view(uav, t, name, writable=True)
    if kind not in _UAV_DIMENSION_OF:
        raise ViewBindingError(f"{name} is a {kind}; shader access to it is not supported yet")
    want = _UAV_DIMENSION_OF[kind][0]
    if uav.view_dimension is not want or uav.structured or uav.raw_view:
        raise _view_mismatch(uav, kind, want.name, name)
    res = uav.resource
    elem = t.element if t.element is not None else T.VectorType(T.ScalarKind.FLOAT, 4)
    dt, shape = _elem_info(elem)
    if len(shape) > 1:
        raise ViewBindingError(f"{name}: a typed UAV element must be a scalar or a vector, not {elem}")
    k = shape[0] if shape else 1
    info = _check_return_type(uav, kind, elem, dt, name)
    dtype = np.dtype(_SHADER_DTYPES[dt])
    chans = [c for c in info.channels if c.component is not None]
    alias = (len(chans) == k and info.bytes_per_element == 4 * k
             and all(c.bits == 32 and c.kind is _CHANNEL_KIND.get(dt) for c in chans))
    dims = _UAV_DIMENSION_OF[kind][1]
    if isinstance(res, Buffer):
        subs = [uav.buffer_bytes().reshape(uav.num_elements, info.bytes_per_element)]
    else:
        subs = uav.texture_slices()
    stacked = dims > len(subs[0].shape) - 1      # array views: slices side by side
    if alias and not stacked:
        a = subs[0].view(dtype)
        view = RWTextureView(a.reshape(a.shape[:-1]) if k == 1 else a, dims=dims, name=name)
        return view, res.touch
    raw = np.stack(subs) if stacked else subs[0]
    if alias:
        vals = raw.view(dtype).copy()
        vals = vals.reshape(vals.shape[:-1]) if k == 1 else vals
        before = None
    else:
        before = decode(uav.format, raw)
        vals = before[..., :k].astype(dtype)
        vals = vals[..., 0].copy() if k == 1 else np.ascontiguousarray(vals)
    view = RWTextureView(vals, dims=dims, name=name)

    def finish_typed() -> None:
        if before is None:
            new = (vals[..., None] if k == 1 else vals).view(np.uint8)
        else:
            full = before.copy()
            full[..., :k] = (vals[..., None] if k == 1 else vals).astype(full.dtype)
            changed = (full.view(np.uint32) != before.view(np.uint32)).any(axis=-1)
            new = raw.copy()
            if changed.any():
                new[changed] = encode(uav.format, full[changed])
        if stacked:
            for s, sub in enumerate(subs):
                sub[...] = new[s]
        else:
            subs[0][...] = new
        res.touch()

    return view, finish_typed


# --------------------------------------------------------------------------------------------
# GenerateMips and PNG output


def generate_mips(view: ShaderResourceView) -> None:
    """ID3D11DeviceContext::GenerateMips: rebuild every mip of the view below its most detailed
    one from that mip, with a box filter (``sampling.generate_mips``), for each viewed slice.

    Filtering happens on the values the view reads (linear for an sRGB view) and the results
    are encoded back in the view's format."""
    api = "ID3D11DeviceContext::GenerateMips"
    if not isinstance(view, ShaderResourceView) or not isinstance(view.resource, Texture):
        raise PipelineError(f"{api}: pShaderResourceView must be a texture's ShaderResourceView")
    tex = view.resource
    if not tex.misc_flags & ResourceMiscFlag.GENERATE_MIPS:
        raise PipelineError(f"{api}: The Resource was not created with "
                            "D3D11_RESOURCE_MISC_GENERATE_MIPS (which needs D3D11_BIND_RENDER_TARGET "
                            "and D3D11_BIND_SHADER_RESOURCE).")
    info = format_info(view.format)
    if info.shader_type != "float" or info.is_depth or not info.codec:
        raise PipelineError(f"{api}: {view.format.label} does not support mip generation "
                            "(only renderable, filterable formats do)")
    if view.mip_levels < 2:
        return
    dim = {"1d": "1d", "2d": "2d", "3d": "3d"}[tex.dimension]
    for s in range(view.first_array_slice, view.first_array_slice + view.array_size):
        top = tex.subresources[tex.subresource_index(view.most_detailed_mip, s)]
        vals = decode(view.format, top)[..., : max(1, info.component_count)]
        chain = sampling.generate_mips(vals, dimension=dim, count=view.mip_levels)
        for k in range(1, view.mip_levels):
            dst = tex.subresources[tex.subresource_index(view.most_detailed_mip + k, s)]
            dst[...] = encode(view.format, _pad4(chain[k]))
    tex.touch()


def _pad4(a: np.ndarray) -> np.ndarray:
    if a.shape[-1] == 4:
        return a
    out = np.zeros(a.shape[:-1] + (4,), np.float32)
    out[..., 3] = 1
    out[..., : a.shape[-1]] = a
    return out


def save_png(source: Texture | View | np.ndarray, path: str | os.PathLike, *, alpha: bool = False) -> None:
    """Write a texture or view (its first subresource) as an 8-bit PNG, the way a swap chain
    would show it: UNORM and sRGB codes as stored, float formats clamped to [0, 1] like an
    UNORM back buffer, depth as grey.  ``alpha`` keeps the alpha channel (off: Present ignores
    it)."""
    from PIL import Image

    if isinstance(source, np.ndarray):
        vals = source.astype(np.float32)
        fmt = Format.R8G8B8A8_UNORM
    elif isinstance(source, View):
        fmt = source.format
        vals = source.to_numpy()
    elif isinstance(source, Texture):
        fmt = source.format
        vals = source.to_numpy()
    else:
        raise PipelineError(f"save_png: cannot save a {type(source).__name__}")
    vals = np.asarray(vals)
    if vals.ndim == 2:
        vals = np.repeat(vals[..., None], 3, axis=2)
        vals = np.concatenate([vals, np.ones(vals.shape[:2] + (1,), vals.dtype)], axis=2)
    if vals.ndim != 3:
        raise PipelineError(f"save_png: expected a 2D image, got shape {vals.shape}")
    if vals.shape[2] < 4:
        vals = _pad4(vals.astype(np.float32))
    info = format_info(fmt)
    if info.shader_type in ("uint", "int"):
        rgba = np.clip(vals, 0, 255).astype(np.uint8)
    else:
        enc = Format.R8G8B8A8_UNORM_SRGB if info.is_srgb else Format.R8G8B8A8_UNORM
        rgba = encode(enc, vals.astype(np.float32))
    img = rgba if alpha else rgba[..., :3]
    Image.fromarray(np.ascontiguousarray(img), "RGBA" if alpha else "RGB").save(os.fspath(path))
