"""DXGI formats: exact encode/decode per D3D11.3 spec section 3.2, depth quantization, views."""

from __future__ import annotations

import numpy as np
import pytest

from hlslpy.pipeline import formats
from hlslpy.pipeline.formats import (
    SRGB_TO_FLOAT_TABLE,
    Format,
    Kind,
    check_view_format,
    decode,
    decode_depth,
    decode_stencil,
    encode,
    encode_depth_stencil,
    family_members,
    float10_bits_to_float32,
    float11_bits_to_float32,
    float16_bits_to_float32,
    float32_to_float10_bits,
    float32_to_float11_bits,
    float32_to_float16_bits,
    format_info,
    quantize_depth,
    typeless_family,
    view_format_supported,
)

F32 = np.float32


def u32(raw: np.ndarray) -> int:
    """The little-endian 32-bit word of a 4-byte element."""
    return int(np.asarray(raw, np.uint8)[..., :4].view("<u4").reshape(-1)[0])


# --- the enum --------------------------------------------------------------------------------

def test_numeric_values_match_dxgiformat_h():
    assert Format.R32G32B32A32_FLOAT == 2
    assert Format.R8G8B8A8_UNORM == 28 and Format.R8G8B8A8_UNORM_SRGB == 29
    assert Format.D32_FLOAT == 40 and Format.D24_UNORM_S8_UINT == 45 and Format.D16_UNORM == 55
    assert Format.R16_UNORM == 56 and Format.R8_UNORM == 61
    assert Format.B8G8R8A8_UNORM == 87 and Format.B8G8R8A8_UNORM_SRGB == 91
    assert Format.BC7_UNORM_SRGB == 99 and Format.B4G4R4A4_UNORM == 115
    assert Format.R8G8B8A8_UNORM.label == "(0x1c, R8G8B8A8_UNORM)"


def test_parse():
    assert Format.parse("DXGI_FORMAT_R8G8B8A8_UNORM") is Format.R8G8B8A8_UNORM
    assert Format.parse("r8g8b8a8_unorm") is Format.R8G8B8A8_UNORM
    assert Format.parse(Format.D16_UNORM) is Format.D16_UNORM
    assert Format.parse(45) is Format.D24_UNORM_S8_UINT
    assert Format.parse("420_OPAQUE") is Format.OPAQUE_420
    with pytest.raises(ValueError, match=r"did you mean R8G8B8A8_UNORM_SRGB"):
        Format.parse("R8G8B8A8_UNORM_SRBG")
    with pytest.raises(ValueError, match="not a DXGI_FORMAT value"):
        Format.parse(999)
    with pytest.raises(TypeError, match="format must be"):
        Format.parse(1.5)  # type: ignore[arg-type]
    assert str(Format.R16_FLOAT) == "R16_FLOAT" and f"{Format.R16_FLOAT}" == "R16_FLOAT"


# --- format_info ---------------------------------------------------------------------------------

def test_format_info_layouts():
    i = format_info("R8G8B8A8_UNORM_SRGB")
    assert i.bytes_per_element == 4 and i.channel_names == ("R", "G", "B", "A")
    assert i.channel_kinds == (Kind.SRGB, Kind.SRGB, Kind.SRGB, Kind.UNORM)
    assert i.is_srgb and i.shader_type == "float" and i.typeless_family is Format.R8G8B8A8_TYPELESS
    i = format_info(Format.B8G8R8A8_UNORM)
    assert i.channel_names == ("B", "G", "R", "A")
    assert [c.component for c in i.channels] == [2, 1, 0, 3]
    i = format_info(Format.R11G11B10_FLOAT)
    assert i.channel_bits == (11, 11, 10) and i.typeless_family is None
    i = format_info(Format.D24_UNORM_S8_UINT)
    assert i.is_depth and i.has_stencil and i.shader_type is None
    assert i.channel_names == ("D", "S") and i.channel_bits == (24, 8)
    assert i.typeless_family is Format.R24G8_TYPELESS
    i = format_info(Format.R24G8_TYPELESS)
    assert i.is_typeless and not i.is_depth
    assert format_info(Format.R24_UNORM_X8_TYPELESS).shader_type == "float"
    assert format_info(Format.X24_TYPELESS_G8_UINT).shader_type == "uint"
    assert format_info(Format.D32_FLOAT_S8X24_UINT).bytes_per_element == 8
    assert format_info(Format.R32G32B32_UINT).bytes_per_element == 12
    assert format_info(Format.R16G16B16A16_SINT).shader_type == "int"
    bc1 = format_info(Format.BC1_UNORM)
    assert bc1.is_block_compressed and bc1.block_size == 4 and bc1.bytes_per_element == 8
    assert format_info(Format.BC7_UNORM).bytes_per_element == 16
    with pytest.raises(ValueError, match="not modeled"):
        format_info(Format.NV12)


