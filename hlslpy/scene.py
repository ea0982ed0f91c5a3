"""Scene files: one frame (a draw, or a few) described as JSON data.

A scene file is the declarative twin of a scene script, made for exercises, bug reports and
for comparing hlslpy with other implementations draw for draw.  ``load``/``parse`` turn one
into a frozen, fully resolved ``Scene``: every default applied, every path resolved against the
scene file's folder, vertex/index/constant/texture data already packed into the bytes a D3D11
program would upload.  So a renderer only translates ``Scene`` into API calls, one field per
D3D11 call argument, and two renderers given the same ``Scene`` upload identical bytes.

The format is documented in docs/scene-format.md; this module is its executable definition.
Bad input raises ``SceneError`` naming the key path (``draws[1].blend.src``), what is wrong and,
when there is one, the fix.
"""

from __future__ import annotations

import difflib
import json
import math
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from types import MappingProxyType
from typing import Any, NoReturn

import numpy as np

from .pipeline.clip import Viewport
from .pipeline.formats import Format, decode, encode, encode_depth_stencil, format_info
from .pipeline.ia import PrimitiveTopology, element_alignment
from .pipeline.states import (
    Blend,
    BlendDesc,
    BlendOp,
    ColorWriteEnable,
    ComparisonFunc,
    CullMode,
    DepthStencilDesc,
    DepthStencilOpDesc,
    DepthWriteMask,
    FillMode,
    Filter,
    FilterReductionType,
    FilterType,
    RasterizerDesc,
    RenderTargetBlendDesc,
    SamplerDesc,
    StencilOp,
    TextureAddressMode,
)

__all__ = [
    "SceneError", "Scene", "DrawSpec", "RenderTargetSpec", "DepthBufferSpec", "ShaderSpec",
    "InputElement", "VertexBufferSpec", "IndexBufferSpec", "CBufferSpec", "TextureSpec",
    "TextureLevel", "SamplerSpec", "ResourceSpec", "ViewSpec", "UavSpec", "DispatchSpec",
    "load", "loads", "parse",
    "generate_pattern", "CBUFFER_BYTES", "RENDER_TARGET_FORMATS", "DEPTH_FORMATS",
    "TEXTURE_FORMATS", "VERTEX_FORMATS", "RESOURCE_FORMATS",
]

CBUFFER_BYTES = 65536
"""Every constant buffer is uploaded at D3D11's maximum size (4096 registers), zero-padded, so
a shader reading past the data the scene gives reads 0 instead of out-of-bounds garbage."""

RENDER_TARGET_FORMATS = (Format.R8G8B8A8_UNORM, Format.R8G8B8A8_UNORM_SRGB,
                         Format.B8G8R8A8_UNORM, Format.R16G16B16A16_FLOAT,
                         Format.R32G32B32A32_FLOAT)
DEPTH_FORMATS = (Format.D32_FLOAT, Format.D16_UNORM, Format.D24_UNORM_S8_UINT)
TEXTURE_FORMATS = (Format.R8G8B8A8_UNORM, Format.R8G8B8A8_UNORM_SRGB,
                   Format.R32G32B32A32_FLOAT, Format.B8G8R8A8_UNORM,
                   Format.R16G16B16A16_FLOAT)
VERTEX_FORMATS = tuple(Format[n] for n in (
    "R32G32B32A32_FLOAT R32G32B32A32_UINT R32G32B32A32_SINT "
    "R32G32B32_FLOAT R32G32B32_UINT R32G32B32_SINT R32G32_FLOAT R32G32_UINT R32G32_SINT "
    "R32_FLOAT R32_UINT R32_SINT "
    "R16G16B16A16_FLOAT R16G16B16A16_UNORM R16G16B16A16_SNORM R16G16B16A16_UINT "
    "R16G16B16A16_SINT R16G16_FLOAT R16G16_UNORM R16G16_SNORM R16G16_UINT R16G16_SINT "
    "R8G8B8A8_UNORM R8G8B8A8_SNORM R8G8B8A8_UINT R8G8B8A8_SINT "
    "R8G8_UNORM R8G8_SNORM R8G8_UINT R8G8_SINT B8G8R8A8_UNORM "
    "R10G10B10A2_UNORM R10G10B10A2_UINT").split())

_MAX_TEXTURE_SIZE = 16384          # D3D11_REQ_TEXTURE2D_U_OR_V_DIMENSION
_CBUFFER_SLOTS = 14                # D3D11_COMMONSHADER_CONSTANT_BUFFER_API_SLOT_COUNT
_TEXTURE_SLOTS = 128               # D3D11_COMMONSHADER_INPUT_RESOURCE_SLOT_COUNT
_SAMPLER_SLOTS = 16                # D3D11_COMMONSHADER_SAMPLER_SLOT_COUNT
_MAX_TARGETS = 8                   # D3D11_SIMULTANEOUS_RENDER_TARGET_COUNT
_U32 = 0xFFFFFFFF


# --------------------------------------------------------------------------------------------
# errors


class SceneError(ValueError):
    """A scene file that cannot be rendered: ``path`` is the key path (``draws[1].blend.src``,
    empty for the whole document), ``message`` what is wrong and how to fix it."""

    def __init__(self, path: str, message: str, file: Path | str | None = None) -> None:
        self.path = path
        self.message = message
        self.file = None if file is None else Path(file)
        super().__init__(str(self))

    def __str__(self) -> str:
        where = self.path or "(top level)"
        text = f"{where}: {self.message}"
        return f"{self.file}: {text}" if self.file is not None else text

    def in_file(self, file: Path | str) -> SceneError:
        """The same error, located in a scene file (``load`` adds the file name)."""
        return SceneError(self.path, self.message, file)


def _fail(path: str, message: str) -> NoReturn:
    raise SceneError(path, message)


def _key(path: str, key: str) -> str:
    return f"{path}.{key}" if path else key


def _idx(path: str, i: int) -> str:
    return f"{path}[{i}]"


def _suggest(word: str, choices: Sequence[str]) -> str:
    close = difflib.get_close_matches(word, list(choices), n=1, cutoff=0.6)
    if not close:
        close = difflib.get_close_matches(word.lower(), [c.lower() for c in choices], n=1,
                                          cutoff=0.6)
        close = [c for c in choices if c.lower() in close]
    return f"; did you mean {close[0]!r}?" if close else ""


def _describe(value: Any) -> str:
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return f"the string {value!r}"
    if isinstance(value, int | float):
        return f"the number {value!r}"
    if isinstance(value, list):
        return f"a list of {len(value)}"
    if isinstance(value, dict):
        return "an object"
    return type(value).__name__


# --------------------------------------------------------------------------------------------
# D3D11 enum names


def _enum(cls: Any, value: Any, path: str, prefix: str, exclude: Sequence[str] = ()) -> Any:
    """A member of a pipeline enum from its D3D11 name (``SRC_ALPHA``, ``D3D11_BLEND_SRC_ALPHA``,
    any case); anything else names the accepted spellings."""
    names = [m.name for m in cls if m.name not in exclude]
    if isinstance(value, str):
        key = value.strip().upper().replace("-", "_").replace(" ", "_").removeprefix(prefix)
        if key in names:
            return cls[key]
        _fail(path, f"{value!r} is not one of {', '.join(names)}{_suggest(key, names)}")
    _fail(path, f"expected one of {', '.join(names)}, got {_describe(value)}")


# --------------------------------------------------------------------------------------------
# the normalized scene


@dataclass(frozen=True)
class RenderTargetSpec:
    """A colour target (Texture2D + RTV, one mip); ``clear`` is ClearRenderTargetView's colour."""

    width: int
    height: int
    format: Format
    clear: tuple[float, float, float, float]


@dataclass(frozen=True)
class DepthBufferSpec:
    """The depth buffer (Texture2D + DSV), cleared to ``clear`` (and its stencil to
    ``clear_stencil``) before the first draw."""

    format: Format
    clear: float
    clear_stencil: int = 0


@dataclass(frozen=True)
class ShaderSpec:
    """One stage's shader: the HLSL text (read at load time, so a Scene is self-contained),
    where it came from (``path`` is None for inline ``source``; ``#include`` resolves next to
    it), its entry point and profile (``vs_5_0``)."""

    stage: str
    entry: str
    profile: str
    source: str
    file: str | None
    path: Path | None


@dataclass(frozen=True)
class InputElement:
    """A D3D11_INPUT_ELEMENT_DESC of slot 0, per-vertex data, its offset resolved."""

    semantic: str
    index: int
    format: Format
    offset: int
    size: int
    name: str | None


@dataclass(frozen=True)
class VertexBufferSpec:
    """The packed vertex buffer of slot 0 (IASetVertexBuffers with this stride, offset 0)."""

    data: bytes
    stride: int
    count: int


@dataclass(frozen=True)
class IndexBufferSpec:
    """The packed index buffer (IASetIndexBuffer with this format, offset 0); ``values`` are
    the indices as given, cut values included."""

    data: bytes
    format: Format
    values: tuple[int, ...]

    @property
    def cut_value(self) -> int:
        """0xFFFF or 0xFFFFFFFF: the index that restarts a strip."""
        return 0xFFFF if self.format is Format.R16_UINT else _U32


@dataclass(frozen=True)
class CBufferSpec:
    """A constant buffer bound to register ``b{slot}`` of every stage: ``data`` is always
    CBUFFER_BYTES long; ``registers`` counts the 16-byte registers the scene gave."""

    slot: int
    data: bytes
    registers: int


@dataclass(frozen=True)
class TextureLevel:
    """One mip level: rows top to bottom, tightly packed (RowPitch = width * bytes per texel)."""

    width: int
    height: int
    data: bytes


@dataclass(frozen=True)
class TextureSpec:
    """A Texture2D with a full-resource SRV bound to register ``t{slot}`` of every stage."""

    slot: int
    format: Format
    levels: tuple[TextureLevel, ...]
    source: str

    @property
    def width(self) -> int:
        return self.levels[0].width

    @property
    def height(self) -> int:
        return self.levels[0].height

    @property
    def mip_levels(self) -> int:
        return len(self.levels)

    def texels(self, level: int = 0) -> np.ndarray:
        """The level as a shader reads it, float32 ``(H, W, 4)``."""
        lv = self.levels[level]
        nbytes = format_info(self.format).bytes_per_element
        raw = np.frombuffer(lv.data, np.uint8).reshape(lv.height, lv.width, nbytes)
        return decode(self.format, raw)


@dataclass(frozen=True)
class SamplerSpec:
    """A sampler state bound to register ``s{slot}`` of every stage."""

    slot: int
    desc: SamplerDesc


@dataclass(frozen=True)
class DrawSpec:
    """One draw call with all the state it runs under.

    ``index_buffer`` set means DrawIndexedInstanced(index_count, instance_count, start_index,
    base_vertex, start_instance), else DrawInstanced(vertex_count, instance_count, start_vertex,
    start_instance).  ``vertex_buffer`` is None when the draw has no vertex data (SV_VertexID
    only).  ``cbuffers``/``textures``/``samplers`` map register numbers to what is bound there,
    for every stage.  ``rasterizer``, ``depth_stencil`` and ``blend`` are the pipeline's own
    state descriptors (CreateRasterizerState & co.); ``scissor`` is RSSetScissorRects' D3D11_RECT
    (left, top, right, bottom) when ``rasterizer.scissor_enable``; ``blend_factor`` is
    OMSetBlendState's (the sample mask is always 0xFFFFFFFF).

    ``render_target_views`` None means the frame's render targets (and then ``frame_depth``
    says whether the frame's depth buffer is bound); otherwise the draw renders into views of
    scene resources, ``depth_view`` its depth-stencil view.  ``resource_views`` are SRVs of
    scene resources by t# register, ``uavs`` the output merger's UAVs by u# register;
    ``stencil_ref`` is OMSetDepthStencilState's StencilRef.
    """

    vs: ShaderSpec
    ps: ShaderSpec | None
    gs: ShaderSpec | None
    defines: tuple[tuple[str, str], ...]
    nan_clamp: bool
    input_layout: tuple[InputElement, ...]
    vertex_buffer: VertexBufferSpec | None
    index_buffer: IndexBufferSpec | None
    topology: PrimitiveTopology
    vertex_count: int
    index_count: int
    instance_count: int
    start_vertex: int
    start_index: int
    base_vertex: int
    start_instance: int
    cbuffers: Mapping[int, CBufferSpec]
    textures: Mapping[int, TextureSpec]
    samplers: Mapping[int, SamplerSpec]
    rasterizer: RasterizerDesc
    scissor: tuple[int, int, int, int] | None
    depth_stencil: DepthStencilDesc
    blend: BlendDesc
    blend_factor: tuple[float, float, float, float]
    viewport: Viewport
    render_target_views: tuple[ViewSpec, ...] | None = None
    depth_view: ViewSpec | None = None
    frame_depth: bool = False
    resource_views: Mapping[int, ViewSpec] = field(default_factory=lambda: MappingProxyType({}))
    uavs: Mapping[int, UavSpec] = field(default_factory=lambda: MappingProxyType({}))
    stencil_ref: int = 0

    @property
    def indexed(self) -> bool:
        return self.index_buffer is not None

    @property
    def shaders(self) -> tuple[ShaderSpec, ...]:
        """The stages present, in pipeline order."""
        return tuple(s for s in (self.vs, self.gs, self.ps) if s is not None)


