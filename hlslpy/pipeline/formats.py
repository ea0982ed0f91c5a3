"""DXGI formats: what each one stores, and the exact D3D11 rules for turning values into bytes
and back.

Every conversion follows section 3.2 "Data Conversion" of the D3D11.3 functional spec, using the
spec's *ideal* rule (no use of the allowed 0.6 ULP tolerance), so results are deterministic:

* FLOAT -> UNORM (3.2.3.6): NaN -> 0, clamp to [0, 1], ``c * (2^n - 1)``, then ``+ 0.5`` and drop
  the fraction, i.e. round half *up* (0.5 -> 128 in 8 bits).  Computed in float64, which is exact
  for a float32 input and n <= 24, so this is the infinitely precise ideal.
* UNORM -> FLOAT (3.2.3.5): ``code / (2^n - 1)`` as one correctly rounded float32 division.
* FLOAT -> SNORM (3.2.3.4): NaN -> 0, clamp to [-1, 1], ``c * (2^(n-1) - 1)``, then ``+ 0.5``
  (``- 0.5`` when negative) and drop the fraction (round half away from zero).
* SNORM -> FLOAT (3.2.3.3): the most negative code and the one after it both give -1.0; every
  other code is ``c / (2^(n-1) - 1)`` correctly rounded (3.2.3.2 asks for full IEEE precision).
* FLOAT -> SRGB (3.2.3.8): NaN -> 0, clamp, ``12.92 c`` up to 0.0031308 else
  ``1.055 c^(1/2.4) - 0.055``, then as UNORM.  SRGB -> FLOAT (3.2.3.7): ``c / 12.92`` up to
  0.04045 else ``((c + 0.055) / 1.055)^2.4``, here a 256-entry table computed in float64 and
  rounded once to float32 (0 and 1 come out exact, as the spec requires).
* FLOAT32 -> FLOAT16/11/10 (3.2.2): the spec mandates **round-to-zero** for conversions to a
  smaller float format, so a finite value too large becomes the largest finite value (65504 for
  float16), never infinity; INF stays INF, NaN stays NaN, denormals are kept (3.1.5, 3.1.6), and
  float11/float10 have no sign so negative values become 0 (3.1.6).  ``rounding="nearest_even"``
  is available for IEEE round-to-nearest-even (what numpy's ``astype(float16)`` does).
* Integer formats (3.2.3.9-13): values are clamped to the target's range ("SINT or UINT -> SINT
  or UINT with fewer or equal bits ... is simply clamped"), e.g. 300 -> 255 in R8_UINT, -1 -> 0.

Shader reads (``decode``) fill the components a format lacks with (0, 0, 0, 1), as D3D11 does
for texture loads and samples.  Element bytes are little-endian with the first-named component in
the least significant bits, which is also C-array order for byte-aligned components (so
B8G8R8A8 stores blue in byte 0 and the shader still sees (r, g, b, a)).

View compatibility (``check_view_format``) follows D3D11's casting rule: a typeless resource may
be viewed with any fully typed format of its family; a typed resource only with its own format
(so sRGB and non-sRGB are not interchangeable unless the resource is typeless).  Errors are
worded like the D3D11 debug layer.
"""

from __future__ import annotations

import difflib
import re
from dataclasses import dataclass
from enum import IntEnum, StrEnum
from functools import cache
from typing import Any, Literal

import numpy as np

__all__ = [
    "Format", "Kind", "Channel", "FormatInfo", "format_info", "typeless_family",
    "family_members", "encode", "decode", "encode_depth_stencil", "decode_depth",
    "decode_stencil", "quantize_depth", "check_view_format", "view_format_supported",
    "float32_to_float16_bits", "float16_bits_to_float32", "float32_to_float11_bits",
    "float11_bits_to_float32", "float32_to_float10_bits", "float10_bits_to_float32",
    "SRGB_TO_FLOAT_TABLE", "Rounding",
]

Rounding = Literal["zero", "nearest_even"]