def test_every_modeled_format_is_consistent():
    for f in Format:
        try:
            i = format_info(f)
        except ValueError:
            continue
        if not i.is_block_compressed:
            assert i.bytes_per_element * 8 == i.bits_per_element == sum(i.channel_bits), f
        fam = i.typeless_family
        if fam is not None:
            assert format_info(fam).is_typeless and fam in family_members(fam)


def test_typeless_families():
    assert typeless_family(Format.D16_UNORM) is Format.R16_TYPELESS
    assert typeless_family(Format.R16_UNORM) is Format.R16_TYPELESS
    assert typeless_family(Format.D32_FLOAT) is Format.R32_TYPELESS
    assert typeless_family(Format.R24_UNORM_X8_TYPELESS) is Format.R24G8_TYPELESS
    assert typeless_family(Format.BC3_UNORM_SRGB) is Format.BC3_TYPELESS
    assert typeless_family(Format.A8_UNORM) is None
    assert set(family_members(Format.R16_TYPELESS)) == {
        Format.R16_TYPELESS, Format.R16_FLOAT, Format.D16_UNORM, Format.R16_UNORM,
        Format.R16_UINT, Format.R16_SNORM, Format.R16_SINT}


# --- UNORM ---------------------------------------------------------------------------------------

def test_unorm8_round_trips_all_codes():
    raw = np.arange(256, dtype=np.uint8)[:, None]
    vals = decode(Format.R8_UNORM, raw)
    assert vals.dtype == np.float32 and vals.shape == (256, 4)
    assert np.array_equal(vals[:, 0], np.arange(256, dtype=F32) / F32(255))
    assert np.array_equal(vals[:, 1:], np.tile([0, 0, 1], (256, 1)))   # missing -> (0, 0, 1)
    assert np.array_equal(encode(Format.R8_UNORM, vals), raw)


def test_unorm16_round_trips_all_codes():
    codes = np.arange(65536, dtype=np.uint16)
    raw = codes.view(np.uint8).reshape(-1, 2)
    vals = decode(Format.R16_UNORM, raw)
    assert np.array_equal(vals[:, 0], codes.astype(F32) / F32(65535))
    assert np.array_equal(encode(Format.R16_UNORM, vals), raw)


def test_float_to_unorm_hand_picked():
    # round half up: 0.5 * 255 = 127.5 -> 128;  NaN -> 0;  clamps
    x = np.array([0.5, np.nan, -1.0, 2.0, np.inf, -np.inf, 1.0, 0.0, 0.25], F32)[:, None]
    assert encode(Format.R8_UNORM, x)[:, 0].tolist() == [128, 0, 0, 255, 255, 0, 255, 0, 64]
    got = encode(Format.R16_UNORM, [[0.5]]).view("<u2")
    assert int(got[0, 0]) == 32768                       # 32767.5 -> 32768


# --- SNORM ---------------------------------------------------------------------------------------

def test_snorm8_both_minus_one_codes():
    raw = np.array([[0x80], [0x81], [0x7F], [0x00], [0xC0], [0x40]], dtype=np.uint8)
    vals = decode(Format.R8_SNORM, raw)[:, 0]
    assert vals.tolist() == [-1.0, -1.0, 1.0, 0.0, float(F32(-64) / F32(127)), float(F32(64) / F32(127))]
    # -1.0 encodes to the second-minimum code, 0x81
    enc = encode(Format.R8_SNORM, np.array([-1.0, -2.0, np.nan, 0.5, -0.5, 1.0], F32)[:, None])
    assert enc[:, 0].tolist() == [0x81, 0x81, 0x00, 64, 0xC0, 0x7F]


def test_snorm_round_trips_every_code_but_the_extra_minus_one():
    raw8 = np.arange(256, dtype=np.uint8)[:, None]
    back = encode(Format.R8_SNORM, decode(Format.R8_SNORM, raw8))
    expected = raw8.copy()
    expected[0x80] = 0x81
    assert np.array_equal(back, expected)
    codes = np.arange(65536, dtype=np.uint16)
    raw16 = codes.view(np.uint8).reshape(-1, 2)
    v = decode(Format.R16_SNORM, raw16)[:, 0]
    assert v[0x8000] == -1.0 and v[0x8001] == -1.0 and v[0x7FFF] == 1.0
    back16 = encode(Format.R16_SNORM, decode(Format.R16_SNORM, raw16)).view("<u2")[:, 0]
    expected16 = codes.copy()
    expected16[0x8000] = 0x8001
    assert np.array_equal(back16, expected16)