@dataclass(frozen=True)
class Scene:
    """A whole frame: targets cleared once, resources created with their initial contents, then
    every step in order: ``draws`` holds DrawSpec and DispatchSpec entries.  ``outputs`` names
    the resources read back after the frame (the render targets always are)."""

    render_targets: tuple[RenderTargetSpec, ...]
    depth_buffer: DepthBufferSpec | None
    draws: tuple[DrawSpec, ...]
    base_dir: Path
    file: Path | None = None
    description: str = ""
    resources: Mapping[str, ResourceSpec] = field(default_factory=lambda: MappingProxyType({}))
    outputs: tuple[str, ...] = ()

    @property
    def render_target(self) -> RenderTargetSpec:
        """The first (usually only) colour target."""
        return self.render_targets[0]

    @property
    def width(self) -> int:
        return self.render_targets[0].width

    @property
    def height(self) -> int:
        return self.render_targets[0].height


# --------------------------------------------------------------------------------------------
# JSON value readers (each takes the value and its key path)


class _Obj(dict):
    """A JSON object that remembers keys given twice (json keeps only the last)."""

    duplicates: tuple[str, ...] = ()


def _pairs_hook(pairs: list[tuple[str, Any]]) -> _Obj:
    obj = _Obj()
    dups = []
    for k, v in pairs:
        if k in obj:
            dups.append(k)
        obj[k] = v
    obj.duplicates = tuple(dups)
    return obj


def _obj(v: Any, path: str, allowed: Sequence[str], what: str = "an object") -> dict[str, Any]:
    if not isinstance(v, dict):
        _fail(path, f"expected {what}, got {_describe(v)}")
    for k in getattr(v, "duplicates", ()):
        _fail(_key(path, k), "this key is given twice in the same object; keep one")
    for k in v:
        if k not in allowed:
            _fail(_key(path, k), f"unknown key{_suggest(k, allowed)} "
                                 f"(allowed here: {', '.join(allowed)})")
    return v


def _bool(v: Any, path: str) -> bool:
    if not isinstance(v, bool):
        _fail(path, f"expected true or false, got {_describe(v)}")
    return v


def _num(v: Any, path: str, *, finite: bool = True) -> float:
    if isinstance(v, bool) or not isinstance(v, int | float):
        _fail(path, f"expected a number, got {_describe(v)}")
    f = float(v)
    if finite and not math.isfinite(f):
        _fail(path, f"expected a finite number, got {v!r}")
    return f


def _int(v: Any, path: str, lo: int | None = None, hi: int | None = None) -> int:
    if isinstance(v, float) and v.is_integer():
        v = int(v)
    if isinstance(v, bool) or not isinstance(v, int):
        _fail(path, f"expected an integer, got {_describe(v)}")
    if lo is not None and v < lo or hi is not None and v > hi:
        rng = (f"{lo}..{hi}" if lo is not None and hi is not None
               else f">= {lo}" if lo is not None else f"<= {hi}")
        _fail(path, f"{v} is out of range; expected {rng}")
    return v


def _str(v: Any, path: str) -> str:
    if not isinstance(v, str):
        _fail(path, f"expected a string, got {_describe(v)}")
    return v


def _list(v: Any, path: str, what: str = "a list") -> list[Any]:
    if not isinstance(v, list):
        _fail(path, f"expected {what}, got {_describe(v)}")
    return v


def _floats(v: Any, path: str, n: int | tuple[int, int], *, finite: bool = True) -> list[float]:
    lo, hi = (n, n) if isinstance(n, int) else n
    count = str(lo) if lo == hi else f"{lo} to {hi}"
    lst = _list(v, path, f"a list of {count} numbers")
    if not lo <= len(lst) <= hi:
        _fail(path, f"expected {count} numbers, got {len(lst)}")
    return [_num(x, _idx(path, i), finite=finite) for i, x in enumerate(lst)]


def _color(v: Any, path: str) -> tuple[float, float, float, float]:
    """An RGBA colour; three components mean alpha 1."""
    c = _floats(v, path, (3, 4))
    return (c[0], c[1], c[2], c[3] if len(c) == 4 else 1.0)


def _format(v: Any, path: str, allowed: Sequence[Format], what: str) -> Format:
    names = [f.dxgi_name for f in allowed]
    if not isinstance(v, str):
        _fail(path, f"expected a {what} format name ({', '.join(names)}), got {_describe(v)}")
    try:
        fmt = Format.parse(v)
    except ValueError:
        fmt = None
    if fmt not in allowed:
        key = v.strip().upper().removeprefix("DXGI_FORMAT_")
        _fail(path, f"{v!r} is not a {what} format the scene format supports; use one of "
                    f"{', '.join(names)}{_suggest(key, names)}")
    return fmt


def _slot(key: str, path: str, letter: str, count: int) -> int:
    m = re.fullmatch(rf"{letter}(\d+)", key)
    if m is None:
        _fail(path, f"register names are {letter}0..{letter}{count - 1}, got {key!r}")
    slot = int(m.group(1))
    if slot >= count:
        _fail(path, f"register {key} does not exist; D3D11 has {letter}0..{letter}{count - 1}")
    return slot


# --------------------------------------------------------------------------------------------
# keys

_SCENE_KEYS = ("render_target", "clear_color", "depth_buffer", "draws", "description",
               "resources", "outputs")
_DRAW_KEYS = ("shaders", "defines", "nan_clamp", "input_layout", "vertices", "indices",
              "index_format", "topology", "vertex_count", "index_count", "instance_count",
              "start_vertex", "start_index", "base_vertex", "start_instance", "cbuffers",
              "textures", "samplers", "rasterizer", "depth_stencil", "blend", "viewport",
              "render_targets", "depth_stencil_view", "uavs", "stencil_ref")
_MERGED_KEYS = ("shaders", "defines", "cbuffers", "textures", "samplers", "uavs")
_STAGES = ("vs", "ps", "gs")


@dataclass(frozen=True)
class _Given:
    """A draw key's value with the key path where the scene wrote it."""

    value: Any
    path: str


def _draw_inputs(top: dict[str, Any], entry: dict[str, Any] | None, entry_path: str
                 ) -> dict[str, _Given]:
    """Top-level draw keys as defaults, overridden by the draw entry.  Slot maps (shaders,
    defines, cbuffers, textures, samplers) merge slot by slot; null in a draw removes a slot."""
    out: dict[str, _Given] = {k: _Given(top[k], k) for k in _DRAW_KEYS if k in top}
    if entry is None:
        return out
    for k, v in entry.items():
        p = _key(entry_path, k)
        if k in _MERGED_KEYS and k in out:
            base = out[k]
            if not isinstance(base.value, dict):
                _obj(base.value, base.path, ())          # reports the top-level mistake
            if not isinstance(v, dict):
                _fail(p, f"expected an object, got {_describe(v)}")
            for dk in getattr(v, "duplicates", ()):
                _fail(_key(p, dk), "this key is given twice in the same object; keep one")
            merged: dict[str, _Given] = {
                sk: (sv if isinstance(sv, _Given) else _Given(sv, _key(base.path, sk)))
                for sk, sv in base.value.items()}
            for sk, sv in v.items():
                if sv is None:
                    merged.pop(sk, None)
                else:
                    merged[sk] = _Given(sv, _key(p, sk))
            out[k] = _Given(merged, p)
        else:
            out[k] = _Given(v, p)
    return out


def _items(g: _Given) -> list[tuple[str, Any, str]]:
    """(key, value, path) of a slot map, merged or as written."""
    if not isinstance(g.value, dict):
        _fail(g.path, f"expected an object, got {_describe(g.value)}")
    for k in getattr(g.value, "duplicates", ()):
        _fail(_key(g.path, k), "this key is given twice in the same object; keep one")
    out = []
    for k, v in g.value.items():
        if isinstance(v, _Given):
            out.append((k, v.value, v.path))
        elif v is not None:
            out.append((k, v, _key(g.path, k)))
    return out


# --------------------------------------------------------------------------------------------
# scene-level keys


def _render_targets(v: Any, path: str, clear: tuple[float, float, float, float]
                    ) -> tuple[RenderTargetSpec, ...]:
    if v is None:
        return (RenderTargetSpec(256, 256, Format.R8G8B8A8_UNORM, clear),)
    entries = v if isinstance(v, list) else [v]
    if not entries or len(entries) > _MAX_TARGETS:
        _fail(path, f"give 1 to {_MAX_TARGETS} render targets, got {len(entries)}")
    out = []
    for i, e in enumerate(entries):
        p = _idx(path, i) if isinstance(v, list) else path
        d = _obj(e, p, ("width", "height", "format", "clear"),
                 "an object like {\"width\": 256, \"height\": 256, \"format\": \"R8G8B8A8_UNORM\"}"
                 " (or a list of them)")
        w = _int(d.get("width", 256), _key(p, "width"), 1, _MAX_TEXTURE_SIZE)
        h = _int(d.get("height", 256), _key(p, "height"), 1, _MAX_TEXTURE_SIZE)
        fmt = (_format(d["format"], _key(p, "format"), RENDER_TARGET_FORMATS, "render-target")
               if "format" in d else Format.R8G8B8A8_UNORM)
        c = _floats(d["clear"], _key(p, "clear"), 4, finite=False) if "clear" in d else clear
        out.append(RenderTargetSpec(w, h, fmt, tuple(c)))
    first = out[0]
    for i, rt in enumerate(out[1:], 1):
        if (rt.width, rt.height) != (first.width, first.height):
            _fail(_idx(path, i), f"all render targets of a draw must have one size (D3D11 "
                                 f"OMSetRenderTargets); target 0 is {first.width}x{first.height}, "
                                 f"this one {rt.width}x{rt.height}")
    return tuple(out)


def _depth_buffer(v: Any, path: str) -> DepthBufferSpec | None:
    if v is None or v is False:
        return None
    if v is True:
        return DepthBufferSpec(Format.D32_FLOAT, 1.0)
    d = _obj(v, path, ("format", "clear", "clear_stencil"),
             "true, false or an object like {\"format\": \"D32_FLOAT\", \"clear\": 1.0}")
    fmt = (_format(d["format"], _key(path, "format"), DEPTH_FORMATS, "depth")
           if "format" in d else Format.D32_FLOAT)
    clear = _num(d.get("clear", 1.0), _key(path, "clear"))
    if not 0.0 <= clear <= 1.0:
        _fail(_key(path, "clear"), f"{clear} is outside the depth range 0..1")
    stencil = 0
    if "clear_stencil" in d:
        if fmt is not Format.D24_UNORM_S8_UINT:
            _fail(_key(path, "clear_stencil"), f"{fmt.dxgi_name} has no stencil; use "
                                               "\"format\": \"D24_UNORM_S8_UINT\"")
        stencil = _int(d["clear_stencil"], _key(path, "clear_stencil"), 0, 0xFF)
    return DepthBufferSpec(fmt, clear, stencil)


# --------------------------------------------------------------------------------------------
# shaders and defines

_PROFILE_RE = re.compile(r"(vs|ps|gs|cs)_(4_0|4_1|5_0)")
_IDENT_RE = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")


def _shaders(g: _Given | None, draw_path: str, base_dir: Path
             ) -> tuple[ShaderSpec, ShaderSpec | None, ShaderSpec | None]:
    if g is None:
        _fail(_key(draw_path, "shaders"), "missing; a draw needs at least a vertex shader: "
                                          "\"shaders\": {\"vs\": {\"file\": \"x.hlsl\"}}")
    found: dict[str, ShaderSpec] = {}
    for stage, v, p in _items(g):
        if stage not in _STAGES:
            _fail(p, f"unknown shader stage{_suggest(stage, _STAGES)} (stages: vs, ps, gs)")
        found[stage] = _shader(stage, v, p, base_dir)
    if "vs" not in found:
        _fail(_key(g.path, "vs"), "missing; every draw needs a vertex shader")
    return found["vs"], found.get("ps"), found.get("gs")


def _shader(stage: str, v: Any, path: str, base_dir: Path) -> ShaderSpec:
    d = _obj(v, path, ("file", "source", "entry", "profile"),
             f"an object like {{\"file\": \"x.hlsl\", \"entry\": \"main\", \"profile\": \"{stage}_5_0\"}}")
    entry = _str(d.get("entry", "main"), _key(path, "entry"))
    if not _IDENT_RE.fullmatch(entry):
        _fail(_key(path, "entry"), f"{entry!r} is not a function name")
    profile = _str(d.get("profile", f"{stage}_5_0"), _key(path, "profile"))
    m = _PROFILE_RE.fullmatch(profile)
    if m is None:
        _fail(_key(path, "profile"), f"{profile!r} is not a shader profile; use "
                                     f"{stage}_5_0, {stage}_4_1 or {stage}_4_0")
    if m.group(1) != stage:
        _fail(_key(path, "profile"), f"{profile!r} is a {m.group(1)} profile but this is the {stage} "
                                     f"shader; use {stage}_{m.group(2)}")
    if ("file" in d) == ("source" in d):
        _fail(path, "give exactly one of \"file\" (a path relative to the scene file) "
                    "and \"source\" (the HLSL text)")
    if "source" in d:
        return ShaderSpec(stage, entry, profile, _str(d["source"], _key(path, "source")), None,
                          None)
    file = _str(d["file"], _key(path, "file"))
    full = (base_dir / file).resolve()
    if not full.is_file():
        _fail(_key(path, "file"), f"no such file: {full}")
    try:
        text = full.read_text(encoding="utf-8-sig")
    except (OSError, UnicodeDecodeError) as exc:
        _fail(_key(path, "file"), f"cannot read {full}: {exc}")
    return ShaderSpec(stage, entry, profile, text, file, full)


