"""Pixel-shader inputs the code never reads are not interpolated (hlslpy.lang.usage).

Skipping them is invisible: the tests draw with the analysis and with every input computed
(the analysis replaced by "everything is read") and compare the bytes.  The analysis itself
is conservative — a whole-struct use counts as reading every member.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from test_pipeline import bind_targets, textured_quad

import hlslpy
from hlslpy.lang.usage import is_read, read_paths
from hlslpy.pipeline import draw as draw_mod
from hlslpy.pipeline.context import create_device
from hlslpy.pipeline.resources import Texture
from hlslpy.pipeline.states import SamplerDesc

LISTINGS = Path(__file__).resolve().parents[1] / "tutorials" / "book" / "listings"


def unread(shader: hlslpy.Shader) -> list[str]:
    paths = read_paths(shader.program)
    return [e.semantic for e in shader.reflection.inputs if not is_read(e, paths)]


def test_book_texture_shader_reads_only_the_texture_coordinate():
    assert unread(hlslpy.compile(LISTINGS / "ch2_09_ps_texture.hlsl")) == ["SV_POSITION", "COLOR0"]


def test_phong_shader_reads_normal_and_vectors_but_not_position_or_tex():
    assert unread(hlslpy.compile(LISTINGS / "app2_ps_phong.hlsl")) == ["SV_POSITION", "TEXCOORD0"]


STRUCT = """
struct IN { float4 pos : SV_Position; float4 col : COLOR0; float2 uv : TEXCOORD0; };
float4 shade(IN i) { return i.col; }
float4 main(IN input, float4 extra : COLOR1, float unused : TEXCOORD1) : SV_Target
{ %s }
"""


@pytest.mark.parametrize("body, expected", [
    ("return input.uv.xyxy;", ["SV_Position", "COLOR0", "COLOR1", "TEXCOORD1"]),
    ("return shade(input);", ["COLOR1", "TEXCOORD1"]),                   # whole struct: all
    ("IN copy = input; return copy.col;", ["COLOR1", "TEXCOORD1"]),
    ("input.col = 1; return input.col + extra;", ["SV_Position", "TEXCOORD0", "TEXCOORD1"]),
    ("return input.pos.x > 0 ? extra : 0;", ["COLOR0", "TEXCOORD0", "TEXCOORD1"]),
])
def test_usage_is_conservative(body, expected):
    assert unread(hlslpy.compile(STRUCT % body, profile="ps_5_0")) == expected


def _quad(ps_source: str | Path, w: int = 96, h: int = 64) -> np.ndarray:
    """The book's full-screen textured quad (2.9) with ``ps_source``, read back as bytes."""
    dev, ctx = create_device()
    profile = None if isinstance(ps_source, Path) else "ps_5_0"
    yy, xx = np.mgrid[0:64, 0:64]
    img = np.stack([xx * 4, yy * 4, (xx ^ yy) & 255, np.full_like(xx, 255)], -1).astype(np.uint8)
    srv = dev.create_shader_resource_view(Texture.from_image(img, mips=0))
    rt, _, _ = bind_targets(dev, ctx, w, h)
    textured_quad(dev, ctx, srv, SamplerDesc(filter="MIN_MAG_MIP_LINEAR", address_u="WRAP",
                                             address_v="WRAP", address_w="WRAP"),
                  hlslpy.compile(ps_source, profile=profile))
    return rt.to_numpy().copy()


TEX_PS = """
Texture2D t : register(t0); SamplerState s : register(s0);
struct IN { float4 pos : SV_Position; float4 col : COLOR0; float2 uv : TEXCOORD0; };
float4 main(IN input) : SV_Target { %s }
"""


@pytest.mark.parametrize("ps", [
    LISTINGS / "ch2_09_ps_texture.hlsl",                        # colour and position unread
    TEX_PS % "return t.Sample(s, input.uv) * input.col;",       # position unread
    TEX_PS % "return float4(input.pos.xy / 128, 0, 1);",        # colour and uv unread
])
def test_skipping_unread_inputs_gives_the_same_bytes(ps, monkeypatch):
    fast = _quad(ps)
    monkeypatch.setattr(draw_mod, "read_paths", lambda program: {(p.name,) for p in program.entry.decl.params})
    general = _quad(ps)
    assert fast.tobytes() == general.tobytes()
    assert len(np.unique(fast.reshape(-1, 4), axis=0)) > 16       # a real picture, not a flat fill