# --- sRGB ----------------------------------------------------------------------------------------

def test_srgb_known_values():
    # 1.055 * 0.5^(1/2.4) - 0.055 = 0.73536 -> * 255 = 187.52 -> 188
    assert encode(Format.R8G8B8A8_UNORM_SRGB, [[0.5, 0.0, 1.0, 0.5]])[0].tolist() == [188, 0, 255, 128]
    # linear segment: 12.92 * 0.001 * 255 = 3.29 -> 3
    assert encode(Format.R8G8B8A8_UNORM_SRGB, [[0.001, np.nan, -1.0, 2.0]])[0].tolist() == [3, 0, 0, 255]
    assert SRGB_TO_FLOAT_TABLE[0] == 0.0 and SRGB_TO_FLOAT_TABLE[255] == 1.0
    assert SRGB_TO_FLOAT_TABLE[10] == F32((10 / 255) / 12.92)
    assert SRGB_TO_FLOAT_TABLE[188] == F32(((188 / 255 + 0.055) / 1.055) ** 2.4)
    v = decode(Format.R8G8B8A8_UNORM_SRGB, np.array([[188, 10, 255, 128]], np.uint8))[0]
    assert v[0] == SRGB_TO_FLOAT_TABLE[188] and v[1] == SRGB_TO_FLOAT_TABLE[10] and v[2] == 1.0
    assert v[3] == F32(128) / F32(255)                  # alpha stays linear UNORM


def test_srgb_round_trips_all_codes_and_bgra_swizzle():
    raw = np.repeat(np.arange(256, dtype=np.uint8)[:, None], 4, axis=1)
    for f in (Format.R8G8B8A8_UNORM_SRGB, Format.B8G8R8A8_UNORM_SRGB):
        assert np.array_equal(encode(f, decode(f, raw)), raw)
    px = decode(Format.B8G8R8A8_UNORM_SRGB, np.array([[0, 0, 255, 255]], np.uint8))[0]
    assert px.tolist() == [1.0, 0.0, 0.0, 1.0]


def test_bgra_and_bgrx():
    assert encode(Format.B8G8R8A8_UNORM, [[1.0, 0.0, 0.0, 1.0]])[0].tolist() == [0, 0, 255, 255]
    assert encode(Format.B8G8R8A8_UNORM, [[0.0, 0.0, 1.0, 0.0]])[0].tolist() == [255, 0, 0, 0]
    assert encode(Format.B8G8R8X8_UNORM, [[1.0, 0.5, 0.0, 0.0]])[0].tolist() == [0, 128, 255, 0]
    v = decode(Format.B8G8R8X8_UNORM, np.array([[0, 128, 255, 77]], np.uint8))[0]
    assert v.tolist() == [1.0, float(F32(128) / F32(255)), 0.0, 1.0]   # X reads as alpha 1
    assert decode(Format.A8_UNORM, np.array([[255]], np.uint8))[0].tolist() == [0, 0, 0, 1.0]


# --- float16 (3.1.5, conversions per 3.2.2: round-to-zero) -------------------------------------------

def test_half_overflow_inf_nan():
    x = np.array([65504.0, 65520.0, 1e6, np.inf, -np.inf, -65520.0, 65519.0], F32)
    assert float32_to_float16_bits(x).tolist() == [0x7BFF, 0x7BFF, 0x7BFF, 0x7C00, 0xFC00, 0xFBFF, 0x7BFF]
    ne = float32_to_float16_bits(x, rounding="nearest_even").tolist()
    assert ne == [0x7BFF, 0x7C00, 0x7C00, 0x7C00, 0xFC00, 0xFC00, 0x7BFF]
    nan = int(float32_to_float16_bits(np.float32(np.nan)))
    assert nan & 0x7C00 == 0x7C00 and nan & 0x3FF != 0
    assert np.isnan(float16_bits_to_float32(nan))


