"""Shader traces as plain data, with time travel and watch expressions.

A :class:`ShaderTrace` is what the debugger shows for one invocation (a pixel and its quad
helpers, or a vertex): the list of :class:`Step`s the shader took — source span, function,
call depth, which of the recorded lanes were active, every variable written with its value
before and after — plus the inputs and outputs.  The values of all variables at any step are
reconstructed from the writes (stepping backwards is as cheap as forwards), and
:meth:`ShaderTrace.evaluate` runs any HLSL expression in the scope of a step with the same
compiler.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..codegen.emit import Emitter, _Fn
from ..codegen.module import runtime_namespace
from ..lang import ast
from ..lang.check import Checker, ErrorType
from ..lang.diagnostics import CompileError, DiagnosticSink
from ..lang.parser import PlainText, parse_fragment
from ..lang.source import Span
from ..lang.symbols import Scope, VarSymbol
from ..runtime.core import Context
from ..runtime.footprint import TextureFetch
from ..runtime.tracer import Recorder


@dataclass
class Write:
    """A variable written by a step: its value (recorded lanes) before and after."""

    name: str
    var_id: int
    before: Any
    after: Any


@dataclass
class Step:
    """One executed statement (or function entry/exit, branch, loop iteration, return, discard,
    a geometry shader's ``append`` / ``restart``)."""

    index: int
    kind: str
    span: Span | None
    function: str
    depth: int
    active: np.ndarray
    writes: list[Write] = field(default_factory=list)
    taken: np.ndarray | None = None
    iteration: int | None = None
    #: ``append``: the emitted vertex (the output struct, recorded lanes); ``return``: the value
    value: Any = None
    #: the texture reads the statement made (footprints: coordinates, LOD, texels, result)
    fetches: list[TextureFetch] = field(default_factory=list)

    @property
    def line(self) -> int | None:
        return self.span.line if self.span else None


class ShaderTrace:
    """The recorded execution of one batch of lanes (a quad: the pixel and its helpers)."""

    def __init__(self, shader: Any, recorder: Recorder, outputs: dict[str, Any], lane: int = 0,
                 inputs: dict[str, Any] | None = None):
        self.shader = shader
        self.module = shader.traced_module
        self.lane = lane
        self.outputs = outputs
        self.inputs = inputs or {}
        self.truncated = recorder.truncated
        self.steps: list[Step] = []
        self._build(recorder)

    # ---------------------------------------------------------------- building
    def _build(self, rec: Recorder) -> None:
        mod = self.module
        current: dict[int, Any] = {}
        stack: list[str] = [mod.functions.get(1).name if mod.functions else "main"]
        pending: list[tuple[int, TextureFetch]] = []   # (call depth, read) until its statement
        for ev in rec.events:
            if ev.kind == "fetch":          # belongs to the statement that made the read
                if 0 <= ev.sid < len(mod.spans):
                    ev.value.texture = self._object_text(mod.spans[ev.sid]) or ev.value.texture
                pending.append((ev.depth, ev.value))
                continue
            span = None
            fname = stack[-1] if stack else "?"
            if ev.kind in ("enter", "leave"):
                f = mod.functions.get(ev.sid)
                fname = f.name if f is not None else "?"
                span = f.decl.span if f is not None else None
                if ev.kind == "enter":
                    stack.append(fname)
                elif len(stack) > 1:
                    stack.pop()
            elif 0 <= ev.sid < len(mod.spans):
                span = mod.spans[ev.sid]
            writes = []
            for vid, val in ev.writes.items():
                sym = mod.symbols.get(vid)
                writes.append(Write(sym.name if sym else f"v{vid}", vid, current.get(vid), val))
                current[vid] = val
            step = Step(len(self.steps), ev.kind, span, fname, ev.depth, ev.active, writes,
                        ev.taken, ev.value if ev.kind == "iteration" else None,
                        ev.value if ev.kind in ("append", "return") else None)
            if ev.kind not in ("enter", "leave"):
                step.fetches = [fp for d, fp in pending if d == ev.depth]
                pending = [(d, fp) for d, fp in pending if d != ev.depth]
            self.steps.append(step)

    def _object_text(self, span: Span) -> str | None:
        """The texture expression of a read (``diffuse_map`` of ``diffuse_map.Sample(...)``)."""
        text = self.shader.sources.line(span.file, span.line) if hasattr(self.shader, "sources") else None
        if not text:
            return None
        head = text[span.column - 1:]
        for i, ch in enumerate(head):
            if ch == "." or (ch == "[" and i > 0 and head[:i].strip().isidentifier()):
                return head[:i].strip() or None
        return None

    # ---------------------------------------------------------------- time travel
    def values_at(self, step: int) -> dict[str, Any]:
        """Every variable's value after ``step`` (innermost function's names win)."""
        out: dict[str, Any] = {}
        ids: dict[str, int] = {}
        for s in self.steps[: step + 1]:
            for w in s.writes:
                out[w.name] = w.after
                ids[w.name] = w.var_id
        return out

    def value(self, step: int, name: str) -> Any:
        vals = self.values_at(step)
        if name not in vals:
            raise KeyError(f"'{name}' has no value at step {step} (not written yet, or not in this shader)")
        return vals[name]

    def lane_value(self, step: int, name: str) -> Any:
        """The traced lane's value of ``name`` after ``step``."""
        v = np.asarray(self.value(step, name)) if not isinstance(self.value(step, name), dict) else self.value(step, name)
        return _lane(v, self.lane)

    def next_write(self, name: str, after: int = -1) -> int | None:
        """Index of the next step (after ``after``) that writes ``name`` for the traced lane."""
        for s in self.steps[after + 1:]:
            if s.active[self.lane] and any(w.name == name for w in s.writes):
                return s.index
        return None

    def run_to_line(self, line: int, after: int = -1) -> int | None:
        for s in self.steps[after + 1:]:
            if s.line == line and s.kind == "step" and s.active[self.lane]:
                return s.index
        return None

    def find(self, condition: str, after: int = -1) -> int | None:
        """The first step after ``after`` where the HLSL ``condition`` holds for the traced lane."""
        for s in self.steps[after + 1:]:
            if s.kind != "step":
                continue
            try:
                v = self.evaluate(s.index, condition)
            except (CompileError, KeyError):
                continue
            if bool(np.asarray(_lane(np.asarray(v), self.lane)).all()):
                return s.index
        return None

    # ---------------------------------------------------------------- watch expressions
    def evaluate(self, step: int, expression: str) -> Any:
        """Value of an HLSL expression in the scope of ``step`` (recorded lanes), compiled by
        the same compiler; errors are CompileError with fxc-style diagnostics."""
        prog = self.shader.program
        values = self.values_at(step)
        mod = self.module
        by_name: dict[str, VarSymbol] = {}
        for sym in mod.symbols.values():
            if sym.name in values and sym.kind in ("local", "param", "static"):
                by_name[sym.name] = sym
        sink = DiagnosticSink()
        tm = PlainText(f"({expression});", "<watch>")
        fr = parse_fragment(tm, sink, known_types=set(prog.structs))
        if fr is None or sink.has_errors or len(fr.body) != 1 or not isinstance(fr.body[0], ast.ExprStmt):
            if not sink.has_errors:
                sink.error("X3000", "a watch is one expression", tm.span(0, len(tm.text)))
            raise CompileError(sink.sorted())
        e = fr.body[0].expr
        chk = Checker(sink)
        chk.profile = prog.profile
        for g in prog.globals:
            chk.file_scope.vars[g.name] = g
        for cb in prog.cbuffers:
            for m in cb.members:
                chk.file_scope.vars[m.name] = m
        for fs in prog.functions:
            chk.functions.setdefault(fs.name, []).append(fs)
        chk.structs.update(prog.structs)
        from ..lang.symbols import TypeSymbol
        for n, st in prog.structs.items():
            chk.types[n] = TypeSymbol(n, st, st and Span("<watch>", 1, 1, 1, 1))
        chk.scope = Scope(chk.file_scope)
        for name, sym in by_name.items():
            chk.scope.vars[name] = sym
        t = chk.expr(e)
        if sink.has_errors or isinstance(t, ErrorType):
            raise CompileError(sink.sorted())
        em = Emitter(prog)
        em.fn = _Fn(prog.entry)
        em.out = []
        em.ind = 1
        code = em.ex(e)
        lines = ["def watch(c, m, G):"] + em.out + [f"    return {code}"]
        src = "\n".join(em.const_lines + lines) + "\n"
        ns = runtime_namespace()
        exec(compile(src, "<hlslpy watch>", "exec"), ns)  # noqa: S102 - sealed like shader modules
        c = self._bound(len(np.asarray(self.steps[0].active)) if self.steps else 1)
        local = {em.var(sym): values[name] for name, sym in by_name.items()}
        fn = ns["watch"]
        fn.__globals__.update(local)
        return fn(c, None, c.g)

    _constants: dict[str, Any] | None = None
    _resources: dict[str, Any] | None = None
    _cbuffer_data: dict[str, bytes] | None = None

    def _bound(self, n: int = 1) -> Context:
        """A context of ``n`` lanes with the globals the traced run saw: cbuffer members decoded
        through fxc's packing from the bound buffers' bytes, uniforms and resource views."""
        from ..codegen.invoke import bind_globals

        c = Context(n=n)
        bind_globals(c, self.shader.program, self.shader.module, self._constants, self._resources,
                     self._cbuffer_data)
        return c

    def constants(self) -> dict[str, dict[str, Any]]:
        """The bound constants by constant buffer and member (``{"cbPerFrame": {"light": ...}}``),
        each value as the shader reads it (numpy, the member's shape)."""
        g = self._bound().g
        return {cb.name: {m.name: g.get(f"g_{m.name}") for m in cb.members}
                for cb in self.shader.program.cbuffers}

    def resources(self) -> dict[str, Any]:
        """The resources and samplers the shader declares, by name, with what was bound to each
        (a view, a sampler state, or an unbound marker)."""
        g = self._bound().g
        return {v.name: g.get(f"g_{v.name}") for v in self.shader.program.globals if v.kind == "resource"}

    # ---------------------------------------------------------------- plain data
    def to_json(self) -> dict[str, Any]:
        """The documented trace format (lists and numbers only).

        Every value is lane-first: one entry per recorded lane (uniform values repeated), and
        ``lane`` is the traced lane's index among them.  A step may carry ``value`` (the vertex
        an ``append`` emits, the value a ``return`` returns) and ``fetches`` (its texture reads:
        method, texture, dimension, filter and per recorded lane the coordinates, ``lod`` and
        ``clamped_lod``, ``mips`` as [level, weight], ``texels`` as {slice, mip, x, y, z,
        weight, border} and the ``result``; null for an inactive lane).  A geometry-shader
        trace's ``outputs`` are the vertices the invocation emitted, in emission order.
        """
        return {
            "entry": self.shader.entry, "profile": self.shader.profile, "lane": self.lane,
            "truncated": self.truncated,
            "steps": [{
                "index": s.index, "kind": s.kind, "function": s.function, "depth": s.depth,
                "file": s.span.file if s.span else None, "line": s.line,
                "column": s.span.column if s.span else None,
                "end_column": s.span.end_column if s.span else None,
                "active": np.asarray(s.active).tolist(),
                "taken": None if s.taken is None else np.asarray(s.taken).tolist(),
                "iteration": s.iteration,
                **({"value": _json(s.value)} if s.value is not None else {}),
                **({"fetches": [f.to_json() for f in s.fetches]} if s.fetches else {}),
                "writes": [{"name": w.name, "before": _json(w.before), "after": _json(w.after)} for w in s.writes],
            } for s in self.steps],
            "outputs": {k: _json(v) for k, v in self.outputs.items()},
        }


def _lane(v: Any, lane: int) -> Any:
    if isinstance(v, dict):
        return {k: _lane(x, lane) for k, x in v.items()}
    a = np.asarray(v)
    return a[lane] if a.ndim >= 1 and a.shape[0] > lane and a.ndim > 0 else a


def _json(v: Any) -> Any:
    if v is None:
        return None
    if isinstance(v, dict):
        return {k[2:] if k.startswith("m_") else k: _json(x) for k, x in v.items()}
    a = np.asarray(v)
    if a.dtype == np.bool_:
        return a.tolist()
    if a.dtype.kind == "f":
        return np.where(np.isfinite(a), a, np.nan).astype(float).tolist() if a.ndim else float(a)
    return a.tolist()


def trace_run(shader: Any, inputs: dict[str, Any], *, constants: dict[str, Any] | None = None,
              resources: dict[str, Any] | None = None, lanes: int | None = None, quads: bool = False,
              lane: int = 0, cbuffer_data: dict[str, bytes] | None = None) -> ShaderTrace:
    """Run ``shader`` traced on a few lanes (a quad for pixel shaders) and return the trace."""
    rec = Recorder()
    out = shader.run(inputs, constants=constants, resources=resources, lanes=lanes, quads=quads, tracer=rec,
                     cbuffer_data=cbuffer_data)
    tr = ShaderTrace(shader, rec, out, lane=lane, inputs=inputs)
    tr._constants = constants
    tr._resources = resources
    tr._cbuffer_data = cbuffer_data
    return tr
