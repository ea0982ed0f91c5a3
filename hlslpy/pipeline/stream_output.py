"""The stream-output stage (D3D11.3 §14): vertices of the last stage before the rasterizer
written to buffers, primitive by primitive.

``StreamOutputDecl.create`` checks a D3D11_SO_DECLARATION_ENTRY list against the output
signature of the shader given to CreateGeometryShaderWithStreamOutput, with the debug layer's
messages: each entry takes ``component_count`` 32-bit components (from ``start_component``) of
the output ``semantic_name``/``semantic_index`` of stream ``stream`` into buffer
``output_slot``, one after the other; an entry without a semantic is a gap that skips
components (their bytes are left as they are).  Every slot's record of one vertex is its
stride (``buffer_strides``, at least the packed size; inferred when not given).

``write`` appends whole primitives, as lists (strips unrolled in the pipeline's primitive
order, leading vertex first), at each bound buffer's filled size: when one of the stream's
bound buffers has no room for the next primitive, writing stops for all of them for the rest
of the draw, while the storage needed keeps being counted (the SO statistics:
NumPrimitivesWritten / PrimitivesStorageNeeded).  Slots of the declaration with no buffer bound
are discarded and do not limit the others.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..lang import types as T
from .errors import PipelineError

__all__ = ["SODeclarationEntry", "StreamOutputDecl", "SO_NO_RASTERIZED_STREAM",
           "SO_BUFFER_SLOT_COUNT", "SO_STREAM_COUNT"]

SO_BUFFER_SLOT_COUNT = 4               # D3D11_SO_BUFFER_SLOT_COUNT
SO_STREAM_COUNT = 4                    # D3D11_SO_STREAM_COUNT
SO_OUTPUT_COMPONENT_COUNT = 128        # D3D11_SO_OUTPUT_COMPONENT_COUNT
SO_BUFFER_MAX_STRIDE_IN_BYTES = 2048   # D3D11_SO_BUFFER_MAX_STRIDE_IN_BYTES
SO_NO_RASTERIZED_STREAM = 0xFFFFFFFF   # D3D11_SO_NO_RASTERIZED_STREAM
_API = "ID3D11Device::CreateGeometryShaderWithStreamOutput"


@dataclass(frozen=True)
class SODeclarationEntry:
    """D3D11_SO_DECLARATION_ENTRY (fields in the header's order); ``semantic_name`` None is a
    gap of ``component_count`` components."""

    stream: int = 0
    semantic_name: str | None = None
    semantic_index: int = 0
    start_component: int = 0
    component_count: int = 4
    output_slot: int = 0


@dataclass(frozen=True)
class _Placed:
    """One declared entry: ``count`` components from ``first`` of the output (element, row)
    go to 32-bit word ``word`` of the slot's vertex record."""

    slot: int
    word: int
    semantic: str
    row: int | None
    first: int
    count: int


def _fail(text: str, num: int | None, name: str) -> PipelineError:
    tag = f"#{num}: " if num is not None else ""
    return PipelineError(f"{_API}: {text} [ STATE_CREATION ERROR {tag}"
                         f"CREATEGEOMETRYSHADERWITHSTREAMOUTPUT_{name} ]")


def _entry(e: Any) -> SODeclarationEntry:
    if isinstance(e, SODeclarationEntry):
        return e
    if isinstance(e, dict):
        return SODeclarationEntry(**e)
    return SODeclarationEntry(*e)


def _outputs_by_semantic(outputs: Sequence[Any]) -> dict[tuple[str, int], tuple[Any, int | None]]:
    """(NAME, index) -> (signature element, matrix row or None)."""
    table: dict[tuple[str, int], tuple[Any, int | None]] = {}
    for e in outputs:
        if isinstance(e.type, T.MatrixType):
            for r in range(e.type.rows):
                table[(e.name.upper(), e.index + r)] = (e, r)
        else:
            table[(e.name.upper(), e.index)] = (e, None)
    return table


def _width(e: Any) -> int:
    t = e.type
    if isinstance(t, T.MatrixType):
        return t.cols
    return T.component_count(t) if T.is_numeric(t) else 4


@dataclass(frozen=True)
class StreamOutputDecl:
    """A validated stream-output declaration: the entries placed per slot, each slot's
    stride in bytes (0: unused), and the rasterized stream (None: D3D11_SO_NO_RASTERIZED_STREAM)."""

    entries: tuple[SODeclarationEntry, ...]
    placed: tuple[_Placed, ...]
    strides: tuple[int, ...]
    rasterized_stream: int | None

    @classmethod
    def create(cls, entries: Sequence[Any], strides: Sequence[int] | None, rasterized_stream: int,
               outputs: Sequence[Any]) -> StreamOutputDecl:
        ents = tuple(_entry(e) for e in entries)
        if not 0 < len(ents) <= SO_STREAM_COUNT * SO_OUTPUT_COMPONENT_COUNT:
            raise _fail(f"NumEntries ({len(ents)}) must be between 1 and "
                        f"{SO_STREAM_COUNT * SO_OUTPUT_COMPONENT_COUNT}.", 174, "INVALIDNUMENTRIES")
        table = _outputs_by_semantic(outputs)
        words = [0] * SO_BUFFER_SLOT_COUNT
        real = [False] * SO_BUFFER_SLOT_COUNT
        stream_of: dict[int, int] = {}
        taken: set[tuple[str, int, int]] = set()
        placed = []
        for k, e in enumerate(ents):
            where = f"pSODeclaration[{k}]"
            if not 0 <= e.stream < SO_STREAM_COUNT:
                raise _fail(f"{where}: Stream ({e.stream}) must be less than {SO_STREAM_COUNT}.",
                            None, "INVALIDSTREAM")
            if not 0 <= e.output_slot < SO_BUFFER_SLOT_COUNT:
                raise _fail(f"{where}: OutputSlot ({e.output_slot}) must be less than "
                            f"{SO_BUFFER_SLOT_COUNT}.", 179, "INVALIDOUTPUTSLOT")
            if stream_of.setdefault(e.output_slot, e.stream) != e.stream:
                raise _fail(f"{where}: OutputSlot {e.output_slot} is already fed by stream "
                            f"{stream_of[e.output_slot]}; one buffer slot takes one stream.",
                            180, "ONLYONEELEMENTPERSLOT")
            if not 1 <= e.component_count <= 4:
                raise _fail(f"{where}: ComponentCount ({e.component_count}) must be 1..4.",
                            181, "INVALIDCOMPONENTCOUNT")
            if e.semantic_name is None:
                if e.start_component:
                    raise _fail(f"{where}: a gap (SemanticName NULL) must have StartComponent 0.",
                                183, "INVALIDGAPDEFINITION")
                words[e.output_slot] += e.component_count
                continue
            if e.start_component < 0 or e.start_component + e.component_count > 4:
                raise _fail(f"{where}: StartComponent ({e.start_component}) + ComponentCount "
                            f"({e.component_count}) must be at most 4.", 182,
                            "INVALIDSTARTCOMPONENTANDCOMPONENTCOUNT")
            key = (e.semantic_name.upper(), int(e.semantic_index))
            hit = table.get(key) if e.stream == 0 else None
            if hit is None:
                raise _fail(f"{where}: the output signature of stream {e.stream} has no "
                            f"{e.semantic_name}{e.semantic_index or ''}.", 186, "MISSINGSEMANTIC")
            elem, row = hit
            if e.start_component + e.component_count > _width(elem):
                comps = "xyzw"[e.start_component:e.start_component + e.component_count]
                raise _fail(f"{where}: components .{comps} of {elem.semantic} are not all "
                            f"written by the shader (its mask is .{'xyzw'[:_width(elem)]}).",
                            187, "MASKMISMATCH")
            for c in range(e.start_component, e.start_component + e.component_count):
                if (key[0], key[1], c) in taken:
                    raise _fail(f"{where}: component {'xyzw'[c]} of {e.semantic_name}"
                                f"{e.semantic_index or ''} is streamed out twice.", 184,
                                "REPEATEDOUTPUT")
                taken.add((key[0], key[1], c))
            placed.append(_Placed(e.output_slot, words[e.output_slot], elem.semantic, row,
                                  e.start_component, e.component_count))
            words[e.output_slot] += e.component_count
            real[e.output_slot] = True
        for s in range(SO_BUFFER_SLOT_COUNT):
            if words[s] and not real[s]:
                raise _fail(f"OutputSlot {s} is declared with gaps only.", 188, "CANTHAVEONLYGAPS")
        out_strides = cls._strides(strides, words)
        if rasterized_stream == SO_NO_RASTERIZED_STREAM or rasterized_stream == -1:
            rs: int | None = None
        elif 0 <= rasterized_stream < SO_STREAM_COUNT:
            rs = int(rasterized_stream)
        else:
            raise _fail(f"RasterizedStream ({rasterized_stream}) must be less than "
                        f"{SO_STREAM_COUNT} or D3D11_SO_NO_RASTERIZED_STREAM.", None,
                        "INVALIDRASTERIZEDSTREAM")
        return cls(ents, tuple(placed), out_strides, rs)

    @staticmethod
    def _strides(strides: Sequence[int] | None, words: list[int]) -> tuple[int, ...]:
        if not strides:                              # NumStrides 0: the packed size of each slot
            return tuple(4 * w for w in words)
        if len(strides) > SO_BUFFER_SLOT_COUNT:
            raise _fail(f"NumStrides ({len(strides)}) must be at most {SO_BUFFER_SLOT_COUNT}.",
                        185, "INVALIDOUTPUTSTREAMSTRIDE")
        out = []
        for s in range(SO_BUFFER_SLOT_COUNT):
            st = int(strides[s]) if s < len(strides) else 0
            need = 4 * words[s]
            if st and not need:
                raise _fail(f"pBufferStrides[{s}] ({st}) is set, but no entry uses OutputSlot "
                            f"{s}.", 175, "OUTPUTSTREAMSTRIDEUNUSED")
            if need and (st % 4 or st < need or st > SO_BUFFER_MAX_STRIDE_IN_BYTES):
                raise _fail(f"pBufferStrides[{s}] ({st}) must be a multiple of 4, at least the "
                            f"{need} bytes declared for OutputSlot {s} and at most "
                            f"{SO_BUFFER_MAX_STRIDE_IN_BYTES}.", 185, "INVALIDOUTPUTSTREAMSTRIDE")
            out.append(st)
        return tuple(out)

    @property
    def slots(self) -> list[int]:
        return [s for s, st in enumerate(self.strides) if st]

    def write(self, targets: Sequence[Any], values: dict[str, Any], local: np.ndarray) -> tuple[int, int]:
        """Stream the primitives ``local`` (P, k rows into ``values``: the stage's outputs by
        semantic, one row per vertex) into ``targets`` (a Buffer or None per slot), each at its
        ``so_filled_size``; returns (primitives written, primitives needed)."""
        p, k = local.shape
        room = p
        bound = [s for s in self.slots if s < len(targets) and targets[s] is not None]
        for s in bound:
            buf = targets[s]
            room = min(room, max(0, buf.byte_width - buf.so_filled_size) // (k * self.strides[s]))
        if room:
            rows = local[:room].reshape(-1)             # vertex rows in output order
            for s in bound:
                self._write_slot(targets[s], s, values, rows)
        return room, p

    def _write_slot(self, buf: Any, s: int, values: dict[str, Any], rows: np.ndarray) -> None:
        stride = self.strides[s] // 4
        start = buf.so_filled_size
        end = start + rows.size * stride * 4
        rec = buf.data[start:end].view(np.uint32).reshape(rows.size, stride)
        for pl in (p for p in self.placed if p.slot == s):
            v = np.asarray(values[pl.semantic])
            v = v.reshape((v.shape[0], -1)) if pl.row is None else v[:, pl.row]
            comps = np.ascontiguousarray(v[rows][:, pl.first:pl.first + pl.count])
            rec[:, pl.word:pl.word + pl.count] = _words(comps)
        buf.so_filled_size = end
        buf.touch()


def _words(a: np.ndarray) -> np.ndarray:
    """32-bit components' bits (float32, int32, uint32; bools as 0/1, doubles as float32)."""
    if a.dtype == np.bool_:
        return a.astype(np.uint32)
    if a.dtype == np.float64:
        a = a.astype(np.float32)
    return a.view(np.uint32)