def test_half_denormals_and_ties():
    x = np.array([2.0**-24, 2.0**-25, 3 * 2.0**-26, 2.0**-14, 1023 * 2.0**-24, 1e-30, -0.0,
                  1 + 2.0**-11, 1 + 3 * 2.0**-11, 1 + 2.0**-10], F32)
    rtz = [0x0001, 0x0000, 0x0000, 0x0400, 0x03FF, 0x0000, 0x8000, 0x3C00, 0x3C01, 0x3C01]
    rne = [0x0001, 0x0000, 0x0001, 0x0400, 0x03FF, 0x0000, 0x8000, 0x3C00, 0x3C02, 0x3C01]
    assert float32_to_float16_bits(x).tolist() == rtz
    assert float32_to_float16_bits(x, rounding="nearest_even").tolist() == rne
    with pytest.raises(ValueError, match="rounding"):
        float32_to_float16_bits(x, rounding="up")  # type: ignore[arg-type]


def test_half_decode_all_codes_and_round_trip():
    codes = np.arange(65536, dtype=np.uint32)
    ours = float16_bits_to_float32(codes)
    ref = codes.astype(np.uint16).view(np.float16).astype(F32)
    nan = np.isnan(ref)
    assert np.array_equal(np.isnan(ours), nan)
    assert np.array_equal(ours[~nan].view(np.uint32), ref[~nan].view(np.uint32))
    for mode in ("zero", "nearest_even"):
        assert np.array_equal(float32_to_float16_bits(ours[~nan], rounding=mode), codes[~nan])


def test_half_nearest_even_matches_ieee():
    rng = np.random.default_rng(5)
    x = np.concatenate([rng.normal(size=20000) * 1000, rng.uniform(-1e-4, 1e-4, 20000)]).astype(F32)
    assert np.array_equal(float32_to_float16_bits(x, rounding="nearest_even"),
                          x.astype(np.float16).view(np.uint16))


def test_r16_float_encode_uses_round_to_zero():
    assert encode(Format.R16_FLOAT, [[65520.0]])[0].tolist() == [0xFF, 0x7B]
    assert encode(Format.R16_FLOAT, [[65520.0]], float_rounding="nearest_even")[0].tolist() == [0x00, 0x7C]
    v = decode(Format.R16G16_FLOAT, np.array([[0x00, 0x3C, 0x00, 0xC0]], np.uint8))[0]
    assert v.tolist() == [1.0, -2.0, 0.0, 1.0]


# --- packed formats --------------------------------------------------------------------------------

def test_r10g10b10a2_packing():
    raw = encode(Format.R10G10B10A2_UNORM, [[1.0, 0.0, 0.5, 1.0]])
    # R = 1023, G = 0, B = 511.5 -> 512, A = 3:  1023 | 512 << 20 | 3 << 30
    assert u32(raw[0]) == 0xE00003FF and raw[0].tolist() == [0xFF, 0x03, 0x00, 0xE0]
    v = decode(Format.R10G10B10A2_UNORM, raw)[0]
    assert v.tolist() == [1.0, 0.0, float(F32(512) / F32(1023)), 1.0]
    assert encode(Format.R10G10B10A2_UNORM, [[0, 0, 0, 0.5]])[0].tolist() == [0, 0, 0, 0x80]  # 1.5 -> 2
    raw = encode(Format.R10G10B10A2_UINT, np.array([[1023, 2000, 5, 7]], np.uint32))
    assert u32(raw[0]) == 1023 | (1023 << 10) | (5 << 20) | (3 << 30)
    assert decode(Format.R10G10B10A2_UINT, raw)[0].tolist() == [1023, 1023, 5, 3]


def test_r11g11b10_packing():
    raw = encode(Format.R11G11B10_FLOAT, [[1.0, 1.0, 1.0]])
    # float11 1.0 = 15 << 6 = 0x3C0; float10 1.0 = 15 << 5 = 0x1E0
    assert u32(raw[0]) == 0x3C0 | (0x3C0 << 11) | (0x1E0 << 22) == 0x781E03C0
    assert raw[0].tolist() == [0xC0, 0x03, 0x1E, 0x78]
    assert decode(Format.R11G11B10_FLOAT, raw)[0].tolist() == [1.0, 1.0, 1.0, 1.0]
    raw = encode(Format.R11G11B10_FLOAT, [[0.5, -3.0, 2.0**-14 / 32]])
    assert u32(raw[0]) == 0x380 | (0 << 11) | (1 << 22)   # 0.5; negative -> 0; smallest denormal
    assert float32_to_float11_bits(np.float32(1e9)).tolist() == 0x7BF                  # 65024
    assert float32_to_float11_bits(np.float32(1e9), rounding="nearest_even").tolist() == 0x7C0
    assert float11_bits_to_float32(0x7BF) == 65024.0 and float10_bits_to_float32(0x3DF) == 64512.0
    assert float32_to_float10_bits(np.float32(np.inf)).tolist() == 0x3E0
    assert float32_to_float10_bits(np.float32(-np.inf)).tolist() == 0
    assert np.isnan(float11_bits_to_float32(float32_to_float11_bits(np.float32(np.nan))))
    codes = np.arange(0x7C0)                          # every finite float11 round-trips
    assert np.array_equal(float32_to_float11_bits(float11_bits_to_float32(codes)), codes)