class Format(IntEnum):
    """DXGI_FORMAT, with the numeric values of dxgiformat.h (shown in debug-layer messages)."""

    UNKNOWN = 0
    R32G32B32A32_TYPELESS = 1
    R32G32B32A32_FLOAT = 2
    R32G32B32A32_UINT = 3
    R32G32B32A32_SINT = 4
    R32G32B32_TYPELESS = 5
    R32G32B32_FLOAT = 6
    R32G32B32_UINT = 7
    R32G32B32_SINT = 8
    R16G16B16A16_TYPELESS = 9
    R16G16B16A16_FLOAT = 10
    R16G16B16A16_UNORM = 11
    R16G16B16A16_UINT = 12
    R16G16B16A16_SNORM = 13
    R16G16B16A16_SINT = 14
    R32G32_TYPELESS = 15
    R32G32_FLOAT = 16
    R32G32_UINT = 17
    R32G32_SINT = 18
    R32G8X24_TYPELESS = 19
    D32_FLOAT_S8X24_UINT = 20
    R32_FLOAT_X8X24_TYPELESS = 21
    X32_TYPELESS_G8X24_UINT = 22
    R10G10B10A2_TYPELESS = 23
    R10G10B10A2_UNORM = 24
    R10G10B10A2_UINT = 25
    R11G11B10_FLOAT = 26
    R8G8B8A8_TYPELESS = 27
    R8G8B8A8_UNORM = 28
    R8G8B8A8_UNORM_SRGB = 29
    R8G8B8A8_UINT = 30
    R8G8B8A8_SNORM = 31
    R8G8B8A8_SINT = 32
    R16G16_TYPELESS = 33
    R16G16_FLOAT = 34
    R16G16_UNORM = 35
    R16G16_UINT = 36
    R16G16_SNORM = 37
    R16G16_SINT = 38
    R32_TYPELESS = 39
    D32_FLOAT = 40
    R32_FLOAT = 41
    R32_UINT = 42
    R32_SINT = 43
    R24G8_TYPELESS = 44
    D24_UNORM_S8_UINT = 45
    R24_UNORM_X8_TYPELESS = 46
    X24_TYPELESS_G8_UINT = 47
    R8G8_TYPELESS = 48
    R8G8_UNORM = 49
    R8G8_UINT = 50
    R8G8_SNORM = 51
    R8G8_SINT = 52
    R16_TYPELESS = 53
    R16_FLOAT = 54
    D16_UNORM = 55
    R16_UNORM = 56
    R16_UINT = 57
    R16_SNORM = 58
    R16_SINT = 59
    R8_TYPELESS = 60
    R8_UNORM = 61
    R8_UINT = 62
    R8_SNORM = 63
    R8_SINT = 64
    A8_UNORM = 65
    R1_UNORM = 66
    R9G9B9E5_SHAREDEXP = 67
    R8G8_B8G8_UNORM = 68
    G8R8_G8B8_UNORM = 69
    BC1_TYPELESS = 70
    BC1_UNORM = 71
    BC1_UNORM_SRGB = 72
    BC2_TYPELESS = 73
    BC2_UNORM = 74
    BC2_UNORM_SRGB = 75
    BC3_TYPELESS = 76
    BC3_UNORM = 77
    BC3_UNORM_SRGB = 78
    BC4_TYPELESS = 79
    BC4_UNORM = 80
    BC4_SNORM = 81
    BC5_TYPELESS = 82
    BC5_UNORM = 83
    BC5_SNORM = 84
    B5G6R5_UNORM = 85
    B5G5R5A1_UNORM = 86
    B8G8R8A8_UNORM = 87
    B8G8R8X8_UNORM = 88
    R10G10B10_XR_BIAS_A2_UNORM = 89
    B8G8R8A8_TYPELESS = 90
    B8G8R8A8_UNORM_SRGB = 91
    B8G8R8X8_TYPELESS = 92
    B8G8R8X8_UNORM_SRGB = 93
    BC6H_TYPELESS = 94
    BC6H_UF16 = 95
    BC6H_SF16 = 96
    BC7_TYPELESS = 97
    BC7_UNORM = 98
    BC7_UNORM_SRGB = 99
    AYUV = 100
    Y410 = 101
    Y416 = 102
    NV12 = 103
    P010 = 104
    P016 = 105
    OPAQUE_420 = 106      # DXGI_FORMAT_420_OPAQUE (a Python name cannot start with a digit)
    YUY2 = 107
    Y210 = 108
    Y216 = 109
    NV11 = 110
    AI44 = 111
    IA44 = 112
    P8 = 113
    A8P8 = 114
    B4G4R4A4_UNORM = 115
    P208 = 130
    V208 = 131
    V408 = 132

    @property
    def dxgi_name(self) -> str:
        """The short DXGI spelling, e.g. ``R8G8B8A8_UNORM`` (``420_OPAQUE`` for OPAQUE_420)."""
        return "420_OPAQUE" if self is Format.OPAQUE_420 else self.name

    @property
    def label(self) -> str:
        """``(0x1c, R8G8B8A8_UNORM)``: how the debug layer names a format."""
        return f"(0x{int(self):x}, {self.dxgi_name})"

    def __str__(self) -> str:
        return self.dxgi_name

    @classmethod
    def parse(cls, value: Format | str | int) -> Format:
        """A Format from itself, its name (with or without ``DXGI_FORMAT_``, any case) or its
        numeric value; unknown names raise ValueError suggesting the closest ones."""
        if isinstance(value, Format):
            return value
        if isinstance(value, bool):
            raise TypeError("format must be a Format, a DXGI format name or a DXGI_FORMAT value, not bool")
        if isinstance(value, int | np.integer):
            try:
                return cls(int(value))
            except ValueError:
                raise ValueError(f"format {int(value)} (0x{int(value):x}) is not a DXGI_FORMAT value") from None
        if not isinstance(value, str):
            raise TypeError("format must be a Format, a DXGI format name or a DXGI_FORMAT value, "
                            f"not {type(value).__name__}")
        key = value.strip().upper()
        if key.startswith("DXGI_FORMAT_"):
            key = key[len("DXGI_FORMAT_"):]
        found = _BY_NAME.get(key)
        if found is not None:
            return found
        names = list(_BY_NAME)
        close = difflib.get_close_matches(key, names, n=5, cutoff=0.6)
        close += [n for n in names if key and key in n and n not in close][: max(0, 5 - len(close))]
        hint = f"; did you mean {', '.join(close)}?" if close else ""
        raise ValueError(f"unknown DXGI format {value!r}{hint}")


_BY_NAME: dict[str, Format] = {f.dxgi_name: f for f in Format}


class Kind(StrEnum):
    """How one channel's bits are interpreted (the DXGI name modifiers)."""

    UNORM = "UNORM"
    SNORM = "SNORM"
    UINT = "UINT"
    SINT = "SINT"
    FLOAT = "FLOAT"
    SRGB = "SRGB"
    TYPELESS = "TYPELESS"


@dataclass(frozen=True)
class Channel:
    """One bit field of an element: ``name`` is R/G/B/A, D (depth), S (stencil), E (shared
    exponent) or X (unused); ``offset`` counts bits from the element's least significant bit;
    ``component`` is the shader component it lands in (0..3) or None."""

    name: str
    bits: int
    offset: int
    kind: Kind
    component: int | None


@dataclass(frozen=True)
class FormatInfo:
    """What a format stores.  ``channels`` are in memory order (least significant bits first);
    ``bytes_per_element`` is per texel, or per 4x4 block when ``block_size`` is 4;
    ``shader_type`` is what a shader reading it sees ("float", "uint", "int"), None when the
    format is typeless or mixes depth and stencil; ``codec`` tells whether encode and decode handle
    it (R9G9B9E5_SHAREDEXP is decode-only)."""

    format: Format
    bits_per_element: int
    bytes_per_element: int
    block_size: int
    channels: tuple[Channel, ...]
    typeless_family: Format | None
    is_typeless: bool
    is_depth: bool
    has_stencil: bool
    is_srgb: bool
    is_block_compressed: bool
    shader_type: str | None
    codec: bool

    @property
    def name(self) -> str:
        return self.format.dxgi_name

    @property
    def value(self) -> int:
        return int(self.format)

    @property
    def channel_names(self) -> tuple[str, ...]:
        return tuple(c.name for c in self.channels)

    @property
    def channel_bits(self) -> tuple[int, ...]:
        return tuple(c.bits for c in self.channels)

    @property
    def channel_kinds(self) -> tuple[Kind, ...]:
        return tuple(c.kind for c in self.channels)

    @property
    def component_count(self) -> int:
        """Number of shader components the format provides (the rest read as 0, 0, 0, 1)."""
        return sum(1 for c in self.channels if c.component is not None)


# --------------------------------------------------------------------------------------------
# the format table

_COMPONENT = {"R": 0, "G": 1, "B": 2, "A": 3, "D": 0, "S": 1}
_DEPTH_FORMATS = (Format.D16_UNORM, Format.D24_UNORM_S8_UINT, Format.D32_FLOAT,
                  Format.D32_FLOAT_S8X24_UINT)
