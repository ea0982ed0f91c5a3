"""``hlslpy.compile``: HLSL text or file → a :class:`Shader` (checked program + reflection)."""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from functools import cached_property
from typing import Any

import numpy as np

from .codegen.emit import tinfo
from .codegen.invoke import (
    ShaderArgumentError,
    bind_globals,
    call_function,
    entry_arguments,
    outputs_of,
)
from .codegen.module import ShaderModule, build_module, cached_module, source_hash
from .lang import types as T
from .lang.check import Program
from .lang.compiler import compile_program
from .lang.diagnostics import CompileError, Diagnostic
from .lang.reflection import Reflection, reflect
from .lang.source import SourceManager

__all__ = ["Shader", "compile", "CompileError"]


class Shader:
    """A compiled shader: what the checker proved about it and how the runtime sees it.

    ``reflection`` mirrors ID3D11ShaderReflection (signatures, cbuffers with offsets,
    resource bindings); ``warnings`` are the compiler's non-fatal diagnostics.
    """

    def __init__(self, program: Program, sources: SourceManager, warnings: list[Diagnostic],
                 source_name: str, cache_key: tuple[Any, ...] | None = None):
        self.program = program
        self.sources = sources
        self.warnings = warnings
        self.source_name = source_name
        #: (source hash, entry, profile, defines): shaders with equal keys share one module
        self.cache_key = cache_key
        self.origin: dict[str, Any] | None = None

    @property
    def entry(self) -> str:
        return self.program.entry.name

    @property
    def profile(self) -> str:
        return self.program.profile

    @property
    def stage(self) -> str:
        return self.program.stage

    @cached_property
    def reflection(self) -> Reflection:
        return reflect(self.program)

    #: Default iteration limit of every loop (a located RuntimeShaderError past it).
    loop_limit: int = 65536

    @cached_property
    def module(self) -> ShaderModule:
        """The generated Python module (built on first use, cached across compilations)."""
        if self.cache_key is None:
            return build_module(self.program)
        return cached_module(self.cache_key + (False,), self.program, trace=False)

    @cached_property
    def traced_module(self) -> ShaderModule:
        """The tracing variant: reports every statement's writes to ``c.tracer``."""
        if self.cache_key is None:
            return build_module(self.program, trace=True)
        return cached_module(self.cache_key + (True,), self.program, trace=True)

    @property
    def python_source(self) -> str:
        """The generated Python, with each HLSL statement's source line as a comment above it."""
        mod = self.module
        lines = mod.source.splitlines()
        marks: dict[int, list[Any]] = {}
        for idx, span in mod.line_marks:
            marks.setdefault(idx, []).append(span)
        out: list[str] = []
        last = None
        for i, line in enumerate(lines):
            for span in marks.get(i, []):
                text = self.sources.line(span.file, span.line)
                if text is not None and (span.file, span.line) != last:
                    last = (span.file, span.line)
                    indent = line[: len(line) - len(line.lstrip())]
                    safe = "".join(ch if 32 <= ord(ch) < 127 else "?" for ch in text.strip())
                    out.append(f"{indent}# {span.line}: {safe}")
            out.append(line)
        return "\n".join(out) + "\n"

    def run(self, inputs: dict[str, Any] | None = None, *, constants: dict[str, Any] | None = None,
            resources: dict[str, Any] | None = None, lanes: int | None = None, quads: bool = False,
            loop_limit: int | None = None, tracer: Any = None,
            cbuffer_data: dict[str, bytes] | None = None,
            live: np.ndarray | None = None, watch: np.ndarray | None = None) -> dict[str, Any]:
        """Run the entry point on arrays keyed by parameter, field or semantic name.

        Per-lane inputs have a leading lane axis; a value without it is the same for every
        lane.  ``constants`` are cbuffer members by name (packed and read back through the
        fxc layout, so you get exactly what the shader would see).  Returns the outputs keyed
        by semantic (``SV_POSITION``, ``COLOR0``, ``SV_TARGET``), plus ``discarded`` for pixel
        shaders that discard.  ``quads=True`` says lanes 4k..4k+3 form 2x2 quads (derivatives).
        ``cbuffer_data`` gives whole constant buffers as bytes by cbuffer name (what the
        pipeline binds); named ``constants`` are applied on top.  ``live`` (lanes,) bool marks
        the lanes that are real pixel-shader invocations; the others (helper lanes) run for
        derivatives only and their UAV accesses have no effect (D3D11.3 16.12.2).  ``watch``
        (lanes,) int64 is pixel history's fragment key per lane (-1: not watched); it follows
        the lanes through chunks and compaction so UAV recorders can attribute accesses.
        """

        args, n, _ = entry_arguments(self.program, inputs or {})
        n = lanes or n or 1
        mod = self.traced_module if tracer is not None else self.module
        chunk = self.chunk_lanes
        if tracer is None and self.stage in ("vs", "ps") and n > chunk:
            # Big batches run in cache-sized chunks: numpy is several times faster on arrays
            # that fit the cache than on fresh multi-megabyte ones (and memory stays bounded).
            ranks = [tinfo(t) for t in self.program.entry.param_types]
            parts = []
            for lo in range(0, n, chunk):
                hi = min(n, lo + chunk)
                sub = [_slice(a, r, lo, hi, n) for a, r in zip(args, ranks, strict=True)]
                parts.append(self._run_once(mod, sub, hi - lo, quads, loop_limit, None, constants,
                                            resources, cbuffer_data,
                                            None if live is None else live[lo:hi],
                                            None if watch is None else watch[lo:hi]))
            return _concat(parts)
        return self._run_once(mod, args, n, quads, loop_limit, tracer, constants, resources, cbuffer_data,
                              live, watch)

    def dispatch(self, groups_x: int, groups_y: int = 1, groups_z: int = 1, *,
                 constants: dict[str, Any] | None = None, resources: dict[str, Any] | None = None,
                 cbuffer_data: dict[str, bytes] | None = None, max_threads: int = 1 << 26) -> None:
        """Run a compute shader for ``groups_x * groups_y * groups_z`` thread groups.

        All threads run as lanes, group after group, threads in SV_GroupIndex order (the order
        UAV writes and atomics are resolved in).  Each group has its own groupshared memory;
        barriers are implicit because every statement runs for all threads before the next
        (divergent barriers are rejected at compile time).  Results land in the bound UAVs.
        """
        from .runtime.core import Context

        prog = self.program
        if prog.stage != "cs" or prog.num_threads is None:
            raise ShaderArgumentError(f"dispatch needs a compute shader; this is a {prog.profile} shader")
        for name, v in (("groups_x", groups_x), ("groups_y", groups_y), ("groups_z", groups_z)):
            if not isinstance(v, int | np.integer) or not 0 <= int(v) <= 65535:
                raise ShaderArgumentError(f"Dispatch: {name} = {v} is out of range 0..65535 (D3D11_CS_DISPATCH_MAX_THREAD_GROUPS_PER_DIMENSION)")
        tx, ty, tz = prog.num_threads
        per_group = tx * ty * tz
        total_groups = int(groups_x) * int(groups_y) * int(groups_z)
        if total_groups * per_group > max_threads:
            raise ShaderArgumentError(f"Dispatch of {total_groups * per_group} threads is more than max_threads={max_threads}")
        if total_groups == 0:
            return
        t = np.arange(per_group)
        tid = np.stack([t % tx, (t // tx) % ty, t // (tx * ty)], 1).astype(np.uint32)
        step = max(1, self.chunk_lanes // per_group)
        for g0 in range(0, total_groups, step):
            g = np.arange(g0, min(total_groups, g0 + step))
            gid = np.stack([g % groups_x, (g // groups_x) % groups_y, g // (groups_x * groups_y)], 1).astype(np.uint32)
            lanes_gid = np.repeat(gid, per_group, axis=0)
            lanes_tid = np.tile(tid, (len(g), 1))
            sv = {"SV_GROUPID": lanes_gid, "SV_GROUPTHREADID": lanes_tid,
                  "SV_DISPATCHTHREADID": lanes_gid * np.array([tx, ty, tz], np.uint32) + lanes_tid,
                  "SV_GROUPINDEX": np.tile(t.astype(np.uint32), len(g))}
            inputs = {}
            for p, pt in zip(prog.entry.decl.params, prog.entry.param_types, strict=True):
                sem = (p.semantic or "").upper()
                if sem not in sv:
                    raise ShaderArgumentError(f"compute shader parameter '{p.name}' needs a compute system value semantic")
                v = sv[sem]
                k = T.component_count(pt)
                inputs[p.name] = v[:, :k] if v.ndim == 2 and k < 3 else (v[:, 0] if v.ndim == 2 and k == 1 else v)
                if k == 1 and v.ndim == 2:
                    inputs[p.name] = v[:, 0]
            args, _, _ = entry_arguments(prog, inputs)
            n = len(g) * per_group
            c = Context(n=n, loop_limit=self.loop_limit, spans=self.module.spans)
            c.group = np.repeat(np.arange(len(g)), per_group)
            c.groups = len(g)
            bind_globals(c, prog, self.module, constants, resources, cbuffer_data)
            self.module.entry(c, None, *args)

    def run_geometry(self, inputs: dict[str, Any] | None = None, *, constants: dict[str, Any] | None = None,
                     resources: dict[str, Any] | None = None, lanes: int | None = None,
                     tracer: Any = None, cbuffer_data: dict[str, bytes] | None = None) -> Any:
        """Run a geometry shader, one lane per input primitive, and assemble what it emits.

        Inputs are the vertices of each primitive: an array parameter ``input[3]`` takes, per
        member, arrays of shape (primitives, 3, ...).  Returns a :class:`StreamOutput`
        (vertices in emission order, assembled primitives, their source primitive).
        """
        from .runtime.core import Context
        from .runtime.streams import StreamCollector

        prog = self.program
        if prog.stage != "gs" or prog.gs_stream is None:
            raise ShaderArgumentError(f"run_geometry needs a geometry shader; this is a {prog.profile} shader")
        stream_param = next(p for p, t in zip(prog.entry.decl.params, prog.entry.param_types, strict=True)
                            if isinstance(t, T.ObjectType) and t.kind.value.endswith("Stream"))
        kind = {"PointStream": "point", "LineStream": "line", "TriangleStream": "triangle"}[prog.gs_stream.kind.value]
        collector = StreamCollector(kind, prog.max_vertex_count or 1, tinfo(prog.gs_stream.element))
        args, n, _ = entry_arguments(prog, dict(inputs or {}), objects={stream_param.name: collector})
        n = lanes or n or 1
        mod = self.traced_module if tracer is not None else self.module
        if tracer is not None and hasattr(tracer, "bind"):
            tracer.bind(n)
        c = Context(n=n, loop_limit=self.loop_limit, spans=mod.spans, tracer=tracer, stream=collector)
        bind_globals(c, prog, mod, constants, resources, cbuffer_data)
        mod.entry(c, None, *args)
        return collector.assemble()

    #: Lanes per chunk for big runs (a multiple of 4 keeps 2x2 quads whole).
    chunk_lanes: int = 65536

    def _run_once(self, mod: ShaderModule, args: list[Any], n: int, quads: bool, loop_limit: int | None,
                  tracer: Any, constants: Any, resources: Any, cbuffer_data: Any,
                  live: np.ndarray | None = None, watch: np.ndarray | None = None) -> dict[str, Any]:
        from .runtime.core import Context

        if tracer is not None and hasattr(tracer, "bind"):
            tracer.bind(n)
        c = Context(n=n, quads=quads, loop_limit=loop_limit or self.loop_limit, spans=mod.spans, tracer=tracer,
                    live=None if live is None else np.asarray(live, bool),
                    watch=None if watch is None else np.asarray(watch, np.int64))
        bind_globals(c, self.program, mod, constants, resources, cbuffer_data)
        res = mod.entry(c, None, *args)
        outs: list[Any] = []
        if isinstance(res, tuple):
            res, *outs = res
        return outputs_of(self.program, res, outs, c)

    def call(self, function: str, *args: Any, constants: dict[str, Any] | None = None,
             resources: dict[str, Any] | None = None, lanes: int | None = None, quads: bool = False) -> Any:
        """Call any function of the shader (not just the entry) with per-lane or uniform arguments.

        Returns the function's value, or ``(value, {out_param: value})`` when it has out
        parameters.  Handy for testing helpers like ``GGX_D`` against hand-computed values.
        """
        from .codegen.invoke import _as_value
        from .runtime.core import Context

        cands = [f for f in self.program.functions if f.name == function and f.defined]
        if not cands:
            raise ShaderArgumentError(f"no function named '{function}' in this shader; it has: "
                                      f"{', '.join(sorted({f.name for f in self.program.functions}))}")
        fs = next((f for f in cands if len(f.param_types) == len(args)), None)
        if fs is None:
            raise ShaderArgumentError(f"'{function}' takes {len(cands[0].param_types)} arguments, got {len(args)}")
        vals = []
        n = lanes
        for a, t, mode, p in zip(args, fs.param_types, fs.param_modes, fs.decl.params, strict=True):
            if mode == "out":
                vals.append(None)
                continue
            v, nn = _as_value(a, t, p.name)
            n = n or nn
            vals.append(v)
        c = Context(n=n or 1, quads=quads, loop_limit=self.loop_limit, spans=self.module.spans)
        bind_globals(c, self.program, self.module, constants, resources)
        res = call_function(self.module, self.program, fs, c, vals)
        outs = [p.name for p, m in zip(fs.decl.params, fs.param_modes, strict=True) if m in ("out", "inout")]
        if outs:
            r, *ov = res
            return _lanes(r, fs.return_type, c.n), {k: _lanes(v, t, c.n) for k, v, t in
                                                   zip(outs, ov, [t for t, m in zip(fs.param_types, fs.param_modes, strict=True) if m in ("out", "inout")], strict=True)}
        return _lanes(res, fs.return_type, c.n)

    def __repr__(self) -> str:
        return f"<Shader {self.entry} {self.profile} from {self.source_name}>"


def _slice(v: Any, rank: Any, lo: int, hi: int, n: int) -> Any:
    """Lanes lo:hi of an argument (uniform values and out-parameter placeholders pass)."""
    if v is None:
        return None
    if isinstance(v, dict):
        return {k: _slice(x, rank[k] if isinstance(rank, dict) else rank, lo, hi, n) for k, x in v.items()}
    a = np.asarray(v)
    return a[lo:hi] if a.ndim > rank and a.shape[0] == n else a


def _concat(parts: list[dict[str, Any]]) -> dict[str, Any]:
    keys = list(parts[0])
    for p in parts[1:]:
        for k in p:
            if k not in keys:
                keys.append(k)
    out = {}
    for k in keys:
        if k == "discarded":
            out[k] = np.concatenate([p.get(k, np.zeros(len(next(iter(p.values()))), bool)) for p in parts])
        else:
            out[k] = np.concatenate([p[k] for p in parts])
    return out


def _lanes(v: Any, t: T.Type, n: int) -> Any:
    if v is None or isinstance(t, T.VoidType):
        return None
    if isinstance(v, dict):
        return v
    a = np.asarray(v)
    from .codegen.emit import rank_of
    if a.ndim == rank_of(t) and n > 1:
        a = np.array(np.broadcast_to(a, (n,) + a.shape))
    return a



def compile(source: str | os.PathLike, *, entry: str = "main", profile: str | None = None,  # noqa: A001
            defines: Mapping[str, str] | None = None, include_dirs: Sequence[str | os.PathLike] = (),
            filename: str | None = None, read_file: Any = None) -> Shader:
    """Compile HLSL (text, or a path to a file) for ``entry``.

    ``profile`` (``vs_5_0``, ``ps_5_0``, ``gs_5_0``, ``cs_5_0``, or 4_0/4_1) is inferred from the
    entry's signature and attributes when not given.  Raises :class:`CompileError` whose
    ``diagnostics`` list every error with file, line and column.
    """
    r = compile_program(source, entry=entry, profile=profile, defines=defines,
                        include_dirs=include_dirs, filename=filename, read_file=read_file)
    key = (source_hash(r.pp.text, *r.pp.includes), entry, r.program.profile,
           tuple(sorted((defines or {}).items())))
    sh = Shader(r.program, r.sources, r.warnings, r.program.unit.span.file, key)
    files = {r.name: r.text}
    for inc in r.pp.includes[1:]:
        if inc not in files:
            try:
                files[inc] = (read_file or _read_text)(inc)
            except (OSError, UnicodeDecodeError):
                pass
    #: what recompiling this shader needs (a capture stores it): main file, includes, options
    sh.origin = {"name": r.name, "files": files, "entry": entry, "profile": r.program.profile,
                 "defines": dict(defines or {}), "include_dirs": [str(d) for d in include_dirs]}
    return sh


def _read_text(path: str) -> str:
    from pathlib import Path

    return Path(path).read_text(encoding="utf-8-sig")