# --- integers (3.2.3.13: clamp to the target range) ----------------------------------------------

def test_integer_saturation_and_sign():
    assert encode(Format.R8_UINT, [[300], [-5], [7]])[:, 0].tolist() == [255, 0, 7]
    assert encode(Format.R8_SINT, [[200], [-200], [-1]])[:, 0].tolist() == [127, 0x80, 0xFF]
    big = np.array([[0xFFFFFFFF]], np.uint32)
    assert decode(Format.R32_UINT, encode(Format.R32_UINT, big))[0, 0] == 0xFFFFFFFF
    assert decode(Format.R32_SINT, encode(Format.R32_SINT, big))[0, 0] == 2**31 - 1
    out = decode(Format.R8G8B8A8_SINT, np.array([[0xFF, 0x80, 0x7F, 0x00]], np.uint8))
    assert out.dtype == np.int32 and out[0].tolist() == [-1, -128, 127, 0]
    out = decode(Format.R16_UINT, np.array([[0x34, 0x12]], np.uint8))
    assert out.dtype == np.uint32 and out[0].tolist() == [0x1234, 0, 0, 1]
    assert encode(Format.R16G16_UINT, [[3.0, 4.0]]).view("<u2")[0].tolist() == [3, 4]
    with pytest.raises(ValueError, match="whole numbers"):
        encode(Format.R8_UINT, [[1.5]])


def test_decode_accepts_bytes():
    assert decode(Format.R8G8_UNORM, bytes([255, 0, 0, 255])).tolist() == [[1, 0, 0, 1], [0, 1, 0, 1]]
    with pytest.raises(ValueError, match="whole number"):
        decode(Format.R8G8_UNORM, b"abc")


def test_float32_formats_are_bit_exact():
    x = np.array([[1.5, -0.0, np.inf, 3.4e38]], F32)
    raw = encode(Format.R32G32B32A32_FLOAT, x)
    assert np.array_equal(raw.view(np.uint32), x.view(np.uint32))
    assert np.array_equal(decode(Format.R32G32B32A32_FLOAT, raw).view(np.uint32), x.view(np.uint32))
    assert decode(Format.R32G32_FLOAT, encode(Format.R32G32_FLOAT, [[1, 2, 3, 4]]))[0].tolist() == [1, 2, 0, 1]


def test_shared_exponent_decode():
    # R = 256 (mantissa), G = 128, B = 0, exponent 16: value = m * 2^(16 - 24)
    word = 256 | (128 << 9) | (0 << 18) | (16 << 27)
    raw = np.array([word], "<u4").view(np.uint8).reshape(1, 4)
    assert decode(Format.R9G9B9E5_SHAREDEXP, raw)[0].tolist() == [1.0, 0.5, 0.0, 1.0]
    with pytest.raises(ValueError, match="R9G9B9E5_SHAREDEXP"):
        encode(Format.R9G9B9E5_SHAREDEXP, [[1, 1, 1]])


def test_codec_errors():
    with pytest.raises(ValueError, match="typeless.*R8G8B8A8_UNORM"):
        encode(Format.R8G8B8A8_TYPELESS, [[0, 0, 0, 0]])
    with pytest.raises(ValueError, match="encode_depth_stencil"):
        decode(Format.D24_UNORM_S8_UINT, np.zeros((1, 4), np.uint8))
    with pytest.raises(ValueError, match="block-compressed"):
        decode(Format.BC1_UNORM, np.zeros((1, 8), np.uint8))
    with pytest.raises(ValueError, match="4 bytes per element"):
        decode(Format.R8G8B8A8_UNORM, np.zeros((2, 3), np.uint8))
    with pytest.raises(ValueError, match="2..4 components"):
        encode(Format.R8G8_UNORM, [[0.5]])
    with pytest.raises(TypeError, match="values"):
        encode(Format.R8_UNORM, [["a"]])


# --- depth ------------------------------------------------------------------------------------------