_NOT_MODELED = frozenset({
    Format.UNKNOWN, Format.R1_UNORM, Format.R8G8_B8G8_UNORM, Format.G8R8_G8B8_UNORM,
    Format.AYUV, Format.Y410, Format.Y416, Format.NV12, Format.P010, Format.P016,
    Format.OPAQUE_420, Format.YUY2, Format.Y210, Format.Y216, Format.NV11, Format.AI44,
    Format.IA44, Format.P8, Format.A8P8, Format.P208, Format.V208, Format.V408,
})
# Formats whose layout is not spelled plainly by the name: (name, bits, kind) from the LSB up.
_U, _S, _F, _T = Kind.UINT, Kind.UNORM, Kind.FLOAT, Kind.TYPELESS
_EXPLICIT: dict[Format, tuple[tuple[str, int, Kind], ...]] = {
    Format.R32G8X24_TYPELESS: (("R", 32, _T), ("G", 8, _T), ("X", 24, _T)),
    Format.D32_FLOAT_S8X24_UINT: (("D", 32, _F), ("S", 8, _U), ("X", 24, _T)),
    Format.R32_FLOAT_X8X24_TYPELESS: (("R", 32, _F), ("X", 32, _T)),
    Format.X32_TYPELESS_G8X24_UINT: (("X", 32, _T), ("G", 8, _U), ("X", 24, _T)),
    Format.R24G8_TYPELESS: (("R", 24, _T), ("G", 8, _T)),
    Format.D24_UNORM_S8_UINT: (("D", 24, _S), ("S", 8, _U)),
    Format.R24_UNORM_X8_TYPELESS: (("R", 24, _S), ("X", 8, _T)),
    Format.X24_TYPELESS_G8_UINT: (("X", 24, _T), ("G", 8, _U)),
    Format.D32_FLOAT: (("D", 32, _F),),
    Format.D16_UNORM: (("D", 16, _S),),
    Format.R9G9B9E5_SHAREDEXP: (("R", 9, _F), ("G", 9, _F), ("B", 9, _F), ("E", 5, _F)),
    Format.R10G10B10_XR_BIAS_A2_UNORM: (("R", 10, _S), ("G", 10, _S), ("B", 10, _S), ("A", 2, _S)),
}
_FAMILY_EXCEPTIONS = {
    Format.D32_FLOAT: Format.R32_TYPELESS,
    Format.D16_UNORM: Format.R16_TYPELESS,
    Format.D24_UNORM_S8_UINT: Format.R24G8_TYPELESS,
    Format.R24_UNORM_X8_TYPELESS: Format.R24G8_TYPELESS,
    Format.X24_TYPELESS_G8_UINT: Format.R24G8_TYPELESS,
    Format.D32_FLOAT_S8X24_UINT: Format.R32G8X24_TYPELESS,
    Format.R32_FLOAT_X8X24_TYPELESS: Format.R32G8X24_TYPELESS,
    Format.X32_TYPELESS_G8X24_UINT: Format.R32G8X24_TYPELESS,
}
_BC_CHANNELS = {"BC1": "RGBA", "BC2": "RGBA", "BC3": "RGBA", "BC4": "R", "BC5": "RG",
                "BC6H": "RGB", "BC7": "RGBA"}
_BC_BLOCK_BYTES = {"BC1": 8, "BC4": 8}
_SUFFIX_KIND = {"TYPELESS": Kind.TYPELESS, "FLOAT": Kind.FLOAT, "UNORM": Kind.UNORM,
                "SNORM": Kind.SNORM, "UINT": Kind.UINT, "SINT": Kind.SINT,
                "UNORM_SRGB": Kind.SRGB, "UF16": Kind.FLOAT, "SF16": Kind.FLOAT}
_NAME_RE = re.compile(r"^((?:[RGBAX]\d+)+)_([A-Z0-9_]+)$")


def _fields_from_name(fmt: Format) -> tuple[tuple[str, int, Kind], ...]:
    m = _NAME_RE.match(fmt.dxgi_name)
    if m is None or m.group(2) not in _SUFFIX_KIND:
        raise AssertionError(f"no layout rule for {fmt.dxgi_name}")  # pragma: no cover
    kind = _SUFFIX_KIND[m.group(2)]
    out = []
    for name, bits in re.findall(r"([RGBAX])(\d+)", m.group(1)):
        k = kind
        if name == "X":
            k = Kind.TYPELESS
        elif kind is Kind.SRGB and name == "A":
            k = Kind.UNORM          # sRGB applies to color, alpha stays linear UNORM
        out.append((name, int(bits), k))
    return tuple(out)


def _shader_type(kinds: list[Kind]) -> str | None:
    if not kinds or Kind.TYPELESS in kinds:
        return None
    if all(k in (Kind.UNORM, Kind.SNORM, Kind.FLOAT, Kind.SRGB) for k in kinds):
        return "float"
    if all(k is Kind.UINT for k in kinds):
        return "uint"
    if all(k is Kind.SINT for k in kinds):
        return "int"
    return None


def format_info(fmt: Format | str | int) -> FormatInfo:
    """Describe a format (see FormatInfo).  Video, palette and sub-sampled formats are not
    modeled and raise ValueError."""
    return _format_info(Format.parse(fmt))


@cache
def _format_info(fmt: Format) -> FormatInfo:
    if fmt in _NOT_MODELED:
        raise ValueError(f"format {fmt.label} is not modeled by hlslpy "
                         "(video, palette, 1-bit and 2x1 sub-sampled formats are not)")
    prefix = fmt.dxgi_name.split("_")[0]
    if prefix in _BC_CHANNELS:
        suffix = fmt.dxgi_name[len(prefix) + 1:]
        kind = _SUFFIX_KIND[suffix]
        chans = tuple(
            Channel(n, 0, 0, Kind.UNORM if (kind is Kind.SRGB and n == "A") else kind, _COMPONENT[n])
            for n in _BC_CHANNELS[prefix])
        nbytes = _BC_BLOCK_BYTES.get(prefix, 16)
        family = Format.parse(f"{prefix}_TYPELESS")
        kinds = [c.kind for c in chans]
        return FormatInfo(fmt, nbytes * 8, nbytes, 4, chans, family, Kind.TYPELESS in kinds,
                          False, False, Kind.SRGB in kinds, True, _shader_type(kinds), False)

    fields = _EXPLICIT.get(fmt) or _fields_from_name(fmt)
    chans_list = []
    offset = 0
    for name, bits, kind in fields:
        comp = None if name in ("X", "E") else _COMPONENT[name]
        chans_list.append(Channel(name, bits, offset, kind, comp))
        offset += bits
    chans = tuple(chans_list)
    typed = [c.kind for c in chans if c.name not in ("X", "E")]
    if fmt in _FAMILY_EXCEPTIONS:
        family: Format | None = _FAMILY_EXCEPTIONS[fmt]
    else:
        family = _BY_NAME.get(f"{prefix}_TYPELESS")
    is_typeless = all(k is Kind.TYPELESS for k in typed)
    shader = _shader_type(typed)
    codec = (shader is not None and offset % 8 == 0
             and fmt not in (Format.R10G10B10_XR_BIAS_A2_UNORM, Format.R9G9B9E5_SHAREDEXP))
    return FormatInfo(
        format=fmt, bits_per_element=offset, bytes_per_element=offset // 8, block_size=1,
        channels=chans, typeless_family=family, is_typeless=is_typeless,
        is_depth=fmt in _DEPTH_FORMATS, has_stencil=any(c.name == "S" for c in chans),
        is_srgb=any(c.kind is Kind.SRGB for c in chans), is_block_compressed=False,
        shader_type=shader, codec=codec)