def _defines(g: _Given | None) -> tuple[tuple[str, str], ...]:
    if g is None:
        return ()
    out = []
    for name, v, p in _items(g):
        if not _IDENT_RE.fullmatch(name):
            _fail(p, f"{name!r} is not a macro name")
        if isinstance(v, bool):
            text = "1" if v else "0"
        elif isinstance(v, int):
            text = str(v)
        elif isinstance(v, float):
            if not math.isfinite(v):
                _fail(p, "a macro value must be a finite number or a string")
            text = repr(v)
        elif isinstance(v, str):
            text = v
        else:
            _fail(p, f"a macro value is a string, number or boolean, got {_describe(v)}")
        out.append((name, text))
    return tuple(out)


# --------------------------------------------------------------------------------------------
# input layout, vertices, indices


def _input_layout(g: _Given | None) -> tuple[InputElement, ...]:
    if g is None:
        return ()
    lst = _list(g.value, g.path, "a list of input elements")
    out: list[InputElement] = []
    end = 0
    seen: dict[tuple[str, int], int] = {}
    names: set[str] = set()
    for i, e in enumerate(lst):
        p = _idx(g.path, i)
        d = _obj(e, p, ("semantic", "index", "format", "offset", "name"),
                 "an object like {\"semantic\": \"POSITION\", \"format\": \"R32G32B32_FLOAT\"}")
        if "semantic" not in d:
            _fail(p, "missing \"semantic\"")
        if "format" not in d:
            _fail(p, "missing \"format\" (e.g. \"R32G32B32_FLOAT\")")
        sem = _str(d["semantic"], _key(p, "semantic"))
        if not _IDENT_RE.fullmatch(sem):
            _fail(_key(p, "semantic"), f"{sem!r} is not a semantic name")
        m = re.fullmatch(r"(.*?[^0-9])([0-9]+)", sem)
        if m is not None:
            _fail(_key(p, "semantic"), f"a semantic name cannot end in a digit; write "
                                       f"\"semantic\": \"{m.group(1)}\", \"index\": {int(m.group(2))}")
        if sem.upper() in ("SV_VERTEXID", "SV_INSTANCEID"):
            _fail(_key(p, "semantic"), f"{sem} is generated by the input assembler; "
                                       "remove it from the input layout")
        index = _int(d.get("index", 0), _key(p, "index"), 0, _U32)
        fmt = _format(d["format"], _key(p, "format"), VERTEX_FORMATS, "vertex")
        size = format_info(fmt).bytes_per_element
        align = element_alignment(fmt)
        if "offset" in d:
            offset = _int(d["offset"], _key(p, "offset"), 0, 2047)
            if offset % align:
                _fail(_key(p, "offset"), f"{offset} is not a multiple of {align}, the alignment "
                                         f"of {fmt.dxgi_name}; leave \"offset\" out to append "
                                         "the element aligned")
        else:
            offset = (end + align - 1) // align * align
        if offset + size > 2048:                 # D3D11_IA_VERTEX_INPUT_STRUCTURE_ELEMENTS_COMPONENTS
            _fail(p, "the element ends past byte 2048, the largest vertex D3D11 fetches")
        for j, other in enumerate(out):
            if offset < other.offset + other.size and other.offset < offset + size:
                _fail(p, f"bytes {offset}..{offset + size - 1} overlap element {j} "
                         f"({other.semantic}{other.index}, bytes {other.offset}.."
                         f"{other.offset + other.size - 1})")
        key = (sem.upper(), index)
        if key in seen:
            _fail(p, f"{sem}{index} is already element {seen[key]}; give this one another "
                     "\"index\"")
        seen[key] = i
        name = None
        if "name" in d:
            name = _str(d["name"], _key(p, "name"))
            if name in names:
                _fail(_key(p, "name"), f"name {name!r} is used by another element")
            names.add(name)
        end = offset + size
        out.append(InputElement(sem, index, fmt, offset, size, name))
    return tuple(out)


def _vertex_value(v: Any, path: str, fmt: Format) -> list[float] | list[int]:
    info = format_info(fmt)
    n = info.component_count
    vals = [v] if n == 1 and not isinstance(v, list) else v
    if not isinstance(vals, list) or len(vals) != n:
        got = f"{len(vals)} values" if isinstance(vals, list) else _describe(v)
        _fail(path, f"{fmt.dxgi_name} takes {n} value{'s' if n > 1 else ''}, got {got}")
    kind = info.channels[0].kind.value
    out: list[Any] = []
    for i, x in enumerate(vals):
        p = _idx(path, i)
        if kind in ("UINT", "SINT"):
            bits = next(c.bits for c in info.channels if c.component == i)
            lo, hi = (0, (1 << bits) - 1) if kind == "UINT" else (-(1 << (bits - 1)), (1 << (bits - 1)) - 1)
            out.append(_int(x, p, lo, hi))
        elif kind in ("UNORM", "SNORM"):
            f = _num(x, p)
            lo = 0.0 if kind == "UNORM" else -1.0
            if not lo <= f <= 1.0:
                _fail(p, f"{f} is outside {lo:g}..1, the range of {fmt.dxgi_name}")
            out.append(f)
        else:
            out.append(_num(x, p, finite=False))
    return out


def _vertices(g: _Given | None, layout: tuple[InputElement, ...], layout_path: str
              ) -> VertexBufferSpec | None:
    if g is None:
        return None
    lst = _list(g.value, g.path, "a list of vertex objects")
    if not layout:
        _fail(g.path, f"vertices need an input layout to say how they are stored; add "
                      f"\"input_layout\" (missing at {layout_path})")
    stride = max(e.offset + e.size for e in layout)
    stride = (stride + 3) // 4 * 4
    lookups = []
    for e in layout:
        keys = [k for k in (e.name, f"{e.semantic}{e.index}",
                            e.semantic if e.index == 0 else None) if k is not None]
        lookups.append(keys)
    columns: list[list[Any]] = [[] for _ in layout]
    for vi, vert in enumerate(lst):
        p = _idx(g.path, vi)
        if not isinstance(vert, dict):
            _fail(p, f"expected a vertex object like {{\"POSITION\": [0, 0, 0]}}, got "
                     f"{_describe(vert)}")
        for k in getattr(vert, "duplicates", ()):
            _fail(_key(p, k), "this key is given twice in the same vertex; keep one")
        used: set[str] = set()
        for ei, (e, keys) in enumerate(zip(layout, lookups, strict=True)):
            hit = None
            for k in keys:
                exact = [vk for vk in vert if vk == k] if k == e.name else \
                    [vk for vk in vert if vk.upper() == k.upper()]
                if len(exact) > 1:
                    _fail(_key(p, exact[1]), f"{exact[0]!r} and {exact[1]!r} name the same "
                                             "attribute; keep one")
                if exact:
                    hit = exact[0]
                    break
            if hit is None:
                _fail(p, f"no value for input element {ei} ({e.semantic}{e.index}); give "
                         f"\"{keys[-1]}\": [...]")
            used.add(hit)
            columns[ei].append(_vertex_value(vert[hit], _key(p, hit), e.format))
        extra = [k for k in vert if k not in used]
        if extra:
            accepted = sorted({k for ks in lookups for k in ks})
            _fail(_key(p, extra[0]), f"no input element reads this attribute{_suggest(extra[0], accepted)} "
                                     f"(attributes: {', '.join(accepted)})")
    count = len(lst)
    buf = np.zeros((count, stride), np.uint8)
    for e, col in zip(layout, columns, strict=True):
        if count:
            raw = encode(e.format, np.asarray(col), float_rounding="nearest_even")
            buf[:, e.offset:e.offset + e.size] = raw.reshape(count, e.size)
    return VertexBufferSpec(buf.tobytes(), stride, count)


def _indices(g: _Given | None, fmt_g: _Given | None) -> IndexBufferSpec | None:
    if g is None:
        if fmt_g is not None:
            _fail(fmt_g.path, "index_format without indices; give \"indices\" or remove it")
        return None
    lst = _list(g.value, g.path, "a list of indices")
    fmt = None
    if fmt_g is not None:
        fmt = _format(fmt_g.value, fmt_g.path, (Format.R16_UINT, Format.R32_UINT), "index")
    raw: list[int | None] = []
    for i, x in enumerate(lst):
        if x == "cut":
            raw.append(None)
        else:
            if isinstance(x, str):
                _fail(_idx(g.path, i), f"{x!r} is not an index; use a number or \"cut\" "
                                       "(restarts a strip)")
            raw.append(_int(x, _idx(g.path, i), 0, _U32))
    if fmt is None:
        fmt = Format.R16_UINT if all(x is None or x < 0xFFFF for x in raw) else Format.R32_UINT
    cut = 0xFFFF if fmt is Format.R16_UINT else _U32
    values = tuple(cut if x is None else x for x in raw)
    for i, x in enumerate(values):
        if x > cut:
            _fail(_idx(g.path, i), f"{x} does not fit R16_UINT; use \"index_format\": \"R32_UINT\"")
    dtype = "<u2" if fmt is Format.R16_UINT else "<u4"
    return IndexBufferSpec(np.asarray(values, dtype).tobytes(), fmt, values)


def _topology(g: _Given | None) -> PrimitiveTopology:
    if g is None:
        return PrimitiveTopology.TRIANGLELIST
    names = [t.name.lower() for t in PrimitiveTopology if t is not PrimitiveTopology.UNDEFINED]
    if not isinstance(g.value, str):
        _fail(g.path, f"expected a topology name ({', '.join(names)}), got {_describe(g.value)}")
    try:
        topo = PrimitiveTopology.parse(g.value)
    except Exception:
        topo = PrimitiveTopology.UNDEFINED
    if topo is PrimitiveTopology.UNDEFINED:
        key = g.value.lower().removeprefix("d3d11_primitive_topology_")
        _fail(g.path, f"{g.value!r} is not a primitive topology; use one of "
                      f"{', '.join(names)}{_suggest(key, names)}")
    return topo


# --------------------------------------------------------------------------------------------
# constant buffers


def _register(entry: Any, path: str) -> list[bytes]:
    """One cbuffer entry -> its 16-byte registers."""
    if isinstance(entry, list):
        vals = _floats(entry, path, (1, 4), finite=False)
        return [np.asarray(vals + [0.0] * (4 - len(vals)), "<f4").tobytes()]
    if not isinstance(entry, dict):
        _fail(path, f"expected a register ([x, y, z, w], {{\"float4\": ...}}, {{\"uint4\": ...}}, "
                    f"{{\"int4\": ...}}) or {{\"matrix\": ...}}, got {_describe(entry)}; every "
                    "entry fills whole 16-byte registers")
    kinds = [k for k in ("float4", "uint4", "int4", "matrix") if k in entry]
    if len(kinds) != 1:
        _fail(path, "an entry is exactly one of {\"float4\": [...]}, {\"uint4\": [...]}, "
                    "{\"int4\": [...]}, {\"matrix\": [[...], ...], \"packing\": ...}")
    kind = kinds[0]
    if kind == "matrix":
        d = _obj(entry, path, ("matrix", "packing"))
        return _matrix(d["matrix"], _key(path, "matrix"), d.get("packing", "column_major"),
                       _key(path, "packing"))
    d = _obj(entry, path, (kind,))
    p = _key(path, kind)
    if kind == "float4":
        vals = _floats(d[kind], p, (1, 4), finite=False)
        return [np.asarray(vals + [0.0] * (4 - len(vals)), "<f4").tobytes()]
    lst = _list(d[kind], p, "a list of 1 to 4 integers")
    if not 1 <= len(lst) <= 4:
        _fail(p, f"expected 1 to 4 integers, got {len(lst)}")
    if kind == "uint4":
        ints = [_int(x, _idx(p, i), 0, _U32) for i, x in enumerate(lst)]
        return [np.asarray(ints + [0] * (4 - len(ints)), "<u4").tobytes()]
    ints = [_int(x, _idx(p, i), -(1 << 31), (1 << 31) - 1) for i, x in enumerate(lst)]
    return [np.asarray(ints + [0] * (4 - len(ints)), "<i4").tobytes()]


def _matrix(v: Any, path: str, packing: Any, packing_path: str) -> list[bytes]:
    rows = _list(v, path, "a list of matrix rows")
    if not 1 <= len(rows) <= 4:
        _fail(path, f"a matrix has 1 to 4 rows, got {len(rows)}")
    first = _list(rows[0], _idx(path, 0), "a row (list of numbers)")
    cols = len(first)
    if not 1 <= cols <= 4:
        _fail(_idx(path, 0), f"a matrix row has 1 to 4 numbers, got {cols}")
    m = np.array([_floats(r, _idx(path, i), cols, finite=False) for i, r in enumerate(rows)],
                 np.float32)
    if packing not in ("column_major", "row_major"):
        _fail(packing_path, f"packing is \"column_major\" (HLSL's default) or \"row_major\", "
                            f"got {_describe(packing)}{_suggest(str(packing), ['column_major', 'row_major'])}")
    # column_major: register i holds column i (r components); row_major: register i row i.
    regs = m.T if packing == "column_major" else m
    out = []
    for r in regs:
        out.append(np.concatenate([r, np.zeros(4 - len(r), np.float32)]).astype("<f4").tobytes())
    return out


def _cbuffers(g: _Given | None) -> Mapping[int, CBufferSpec]:
    if g is None:
        return MappingProxyType({})
    out: dict[int, CBufferSpec] = {}
    for name, v, p in _items(g):
        slot = _slot(name, p, "b", _CBUFFER_SLOTS)
        entries = _list(v, p, "a list of registers ([x, y, z, w] or {\"matrix\": ...})")
        regs: list[bytes] = []
        for i, e in enumerate(entries):
            regs.extend(_register(e, _idx(p, i)))
        if len(regs) * 16 > CBUFFER_BYTES:
            _fail(p, f"{len(regs)} registers do not fit in a constant buffer (at most "
                     f"{CBUFFER_BYTES // 16})")
        data = b"".join(regs)
        out[slot] = CBufferSpec(slot, data + bytes(CBUFFER_BYTES - len(data)), len(regs))
    return MappingProxyType(dict(sorted(out.items())))