def test_d16_quantization():
    assert quantize_depth(Format.D16_UNORM, 0.5) == 32768 / 65535
    assert quantize_depth(Format.D16_UNORM, [0.0, 1.0, 2.0, -1.0]).tolist() == [0, 1, 1, 0]
    raw = encode_depth_stencil(Format.D16_UNORM, [0.5, 1.0])
    assert raw.tolist() == [[0x00, 0x80], [0xFF, 0xFF]]
    assert decode_depth(Format.D16_UNORM, raw).tolist() == [float(F32(32768) / F32(65535)), 1.0]
    codes = np.arange(65536, dtype=np.uint16)
    raw = codes.view(np.uint8).reshape(-1, 2)
    stored = quantize_depth(Format.D16_UNORM, decode_depth(Format.D16_UNORM, raw))
    assert np.array_equal(stored, codes / 65535.0)
    with pytest.raises(ValueError, match="no stencil"):
        decode_stencil(Format.D16_UNORM, raw)


def test_d24_quantization_and_stencil():
    # 0.5 * (2^24 - 1) = 8388607.5 -> 8388608
    assert quantize_depth(Format.D24_UNORM_S8_UINT, 0.5) == 8388608 / 16777215
    raw = encode_depth_stencil(Format.D24_UNORM_S8_UINT, 0.5, 0xAB)
    assert raw.tolist() == [0x00, 0x00, 0x80, 0xAB] and u32(raw) == 0xAB800000
    assert decode_stencil(Format.D24_UNORM_S8_UINT, raw) == 0xAB
    assert decode_depth(Format.D24_UNORM_S8_UINT, raw) == F32(8388608) / F32(16777215)
    assert encode_depth_stencil("R24G8_TYPELESS", [np.nan, 7.0], [300, -1]).tolist() == \
        [[0, 0, 0, 255], [0xFF, 0xFF, 0xFF, 0]]
    # every stored value survives decode -> quantize; neighbouring codes stay distinct
    codes = np.concatenate([np.arange(0, 1 << 24, 97), np.arange((1 << 24) - 300, 1 << 24)]).astype("<u4")
    raw = codes.view(np.uint8).reshape(-1, 4)
    stored = quantize_depth(Format.D24_UNORM_S8_UINT, decode_depth(Format.D24_UNORM_S8_UINT, raw))
    assert np.array_equal(stored, codes / 16777215.0)
    assert np.all(np.diff(stored[-300:]) > 0)
    # the shader's view of the same bytes through R24_UNORM_X8_TYPELESS and X24_TYPELESS_G8_UINT
    raw = encode_depth_stencil(Format.D24_UNORM_S8_UINT, 1.0, 5)
    assert decode(Format.R24_UNORM_X8_TYPELESS, raw).tolist() == [1.0, 0.0, 0.0, 1.0]
    assert decode(Format.X24_TYPELESS_G8_UINT, raw).tolist() == [0, 5, 0, 1]


def test_d32_formats():
    assert quantize_depth(Format.D32_FLOAT, 0.1) == float(F32(0.1))
    raw = encode_depth_stencil(Format.D32_FLOAT_S8X24_UINT, 0.25, 9)
    assert raw.tolist() == [0x00, 0x00, 0x80, 0x3E, 9, 0, 0, 0]
    assert decode_depth(Format.D32_FLOAT_S8X24_UINT, raw) == 0.25
    assert decode_stencil(Format.D32_FLOAT_S8X24_UINT, raw) == 9
    assert decode(Format.R32_FLOAT_X8X24_TYPELESS, raw).tolist() == [0.25, 0.0, 0.0, 1.0]
    assert decode(Format.X32_TYPELESS_G8X24_UINT, raw).tolist() == [0, 9, 0, 1]
    with pytest.raises(ValueError, match="not a depth-stencil format"):
        quantize_depth(Format.R8G8B8A8_UNORM, 0.5)


# --- views -------------------------------------------------------------------------------------------

@pytest.mark.parametrize(("resource", "view", "kind"), [
    ("R16_TYPELESS", "R16_UNORM", "SRV"),
    ("R16_TYPELESS", "D16_UNORM", "DSV"),
    ("R24G8_TYPELESS", "R24_UNORM_X8_TYPELESS", "SRV"),
    ("R24G8_TYPELESS", "X24_TYPELESS_G8_UINT", "SRV"),
    ("R24G8_TYPELESS", "D24_UNORM_S8_UINT", "DSV"),
    ("R32_TYPELESS", "D32_FLOAT", "DSV"),
    ("R32_TYPELESS", "R32_FLOAT", "SRV"),
    ("R32G8X24_TYPELESS", "R32_FLOAT_X8X24_TYPELESS", "SRV"),
    ("R8G8B8A8_TYPELESS", "R8G8B8A8_UNORM_SRGB", "RTV"),
    ("R8G8B8A8_TYPELESS", "R8G8B8A8_UNORM", "SRV"),
    ("R8G8B8A8_TYPELESS", "R8G8B8A8_UINT", "UAV"),
    ("R8G8B8A8_UNORM", "R8G8B8A8_UNORM", "RTV"),
    ("D24_UNORM_S8_UINT", "D24_UNORM_S8_UINT", "DepthStencil"),
    ("B8G8R8A8_UNORM_SRGB", "B8G8R8A8_UNORM_SRGB", "ShaderResource"),
])
def test_legal_views(resource, view, kind):
    assert check_view_format(resource, view, kind) is Format.parse(view)