def typeless_family(fmt: Format | str | int) -> Format | None:
    """The *_TYPELESS format whose family ``fmt`` belongs to (itself for a typeless root), or
    None for a format that has no family (R11G11B10_FLOAT, A8_UNORM, ...)."""
    return format_info(fmt).typeless_family


def family_members(family: Format | str | int) -> tuple[Format, ...]:
    """Every modeled format in a typeless family, the root first."""
    root = Format.parse(family)
    out = [root] if format_info(root).typeless_family is root else []
    for f in Format:
        if f in _NOT_MODELED or f is root:
            continue
        if format_info(f).typeless_family is root:
            out.append(f)
    return tuple(out)


# --------------------------------------------------------------------------------------------
# small float formats (3.1.5, 3.1.6) with the 3.2.2 conversion rules


def _minifloat_value(code: np.ndarray, mbits: int) -> np.ndarray:
    """Magnitude of an unsigned 5-bit-exponent minifloat code as float64 (e = 31 -> inf/NaN)."""
    code = code.astype(np.int64)
    e = code >> mbits
    f = code & ((1 << mbits) - 1)
    with np.errstate(all="ignore"):
        normal = np.ldexp((f + (1 << mbits)).astype(np.float64), (e - 15 - mbits).astype(np.int32))
        denorm = np.ldexp(f.astype(np.float64), np.int32(-14 - mbits))
        special = np.where(f == 0, np.inf, np.nan)
    return np.where(e == 0, denorm, np.where(e == 31, special, normal))


def _float_to_minifloat(x: Any, mbits: int, signed: bool, rounding: Rounding) -> np.ndarray:
    """float32 values to 5-bit-exponent minifloat codes (sign bit on top when ``signed``)."""
    if rounding not in ("zero", "nearest_even"):
        raise ValueError(f"rounding must be 'zero' or 'nearest_even', got {rounding!r}")
    x = np.asarray(x, dtype=np.float32)
    a = np.abs(x.astype(np.float64))
    nan, inf = np.isnan(a), np.isinf(a)
    finite = np.where(nan | inf, 0.0, a)
    max_finite = (30 << mbits) | ((1 << mbits) - 1)
    _m, exp2 = np.frexp(finite)
    e = (exp2 - 1).astype(np.int64)            # finite = 1.f * 2^e when finite > 0
    with np.errstate(all="ignore"):
        frac = np.floor(np.ldexp(finite, (mbits - np.clip(e, -200, 200)).astype(np.int32)))
        normal_code = ((e + 15) << mbits) + (frac.astype(np.int64) - (1 << mbits))
        denorm_code = np.floor(np.ldexp(finite, 14 + mbits)).astype(np.int64)
    code = np.where(e >= -14, normal_code, denorm_code)
    code = np.where(finite == 0, 0, np.minimum(code, max_finite))   # round-to-zero result
    if rounding == "nearest_even":
        lo_val = _minifloat_value(code, mbits)
        hi = code + 1
        hi_val = np.where(hi == (31 << mbits), 2.0 ** 16, _minifloat_value(np.minimum(hi, max_finite), mbits))
        d_lo, d_hi = finite - lo_val, hi_val - finite
        up = (d_hi < d_lo) | ((d_hi == d_lo) & (code % 2 == 1))
        code = np.where(up & (finite > 0), hi, code)
    code = np.where(inf, 31 << mbits, code)
    code = np.where(nan, (31 << mbits) | (1 << (mbits - 1)), code)
    neg = np.signbit(x)
    if signed:
        code = code | (neg.astype(np.int64) << (5 + mbits))
    else:
        code = np.where(neg & ~nan, 0, code)          # no sign bit: negatives clamp to 0
    return code.astype(np.uint32)


def _minifloat_to_float(code: Any, mbits: int, signed: bool) -> np.ndarray:
    code = np.asarray(code).astype(np.int64)
    mag = _minifloat_value(code & ((1 << (5 + mbits)) - 1), mbits)
    if signed:
        mag = np.where((code >> (5 + mbits)) & 1, -mag, mag)
    return mag.astype(np.float32)


def float32_to_float16_bits(x: Any, rounding: Rounding = "zero") -> np.ndarray:
    """float32 -> IEEE half bits (uint16).  Default round-to-zero per D3D11 3.2.2 (65520 ->
    0x7BFF = 65504); ``"nearest_even"`` gives IEEE rounding (65520 -> 0x7C00 = inf)."""
    return _float_to_minifloat(x, 10, True, rounding).astype(np.uint16)


def float16_bits_to_float32(bits: Any) -> np.ndarray:
    """IEEE half bits -> float32 (exact, denormals kept)."""
    return _minifloat_to_float(np.asarray(bits, dtype=np.uint16), 10, True)


def float32_to_float11_bits(x: Any, rounding: Rounding = "zero") -> np.ndarray:
    """float32 -> unsigned float11 (5-bit exponent, 6-bit mantissa) codes, as uint32."""
    return _float_to_minifloat(x, 6, False, rounding)


def float11_bits_to_float32(bits: Any) -> np.ndarray:
    """float11 codes -> float32."""
    return _minifloat_to_float(np.asarray(bits) & 0x7FF, 6, False)


def float32_to_float10_bits(x: Any, rounding: Rounding = "zero") -> np.ndarray:
    """float32 -> unsigned float10 (5-bit exponent, 5-bit mantissa) codes, as uint32."""
    return _float_to_minifloat(x, 5, False, rounding)