# --------------------------------------------------------------------------------------------
# textures

_PATTERNS: dict[str, tuple[str, ...]] = {
    "checker": ("cell", "colors"),
    "gradient": (),
    "solid": ("color",),
}


def generate_pattern(pattern: str, width: int, height: int, *, cell: int = 8,
                     colors: Sequence[Sequence[float]] = ((1, 1, 1, 1), (0, 0, 0, 1)),
                     color: Sequence[float] = (1, 1, 1, 1)) -> np.ndarray:
    """A generated texture's texel values, float64 ``(height, width, 4)``, texel (0, 0) at the
    top-left, exactly as docs/scene-format.md defines them."""
    y, x = np.mgrid[0:height, 0:width]
    if pattern == "checker":
        c = np.asarray(colors, np.float64)
        return np.where(((x // cell + y // cell) % 2 == 0)[..., None], c[0], c[1])
    if pattern == "gradient":
        u, v = (x + 0.5) / width, (y + 0.5) / height
        return np.stack([u, v, 1.0 - u, np.ones_like(u)], axis=-1)
    if pattern == "solid":
        return np.broadcast_to(np.asarray(color, np.float64), (height, width, 4)).copy()
    raise ValueError(f"unknown pattern {pattern!r}")


def _texture_file(d: dict[str, Any], path: str, base_dir: Path, fmt: Format) -> np.ndarray:
    """Texel values (H, W, 4) float64, or uint8 codes (H, W, 4) for 8-bit formats."""
    file = _str(d["file"], _key(path, "file"))
    full = (base_dir / file).resolve()
    p = _key(path, "file")
    if not full.is_file():
        _fail(p, f"no such file: {full}")
    suffix = full.suffix.lower()
    if suffix == ".png":
        from PIL import Image, UnidentifiedImageError

        try:
            with Image.open(full) as im:
                codes = np.asarray(im.convert("RGBA"), np.uint8)
        except (OSError, UnidentifiedImageError) as exc:
            _fail(p, f"cannot read {full} as PNG: {exc}")
        return codes
    if suffix == ".npy":
        try:
            arr = np.load(full, allow_pickle=False)
        except (OSError, ValueError) as exc:
            _fail(p, f"cannot read {full} as .npy: {exc}")
        if arr.ndim == 2:
            arr = arr[..., None]
        if arr.ndim != 3 or not 1 <= arr.shape[2] <= 4 or 0 in arr.shape:
            _fail(p, f"a .npy texture is (height, width) or (height, width, 1..4), got shape "
                     f"{arr.shape}")
        if arr.dtype == np.uint8:
            vals = arr.astype(np.float64) / 255.0
        elif np.issubdtype(arr.dtype, np.floating):
            vals = arr.astype(np.float64)
        else:
            _fail(p, f"a .npy texture holds uint8 codes or floats, got dtype {arr.dtype}")
        out = np.zeros(arr.shape[:2] + (4,), np.float64)
        out[..., 3] = 1.0
        out[..., :arr.shape[2]] = vals
        if arr.dtype == np.uint8 and format_info(fmt).bytes_per_element == 4:
            codes = np.zeros(arr.shape[:2] + (4,), np.uint8)
            codes[..., 3] = 255
            codes[..., :arr.shape[2]] = arr
            return codes
        return out
    _fail(p, f"texture files are .png or .npy, got {full.name!r}")


def _encode_texels(fmt: Format, texels: np.ndarray) -> np.ndarray:
    """Values or (for 8-bit formats) uint8 RGBA codes -> element bytes (H, W, bpe)."""
    if texels.dtype == np.uint8:
        if fmt is Format.B8G8R8A8_UNORM:
            return texels[..., [2, 1, 0, 3]].copy()
        if format_info(fmt).bytes_per_element == 4:
            return texels.copy()
        texels = texels.astype(np.float64) / 255.0
    return encode(fmt, texels, float_rounding="nearest_even")


def _mip_chain(fmt: Format, level0: np.ndarray, count: int) -> list[np.ndarray]:
    """Box-filtered mips: each texel of level k+1 is the mean of the 2x2 texels of level k
    (decoded, so sRGB averages in linear), the second row/column clamped for odd sizes."""
    levels = [level0]
    for _ in range(1, count):
        prev = decode(fmt, levels[-1]).astype(np.float64)
        h, w = prev.shape[:2]
        nh, nw = max(1, h // 2), max(1, w // 2)
        ys = np.minimum(np.arange(nh) * 2, h - 1)
        xs = np.minimum(np.arange(nw) * 2, w - 1)
        ys1, xs1 = np.minimum(ys + 1, h - 1), np.minimum(xs + 1, w - 1)
        avg = (prev[ys][:, xs] + prev[ys][:, xs1] + prev[ys1][:, xs] + prev[ys1][:, xs1]) / 4
        levels.append(encode(fmt, avg, float_rounding="nearest_even"))
    return levels


def _texture(slot: int, v: Any, path: str, base_dir: Path) -> TextureSpec:
    if not isinstance(v, dict):
        _fail(path, f"expected {{\"file\": ...}} or {{\"pattern\": ...}}, got {_describe(v)}")
    if ("file" in v) == ("pattern" in v):
        _fail(path, "give exactly one of \"file\" (.png or .npy) and \"pattern\" "
                    f"({', '.join(_PATTERNS)})")
    common = ("format", "mip_levels")
    if "file" in v:
        d = _obj(v, path, ("file",) + common)
    else:
        pat = v["pattern"]
        if pat not in _PATTERNS:
            _fail(_key(path, "pattern"), f"unknown pattern {_describe(pat)}; patterns are "
                                         f"{', '.join(_PATTERNS)}{_suggest(str(pat), list(_PATTERNS))}")
        d = _obj(v, path, ("pattern", "size") + common + _PATTERNS[pat])
    fmt = (_format(d["format"], _key(path, "format"), TEXTURE_FORMATS, "texture")
           if "format" in d else Format.R8G8B8A8_UNORM)
    if "file" in d:
        texels = _texture_file(d, path, base_dir, fmt)
        source = f"file {d['file']}"
    else:
        pat = d["pattern"]
        size = [64, 64]
        if "size" in d:
            lst = _list(d["size"], _key(path, "size"), "[width, height]")
            if len(lst) != 2:
                _fail(_key(path, "size"), f"expected [width, height], got {len(lst)} numbers")
            size = [_int(x, _idx(_key(path, "size"), i), 1, _MAX_TEXTURE_SIZE)
                    for i, x in enumerate(lst)]
        kw: dict[str, Any] = {}
        if "cell" in d:
            kw["cell"] = _int(d["cell"], _key(path, "cell"), 1, _MAX_TEXTURE_SIZE)
        if "colors" in d:
            cl = _list(d["colors"], _key(path, "colors"), "a list of two colours")
            if len(cl) != 2:
                _fail(_key(path, "colors"), f"a checker has two colours, got {len(cl)}")
            kw["colors"] = [_color(c, _idx(_key(path, "colors"), i)) for i, c in enumerate(cl)]
        if "color" in d:
            kw["color"] = _color(d["color"], _key(path, "color"))
        texels = generate_pattern(pat, size[0], size[1], **kw)
        source = f"pattern {pat}"
    h, w = texels.shape[:2]
    full = max(w, h).bit_length()
    mips = _int(d.get("mip_levels", 1), _key(path, "mip_levels"), 0, full)
    level0 = _encode_texels(fmt, texels)
    levels = _mip_chain(fmt, level0, mips or full)
    return TextureSpec(slot, fmt, tuple(TextureLevel(lv.shape[1], lv.shape[0], lv.tobytes())
                                        for lv in levels), source)


def _textures(g: _Given | None, base_dir: Path, resources: Mapping[str, ResourceSpec]
              ) -> tuple[Mapping[int, TextureSpec], Mapping[int, ViewSpec]]:
    """t# -> textures the scene uploads, and t# -> SRVs of named resources
    ({"resource": name, ...})."""
    if g is None:
        return MappingProxyType({}), MappingProxyType({})
    out, views = {}, {}
    for name, v, p in _items(g):
        slot = _slot(name, p, "t", _TEXTURE_SLOTS)
        if isinstance(v, dict) and "resource" in v:
            views[slot] = _view(v, p, "shader_resource", resources)[0]
        else:
            out[slot] = _texture(slot, v, p, base_dir)
    return (MappingProxyType(dict(sorted(out.items()))),
            MappingProxyType(dict(sorted(views.items()))))


# --------------------------------------------------------------------------------------------
# samplers

_SAMPLER_KEYS = ("filter", "min_filter", "mag_filter", "mip_filter", "address", "address_u",
                 "address_v", "address_w", "border_color", "max_anisotropy", "mip_lod_bias",
                 "min_lod", "max_lod", "comparison")
_ADDRESS_NAMES = ("wrap", "clamp", "mirror", "border", "mirror_once")


def _filter_type(v: Any, path: str) -> FilterType:
    if v not in ("point", "linear"):
        _fail(path, f"expected \"point\" or \"linear\", got {_describe(v)}"
                    f"{_suggest(str(v), ['point', 'linear'])}")
    return FilterType.POINT if v == "point" else FilterType.LINEAR


def _sampler(slot: int, v: Any, path: str) -> SamplerSpec:
    d = _obj(v, path, _SAMPLER_KEYS)
    kw: dict[str, Any] = {}
    parts = [FilterType.LINEAR] * 3
    aniso = False
    if "filter" in d:
        f = d["filter"]
        p = _key(path, "filter")
        if f in ("point", "linear"):
            parts = [_filter_type(f, p)] * 3
        elif f == "anisotropic":
            aniso = True
        else:
            try:
                full = Filter.parse(_str(f, p))
            except ValueError:
                _fail(p, f"{f!r} is not a filter; use \"point\", \"linear\", \"anisotropic\" or "
                         "a D3D11_FILTER name like MIN_MAG_LINEAR_MIP_POINT")
            if full.reduction != FilterReductionType.STANDARD:
                _fail(p, f"{f!r} is a comparison/min/max filter; use a basic filter and "
                         "\"comparison\": \"LESS_EQUAL\" for comparison sampling")
            aniso = full.is_anisotropic
            parts = [full.min_filter, full.mag_filter, full.mip_filter]
    for i, k in enumerate(("min_filter", "mag_filter", "mip_filter")):
        if k in d:
            if aniso:
                _fail(_key(path, k), "an anisotropic filter has no separate min/mag/mip filters")
            parts[i] = _filter_type(d[k], _key(path, k))
    reduction = FilterReductionType.STANDARD
    if "comparison" in d:
        p = _key(path, "comparison")
        try:
            kw["comparison_func"] = ComparisonFunc.parse(_str(d["comparison"], p))
        except ValueError:
            _fail(p, f"{d['comparison']!r} is not a comparison function; use one of "
                     f"{', '.join(f.name for f in list(ComparisonFunc)[:8])}")
        reduction = FilterReductionType.COMPARISON
    kw["filter"] = Filter.encode(*parts, reduction=reduction, anisotropic=aniso)
    address = {}
    if "address" in d:
        address = dict.fromkeys("uvw", (d["address"], _key(path, "address")))
    for axis in "uvw":
        k = f"address_{axis}"
        if k in d:
            address[axis] = (d[k], _key(path, k))
    for axis, (a, p) in address.items():
        if a not in _ADDRESS_NAMES:
            _fail(p, f"expected one of {', '.join(_ADDRESS_NAMES)}, got {_describe(a)}"
                     f"{_suggest(str(a), _ADDRESS_NAMES)}")
        kw[f"address_{axis}"] = TextureAddressMode.parse(a)
    if "border_color" in d:
        kw["border_color"] = _floats(d["border_color"], _key(path, "border_color"), 4)
    if "max_anisotropy" in d:
        kw["max_anisotropy"] = _int(d["max_anisotropy"], _key(path, "max_anisotropy"), 1, 16)
    if "mip_lod_bias" in d:
        bias = _num(d["mip_lod_bias"], _key(path, "mip_lod_bias"))
        if not -16.0 <= bias <= 15.99:
            _fail(_key(path, "mip_lod_bias"), f"{bias} is outside D3D11's -16..15.99")
        kw["mip_lod_bias"] = bias
    for k in ("min_lod", "max_lod"):
        if k in d:
            kw[k] = _num(d[k], _key(path, k))
    try:
        desc = SamplerDesc(**kw)
    except ValueError as exc:                               # pragma: no cover - checked above
        _fail(path, str(exc))
    return SamplerSpec(slot, desc)


def _samplers(g: _Given | None) -> Mapping[int, SamplerSpec]:
    if g is None:
        return MappingProxyType({})
    out = {}
    for name, v, p in _items(g):
        slot = _slot(name, p, "s", _SAMPLER_SLOTS)
        out[slot] = _sampler(slot, v, p)
    return MappingProxyType(dict(sorted(out.items())))


# --------------------------------------------------------------------------------------------
# fixed-function state


def _rasterizer(g: _Given | None) -> tuple[RasterizerDesc, tuple[int, int, int, int] | None]:
    if g is None:
        return RasterizerDesc(), None
    path = g.path
    d = _obj(g.value, path, ("cull", "front_counter_clockwise", "fill", "scissor", "depth_bias",
                             "depth_bias_clamp", "slope_scaled_depth_bias", "depth_clip"))
    kw: dict[str, Any] = {}
    if "cull" in d:
        kw["cull_mode"] = _enum(CullMode, d["cull"], _key(path, "cull"), "D3D11_CULL_")
    if "fill" in d:
        kw["fill_mode"] = _enum(FillMode, d["fill"], _key(path, "fill"), "D3D11_FILL_")
    if "front_counter_clockwise" in d:
        kw["front_counter_clockwise"] = _bool(d["front_counter_clockwise"],
                                              _key(path, "front_counter_clockwise"))
    if "depth_bias" in d:
        kw["depth_bias"] = _int(d["depth_bias"], _key(path, "depth_bias"), -(1 << 31), (1 << 31) - 1)
    for k in ("depth_bias_clamp", "slope_scaled_depth_bias"):
        if k in d:
            kw[k] = _num(d[k], _key(path, k))
    if "depth_clip" in d:
        kw["depth_clip_enable"] = _bool(d["depth_clip"], _key(path, "depth_clip"))
    rect = None
    if d.get("scissor") is not None:
        p = _key(path, "scissor")
        lst = _list(d["scissor"], p, "[x, y, width, height] or null")
        if len(lst) != 4:
            _fail(p, f"expected [x, y, width, height], got {len(lst)} numbers")
        x, y = (_int(lst[i], _idx(p, i), -(1 << 31), (1 << 31) - 1) for i in range(2))
        w, h = (_int(lst[i], _idx(p, i), 0, 1 << 30) for i in range(2, 4))
        kw["scissor_enable"] = True
        rect = (x, y, x + w, y + h)
    return RasterizerDesc(**kw), rect


_STENCIL_FACE_KEYS = ("stencil_fail_op", "stencil_depth_fail_op", "stencil_pass_op",
                      "stencil_func")
_DEPTH_STENCIL_KEYS = ("depth_enable", "depth_write", "depth_func", "stencil_enable",
                       "stencil_read_mask", "stencil_write_mask", "front_face", "back_face")


def _stencil_face(v: Any, path: str) -> DepthStencilOpDesc:
    """D3D11_DEPTH_STENCILOP_DESC; keys not given keep CD3D11's KEEP/KEEP/KEEP/ALWAYS."""
    d = _obj(v, path, _STENCIL_FACE_KEYS,
             "an object like {\"stencil_pass_op\": \"REPLACE\", \"stencil_func\": \"ALWAYS\"}")
    kw: dict[str, Any] = {k: _enum(StencilOp, d[k], _key(path, k), "D3D11_STENCIL_OP_")
                          for k in _STENCIL_FACE_KEYS[:3] if k in d}
    if "stencil_func" in d:
        kw["stencil_func"] = _enum(ComparisonFunc, d["stencil_func"], _key(path, "stencil_func"),
                                   "D3D11_COMPARISON_")
    return DepthStencilOpDesc(**kw)


def _depth_stencil(g: _Given | None, depth_format: Format | None) -> DepthStencilDesc:
    """D3D11_DEPTH_STENCIL_DESC; ``depth_format`` is the bound depth-stencil view's (None: no
    view, so the depth test is off by default and cannot be turned on)."""
    has_depth = depth_format is not None
    if g is None:
        return DepthStencilDesc(depth_enable=has_depth)
    path = g.path
    d = _obj(g.value, path, _DEPTH_STENCIL_KEYS)
    enable = has_depth
    if "depth_enable" in d:
        enable = _bool(d["depth_enable"], _key(path, "depth_enable"))
        if enable and not has_depth:
            _fail(_key(path, "depth_enable"), "the depth test needs a depth buffer; add "
                                              "\"depth_buffer\": true at the top level (or a "
                                              "\"depth_stencil_view\" to the draw)")
    write = _bool(d.get("depth_write", True), _key(path, "depth_write"))
    func = ComparisonFunc.LESS
    if "depth_func" in d:
        func = _enum(ComparisonFunc, d["depth_func"], _key(path, "depth_func"),
                     "D3D11_COMPARISON_")
    stencil = False
    if "stencil_enable" in d:
        stencil = _bool(d["stencil_enable"], _key(path, "stencil_enable"))
        if stencil and depth_format is not Format.D24_UNORM_S8_UINT:
            have = "no depth buffer" if depth_format is None else depth_format.dxgi_name
            _fail(_key(path, "stencil_enable"), f"the stencil test needs a depth buffer with "
                                                f"stencil bits (D24_UNORM_S8_UINT), this draw "
                                                f"has {have}")
    masks = {k: _int(d[k], _key(path, k), 0, 0xFF)
             for k in ("stencil_read_mask", "stencil_write_mask") if k in d}
    faces = {k: _stencil_face(d[k], _key(path, k)) for k in ("front_face", "back_face") if k in d}
    return DepthStencilDesc(depth_enable=enable,
                            depth_write_mask=DepthWriteMask.ALL if write else DepthWriteMask.ZERO,
                            depth_func=func, stencil_enable=stencil, **masks, **faces)


_PRESETS = {
    "opaque": RenderTargetBlendDesc(),
    "alpha": RenderTargetBlendDesc(True, Blend.SRC_ALPHA, Blend.INV_SRC_ALPHA, BlendOp.ADD,
                                   Blend.ONE, Blend.INV_SRC_ALPHA, BlendOp.ADD),
    "additive": RenderTargetBlendDesc(True, Blend.ONE, Blend.ONE, BlendOp.ADD,
                                      Blend.ONE, Blend.ONE, BlendOp.ADD),
    "premultiplied": RenderTargetBlendDesc(True, Blend.ONE, Blend.INV_SRC_ALPHA, BlendOp.ADD,
                                           Blend.ONE, Blend.INV_SRC_ALPHA, BlendOp.ADD),
}
_BLEND_KEYS = ("enable", "src", "dst", "op", "src_alpha", "dst_alpha", "op_alpha", "write_mask",
               "blend_factor")
_COLOR_FACTORS = (Blend.SRC_COLOR, Blend.INV_SRC_COLOR, Blend.DEST_COLOR, Blend.INV_DEST_COLOR)
_DUAL_SOURCE = ("SRC1_COLOR", "INV_SRC1_COLOR", "SRC1_ALPHA", "INV_SRC1_ALPHA")


def _write_mask(v: Any, path: str) -> ColorWriteEnable:
    if isinstance(v, int) and not isinstance(v, bool):
        return ColorWriteEnable(_int(v, path, 0, 15))
    s = _str(v, path).upper()
    if any(c not in "RGBA" for c in s) or len(set(s)) != len(s):
        _fail(path, f"a write mask is a string of the channels written, like \"RGBA\" or "
                    f"\"RGB\" (\"\" writes none), got {v!r}")
    return ColorWriteEnable(sum(bit for c, bit in zip("RGBA", (1, 2, 4, 8), strict=True)
                                if c in s))


def _target_blend(v: Any, path: str) -> tuple[RenderTargetBlendDesc, tuple[float, ...] | None]:
    if isinstance(v, str):
        if v not in _PRESETS:
            _fail(path, f"unknown blend preset {v!r}; presets are {', '.join(_PRESETS)}"
                        f"{_suggest(v, list(_PRESETS))}, or give an object with src/dst/op")
        return _PRESETS[v], None
    d = _obj(v, path, _BLEND_KEYS, "a preset name (\"opaque\", \"alpha\", \"additive\") "
                                   "or an object with src, dst, op, ...")
    kw: dict[str, Any] = {}
    for k, attr, cls, prefix in (
            ("src", "src_blend", Blend, "D3D11_BLEND_"), ("dst", "dest_blend", Blend, "D3D11_BLEND_"),
            ("op", "blend_op", BlendOp, "D3D11_BLEND_OP_"),
            ("src_alpha", "src_blend_alpha", Blend, "D3D11_BLEND_"),
            ("dst_alpha", "dest_blend_alpha", Blend, "D3D11_BLEND_"),
            ("op_alpha", "blend_op_alpha", BlendOp, "D3D11_BLEND_OP_")):
        if k in d:
            val = _enum(cls, d[k], _key(path, k), prefix, _DUAL_SOURCE)
            if k in ("src_alpha", "dst_alpha") and val in _COLOR_FACTORS:
                fix = val.name.replace("COLOR", "ALPHA")
                _fail(_key(path, k), f"{val.name} is not allowed for alpha (D3D11 "
                                     f"CreateBlendState rejects it); use {fix}")
            kw[attr] = val
    given = bool(kw)
    kw["blend_enable"] = _bool(d["enable"], _key(path, "enable")) if "enable" in d else given
    if "write_mask" in d:
        kw["render_target_write_mask"] = _write_mask(d["write_mask"], _key(path, "write_mask"))
    factor = None
    if "blend_factor" in d:
        factor = tuple(_floats(d["blend_factor"], _key(path, "blend_factor"), 4))
    return RenderTargetBlendDesc(**kw), factor


def _blend(g: _Given | None, targets: int) -> tuple[BlendDesc, tuple[float, float, float, float]]:
    default_factor = (1.0, 1.0, 1.0, 1.0)
    if g is None:
        return BlendDesc(), default_factor
    if not isinstance(g.value, list):
        spec, factor = _target_blend(g.value, g.path)
        return BlendDesc(render_target=(spec,) * 8), factor or default_factor
    entries = g.value
    if len(entries) != targets:
        _fail(g.path, f"a list gives one blend state per render target: {targets} expected, "
                      f"got {len(entries)} (or give one state for all)")
    specs = []
    factor = None
    for i, e in enumerate(entries):
        s, f = _target_blend(e, _idx(g.path, i))
        if f is not None:
            if factor is not None and f != factor:
                _fail(_key(_idx(g.path, i), "blend_factor"),
                      "there is one blend factor per draw (OMSetBlendState); give the same one")
            factor = f
        specs.append(s)
    independent = len(set(specs)) > 1
    return (BlendDesc(independent_blend_enable=independent, render_target=tuple(specs)),
            factor or default_factor)


def _viewport(g: _Given | None, size: tuple[int, int]) -> Viewport:
    """D3D11_VIEWPORT; ``size`` is the bound targets' (width, height), the default extent."""
    if g is None:
        return Viewport(0.0, 0.0, float(size[0]), float(size[1]), 0.0, 1.0)
    path = g.path
    d = _obj(g.value, path, ("x", "y", "width", "height", "min_depth", "max_depth"))
    vals = {k: _num(d[k], _key(path, k)) for k in d}
    vp = dict(x=0.0, y=0.0, width=float(size[0]), height=float(size[1]), min_depth=0.0,
              max_depth=1.0) | vals
    for k in ("width", "height"):
        if vp[k] < 0:
            _fail(_key(path, k), f"{vp[k]} is negative; a viewport extent is >= 0")
    for k in ("min_depth", "max_depth"):
        if not 0.0 <= vp[k] <= 1.0:
            _fail(_key(path, k), f"{vp[k]} is outside 0..1")
    if vp["min_depth"] > vp["max_depth"]:
        _fail(_key(path, "min_depth"), f"min_depth {vp['min_depth']} is above max_depth "
                                       f"{vp['max_depth']}")
    try:
        return Viewport(vp["x"], vp["y"], vp["width"], vp["height"], vp["min_depth"],
                        vp["max_depth"])
    except ValueError as exc:
        _fail(path, str(exc))


# --------------------------------------------------------------------------------------------
# named resources (texture arrays, cubes, depth textures, structured buffers) and their views

RESOURCE_FORMATS = RENDER_TARGET_FORMATS + (
    Format.R32_FLOAT, Format.R16_UNORM, Format.R32_UINT, Format.R32G32B32A32_UINT) + DEPTH_FORMATS
_DEPTH_TYPELESS = {Format.D32_FLOAT: (Format.R32_TYPELESS, Format.R32_FLOAT),
                   Format.D16_UNORM: (Format.R16_TYPELESS, Format.R16_UNORM),
                   Format.D24_UNORM_S8_UINT: (Format.R24G8_TYPELESS, Format.R24_UNORM_X8_TYPELESS)}
"""A depth texture that is also read by shaders is created typeless (D3D11 cannot make an SRV of
a D* format): the typeless family and the SRV format of each depth format."""
_RESOURCE_KEYS = {
    "texture2d": ("type", "width", "height", "array_size", "cube", "format", "clear",
                  "clear_stencil"),
    "structured_buffer": ("type", "stride", "count", "counter", "clear"),
}
_MAX_ARRAY = 2048                  # D3D11_REQ_TEXTURE2D_ARRAY_AXIS_DIMENSION
_UAV_SLOTS = 8                     # D3D11_PS_CS_UAV_REGISTER_COUNT


@dataclass(frozen=True)
class ResourceSpec:
    """A resource the steps of a scene share by name: a Texture2D (colour or depth, array
    slices, TEXTURECUBE) or a structured buffer (``stride`` bytes x ``count``, optionally with a
    hidden counter).  ``clear`` is the initial contents: a texel value as a shader reads it
    (depth formats: (depth, stencil)), for buffers the 32-bit word every word starts as.
    ``bind`` is the union of the ways the scene binds it ("render_target", "depth_stencil",
    "shader_resource", "unordered_access"): its D3D11 BindFlags."""

    name: str
    kind: str
    format: Format | None
    width: int
    height: int
    array_size: int
    cube: bool
    stride: int
    count: int
    counter: bool
    clear: tuple[float, ...]
    bind: frozenset[str] = frozenset()

    @property
    def is_depth(self) -> bool:
        return self.format in DEPTH_FORMATS

    @property
    def texture_format(self) -> Format | None:
        """The format the Texture2D is created with (typeless for a sampled depth texture)."""
        if self.is_depth and "shader_resource" in self.bind:
            return _DEPTH_TYPELESS[self.format][0]
        return self.format

    def view_format(self, use: str) -> Format | None:
        """The view format of a ``use`` ("shader_resource", "depth_stencil", ...) view."""
        if self.is_depth and use == "shader_resource":
            return _DEPTH_TYPELESS[self.format][1]
        return self.format

    def initial_slice(self) -> bytes:
        """One array slice (or the whole buffer) filled with ``clear``."""
        if self.kind == "structured_buffer":
            return np.full(self.stride * self.count // 4, int(self.clear[0]), "<u4").tobytes()
        if self.is_depth:
            texel = encode_depth_stencil(self.format, np.float32(self.clear[0]), int(self.clear[1]))
        else:
            texel = encode(self.format, np.asarray([self.clear]))
        return np.tile(np.asarray(texel, np.uint8).reshape(1, -1),
                       (self.width * self.height, 1)).tobytes()


@dataclass(frozen=True)
class ViewSpec:
    """A view of a scene resource: mip 0, array slices ``first_slice`` .. ``first_slice +
    array_size - 1`` (buffers: every element).  ``dimension`` is the D3D11 view dimension:
    TEXTURE2D, TEXTURE2DARRAY, TEXTURECUBE or BUFFER."""

    resource: str
    dimension: str
    first_slice: int
    array_size: int


@dataclass(frozen=True)
class UavSpec:
    """A UAV bound to register ``u{slot}``; ``initial_count`` is pUAVInitialCounts' entry
    (-1 keeps the hidden counter; a counter's first binding in the frame defaults to 0)."""

    slot: int
    view: ViewSpec
    initial_count: int


def _resources(v: Any, path: str) -> dict[str, ResourceSpec]:
    if v is None:
        return {}
    d = _obj(v, path, tuple(v) if isinstance(v, dict) else (),
             "an object of named resources like {\"shadow\": {\"type\": \"texture2d\", ...}}")
    out = {}
    for name, spec in d.items():
        p = _key(path, name)
        if not _IDENT_RE.fullmatch(name):
            _fail(p, f"{name!r} is not a resource name (letters, digits, _)")
        out[name] = _resource(name, spec, p)
    return out


def _resource(name: str, v: Any, path: str) -> ResourceSpec:
    if not isinstance(v, dict) or "type" not in v:
        _fail(path, "expected an object with \"type\": \"texture2d\" or \"structured_buffer\"")
    kind = v["type"]
    if kind not in _RESOURCE_KEYS:
        _fail(_key(path, "type"), f"unknown resource type {_describe(kind)}; use texture2d or "
                                  f"structured_buffer{_suggest(str(kind), list(_RESOURCE_KEYS))}")
    d = _obj(v, path, _RESOURCE_KEYS[kind])
    if kind == "structured_buffer":
        stride = _int(d.get("stride", 4), _key(path, "stride"), 4, 2048)
        if stride % 4:
            _fail(_key(path, "stride"), f"{stride} is not a multiple of 4; a structured "
                                        "buffer's StructureByteStride is")
        count = _int(d.get("count", 1), _key(path, "count"), 1, (1 << 27) // stride)
        counter = _bool(d.get("counter", False), _key(path, "counter"))
        word = _int(d.get("clear", 0), _key(path, "clear"), 0, _U32)
        return ResourceSpec(name, kind, None, 0, 0, 1, False, stride, count, counter, (word,))
    w = _int(d.get("width", 256), _key(path, "width"), 1, _MAX_TEXTURE_SIZE)
    h = _int(d.get("height", 256), _key(path, "height"), 1, _MAX_TEXTURE_SIZE)
    cube = _bool(d.get("cube", False), _key(path, "cube"))
    slices = _int(d.get("array_size", 6 if cube else 1), _key(path, "array_size"), 1, _MAX_ARRAY)
    if cube and (slices % 6 or w != h):
        _fail(_key(path, "cube"), f"a TEXTURECUBE is square with a multiple of 6 slices; this "
                                  f"one is {w}x{h} with {slices}")
    fmt = (_format(d["format"], _key(path, "format"), RESOURCE_FORMATS, "resource")
           if "format" in d else Format.R8G8B8A8_UNORM)
    if fmt in DEPTH_FORMATS:
        depth = _num(d.get("clear", 1.0), _key(path, "clear"))
        if not 0.0 <= depth <= 1.0:
            _fail(_key(path, "clear"), f"{depth} is outside the depth range 0..1")
        stencil = _int(d.get("clear_stencil", 0), _key(path, "clear_stencil"), 0, 0xFF)
        clear: tuple[float, ...] = (depth, stencil)
    else:
        if "clear_stencil" in d:
            _fail(_key(path, "clear_stencil"), f"{fmt.dxgi_name} has no stencil")
        kind_name = format_info(fmt).channels[0].kind.value
        p = _key(path, "clear")
        if kind_name == "UINT":
            lst = _list(d.get("clear", [0]), p, "a list of 1 to 4 integers")
            if not 1 <= len(lst) <= 4:
                _fail(p, f"expected 1 to 4 integers, got {len(lst)}")
            vals = [_int(x, _idx(p, i), 0, _U32) for i, x in enumerate(lst)]
        else:
            vals = _floats(d.get("clear", [0.0]), p, (1, 4), finite=False)
        clear = tuple(vals + [0] * (4 - len(vals)))
    return ResourceSpec(name, kind, fmt, w, h, slices, cube, 0, 0, False, clear)


_VIEW_KEYS = ("resource", "dimension", "first_slice", "array_size")
_VIEW_DIMENSIONS = {"shader_resource": ("TEXTURE2D", "TEXTURE2DARRAY", "TEXTURECUBE"),
                    "render_target": ("TEXTURE2D", "TEXTURE2DARRAY"),
                    "depth_stencil": ("TEXTURE2D", "TEXTURE2DARRAY"),
                    "unordered_access": ("TEXTURE2D", "TEXTURE2DARRAY")}


def _view(v: Any, path: str, use: str, resources: Mapping[str, ResourceSpec],
          extra: Sequence[str] = ()) -> tuple[ViewSpec, dict[str, Any]]:
    """A view of a named resource: its name, or {resource, dimension, first_slice, array_size}
    (plus the ``extra`` keys of the caller, returned as given)."""
    d = {"resource": v} if isinstance(v, str) else _obj(
        v, path, _VIEW_KEYS + tuple(extra), "a resource name or {\"resource\": name, ...}")
    if "resource" not in d:
        _fail(path, "missing \"resource\" (the name of an entry of the top-level \"resources\")")
    p = _key(path, "resource") if isinstance(v, dict) else path
    name = _str(d["resource"], p)
    if name not in resources:
        known = list(resources)
        _fail(p, f"no resource named {name!r}{_suggest(name, known)}"
                 + (f" (resources: {', '.join(known)})" if known else
                    "; declare it in the top-level \"resources\""))
    r = resources[name]
    label = use.replace("_", " ")
    if r.kind == "structured_buffer":
        if use != "unordered_access":
            _fail(p, f"{name!r} is a structured buffer; it can only be bound as a UAV here "
                     "(buffer SRVs are not supported in draws)")
        for k in ("dimension", "first_slice", "array_size"):
            if k in d:
                _fail(_key(path, k), "a buffer view covers the whole buffer; remove it")
        return ViewSpec(name, "BUFFER", 0, r.count), d
    if use == "depth_stencil" and not r.is_depth:
        _fail(p, f"{name!r} is {r.format.dxgi_name}; a depth-stencil view needs a depth format "
                 f"({', '.join(f.dxgi_name for f in DEPTH_FORMATS)})")
    if use in ("render_target", "unordered_access") and r.is_depth:
        _fail(p, f"{name!r} is the depth texture {r.format.dxgi_name}; it cannot be a {label} "
                 "view")
    first = _int(d.get("first_slice", 0), _key(path, "first_slice"), 0, r.array_size - 1)
    count = _int(d.get("array_size", r.array_size - first), _key(path, "array_size"), 1,
                 r.array_size - first)
    dims = _VIEW_DIMENSIONS[use]
    if "dimension" in d:
        dim = _str(d["dimension"], _key(path, "dimension")).upper()
        dim = re.sub(r"^D3D11_(SRV|RTV|DSV|UAV)_DIMENSION_", "", dim)
        if dim not in dims:
            _fail(_key(path, "dimension"), f"{d['dimension']!r} is not a {label} view "
                                           f"dimension; use one of {', '.join(dims)}"
                                           f"{_suggest(dim, dims)}")
    else:
        dim = ("TEXTURECUBE" if r.cube and use == "shader_resource" and count == 6 and first == 0
               else "TEXTURE2DARRAY" if count > 1 or first > 0 else "TEXTURE2D")
    # D3D11_TEX2D_SRV / _RTV / _DSV / _UAV and D3D11_TEXCUBE_SRV have no FirstArraySlice: such
    # a view is slice 0 (and the 6 faces from slice 0); other slices need an array view
    if dim == "TEXTURE2D" and (count != 1 or first != 0):
        _fail(path, "a TEXTURE2D view is slice 0 alone (D3D11's TEXTURE2D views have no "
                    "FirstArraySlice); give \"dimension\": \"TEXTURE2DARRAY\" (a "
                    "Texture2DArray in the shader) for other slices")
    if dim == "TEXTURECUBE" and (not r.cube or count != 6 or first != 0):
        _fail(path, "a TEXTURECUBE view is the 6 faces from slice 0 of a \"cube\": true "
                    "resource")
    return ViewSpec(name, dim, first, count), d


def _uavs(g: _Given | None, resources: Mapping[str, ResourceSpec], first_slot: int,
          counters: set[str]) -> Mapping[int, UavSpec]:
    """u# -> UAV; ``first_slot`` is the lowest register allowed (the output merger's UAVs
    follow its render targets); ``counters`` collects the counter buffers bound so far."""
    if g is None:
        return MappingProxyType({})
    out: dict[int, UavSpec] = {}
    for name, v, p in _items(g):
        slot = _slot(name, p, "u", _UAV_SLOTS)
        if slot < first_slot:
            _fail(p, f"u{slot} is taken by render target {slot}: the output merger's UAV slots "
                     f"follow its render targets (D3D11 OMSetRenderTargetsAndUnorderedAccessViews"
                     f" UAVStartSlot >= NumRTVs); use u{first_slot} or above")
        view, d = _view(v, p, "unordered_access", resources, ("initial_count",))
        r = resources[view.resource]
        if "initial_count" in d:
            if not r.counter:
                _fail(_key(p, "initial_count"), f"{view.resource!r} has no hidden counter; give "
                                                "the resource \"counter\": true")
            count = _int(d["initial_count"], _key(p, "initial_count"), -1, _U32 - 1)
        else:
            count = 0 if r.counter and view.resource not in counters else -1
        if r.counter:
            counters.add(view.resource)
        out[slot] = UavSpec(slot, view, count)
    return MappingProxyType(dict(sorted(out.items())))


def _target_views(g: _Given, resources: Mapping[str, ResourceSpec]) -> tuple[ViewSpec, ...]:
    lst = _list(g.value, g.path, "a list of render-target views (resource names)")
    if len(lst) > _MAX_TARGETS:
        _fail(g.path, f"at most {_MAX_TARGETS} render targets, got {len(lst)}")
    return tuple(_view(e, _idx(g.path, i), "render_target", resources)[0]
                 for i, e in enumerate(lst))


def _check_output_merger(draw_path: str, rtvs: Sequence[ViewSpec], dsv: ViewSpec | None,
                         resources: Mapping[str, ResourceSpec], where: str) -> None:
    """D3D11 OMSetRenderTargets: every view of one size and slice count."""
    views = list(rtvs) + ([dsv] if dsv is not None else [])
    if not views:
        return
    first = resources[views[0].resource]
    for v in views[1:]:
        r = resources[v.resource]
        if (r.width, r.height, v.array_size) != (first.width, first.height, views[0].array_size):
            _fail(_key(draw_path, where), f"{v.resource!r} ({r.width}x{r.height}, "
                                          f"{v.array_size} slices) and {views[0].resource!r} "
                                          f"({first.width}x{first.height}, {views[0].array_size} "
                                          "slices) differ; D3D11 binds render targets and the "
                                          "depth-stencil view of one size and array size together")


@dataclass(frozen=True)
class DispatchSpec:
    """A compute step: Dispatch(groups) with the compute stage's constant buffers, textures,
    samplers and UAVs (CSSet*)."""

    cs: ShaderSpec
    defines: tuple[tuple[str, str], ...]
    groups: tuple[int, int, int]
    cbuffers: Mapping[int, CBufferSpec]
    textures: Mapping[int, TextureSpec]
    resource_views: Mapping[int, ViewSpec]
    samplers: Mapping[int, SamplerSpec]
    uavs: Mapping[int, UavSpec]

    @property
    def shaders(self) -> tuple[ShaderSpec, ...]:
        return (self.cs,)


_DISPATCH_KEYS = ("dispatch", "shaders", "defines", "cbuffers", "textures", "samplers", "uavs")
_MAX_GROUPS = 65535                # D3D11_CS_DISPATCH_MAX_THREAD_GROUPS_PER_DIMENSION


def _dispatch(entry: dict[str, Any], path: str, base_dir: Path,
              resources: Mapping[str, ResourceSpec], counters: set[str]) -> DispatchSpec:
    d = _obj(entry, path, _DISPATCH_KEYS, "a dispatch step")
    p = _key(path, "dispatch")
    lst = _list(d["dispatch"], p, "[x, y, z] thread groups")
    if not 1 <= len(lst) <= 3:
        _fail(p, f"expected 1 to 3 thread-group counts [x, y, z], got {len(lst)}")
    groups = [_int(x, _idx(p, i), 0, _MAX_GROUPS) for i, x in enumerate(lst)] + [1] * (3 - len(lst))
    sp = _key(path, "shaders")
    if "shaders" not in d:
        _fail(sp, "missing; a dispatch needs a compute shader: \"shaders\": {\"cs\": {\"file\": ...}}")
    stages = _obj(d["shaders"], sp, ("cs",), "an object like {\"cs\": {\"file\": \"x.hlsl\"}}")
    if "cs" not in stages:
        _fail(_key(sp, "cs"), "missing; a dispatch runs a compute shader")
    cs = _shader("cs", stages["cs"], _key(sp, "cs"), base_dir)
    g = {k: _Given(d[k], _key(path, k)) for k in d}
    textures, views = _textures(g.get("textures"), base_dir, resources)
    return DispatchSpec(cs, _defines(g.get("defines")), (groups[0], groups[1], groups[2]),
                        _cbuffers(g.get("cbuffers")), textures, views, _samplers(g.get("samplers")),
                        _uavs(g.get("uavs"), resources, 0, counters))


def _bind_uses(steps: Sequence[Any], paths: Sequence[str],
               resources: dict[str, ResourceSpec]) -> dict[str, ResourceSpec]:
    """Each resource with the BindFlags its bindings need; one left unbound is an error (it
    would only be cleared), and a step may not read a resource it also writes.  ``paths`` are
    the steps' key paths."""
    uses: dict[str, set[str]] = {n: set() for n in resources}
    for s, step_path in zip(steps, paths, strict=True):
        step_uses: dict[str, set[str]] = {}
        views = [(v, "shader_resource") for v in s.resource_views.values()]
        views += [(u.view, "unordered_access") for u in s.uavs.values()]
        if isinstance(s, DrawSpec):
            views += [(v, "render_target") for v in s.render_target_views or ()]
            if s.depth_view is not None:
                views += [(s.depth_view, "depth_stencil")]
        for v, use in views:
            uses[v.resource].add(use)
            step_uses.setdefault(v.resource, set()).add(use)
        for name, u in step_uses.items():
            if "shader_resource" in u and len(u) > 1:
                other = sorted(u - {"shader_resource"})[0].replace("_", " ")
                _fail(step_path, f"{name!r} is read through a texture register and bound "
                                        f"as a {other} view in the same step; D3D11 unbinds the "
                                        "shader-resource view (\"Resource being set to OM ... is "
                                        "still bound on input\"): use another resource")
    out = {}
    for name, r in resources.items():
        if not uses[name]:
            _fail(_key("resources", name), "this resource is never bound; remove it or bind it")
        out[name] = replace(r, bind=frozenset(uses[name]))
    return out


# --------------------------------------------------------------------------------------------
# a draw


_COUNT_KEYS = ("vertex_count", "index_count", "instance_count", "start_vertex", "start_index",
               "base_vertex", "start_instance")


def _draw(inputs: dict[str, _Given], draw_path: str, base_dir: Path,
          targets: tuple[RenderTargetSpec, ...], depth: DepthBufferSpec | None,
          resources: Mapping[str, ResourceSpec], counters: set[str]) -> DrawSpec:
    get = inputs.get
    rtvs = None
    if "render_targets" in inputs:
        rtvs = _target_views(inputs["render_targets"], resources)
    frame_depth = rtvs is None and depth is not None
    dsv = None
    if "depth_stencil_view" in inputs:
        g = inputs["depth_stencil_view"]
        frame_depth = False
        if g.value is not None:
            dsv = _view(g.value, g.path, "depth_stencil", resources)[0]
    if rtvs is not None or dsv is not None:
        _check_output_merger(draw_path, rtvs or (), dsv, resources,
                             "render_targets" if rtvs else "depth_stencil_view")
        if rtvs is None:
            _fail(_key(draw_path, "depth_stencil_view"),
                  "a draw into the frame's render targets can only use the frame's depth buffer "
                  "(or null); give \"render_targets\" too ([] for a depth-only pass)")
        first = resources[(list(rtvs) + [dsv])[0].resource]
        size = (first.width, first.height)
        depth_format = resources[dsv.resource].format if dsv is not None else None
        n_targets = len(rtvs)
    else:
        size = (targets[0].width, targets[0].height)
        depth_format = depth.format if frame_depth and depth is not None else None
        n_targets = len(targets)
    vs, ps, gs = _shaders(get("shaders"), draw_path, base_dir)
    defines = _defines(get("defines"))
    nan_clamp = _bool(get("nan_clamp").value, get("nan_clamp").path) if "nan_clamp" in inputs else False
    layout = _input_layout(get("input_layout"))
    vb = _vertices(get("vertices"), layout, _key(draw_path, "input_layout"))
    ib = _indices(get("indices"), get("index_format"))
    topology = _topology(get("topology"))
    counts: dict[str, int] = {}
    for k in _COUNT_KEYS:
        if k in inputs:
            lo, hi = ((-(1 << 31), (1 << 31) - 1) if k == "base_vertex" else (0, _U32))
            counts[k] = _int(inputs[k].value, inputs[k].path, lo, hi)
    if ib is not None:
        for k in ("vertex_count", "start_vertex"):
            if k in counts:
                other = "index_count" if k == "vertex_count" else "start_index"
                _fail(inputs[k].path, f"{k} is a Draw argument but this draw has indices "
                                      f"(DrawIndexed); use {other}")
    else:
        for k in ("index_count", "start_index", "base_vertex"):
            if k in counts:
                _fail(inputs[k].path, f"{k} is a DrawIndexed argument but this draw has no "
                                      "\"indices\"")
        if vb is None and "vertex_count" not in counts:
            _fail(draw_path, "nothing to draw: give \"vertices\", \"indices\" or \"vertex_count\"")
    vertex_count = counts.get("vertex_count", vb.count if vb is not None else 0)
    rasterizer, scissor = _rasterizer(get("rasterizer"))
    blend, blend_factor = _blend(get("blend"), max(1, n_targets))
    index_count = counts.get("index_count", len(ib.values) if ib is not None else 0)
    textures, resource_views = _textures(get("textures"), base_dir, resources)
    stencil_ref = (_int(inputs["stencil_ref"].value, inputs["stencil_ref"].path, 0, 0xFF)
                   if "stencil_ref" in inputs else 0)
    uavs = _uavs(get("uavs"), resources, n_targets, counters)
    if uavs and ps is None:
        _fail(_key(draw_path, "uavs"), "UAVs of a draw are the pixel shader's; add a \"ps\"")
    return DrawSpec(
        vs=vs, ps=ps, gs=gs, defines=defines, nan_clamp=nan_clamp, input_layout=layout,
        vertex_buffer=vb, index_buffer=ib, topology=topology,
        vertex_count=vertex_count if ib is None else 0, index_count=index_count,
        instance_count=counts.get("instance_count", 1),
        start_vertex=counts.get("start_vertex", 0), start_index=counts.get("start_index", 0),
        base_vertex=counts.get("base_vertex", 0), start_instance=counts.get("start_instance", 0),
        cbuffers=_cbuffers(get("cbuffers")), textures=textures,
        samplers=_samplers(get("samplers")), rasterizer=rasterizer, scissor=scissor,
        depth_stencil=_depth_stencil(get("depth_stencil"), depth_format), blend=blend,
        blend_factor=blend_factor, viewport=_viewport(get("viewport"), size),
        render_target_views=rtvs, depth_view=dsv, frame_depth=frame_depth,
        resource_views=resource_views, uavs=uavs, stencil_ref=stencil_ref)


# --------------------------------------------------------------------------------------------
# entry points


def parse(data: Any, base_dir: Path | str = ".", *, file: Path | str | None = None) -> Scene:
    """A Scene from a decoded JSON document; relative paths resolve against ``base_dir``."""
    base = Path(base_dir).resolve()
    top = _obj(data, "", _SCENE_KEYS + _DRAW_KEYS, "a JSON object (the scene)")
    clear = (tuple(_floats(top["clear_color"], "clear_color", 4, finite=False))
             if "clear_color" in top else (0.0, 0.0, 0.0, 0.0))
    targets = _render_targets(top.get("render_target"), "render_target", clear)
    depth = _depth_buffer(top.get("depth_buffer"), "depth_buffer")
    description = _str(top.get("description", ""), "description")
    resources = _resources(top.get("resources"), "resources")
    counters: set[str] = set()
    draws: list[DrawSpec | DispatchSpec] = []
    if "draws" in top:
        entries = _list(top["draws"], "draws", "a list of draw (or dispatch) objects")
        for i, e in enumerate(entries):
            p = _idx("draws", i)
            if isinstance(e, dict):
                for k in e:
                    if k in _SCENE_KEYS:
                        _fail(_key(p, k), f"{k} belongs to the whole scene; move it to the "
                                          "top level")
            if isinstance(e, dict) and "dispatch" in e:
                draws.append(_dispatch(e, p, base, resources, counters))
                continue
            entry = _obj(e, p, _DRAW_KEYS, "a draw object (or a dispatch: {\"dispatch\": "
                                           "[x, y, z], ...})")
            draws.append(_draw(_draw_inputs(top, entry, p), p, base, targets, depth, resources,
                               counters))
    else:
        draws.append(_draw(_draw_inputs(top, None, ""), "", base, targets, depth, resources,
                           counters))
    outputs: list[str] = []
    if "outputs" in top:
        for i, name in enumerate(_list(top["outputs"], "outputs", "a list of resource names")):
            p = _idx("outputs", i)
            if not isinstance(name, str) or name not in resources:
                _fail(p, f"{_describe(name)} is not a resource of this scene"
                         f"{_suggest(str(name), list(resources))}")
            if name in outputs:
                _fail(p, f"{name!r} is listed twice")
            outputs.append(name)
    paths = [_idx("draws", i) for i in range(len(draws))] if "draws" in top else [""]
    resources = _bind_uses(draws, paths, resources)
    return Scene(tuple(targets), depth, tuple(draws), base,
                 None if file is None else Path(file), description,
                 MappingProxyType(resources), tuple(outputs))


def loads(text: str, base_dir: Path | str = ".", *, file: Path | str | None = None) -> Scene:
    """A Scene from JSON text (errors name ``file`` when given)."""
    try:
        data = json.loads(text, object_pairs_hook=_pairs_hook)
    except json.JSONDecodeError as exc:
        err = SceneError("", f"not valid JSON: {exc.msg} at line {exc.lineno} column {exc.colno}")
        raise (err.in_file(file) if file is not None else err) from None
    try:
        return parse(data, base_dir, file=file)
    except SceneError as exc:
        raise (exc.in_file(file) if file is not None else exc) from None


def load(path: Path | str) -> Scene:
    """Read and validate a scene file; paths inside it are relative to its folder."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8-sig")
    except OSError as exc:
        raise SceneError("", f"cannot read the scene file: {exc.strerror or exc}", p) from None
    except UnicodeDecodeError:
        raise SceneError("", "the scene file is not UTF-8 text", p) from None
    return loads(text, p.resolve().parent, file=p)



# --------------------------------------------------------------------------------------------
# Rendering a scene through the reference pipeline


@dataclass
class SceneResult:
    """What rendering a scene produced: every colour target decoded (float32 (H, W, 4)), their
    raw bytes, the depth plane (H, W) when there is a depth buffer, frame times, and each
    resource named in ``outputs`` (see ``read_output``)."""

    targets: list[np.ndarray]
    raw: list[np.ndarray]
    formats: list[Format]
    depth: np.ndarray | None
    frame_ms: list[float]
    outputs: dict[str, np.ndarray] = field(default_factory=dict)


def read_output(r: ResourceSpec, slices: Sequence[np.ndarray]) -> np.ndarray:
    """An output resource from its raw bytes (one array per slice; a buffer is one slice):
    colour textures as a shader reads them, (slices, H, W, 4) (float32, uint32 for UINT
    formats); depth textures (slices, H, W, 2) float32 depth and stencil (0 without stencil);
    structured buffers (count, stride / 4) uint32 words."""
    if r.kind == "structured_buffer":
        return np.frombuffer(bytes(slices[0]), "<u4").reshape(r.count, r.stride // 4).copy()
    planes = []
    for raw in slices:
        raw = np.asarray(raw, np.uint8).reshape(r.height, r.width, -1)
        if r.is_depth:
            from .pipeline.formats import decode_depth, decode_stencil

            dep = decode_depth(r.format, raw).astype(np.float32)
            sten = (decode_stencil(r.format, raw).astype(np.float32)
                    if r.format is Format.D24_UNORM_S8_UINT else np.zeros_like(dep))
            planes.append(np.stack([dep, sten], axis=-1))
        else:
            planes.append(decode(r.format, raw))
    return np.stack(planes)


def render(scene: Scene, *, frames: int = 1, strict: bool = False) -> SceneResult:
    """Draw ``scene`` with hlslpy's Device/DeviceContext, one D3D11 call per scene field.

    Shaders are compiled once; with ``frames > 1`` the frame (resource creation, clears,
    steps) is repeated and each repetition timed, compilation excluded.
    """
    import time

    import hlslpy

    from .pipeline.context import create_device

    compiled: dict[tuple[Any, ...], Any] = {}

    def shader(spec: ShaderSpec, defines: dict[str, str]) -> Any:
        key = (spec.source, spec.file, spec.entry, spec.profile, tuple(sorted(defines.items())))
        sh = compiled.get(key)
        if sh is None:
            src = spec.path if spec.path is not None else spec.source
            sh = hlslpy.compile(src, entry=spec.entry, profile=spec.profile, defines=defines)
            compiled[key] = sh
        return sh

    for d in scene.draws:
        for spec in d.shaders:
            shader(spec, dict(d.defines))

    times: list[float] = []
    result: SceneResult | None = None
    for _ in range(max(1, frames)):
        t0 = time.perf_counter()
        dev, ctx = create_device(strict=strict)
        frame = _Frame(scene, dev, ctx)
        for step in scene.draws:
            if isinstance(step, DispatchSpec):
                frame.dispatch(step, shader(step.cs, dict(step.defines)))
            else:
                defines = dict(step.defines)
                frame.draw(step, *(shader(sp, defines) if sp is not None else None
                                   for sp in (step.vs, step.gs, step.ps)))
        times.append((time.perf_counter() - t0) * 1000.0)
        result = frame.result(times)
    assert result is not None
    return result


class _Frame:
    """One frame on a device: the frame's targets and the scene's resources, created and
    cleared up front, then one method per step, each a sequence of D3D11 calls."""

    def __init__(self, scene: Scene, dev: Any, ctx: Any) -> None:
        from .pipeline.output_merger import ClearFlag
        from .pipeline.resources import BindFlag, Texture2DDesc

        self.scene, self.dev, self.ctx = scene, dev, ctx
        w, h = scene.width, scene.height
        self.rt_tex, self.rtvs = [], []
        for rt in scene.render_targets:
            tex = dev.create_texture2d(Texture2DDesc(rt.width, rt.height, 1, 1, rt.format,
                                                     bind_flags=BindFlag.RENDER_TARGET))
            rtv = dev.create_render_target_view(tex)
            ctx.clear_render_target_view(rtv, rt.clear)
            self.rt_tex.append(tex)
            self.rtvs.append(rtv)
        self.dsv = self.depth_tex = None
        db = scene.depth_buffer
        if db is not None:
            self.depth_tex = dev.create_texture2d(Texture2DDesc(
                w, h, 1, 1, db.format, bind_flags=BindFlag.DEPTH_STENCIL))
            self.dsv = dev.create_depth_stencil_view(self.depth_tex)
            flags = ClearFlag.DEPTH | (ClearFlag.STENCIL if db.format is Format.D24_UNORM_S8_UINT
                                       else 0)
            ctx.clear_depth_stencil_view(self.dsv, flags, db.clear, db.clear_stencil)
        self.resources = {name: self._create(r) for name, r in scene.resources.items()}
        self.views: dict[tuple[ViewSpec, str], Any] = {}
        self.bound_srvs: set[int] = set()
        self.om_uavs = False

    def _create(self, r: ResourceSpec) -> Any:
        from .pipeline.resources import (
            BindFlag,
            BufferDesc,
            ResourceMiscFlag,
            SubresourceData,
            Texture2DDesc,
        )

        flags = BindFlag.NONE
        for use in r.bind:
            flags |= BindFlag[use.upper()]
        data = r.initial_slice()
        if r.kind == "structured_buffer":
            return self.dev.create_buffer(BufferDesc(
                r.stride * r.count, bind_flags=flags, misc_flags=ResourceMiscFlag.BUFFER_STRUCTURED,
                structure_byte_stride=r.stride), SubresourceData(data))
        misc = ResourceMiscFlag.TEXTURECUBE if r.cube else ResourceMiscFlag.NONE
        return self.dev.create_texture2d(Texture2DDesc(
            r.width, r.height, 1, r.array_size, r.texture_format, bind_flags=flags,
            misc_flags=misc), [SubresourceData(data)] * r.array_size)

    def view(self, v: ViewSpec, use: str) -> Any:
        """The D3D11 view of ``v`` for ``use``, made once per frame."""
        from .pipeline import resources as res

        key = (v, use)
        if key in self.views:
            return self.views[key]
        r = self.scene.resources[v.resource]
        obj = self.resources[v.resource]
        fmt = r.view_format(use)
        slices = dict(first_array_slice=v.first_slice, array_size=v.array_size)
        if v.dimension != "TEXTURE2DARRAY":
            slices = {}
        if use == "shader_resource":
            made = self.dev.create_shader_resource_view(obj, res.ShaderResourceViewDesc(
                fmt, res.SrvDimension[v.dimension], most_detailed_mip=0, mip_levels=1, **slices))
        elif use == "render_target":
            made = self.dev.create_render_target_view(obj, res.RenderTargetViewDesc(
                fmt, res.RtvDimension[v.dimension], mip_slice=0, **slices))
        elif use == "depth_stencil":
            made = self.dev.create_depth_stencil_view(obj, res.DepthStencilViewDesc(
                fmt, res.DsvDimension[v.dimension], mip_slice=0, **slices))
        elif v.dimension == "BUFFER":
            made = self.dev.create_unordered_access_view(obj, res.UnorderedAccessViewDesc(
                Format.UNKNOWN, res.UavDimension.BUFFER, first_element=0, num_elements=r.count,
                flags=res.BufferUavFlag.COUNTER if r.counter else 0))
        else:
            made = self.dev.create_unordered_access_view(obj, res.UnorderedAccessViewDesc(
                fmt, res.UavDimension[v.dimension], mip_slice=0, **slices))
        self.views[key] = made
        return made

    def _uav_list(self, uavs: Mapping[int, UavSpec]) -> tuple[int, list[Any], list[int]]:
        start = min(uavs)
        views = [None] * (max(uavs) - start + 1)
        counts = [-1] * len(views)
        for slot, u in uavs.items():
            views[slot - start] = self.view(u.view, "unordered_access")
            counts[slot - start] = u.initial_count
        return start, views, [c & _U32 for c in counts]

    def _bind_inputs(self, stages: Sequence[str], spec: Any) -> None:
        """cbuffers, textures (uploaded or views of scene resources) and samplers of a step,
        on the same registers of every stage it runs; the previous step's resource views are
        unbound first (a resource it read may be a target now)."""
        from .pipeline.resources import BindFlag, BufferDesc, SubresourceData, Texture2DDesc

        dev, ctx = self.dev, self.ctx
        for slot in self.bound_srvs:
            for stage in ("vs", "gs", "ps", "cs"):
                getattr(ctx, f"{stage}_set_shader_resources")(slot, [None])
        self.bound_srvs = set(spec.resource_views)
        cbs = {slot: dev.create_buffer(BufferDesc(len(cb.data), bind_flags=BindFlag.CONSTANT_BUFFER),
                                       SubresourceData(cb.data)) for slot, cb in spec.cbuffers.items()}
        srvs = {}
        for slot, t in spec.textures.items():
            tex = dev.create_texture2d(Texture2DDesc(t.width, t.height, t.mip_levels, 1, t.format),
                                       [SubresourceData(lv.data) for lv in t.levels])
            srvs[slot] = dev.create_shader_resource_view(tex)
        samps = {slot: dev.create_sampler_state(s.desc) for slot, s in spec.samplers.items()}
        self.pending = (stages, cbs, srvs, samps, spec.resource_views)

    def _set_inputs(self) -> None:
        stages, cbs, srvs, samps, views = self.pending
        ctx = self.ctx
        for stage in stages:
            for slot, b in cbs.items():
                getattr(ctx, f"{stage}_set_constant_buffers")(slot, [b])
            for slot, v in srvs.items():
                getattr(ctx, f"{stage}_set_shader_resources")(slot, [v])
            for slot, v in views.items():
                getattr(ctx, f"{stage}_set_shader_resources")(slot, [self.view(v, "shader_resource")])
            for slot, s in samps.items():
                getattr(ctx, f"{stage}_set_samplers")(slot, [s])

    def draw(self, d: DrawSpec, vs_sh: Any, gs_sh: Any, ps_sh: Any) -> None:
        from .pipeline.ia import InputElementDesc
        from .pipeline.resources import BindFlag, BufferDesc, SubresourceData

        dev, ctx = self.dev, self.ctx
        vs = dev.create_vertex_shader(vs_sh)
        ctx.vs_set_shader(vs)
        ctx.ps_set_shader(dev.create_pixel_shader(ps_sh) if ps_sh is not None else None)
        ctx.gs_set_shader(dev.create_geometry_shader(gs_sh) if gs_sh is not None else None)
        if d.input_layout:
            ctx.ia_set_input_layout(dev.create_input_layout(
                [InputElementDesc(e.semantic, e.index, e.format, 0, e.offset) for e in d.input_layout], vs))
        else:
            ctx.ia_set_input_layout(None)
        if d.vertex_buffer is not None:
            vb = dev.create_buffer(BufferDesc(len(d.vertex_buffer.data), bind_flags=BindFlag.VERTEX_BUFFER),
                                   SubresourceData(d.vertex_buffer.data))
            ctx.ia_set_vertex_buffers(0, [vb], [d.vertex_buffer.stride], [0])
        if d.index_buffer is not None:
            ib = dev.create_buffer(BufferDesc(len(d.index_buffer.data), bind_flags=BindFlag.INDEX_BUFFER),
                                   SubresourceData(d.index_buffer.data))
            ctx.ia_set_index_buffer(ib, d.index_buffer.format, 0)
        ctx.ia_set_primitive_topology(d.topology)
        self._bind_inputs(("vs", "ps", "gs"), d)
        if d.render_target_views is None:
            rtvs, dsv = self.rtvs, (self.dsv if d.frame_depth else None)
        else:
            rtvs = [self.view(v, "render_target") for v in d.render_target_views]
            dsv = self.view(d.depth_view, "depth_stencil") if d.depth_view is not None else None
        if d.uavs:
            start, uavs, counts = self._uav_list(d.uavs)
            ctx.om_set_render_targets_and_unordered_access_views(
                len(rtvs), rtvs, dsv, start, len(uavs), uavs, counts)
            self.om_uavs = True
        elif self.om_uavs:                  # a draw's UAVs are its own: NumUAVs 0 unbinds them
            ctx.om_set_render_targets_and_unordered_access_views(len(rtvs), rtvs, dsv,
                                                                 len(rtvs), 0, [], None)
            self.om_uavs = False
        else:
            ctx.om_set_render_targets(rtvs, dsv)
        self._set_inputs()
        ctx.rs_set_state(dev.create_rasterizer_state(d.rasterizer))
        if d.scissor is not None:
            ctx.rs_set_scissor_rects([d.scissor])
        ctx.om_set_depth_stencil_state(dev.create_depth_stencil_state(d.depth_stencil), d.stencil_ref)
        ctx.om_set_blend_state(dev.create_blend_state(d.blend), d.blend_factor)
        ctx.rs_set_viewports([d.viewport])
        if d.index_buffer is not None:
            ctx.draw_indexed_instanced(d.index_count, d.instance_count, d.start_index, d.base_vertex,
                                       d.start_instance)
        else:
            ctx.draw_instanced(d.vertex_count, d.instance_count, d.start_vertex, d.start_instance)

    def dispatch(self, d: DispatchSpec, cs_sh: Any) -> None:
        ctx = self.ctx
        ctx.cs_set_shader(self.dev.create_compute_shader(cs_sh))
        self._bind_inputs(("cs",), d)
        if d.uavs:
            start, uavs, counts = self._uav_list(d.uavs)
            ctx.cs_set_unordered_access_views(start, uavs, counts)
        self._set_inputs()
        ctx.dispatch(*d.groups)
        if d.uavs:                          # a later draw may read what the dispatch wrote
            ctx.cs_set_unordered_access_views(start, [None] * len(uavs))

    def result(self, times: list[float]) -> SceneResult:
        outputs = {}
        for name in self.scene.outputs:
            r = self.scene.resources[name]
            obj = self.resources[name]
            if r.kind == "structured_buffer":
                slices = [obj.to_numpy()]
            else:
                slices = [np.array(obj.raw_subresource(0, k)) for k in range(r.array_size)]
            outputs[name] = read_output(r, slices)
        return SceneResult([t.to_numpy().astype(np.float32) for t in self.rt_tex],
                           [np.array(t.raw_subresource(0, 0)) for t in self.rt_tex],
                           [rt.format for rt in self.scene.render_targets],
                           self.depth_tex.to_numpy() if self.depth_tex is not None else None,
                           list(times), outputs)


def target_rgba8(result: SceneResult, k: int = 0) -> np.ndarray:
    """Render target ``k`` as 8-bit RGBA for a PNG: the stored bytes of 8-bit UNORM (sRGB)
    targets as they are, other formats clamped to [0, 1] and rounded."""
    fmt = result.formats[k]
    raw = result.raw[k]
    name = fmt.name
    if name in ("R8G8B8A8_UNORM", "R8G8B8A8_UNORM_SRGB"):
        return np.array(raw.reshape(raw.shape[0], raw.shape[1], 4))
    if name in ("B8G8R8A8_UNORM", "B8G8R8A8_UNORM_SRGB"):
        return np.array(raw.reshape(raw.shape[0], raw.shape[1], 4)[..., [2, 1, 0, 3]])
    v = np.nan_to_num(result.targets[k], nan=0.0)
    return (np.clip(v, 0.0, 1.0) * 255.0 + 0.5).astype(np.uint8)


def save_target_png(result: SceneResult, k: int, path: str | Path) -> None:
    from PIL import Image

    Image.fromarray(target_rgba8(result, k), "RGBA").save(path)


#: The name the differential tests look for.
render_with_pipeline = render
__all__ += ["SceneResult", "render", "render_with_pipeline", "target_rgba8", "save_target_png",
            "read_output"]