def test_unknown_view_format_means_resource_format():
    assert check_view_format(Format.R16_FLOAT, Format.UNKNOWN, "SRV") is Format.R16_FLOAT
    with pytest.raises(ValueError, match="cannot be used"):
        check_view_format(Format.R16_TYPELESS, Format.UNKNOWN, "SRV")


def test_illegal_view_messages():
    with pytest.raises(ValueError) as e:
        check_view_format("R8G8B8A8_UNORM", "R8G8B8A8_UNORM_SRGB", "SRV")
    assert str(e.value) == (
        "ID3D11Device::CreateShaderResourceView: The Format (0x1d, R8G8B8A8_UNORM_SRGB) is invalid, "
        "when creating a View; it is not a fully qualified Format castable from the Format of the "
        "Resource (0x1c, R8G8B8A8_UNORM). [ STATE_CREATION ERROR #127: "
        "CREATESHADERRESOURCEVIEW_INVALIDFORMAT ]")
    with pytest.raises(ValueError, match=r"The Format \(0x3d, R8_UNORM\) is invalid.*\(0x35, R16_TYPELESS\)"):
        check_view_format("R16_TYPELESS", "R8_UNORM", "SRV")
    # a typed depth resource cannot be reinterpreted, only a typeless one
    with pytest.raises(ValueError, match=r"\(0x2e, R24_UNORM_X8_TYPELESS\) is invalid.*\(0x2d, D24_UNORM_S8_UINT\)"):
        check_view_format("D24_UNORM_S8_UINT", "R24_UNORM_X8_TYPELESS", "SRV")
    with pytest.raises(ValueError) as e:
        check_view_format("R16_TYPELESS", "R16_TYPELESS", "SRV")
    assert str(e.value) == (
        "ID3D11Device::CreateShaderResourceView: The format (0x35, R16_TYPELESS) cannot be used with "
        "a ShaderResource view. [ STATE_CREATION ERROR #127: CREATESHADERRESOURCEVIEW_INVALIDFORMAT ]")
    with pytest.raises(ValueError, match=r"CreateShaderResourceView: The format \(0x37, D16_UNORM\) cannot"):
        check_view_format("R16_TYPELESS", "D16_UNORM", "SRV")
    with pytest.raises(ValueError, match=r"CreateDepthStencilView: The format \(0x38, R16_UNORM\).*#144"):
        check_view_format("R16_TYPELESS", "R16_UNORM", "DSV")
    with pytest.raises(ValueError, match=r"CreateRenderTargetView: .*R24_UNORM_X8_TYPELESS.*#136"):
        check_view_format("R24G8_TYPELESS", "R24_UNORM_X8_TYPELESS", "RTV")
    with pytest.raises(ValueError, match=r"CreateUnorderedAccessView: .*R8G8B8A8_UNORM_SRGB"):
        check_view_format("R8G8B8A8_TYPELESS", "R8G8B8A8_UNORM_SRGB", "UAV")
    with pytest.raises(ValueError, match="view_kind must be one of"):
        check_view_format("R8G8B8A8_UNORM", "R8G8B8A8_UNORM", "texture")


def test_view_support_table():
    assert view_format_supported(Format.D32_FLOAT, "DSV")
    assert not view_format_supported(Format.R32_FLOAT, "DSV")
    assert view_format_supported(Format.BC1_UNORM, "SRV")
    assert not view_format_supported(Format.BC1_UNORM, "RTV")
    assert view_format_supported(Format.R11G11B10_FLOAT, "RTV")


# --- the fast paths against the general path ------------------------------------------------
# Not spec values: encode/decode of the formats with a fast path must give the general path's
# bytes and values bit for bit.

FAST_FORMATS = ["R8G8B8A8_UNORM", "R8G8B8A8_UNORM_SRGB", "B8G8R8A8_UNORM",
                "B8G8R8A8_UNORM_SRGB", "R32_FLOAT", "D32_FLOAT", "R32G32B32A32_FLOAT"]