def float10_bits_to_float32(bits: Any) -> np.ndarray:
    """float10 codes -> float32."""
    return _minifloat_to_float(np.asarray(bits) & 0x3FF, 5, False)


# --------------------------------------------------------------------------------------------
# normalized and sRGB conversions (3.2.3)

_SRGB_F64 = np.arange(256, dtype=np.float64) / 255.0
SRGB_TO_FLOAT_TABLE: np.ndarray = np.where(
    _SRGB_F64 <= 0.04045, _SRGB_F64 / 12.92, ((_SRGB_F64 + 0.055) / 1.055) ** 2.4).astype(np.float32)
"""SRGB -> FLOAT (3.2.3.7) for every 8-bit code: computed in float64, rounded once to float32."""
SRGB_TO_FLOAT_TABLE.flags.writeable = False
del _SRGB_F64


def _float_to_unorm(x: np.ndarray, bits: int) -> np.ndarray:
    c = np.nan_to_num(x.astype(np.float64), nan=0.0, posinf=1.0, neginf=0.0)
    c = np.clip(c, 0.0, 1.0) * float((1 << bits) - 1)
    return np.floor(c + 0.5).astype(np.int64)


def _float_to_snorm(x: np.ndarray, bits: int) -> np.ndarray:
    c = np.nan_to_num(x.astype(np.float64), nan=0.0, posinf=1.0, neginf=-1.0)
    c = np.clip(c, -1.0, 1.0) * float((1 << (bits - 1)) - 1)
    c = np.trunc(np.where(c >= 0, c + 0.5, c - 0.5)).astype(np.int64)
    return c & ((1 << bits) - 1)


def _float_to_srgb(x: np.ndarray, bits: int) -> np.ndarray:
    c32 = np.nan_to_num(x.astype(np.float32), nan=0.0, posinf=1.0, neginf=0.0)
    c32 = np.clip(c32, np.float32(0), np.float32(1))
    c = c32.astype(np.float64)
    c = np.where(c32 <= np.float32(0.0031308), 12.92 * c, 1.055 * c ** (1.0 / 2.4) - 0.055)
    return np.floor(c * float((1 << bits) - 1) + 0.5).astype(np.int64)


def _unorm_to_float(code: np.ndarray, bits: int) -> np.ndarray:
    return code.astype(np.float32) / np.float32((1 << bits) - 1)


def _snorm_to_float(code: np.ndarray, bits: int) -> np.ndarray:
    half = 1 << (bits - 1)
    signed = np.where(code >= half, code - (1 << bits), code)
    signed = np.maximum(signed, -(half - 1))      # -2^(n-1) reads as -1.0 too
    return signed.astype(np.float32) / np.float32(half - 1)


# --------------------------------------------------------------------------------------------
# bytes <-> per-channel codes


def _as_raw(raw: Any, info: FormatInfo) -> np.ndarray:
    if isinstance(raw, bytes | bytearray | memoryview):
        data = np.frombuffer(raw, dtype=np.uint8)
        if data.size % info.bytes_per_element:
            raise ValueError(f"raw for {info.name} must be a whole number of "
                             f"{info.bytes_per_element}-byte elements, got {data.size} bytes")
        return data.reshape(-1, info.bytes_per_element)
    arr = np.asarray(raw)
    if arr.dtype != np.uint8:
        if not np.issubdtype(arr.dtype, np.integer):
            raise TypeError(f"raw must be a uint8 byte array, got dtype {arr.dtype}")
        if arr.size and (arr.min() < 0 or arr.max() > 255):
            raise ValueError("raw must hold bytes (0..255)")
        arr = arr.astype(np.uint8)
    if arr.ndim == 0 or arr.shape[-1] != info.bytes_per_element:
        raise ValueError(f"raw for {info.name} must have {info.bytes_per_element} bytes per element "
                         f"in its last axis, got shape {arr.shape}")
    return arr


def _read_field(raw: np.ndarray, offset: int, bits: int) -> np.ndarray:
    start, stop = offset // 8, (offset + bits + 7) // 8
    word = np.zeros(raw.shape[:-1], dtype=np.uint64)
    for j in range(start, stop):
        word |= raw[..., j].astype(np.uint64) << np.uint64(8 * (j - start))
    word >>= np.uint64(offset - 8 * start)
    return (word & np.uint64((1 << bits) - 1)).astype(np.int64)


def _write_field(raw: np.ndarray, offset: int, bits: int, code: np.ndarray) -> None:
    start, stop = offset // 8, (offset + bits + 7) // 8
    word = (code.astype(np.uint64) & np.uint64((1 << bits) - 1)) << np.uint64(offset - 8 * start)
    for j in range(start, stop):
        raw[..., j] |= ((word >> np.uint64(8 * (j - start))) & np.uint64(0xFF)).astype(np.uint8)


# --------------------------------------------------------------------------------------------
# fast paths for the common render-target and texture formats
#
# encode/decode of the 8-bit 4-channel UNORM and UNORM_SRGB formats and of the 32-bit float
# formats skip the per-channel bit-field machinery above.  They apply the same conversions as
# the general path, so bytes and values are identical (tests/test_formats.py compares the two
# on random inputs):
#
# * FLOAT -> UNORM8 clamps in float32 (+-inf to the ends, NaN -> 0: clamping is exact, so
#   this is the general path's nan_to_num + clip), then ``c * 255 + 0.5`` in float64 (exact
#   for a float32 c in [0, 1]) and the conversion to uint8 drops the fraction (floor, the
#   value being positive);
# * FLOAT -> SRGB8 is the general path's ``_float_to_srgb``, run on the 3 colour channels at
#   once; SRGB8 -> FLOAT reads SRGB_TO_FLOAT_TABLE; UNORM8 -> FLOAT is the same float32
#   division as ``_unorm_to_float``;
# * 32-bit float channels copy their float32 bits (little-endian), as the general path does;
# * long arrays convert in steps of ``_FAST_ROWS`` elements, whose float64 temporaries stay in
#   the cache; column-major (shader output) values one component at a time.

_FAST_CODECS = True     # False sends every encode/decode through the general path (for tests)
_FAST_ROWS = 16384      # elements per conversion step

_IDENTITY = (0, 1, 2, 3)
# format -> (sRGB colour channels, shader component of each byte)
_BYTE4 = {
    Format.R8G8B8A8_UNORM: (False, _IDENTITY),
    Format.R8G8B8A8_UNORM_SRGB: (True, _IDENTITY),
    Format.B8G8R8A8_UNORM: (False, (2, 1, 0, 3)),
    Format.B8G8R8A8_UNORM_SRGB: (True, (2, 1, 0, 3)),
}
# format -> float32 components stored
_FLOAT4 = {Format.R32_FLOAT: 1, Format.D32_FLOAT: 1, Format.R32G32B32A32_FLOAT: 4}