def awkward_floats(rng: np.random.Generator) -> np.ndarray:
    """Rounding boundaries of 8-bit UNORM and sRGB, specials and random values and bits."""
    k = np.arange(256)
    edges = np.concatenate([(k + 0.5) / 255, k / 255, [0.0031308, 0.04045]]).astype(F32)
    below = np.nextafter(edges, F32(-1))
    above = np.nextafter(edges, F32(2))
    specials = np.array([0, -0.0, 1, -1, 2, np.nan, -np.nan, np.inf, -np.inf, 1e-45, -1e-45,
                         1e-38, 3.4e38, -3.4e38, 0.5], F32)
    noise = [rng.random(20000, dtype=F32), rng.normal(0.5, 1, 20000).astype(F32),
             rng.integers(0, 2**32, 20000, dtype=np.uint64).astype(np.uint32).view(F32)]
    return np.concatenate([edges, below, above, specials] + noise)


def general(monkeypatch, fn, *args):
    monkeypatch.setattr(formats, "_FAST_CODECS", False)
    try:
        return fn(*args)
    finally:
        monkeypatch.setattr(formats, "_FAST_CODECS", True)


@pytest.mark.parametrize("fmt", FAST_FORMATS)
def test_fast_encode_is_bit_identical_to_the_general_path(fmt, monkeypatch):
    rng = np.random.default_rng(sum(map(ord, fmt)))
    values = awkward_floats(rng)
    monkeypatch.setattr(formats, "_FAST_ROWS", 1000)            # several conversion steps
    with np.errstate(invalid="ignore"):
        cases = [values[: values.size // 4 * 4].reshape(-1, 4), rng.permutation(values)[:60].reshape(3, 5, 4),
                 values[:4], np.zeros((0, 4), F32)]
        cases += [cases[0].astype(np.float64), cases[0][::-1, ::-1], cases[1].transpose(1, 0, 2),
                  np.asfortranarray(cases[0]),                   # column-major: shader outputs
                  rng.integers(-3, 300, (50, 4)), rng.random((40, 4)) > 0.5]
    if format_info(fmt).component_count == 1:
        cases += [values[:99].reshape(-1, 1), values[:99].reshape(-1, 3)]
    for v in cases:
        with np.errstate(invalid="ignore"):
            fast = encode(fmt, v)
            slow = general(monkeypatch, encode, fmt, v)
        assert fast.dtype == slow.dtype == np.uint8 and fast.shape == slow.shape
        assert np.array_equal(fast, slow), (fmt, v.shape, v.dtype)


def test_fast_unorm8_encode_near_every_rounding_boundary():
    # 3.2.3.6 round-half-up of the exact c * 255 for every float32 within 200 ulps of each
    # boundary (k + 0.5) / 255, where a float32 product c * 255 can round onto the half (so
    # float32 arithmetic would not do), against float64 arithmetic.
    k = np.arange(255)
    centre = ((k + 0.5) / 255).astype(F32).view(np.int32)
    near = (centre[:, None] + np.arange(-200, 201)[None, :]).astype(np.int32).view(F32).reshape(-1)
    expect = np.floor(near.astype(np.float64) * 255.0 + 0.5).astype(np.uint8)
    got = encode("R8_UNORM", near[:, None])[:, 0]
    assert np.array_equal(encode("R8G8B8A8_UNORM", np.repeat(near[:, None], 4, 1))[:, 0], expect)
    assert np.array_equal(got, expect)
    product = near * F32(255)                                    # those cases are in the set
    assert (np.abs(product - np.rint(product)) == F32(0.5)).sum() > 20


@pytest.mark.parametrize("fmt", FAST_FORMATS)
def test_fast_decode_is_bit_identical_to_the_general_path(fmt, monkeypatch):
    rng = np.random.default_rng(sum(map(ord, fmt)) + 1)
    bpe = format_info(fmt).bytes_per_element
    raw = rng.integers(0, 256, (5000, bpe), dtype=np.uint8)
    raw[:256, 0] = np.arange(256)                              # every code in the first byte
    for r in [raw, raw[::3], raw.reshape(50, 100, bpe), raw[0], raw[:0], raw.tobytes(),
              raw.astype(np.int32)]:
        fast = decode(fmt, r)
        slow = general(monkeypatch, decode, fmt, r)
        assert fast.dtype == slow.dtype == F32 and fast.shape == slow.shape
        assert np.array_equal(fast.view(np.uint32), slow.view(np.uint32)), fmt