def _unorm8_codes(c: np.ndarray) -> np.ndarray:
    """FLOAT -> 8-bit UNORM codes as uint8 (see the fast-path notes above)."""
    c = np.maximum(c, np.float32(0))              # NaN stays NaN (fmax would not do for a
    np.minimum(c, np.float32(1), out=c)           # signalling NaN in every loop)
    c[np.isnan(c)] = 0
    y = c.astype(np.float64)
    y *= 255.0
    y += 0.5
    return y.astype(np.uint8)


def _encode_fast(fmt: Format, vals: np.ndarray) -> np.ndarray:
    """``encode`` of a fast-path format; ``vals`` are float32 ``(..., k)``."""
    lead = vals.shape[:-1]
    if fmt in _FLOAT4:
        k = _FLOAT4[fmt]
        words = np.array(vals[..., :k], dtype="<f4", order="C")
        return words.reshape(-1).view(np.uint8).reshape(lead + (4 * k,))
    srgb, order = _BYTE4[fmt]
    flat = vals.reshape(-1, vals.shape[-1])
    raw = np.empty((flat.shape[0], 4), np.uint8)
    if not srgb and flat.flags.f_contiguous and not flat.flags.c_contiguous:
        # column-major values (the shader's outputs): each component is contiguous, converted
        # on its own, the codes stored with a stride
        step = 4 * _FAST_ROWS
        for byte, comp in enumerate(order):
            col = flat[:, comp]
            for start in range(0, flat.shape[0], step):
                raw[start:start + step, byte] = _unorm8_codes(col[start:start + step])
        return raw.reshape(lead + (4,))
    for start in range(0, flat.shape[0], _FAST_ROWS):
        part = flat[start:start + _FAST_ROWS]
        src = part[:, :4] if order == _IDENTITY else part[:, list(order)]
        out = raw[start:start + _FAST_ROWS]
        if srgb:
            out[:, :3] = _float_to_srgb(src[:, :3], 8)
            out[:, 3] = _unorm8_codes(src[:, 3])
        else:
            out[...] = _unorm8_codes(src)
    return raw.reshape(lead + (4,))


def _decode_fast(fmt: Format, raw: np.ndarray) -> np.ndarray:
    """``decode`` of a fast-path format; ``raw`` is uint8 ``(..., bytes_per_element)``."""
    lead = raw.shape[:-1]
    if fmt in _FLOAT4:
        words = np.ascontiguousarray(raw).view("<f4")
        if _FLOAT4[fmt] == 4:
            return words.astype(np.float32)
        out = np.zeros(lead + (4,), dtype=np.float32)
        out[..., 3] = 1
        out[..., 0] = words[..., 0]
        return out
    srgb, order = _BYTE4[fmt]
    src = raw if order == _IDENTITY else raw[..., list(order)]
    if not srgb:
        return src.astype(np.float32) / np.float32(255)
    out = np.empty(lead + (4,), dtype=np.float32)
    out[..., :3] = SRGB_TO_FLOAT_TABLE[src[..., :3]]
    out[..., 3] = src[..., 3].astype(np.float32) / np.float32(255)
    return out


def _codec_info(fmt: Format | str | int, what: str) -> FormatInfo:
    info = format_info(fmt)
    if info.codec:
        return info
    if info.is_block_compressed:
        why = "block-compressed formats are not encoded or decoded texel by texel"
    elif info.is_typeless:
        members = ", ".join(f.dxgi_name for f in family_members(info.format)[1:])
        why = f"a typeless format has no conversion; use a typed member of its family ({members})"
    elif info.format in (Format.D24_UNORM_S8_UINT, Format.D32_FLOAT_S8X24_UINT):
        why = "it mixes depth and stencil; use encode_depth_stencil / decode_depth / decode_stencil"
    elif info.format is Format.R9G9B9E5_SHAREDEXP and what == "decode":
        return info
    else:
        why = "this format's conversion is not modeled"
    raise ValueError(f"cannot {what} {info.format.label}: {why}")


def encode(fmt: Format | str | int, values: Any, *, float_rounding: Rounding = "zero") -> np.ndarray:
    """Values as a pipeline stage would write them -> bytes ``(..., bytes_per_element)`` uint8.

    ``values`` has shape ``(..., k)`` with k between the highest component the format stores
    plus one and 4 (a shader's float4 output works for every format; extra components are
    dropped).  Float-read formats take any real numbers, converted to float32 first as a shader
    output would be; integer formats take integers (integral floats are accepted) and clamp them
    to the format's range.  ``float_rounding`` selects the FLOAT16/11/10 rounding (see module
    docstring; the default is the spec's round-to-zero).
    """
    info = _codec_info(fmt, "encode")
    vals = np.asarray(values)
    if vals.dtype == object or not (np.issubdtype(vals.dtype, np.number) or vals.dtype == np.bool_):
        raise TypeError(f"values must be numbers, got dtype {vals.dtype}")
    need = max(c.component for c in info.channels if c.component is not None) + 1
    if vals.ndim == 0 or not need <= vals.shape[-1] <= 4:
        raise ValueError(f"values for {info.name} must have {need}..4 components in their last axis "
                         f"(the format stores component {need - 1}), got shape {vals.shape}")
    if _FAST_CODECS and (info.format in _BYTE4 or info.format in _FLOAT4):
        return _encode_fast(info.format, vals.astype(np.float32, copy=False))
    if info.shader_type == "float":
        vals = vals.astype(np.float32)
    else:
        vals = _integer_values(vals, info.name)
    raw = np.zeros(vals.shape[:-1] + (info.bytes_per_element,), dtype=np.uint8)
    for ch in info.channels:
        if ch.component is None:
            continue
        v = vals[..., ch.component]
        n = ch.bits
        if ch.kind is Kind.UNORM:
            code = _float_to_unorm(v, n)
        elif ch.kind is Kind.SNORM:
            code = _float_to_snorm(v, n)
        elif ch.kind is Kind.SRGB:
            code = _float_to_srgb(v, n)
        elif ch.kind is Kind.FLOAT:
            if n == 32:
                code = v.astype(np.float32).view(np.uint32).astype(np.int64)
            else:
                code = _float_to_minifloat(v, {16: 10, 11: 6, 10: 5}[n], n == 16, float_rounding)
        elif ch.kind is Kind.UINT:
            code = np.clip(v, 0, (1 << n) - 1)
        else:  # SINT
            code = np.clip(v, -(1 << (n - 1)), (1 << (n - 1)) - 1) & ((1 << n) - 1)
        _write_field(raw, ch.offset, n, np.asarray(code))
    return raw


def _integer_values(vals: np.ndarray, name: str) -> np.ndarray:
    """Integer shader outputs as int64 numeric values (uint32 stays non-negative)."""
    if vals.dtype == np.bool_:
        return vals.astype(np.int64)
    if np.issubdtype(vals.dtype, np.unsignedinteger):
        return np.minimum(vals, np.uint64(2**62)).astype(np.int64)
    if np.issubdtype(vals.dtype, np.integer):
        return vals.astype(np.int64)
    if np.iscomplexobj(vals):
        raise TypeError(f"values for {name} must be integers, got complex numbers")
    if not np.all(np.isfinite(vals)) or not np.all(vals == np.trunc(vals)):
        raise ValueError(f"values for integer format {name} must be whole numbers")
    return np.clip(vals, -(2.0**62), 2.0**62).astype(np.int64)


def decode(fmt: Format | str | int, raw: Any) -> np.ndarray:
    """Bytes ``(..., bytes_per_element)`` (or a ``bytes`` object of whole elements) -> what a
    shader reads, ``(..., 4)``.

    float32 for float/UNORM/SNORM/SRGB formats, uint32 for UINT, int32 for SINT; components the
    format lacks read as (0, 0, 0, 1).
    """
    info = _codec_info(fmt, "decode")
    raw = _as_raw(raw, info)
    if _FAST_CODECS and (info.format in _BYTE4 or info.format in _FLOAT4):
        return _decode_fast(info.format, raw)
    lead = raw.shape[:-1]
    dtype = {"float": np.float32, "uint": np.uint32, "int": np.int32}[info.shader_type or "float"]
    out = np.zeros(lead + (4,), dtype=dtype)
    out[..., 3] = 1
    if info.format is Format.R9G9B9E5_SHAREDEXP:
        exp = _read_field(raw, 27, 5)
        for k in range(3):
            mant = _read_field(raw, 9 * k, 9)
            out[..., k] = np.ldexp(mant.astype(np.float64), (exp - 24).astype(np.int32)).astype(np.float32)
        return out
    for ch in info.channels:
        if ch.component is None:
            continue
        code = _read_field(raw, ch.offset, ch.bits)
        n = ch.bits
        if ch.kind is Kind.UNORM:
            val = _unorm_to_float(code, n)
        elif ch.kind is Kind.SNORM:
            val = _snorm_to_float(code, n)
        elif ch.kind is Kind.SRGB:
            val = SRGB_TO_FLOAT_TABLE[code]
        elif ch.kind is Kind.FLOAT:
            if n == 32:
                val = code.astype(np.uint32).view(np.float32)
            else:
                val = _minifloat_to_float(code, {16: 10, 11: 6, 10: 5}[n], n == 16)
        elif ch.kind is Kind.UINT:
            val = code.astype(np.uint32)
        else:  # SINT: sign-extend
            val = np.where(code >= (1 << (n - 1)), code - (1 << n), code).astype(np.int32)
        out[..., ch.component] = val
    return out


# --------------------------------------------------------------------------------------------
# depth / stencil

_DEPTH_OF = {
    Format.D16_UNORM: Format.D16_UNORM, Format.R16_TYPELESS: Format.D16_UNORM,
    Format.D32_FLOAT: Format.D32_FLOAT, Format.R32_TYPELESS: Format.D32_FLOAT,
    Format.D24_UNORM_S8_UINT: Format.D24_UNORM_S8_UINT,
    Format.R24G8_TYPELESS: Format.D24_UNORM_S8_UINT,
    Format.R24_UNORM_X8_TYPELESS: Format.D24_UNORM_S8_UINT,
    Format.X24_TYPELESS_G8_UINT: Format.D24_UNORM_S8_UINT,
    Format.D32_FLOAT_S8X24_UINT: Format.D32_FLOAT_S8X24_UINT,
    Format.R32G8X24_TYPELESS: Format.D32_FLOAT_S8X24_UINT,
    Format.R32_FLOAT_X8X24_TYPELESS: Format.D32_FLOAT_S8X24_UINT,
    Format.X32_TYPELESS_G8X24_UINT: Format.D32_FLOAT_S8X24_UINT,
}


def _depth_format(fmt: Format | str | int) -> Format:
    f = Format.parse(fmt)
    d = _DEPTH_OF.get(f)
    if d is None:
        raise ValueError(f"{f.label} is not a depth-stencil format; use D16_UNORM, D24_UNORM_S8_UINT, "
                         "D32_FLOAT or D32_FLOAT_S8X24_UINT (or their typeless/view formats)")
    return d


def _depth_values(depth: Any) -> np.ndarray:
    d = np.asarray(depth)
    if d.dtype == object or not (np.issubdtype(d.dtype, np.number) or d.dtype == np.bool_):
        raise TypeError(f"depth must be numbers, got dtype {d.dtype}")
    return d.astype(np.float32)


def encode_depth_stencil(fmt: Format | str | int, depth: Any, stencil: Any = None) -> np.ndarray:
    """Depth (float, shape ``(...)``) and stencil (integers, broadcast; clamped to 0..255) ->
    bytes ``(..., bytes_per_element)``.  UNORM depth uses the FLOAT -> UNORM rule; ``stencil`` is
    ignored for formats without stencil and defaults to 0."""
    df = _depth_format(fmt)
    info = format_info(df)
    d = _depth_values(depth)
    s = np.zeros((), dtype=np.int64) if stencil is None else _integer_values(np.asarray(stencil), "stencil")
    d, s = np.broadcast_arrays(d, s)
    raw = np.zeros(d.shape + (info.bytes_per_element,), dtype=np.uint8)
    dch = info.channels[0]
    if dch.kind is Kind.UNORM:
        code = _float_to_unorm(d, dch.bits)
    else:
        code = d.copy().view(np.uint32).astype(np.int64)
    _write_field(raw, dch.offset, dch.bits, code)
    if info.has_stencil:
        sch = info.channels[1]
        _write_field(raw, sch.offset, sch.bits, np.clip(s, 0, 255))
    return raw


def decode_depth(fmt: Format | str | int, raw: Any) -> np.ndarray:
    """Bytes -> the float32 depth values, as a shader reading the depth plane sees them."""
    info = format_info(_depth_format(fmt))
    raw = _as_raw(raw, info)
    dch = info.channels[0]
    code = _read_field(raw, dch.offset, dch.bits)
    if dch.kind is Kind.UNORM:
        return _unorm_to_float(code, dch.bits)
    return code.astype(np.uint32).view(np.float32)


def decode_stencil(fmt: Format | str | int, raw: Any) -> np.ndarray:
    """Bytes -> the stencil values (uint32 0..255)."""
    info = format_info(_depth_format(fmt))
    if not info.has_stencil:
        raise ValueError(f"{info.format.label} has no stencil")
    raw = _as_raw(raw, info)
    sch = info.channels[1]
    return _read_field(raw, sch.offset, sch.bits).astype(np.uint32)


def quantize_depth(fmt: Format | str | int, z: Any) -> np.ndarray:
    """The depth a buffer of this format actually stores for ``z``, as exact float64.

    UNORM formats give ``code / (2^n - 1)`` with the FLOAT -> UNORM code; float formats give the
    float32 value.  float64 keeps every D24 code distinct and exact, and
    ``quantize_depth(fmt, decode_depth(fmt, raw))`` recovers the stored value, so the depth test
    can compare the incoming fragment's quantized depth against the buffer exactly.
    """
    info = format_info(_depth_format(fmt))
    d = _depth_values(z)
    dch = info.channels[0]
    if dch.kind is Kind.UNORM:
        return _float_to_unorm(d, dch.bits).astype(np.float64) / float((1 << dch.bits) - 1)
    return d.astype(np.float64)


# --------------------------------------------------------------------------------------------
# view compatibility

_VIEW_KINDS = {
    "srv": "SRV", "shaderresource": "SRV", "shaderresourceview": "SRV",
    "rtv": "RTV", "rendertarget": "RTV", "rendertargetview": "RTV",
    "dsv": "DSV", "depthstencil": "DSV", "depthstencilview": "DSV",
    "uav": "UAV", "unorderedaccess": "UAV", "unorderedaccessview": "UAV",
}
# (API method, view word in messages, D3D11_MESSAGE_ID value, message id name)
_VIEW_TEXT = {
    "SRV": ("CreateShaderResourceView", "ShaderResource", 127, "CREATESHADERRESOURCEVIEW_INVALIDFORMAT"),
    "RTV": ("CreateRenderTargetView", "RenderTarget", 136, "CREATERENDERTARGETVIEW_INVALIDFORMAT"),
    "DSV": ("CreateDepthStencilView", "DepthStencil", 144, "CREATEDEPTHSTENCILVIEW_INVALIDFORMAT"),
    "UAV": ("CreateUnorderedAccessView", "UnorderedAccess", 2097343,
            "CREATEUNORDEREDACCESSVIEW_INVALIDFORMAT"),
}
_DEPTH_VIEW_PARTIALS = frozenset({
    Format.R24_UNORM_X8_TYPELESS, Format.X24_TYPELESS_G8_UINT,
    Format.R32_FLOAT_X8X24_TYPELESS, Format.X32_TYPELESS_G8X24_UINT,
})
_NO_RTV = frozenset({Format.R9G9B9E5_SHAREDEXP}) | _DEPTH_VIEW_PARTIALS
_NO_UAV = frozenset({
    Format.R9G9B9E5_SHAREDEXP, Format.R10G10B10_XR_BIAS_A2_UNORM, Format.B5G6R5_UNORM,
    Format.B5G5R5A1_UNORM, Format.B4G4R4A4_UNORM, Format.B8G8R8X8_UNORM,
    Format.R32G32B32_FLOAT, Format.R32G32B32_UINT, Format.R32G32B32_SINT,
}) | _DEPTH_VIEW_PARTIALS


def _normalize_view_kind(view_kind: str) -> str:
    if not isinstance(view_kind, str):
        raise TypeError(f"view_kind must be a string such as 'SRV', not {type(view_kind).__name__}")
    kind = _VIEW_KINDS.get(view_kind.replace("_", "").replace(" ", "").lower())
    if kind is None:
        raise ValueError(f"view_kind must be one of SRV, RTV, DSV, UAV (or ShaderResource, "
                         f"RenderTarget, DepthStencil, UnorderedAccess), got {view_kind!r}")
    return kind


def view_format_supported(view_fmt: Format | str | int, view_kind: str) -> bool:
    """Whether a fully typed format can be used for this kind of view at all (D3D11 format
    support at feature level 11_0, simplified: optional-support formats count as supported)."""
    info = format_info(view_fmt)
    kind = _normalize_view_kind(view_kind)
    f = info.format
    if info.is_typeless:
        return False
    if kind == "DSV":
        return info.is_depth
    if info.is_depth:
        return False
    if kind == "SRV":
        return True
    if kind == "RTV":
        return not info.is_block_compressed and f not in _NO_RTV
    return not (info.is_block_compressed or info.is_srgb or f in _NO_UAV)


def check_view_format(resource_fmt: Format | str | int, view_fmt: Format | str | int,
                      view_kind: str) -> Format:
    """Validate a view's format against its resource's format like the D3D11 runtime; return the
    view's effective format.  ``view_fmt`` UNKNOWN means "same as the resource" (a NULL desc).

    Raises ValueError with the debug layer's wording, e.g. ``ID3D11Device::CreateShaderResourceView:
    The Format (0x3d, R8_UNORM) is invalid, when creating a View; it is not a fully qualified
    Format castable from the Format of the Resource (0x38, R16_UNORM). [ STATE_CREATION ERROR
    #127: CREATESHADERRESOURCEVIEW_INVALIDFORMAT ]``.
    """
    kind = _normalize_view_kind(view_kind)
    res = format_info(resource_fmt)
    view_f = Format.parse(view_fmt)
    if view_f is Format.UNKNOWN:
        view_f = res.format
    view = format_info(view_f)
    method, word, msg_id, msg_name = _VIEW_TEXT[kind]
    tail = f" [ STATE_CREATION ERROR #{msg_id}: {msg_name} ]"
    if not view_format_supported(view.format, kind):
        raise ValueError(f"ID3D11Device::{method}: The format {view.format.label} cannot be used "
                         f"with a {word} view.{tail}")
    castable = (view.format is res.format
                or (res.is_typeless and view.typeless_family is res.format))
    if not castable:
        raise ValueError(f"ID3D11Device::{method}: The Format {view.format.label} is invalid, when "
                         "creating a View; it is not a fully qualified Format castable from the "
                         f"Format of the Resource {res.format.label}.{tail}")
    return view.format
