"""Typed AST → Python source that runs a shader for N lanes at once over numpy.

Each HLSL function becomes one Python function ``f<uid>_<name>(c, m, *params)``: ``c`` is the
run context (lane count, globals, resources, tracer), ``m`` the active-lane mask (``None`` =
all lanes).  Control flow is masked: an ``if`` computes the masks of its two branches and
skips a branch no lane takes; loops run while any lane is active; ``return``, ``break``,
``continue`` and ``discard`` retire lanes from the mask.  Stores under a partial mask keep the
old value in inactive lanes.

Sealing: the source contains no text from the shader except identifiers the checker accepted,
mangled with a prefix (``v12_input``, ``f3_main``, ``'m_color'``), and numbers re-rendered from
their parsed values.  The HLSL source lines are *not* in the executed code; the readable
listing (``Shader.python_source``) interleaves them as comments after generation.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from typing import Any

from ..lang import ast
from ..lang import types as T
from ..lang.check import ErrorType, Program
from ..lang.source import Span
from ..lang.symbols import FunctionSymbol, VarSymbol

_IDENT = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")
_TEXEL_METHODS = {"Sample", "SampleBias", "SampleGrad", "SampleLevel", "Load"}
#: texture reads the traced variant reports with their footprint (Recorder.fetch)
_FETCH_METHODS = {"Sample", "SampleBias", "SampleGrad", "SampleLevel", "SampleCmp", "SampleCmpLevelZero", "Load"}
_RANK_INTRINSICS = {"all", "any", "ddx", "ddx_coarse", "ddx_fine", "ddy", "ddy_coarse", "ddy_fine", "fwidth"}


class CodegenError(Exception):
    """A construct the code generator does not support (reported with its location)."""

    def __init__(self, message: str, span: Span | None):
        self.span = span
        where = f"{span.file}({span.line},{span.column}): " if span else ""
        super().__init__(f"{where}error: {message}")


def ident(name: str) -> str:
    """A checked identifier, ready to be part of a mangled Python name."""
    if not _IDENT.match(name):  # the grammar guarantees this; refuse anything else outright
        raise CodegenError(f"invalid identifier {name!r}", None)
    return name


def dt_of(t: T.Type) -> str:
    k = T.scalar_kind(t)
    if k is None:
        return "f"
    if k == T.ScalarKind.BOOL:
        return "b"
    if k == T.ScalarKind.DOUBLE:
        return "d"
    if k in (T.ScalarKind.UINT, T.ScalarKind.DWORD, T.ScalarKind.MIN16UINT):
        return "u"
    if T.is_int_kind(k):
        return "i"
    return "f"


_CONV_NAME = {"f": "float", "d": "double", "i": "int", "u": "uint", "b": "bool"}


def rank_of(t: T.Type) -> int:
    if isinstance(t, T.ArrayType):
        return 1 + rank_of(t.element)
    if isinstance(t, T.MatrixType):
        return 2
    if isinstance(t, T.VectorType):
        return 1
    return 0


def base_of(t: T.Type) -> T.Type:
    while isinstance(t, T.ArrayType):
        t = t.element
    return t


def is_aggregate(t: T.Type) -> bool:
    return isinstance(base_of(t), T.StructType)


def field_key(name: str) -> str:
    return "m_" + ident(name)


def tinfo(t: T.Type, extra: int = 0) -> Any:
    """Rank description of a value: int for numeric leaves, dict per struct field."""
    if isinstance(t, T.ArrayType):
        return tinfo(t.element, extra + 1)
    if isinstance(t, T.StructType):
        return {field_key(f.name): tinfo(f.type, extra) for f in t.fields}
    return rank_of(t) + extra


def tinfo_code(ti: Any) -> str:
    if isinstance(ti, dict):
        return "{" + ", ".join(f"{k!r}: {tinfo_code(v)}" for k, v in ti.items()) + "}"
    return str(int(ti))


def shape_info(t: T.Type, prefix: tuple[int, ...] = ()) -> Any:
    """(shape, dtype) per leaf — for zero values and struct casts."""
    if isinstance(t, T.ArrayType):
        return shape_info(t.element, prefix + ((t.size or 1),))
    if isinstance(t, T.StructType):
        return {field_key(f.name): shape_info(f.type, prefix) for f in t.fields}
    return (prefix + T.shape_of(t), dt_of(t))


def shape_info_code(si: Any) -> str:
    if isinstance(si, dict):
        return "{" + ", ".join(f"{k!r}: {shape_info_code(v)}" for k, v in si.items()) + "}"
    shape, dt = si
    return f"({tuple(int(x) for x in shape)!r}, {dt!r})"


def zeros_code(t: T.Type) -> str:
    si = shape_info(t)
    return _zeros(si)


def _zeros(si: Any) -> str:
    if isinstance(si, dict):
        return "{" + ", ".join(f"{k!r}: {_zeros(v)}" for k, v in si.items()) + "}"
    shape, dt = si
    return f"R.zeros(c, {tuple(int(x) for x in shape)!r}, {dt!r})"


@dataclass
class _Loop:
    brk: str
    cont: str | None


@dataclass
class _Fn:
    sym: FunctionSymbol
    tmp: int = 0
    loops: list[_Loop] = field(default_factory=list)
    dead: bool = False
    #: uids of array variables updated in place (see _private_arrays)
    private: frozenset[int] = frozenset()


class Emitter:
    """Generates the module source for one checked program."""

    def __init__(self, program: Program, *, trace: bool = False):
        self.p = program
        self.trace = trace
        self.out: list[str] = []
        self.ind = 1
        self.consts: dict[tuple[str, Any], str] = {}
        self.const_values: dict[str, tuple[str, Any]] = {}
        self.const_lines: list[str] = []
        self.spans: list[Span] = []
        self.line_marks: list[tuple[int, Span]] = []   # (output line index, span) for the listing
        self.fn: _Fn | None = None
        self.names: dict[int, str] = {}
        self.ids: dict[int, int] = {}     # symbol uid -> stable variable id (trace records use it)
        self.symbols: dict[int, VarSymbol] = {}
        self.statics: list[VarSymbol] = []
        # Deterministic numbering: the same program always gives the same source.
        self.fnums: dict[int, int] = {id(f): i + 1 for i, f in enumerate(program.functions)}

    # ---------------------------------------------------------------- plumbing
    def w(self, line: str) -> None:
        self.out.append("    " * self.ind + line)

    def mark(self, span: Span) -> int:
        sid = len(self.spans)
        self.spans.append(span)
        self.line_marks.append((len(self.out), span))
        return sid

    def tmp(self) -> str:
        assert self.fn is not None
        self.fn.tmp += 1
        return f"t{self.fn.tmp}"

    def const(self, value: Any, dt: str) -> str:
        key = (dt, value if not (isinstance(value, float) and math.isnan(value)) else "nan")
        if key in self.consts:
            return self.consts[key]
        name = f"K{len(self.consts)}"
        self.consts[key] = name
        self.const_values[name] = (dt, value)
        if dt in ("f", "d"):
            v = float(value)
            lit = "R.INF" if v == math.inf else "-R.INF" if v == -math.inf else "R.NAN" if math.isnan(v) else repr(v)
            self.const_lines.append(f"{name} = R.scalar({lit}, {dt!r})")
        elif dt == "b":
            self.const_lines.append(f"{name} = R.scalar({bool(value)!r}, 'b')")
        else:
            self.const_lines.append(f"{name} = R.scalar({int(value)!r}, {dt!r})")
        return name

    def var(self, sym: VarSymbol) -> str:
        name = self.names.get(sym.uid)
        if name is None:
            if sym.kind in ("uniform", "cbuffer", "resource", "static", "groupshared") and sym.decl is not None \
                    and not self._is_local_static(sym):
                name = f"G['g_{ident(sym.name)}']"
            else:
                name = f"v{len(self.names) + 1}_{ident(sym.name)}"
            self.names[sym.uid] = name
            self.ids[sym.uid] = len(self.ids) + 1
            self.symbols[self.ids[sym.uid]] = sym
        return name

    def _is_local_static(self, sym: VarSymbol) -> bool:
        return False

    # ---------------------------------------------------------------- module
    def module(self) -> str:
        body: list[str] = []
        rel: list[tuple[int, Span]] = []
        for f in self.p.functions:
            if f.decl.body is None or not f.defined:
                continue
            self.out = []
            first = len(self.line_marks)
            self.function(f)
            rel.extend((len(body) + i, sp) for i, sp in self.line_marks[first:])
            body.extend(self.out)
            body.append("")
        self.out = []
        self.ind = 1
        self.globals_init()
        init = self.out
        head = ["# Generated by hlslpy from a checked HLSL program. Do not edit.", ""]
        head.extend(self.const_lines)
        head.append("")
        head.append("def init_globals(c, G):")
        head.extend(init or ["    pass"])
        head.append("")
        self.line_marks = [(len(head) + i, sp) for i, sp in rel]
        return "\n".join(head + body) + "\n"

    def globals_init(self) -> None:
        """Static globals get their initial values once per run."""
        self.fn = _Fn(FunctionSymbol("<globals>", None, [], [], T.VOID))  # type: ignore[arg-type]
        self.w("m = None")
        for g in self.p.globals:
            if g.kind in ("static", "groupshared") and g.decl is not None:
                name = self.var(g)
                if g.kind == "groupshared" and not isinstance(g.type, ErrorType):
                    self.w(f"{name} = R.gs_alloc(c, {shape_info_code(shape_info(g.type))})")
                elif g.decl.init is not None and not isinstance(g.type, ErrorType):
                    code = self.init_value(g.decl.init, g.type)
                    self.w(f"{name} = {code}")
                elif g.kind == "static":
                    self.w(f"{name} = {zeros_code(g.type)}")
        self.fn = None

    # ---------------------------------------------------------------- functions
    def fname(self, f: FunctionSymbol) -> str:
        return f"f{self.fnums.get(id(f), 0)}_{ident(f.name)}"

    def function(self, f: FunctionSymbol) -> None:
        self.fn = _Fn(f)
        params = [self.var(p) for p in f.params]
        self.ind = 0
        self.w(f"def {self.fname(f)}(c, m, {', '.join(params)}):" if params else f"def {self.fname(f)}(c, m):")
        self.ind = 1
        self.w("G = c.g")
        self.w("r = None")
        assert f.decl.body is not None
        if not self.trace:
            self.fn.private = _private_arrays(f.decl.body)
            for p in f.params:
                if p.uid in self.fn.private:
                    self.w(f"{self.var(p)} = R.own(c, {self.var(p)}, {tinfo_code(tinfo(p.type))})")
        if self.trace:
            pairs = ", ".join(f"({self.ids[p.uid]}, {self.var(p)}, {tinfo_code(tinfo(p.type))})"
                              for p in f.params)
            self.w(f"c.tracer.enter({self.fnums.get(id(f), 0)}, m, ({pairs}{',' if len(f.params) == 1 else ''}))")
        assert f.decl.body is not None
        self.stmts(f.decl.body.stmts)
        outs = [self.var(p) for p, mode in zip(f.params, f.param_modes, strict=True) if mode in ("out", "inout")]
        if self.trace:
            self.w(f"c.tracer.leave({self.fnums.get(id(f), 0)}, m)")
        if outs:
            self.w(f"return (r, {', '.join(outs)})")
        else:
            self.w("return r")
        self.fn = None

    # ---------------------------------------------------------------- statements
    def stmt(self, s: ast.Stmt) -> None:
        assert self.fn is not None
        if self.fn.dead:
            return
        if isinstance(s, ast.Block):
            self.stmts(s.stmts)
            return
        if isinstance(s, ast.EmptyStmt | ast.StructStmt | ast.TypedefStmt):
            return
        sid = self.mark(s.span)
        if isinstance(s, ast.DeclStmt):
            for d in s.decls:
                self.decl(d, sid)
        elif isinstance(s, ast.ExprStmt):
            code = self.ex(s.expr, statement=True)
            if code and code != "None":
                self.w(code)
            if not _stream_call(s.expr):     # an Append/RestartStrip is its own traced step
                self.trace_step(sid, self.written(s.expr))
        elif isinstance(s, ast.If):
            self.if_(s, sid)
        elif isinstance(s, ast.For):
            self.loop(s, sid, init=s.init, cond=s.cond, step=s.step, body=s.body, do=False)
        elif isinstance(s, ast.While):
            self.loop(s, sid, init=None, cond=s.cond, step=None, body=s.body, do=False)
        elif isinstance(s, ast.DoWhile):
            self.loop(s, sid, init=None, cond=s.cond, step=None, body=s.body, do=True)
        elif isinstance(s, ast.Switch):
            self.switch(s, sid)
        elif isinstance(s, ast.Return):
            f = self.fn.sym
            if s.value is not None and not isinstance(f.return_type, T.VoidType):
                v = self.conv(self.ex(s.value), s.value.type, f.return_type)
                if is_aggregate(f.return_type) or isinstance(f.return_type, T.ArrayType):
                    self.w(f"r = R.put_agg(c, r, {v}, m, {tinfo_code(tinfo(f.return_type))})")
                else:
                    self.w(f"r = R.put(c, r, {v}, m, {rank_of(f.return_type)})")
            if self.trace:
                self.w(f"c.tracer.event({sid}, m, 'return', r, {tinfo_code(tinfo(f.return_type))})")
            self.w("m = c.nolanes()")
            self.fn.dead = True
        elif isinstance(s, ast.Break):
            loop = self.fn.loops[-1]
            self.w(f"{loop.brk} = R.m_or({loop.brk}, m)")
            self.w("m = c.nolanes()")
            self.fn.dead = True
        elif isinstance(s, ast.Continue):
            loop = next(lp for lp in reversed(self.fn.loops) if lp.cont is not None)
            self.w(f"{loop.cont} = R.m_or({loop.cont}, m)")
            self.w("m = c.nolanes()")
            self.fn.dead = True
        elif isinstance(s, ast.Discard):
            if self.trace:
                self.w(f"c.tracer.event({sid}, m, 'discard', None)")
            self.w("R.discard(c, m)")
            self.w("m = c.nolanes()")
            self.fn.dead = True
        else:  # pragma: no cover - the checker only lets the above through
            raise CodegenError(f"unsupported statement {type(s).__name__}", s.span)

    def stmts(self, stmts: list[ast.Stmt]) -> None:
        """A statement list; after a statement that may retire lanes, the rest is a region
        that can run on compacted lanes."""
        assert self.fn is not None
        for i, s in enumerate(stmts):
            if self.fn.dead:
                return
            self.stmt(s)
            rest = stmts[i + 1:]
            if rest and not self.fn.dead and _retires(s):
                self.region(rest, lambda rest=rest: self.stmts(rest))
                return

    def region(self, nodes: list[ast.Stmt], body: Any) -> None:
        """Emit ``body`` so that, when few lanes are active, it runs on those lanes only."""
        assert self.fn is not None
        if self.trace or self.p.stage not in ("ps", "vs"):
            body()
            return
        used, written, declared = _region_symbols(nodes)
        if any(sym.kind in ("static", "groupshared", "uniform", "cbuffer", "resource") for sym in written):
            body()
            return
        outer = [sym for sym in used if sym not in declared and sym.kind in ("local", "param")
                 and not isinstance(sym.type, ErrorType | T.ObjectType)]
        if not outer and not nodes:
            body()
            return
        cz = self.tmp()
        k = cz[1:]
        self.w(f"{cz} = R.compactor(c, m)")
        self.w(f"if {cz} is not None:")
        self.ind += 1
        self.w(f"c{k} = c")
        for sym in outer:
            v = self.var(sym)
            self.w(f"o{k}_{v} = {v}")
            self.w(f"{v} = {cz}.take({v}, {tinfo_code(tinfo(sym.type))})")
        ret = self.fn.sym.return_type
        has_r = not isinstance(ret, T.VoidType | ErrorType)
        if has_r:
            self.w(f"o{k}_r = r")
            self.w(f"r = {cz}.take(r, {tinfo_code(tinfo(ret))})")
        loops = [(lp.brk, lp.cont) for lp in self.fn.loops]
        for brk, cont in loops:
            for mv in (brk, cont):
                if mv:
                    self.w(f"o{k}_{mv} = {mv}")
                    self.w(f"{mv} = {cz}.take_mask({mv})")
        self.w(f"c = {cz}.c")
        self.w(f"m = {cz}.mask")
        self.ind -= 1
        dead = self.fn.dead
        body()
        self.fn.dead = dead
        self.w(f"if {cz} is not None:")
        self.ind += 1
        for sym in outer:
            if sym in written:
                v = self.var(sym)
                self.w(f"{v} = {cz}.put(o{k}_{v}, {v}, {tinfo_code(tinfo(sym.type))})")
            else:
                self.w(f"{self.var(sym)} = o{k}_{self.var(sym)}")
        if has_r:
            self.w(f"r = {cz}.put(o{k}_r, r, {tinfo_code(tinfo(ret))})")
        for brk, cont in loops:
            for mv in (brk, cont):
                if mv:
                    self.w(f"{mv} = {cz}.put_mask(o{k}_{mv}, {mv})")
        self.w(f"m = {cz}.restore(m)")
        self.w(f"c = c{k}")
        self.ind -= 1

    def trace_step(self, sid: int, syms: list[VarSymbol]) -> None:
        if not self.trace:
            return
        vals = ", ".join(f"({self.ids[s.uid]}, {self.var(s)}, {tinfo_code(tinfo(s.type))})" for s in syms)
        self.w(f"c.tracer.step({sid}, m, ({vals}{',' if len(syms) == 1 else ''}))")

    def written(self, e: ast.Expr) -> list[VarSymbol]:
        """Variables an expression statement writes (for the tracer)."""
        out: list[VarSymbol] = []
        for n in ast.walk(e):
            target = None
            if isinstance(n, ast.Assign):
                target = n.target
            elif isinstance(n, ast.Unary | ast.Postfix) and n.op in ("++", "--"):
                target = n.operand
            elif isinstance(n, ast.Call | ast.MethodCall) and n.resolved is not None:
                modes = getattr(n.resolved, "param_modes", [])
                for a, md in zip(n.args, modes, strict=False):
                    if md in ("out", "inout"):
                        b = _base_name(a)
                        if b is not None and b not in out:
                            out.append(b)
            if target is not None:
                b = _base_name(target)
                if b is not None and b not in out:
                    out.append(b)
        return out

    def decl(self, d: ast.VarDecl, sid: int) -> None:
        sym = d.symbol
        if sym is None or isinstance(sym.type, ErrorType):
            return
        name = self.var(sym)
        if sym.kind == "static" and self.fn is not None and self.fn.sym.decl is not None:
            # A static local keeps one value for the run: initialise it in the globals.
            self.statics.append(sym)
        if d.init is not None:
            code = self.init_value(d.init, sym.type)
        else:
            code = zeros_code(sym.type)
        self.w(f"{name} = {code}")
        if self.fn is not None and sym.uid in self.fn.private:
            self.w(f"{name} = R.own(c, {name}, {tinfo_code(tinfo(sym.type))})")
        self.trace_step(sid, [sym])

    def init_value(self, init: ast.Expr, t: T.Type) -> str:
        if isinstance(init, ast.InitList):
            leaves: list[tuple[str, T.Type]] = []
            self._flatten(init, leaves)
            return self.from_scalars(leaves, t)
        return self.conv(self.ex(init), init.type, t)

    def _flatten(self, e: ast.Expr, out: list[tuple[str, T.Type]]) -> None:
        if isinstance(e, ast.InitList):
            for it in e.items:
                self._flatten(it, out)
            return
        t = e.type
        code = self.ex(e)
        self._scalars_of(code, t, out)

    def _scalars_of(self, code: str, t: T.Type, out: list[tuple[str, T.Type]]) -> None:
        if isinstance(t, T.StructType):
            v = self.tmp()
            self.w(f"{v} = {code}")
            for f in t.fields:
                self._scalars_of(f"{v}[{field_key(f.name)!r}]", f.type, out)
        elif isinstance(t, T.ArrayType):
            v = self.tmp()
            self.w(f"{v} = {code}")
            for i in range(t.size or 0):
                self._scalars_of(f"R.index(c, {v}, {i}, {rank_of(t.element)})", t.element, out)
        else:
            out.append((code, t))

    def from_scalars(self, leaves: list[tuple[str, T.Type]], t: T.Type) -> str:
        """Build a value of type ``t`` from a flat list of component sources (initializer lists)."""
        pos = [0]

        def take(n: int, target: T.Type) -> str:
            parts, ranks = [], []
            got = 0
            while got < n and pos[0] < len(leaves):
                code, lt = leaves[pos[0]]
                pos[0] += 1
                parts.append(self.conv(code, lt, T.with_kind(lt, T.scalar_kind(target) or T.ScalarKind.FLOAT)
                                       if T.is_numeric(lt) else lt))
                ranks.append(rank_of(lt))
                got += T.component_count(lt)
            return f"R.build([{', '.join(parts)}], {ranks!r}, {T.shape_of(target)!r}, {dt_of(target)!r})"

        def build(tt: T.Type) -> str:
            if isinstance(tt, T.StructType):
                return "{" + ", ".join(f"{field_key(f.name)!r}: {build(f.type)}" for f in tt.fields) + "}"
            if isinstance(tt, T.ArrayType):
                elems = [build(tt.element) for _ in range(tt.size or 0)]
                return f"R.stack([{', '.join(elems)}], {tinfo_code(tinfo(tt.element))})"
            return take(T.component_count(tt), tt)

        return build(t)

    # -- control flow
    def if_(self, s: ast.If, sid: int) -> None:
        assert self.fn is not None
        cond = self.cond_code(s.cond)
        t = self.tmp()
        mt, me = self.tmp(), self.tmp()
        self.w(f"{t} = {cond}")
        self.w(f"{mt} = R.m_and(c, m, {t})")
        self.w(f"{me} = R.m_andnot(c, m, {t})")
        if self.trace:
            self.w(f"c.tracer.branch({sid}, m, {mt})")
        self.w(f"if R.live({mt}):")
        self.ind += 1
        self.w(f"m = {mt}")
        dead_before = self.fn.dead
        self.region([s.then], lambda: self.stmt_block(s.then))
        self.w(f"{mt} = m")
        self.ind -= 1
        self.fn.dead = dead_before
        if s.otherwise is not None:
            self.w(f"if R.live({me}):")
            self.ind += 1
            self.w(f"m = {me}")
            self.region([s.otherwise], lambda: self.stmt_block(s.otherwise))
            self.w(f"{me} = m")
            self.ind -= 1
            self.fn.dead = dead_before
        self.w(f"m = R.m_or({mt}, {me})")

    def stmt_block(self, s: ast.Stmt) -> None:
        n = len(self.out)
        self.stmt(s)
        if len(self.out) == n:
            self.w("pass")

    def loop(self, s: ast.Stmt, sid: int, *, init, cond, step, body, do: bool) -> None:
        assert self.fn is not None
        if init is not None:
            self.stmt(init)
        k = self.tmp()
        mb, mc, mx, it = f"mb{k}", f"mc{k}", f"mx{k}", f"it{k}"
        self.w(f"{mb} = c.nolanes()")
        self.w(f"{mx} = c.nolanes()")
        self.w(f"{it} = 0")
        self.w("while True:")
        self.ind += 1
        if not do and cond is not None:
            self._loop_cond(cond, mx)
        self.w(f"{it} += 1")
        self.w(f"if {it} > c.loop_limit:")
        self.w(f"    R.loop_limit(c, {sid}, c.loop_limit)")
        if self.trace:
            self.w(f"c.tracer.iteration({sid}, m, {it})")
        self.w(f"{mc} = c.nolanes()")
        self.fn.loops.append(_Loop(mb, mc))
        dead_before = self.fn.dead
        self.region([body], lambda: self.stmt_block(body))
        self.fn.dead = dead_before
        self.fn.loops.pop()
        self.w(f"m = R.m_or(m, {mc})")
        if step is not None:
            self.w("if R.live(m):")
            self.ind += 1
            code = self.ex(step, statement=True)
            if code and code != "None":
                self.w(code)
            self.w("pass")
            self.ind -= 1
        if do and cond is not None:
            self._loop_cond(cond, mx)
        elif cond is None:
            self.w("if not R.live(m):")
            self.w("    break")
        self.ind -= 1
        self.w(f"m = R.m_or({mx}, {mb})")

    def _loop_cond(self, cond: ast.Expr, mx: str) -> None:
        t = self.tmp()
        self.w(f"{t} = {self.cond_code(cond)}")
        self.w(f"{mx} = R.m_or({mx}, R.m_andnot(c, m, {t}))")
        self.w(f"m = R.m_and(c, m, {t})")
        self.w("if not R.live(m):")
        self.w("    break")

    def switch(self, s: ast.Switch, sid: int) -> None:
        assert self.fn is not None
        sel = self.tmp()
        self.w(f"{sel} = {self.conv(self.ex(s.expr), s.expr.type, T.INT if dt_of(s.expr.type) != 'u' else T.UINT)}")
        k = self.tmp()
        mentry, mb, fall, anym = f"ms{k}", f"mb{k}", f"mf{k}", f"ma{k}"
        self.w(f"{mentry} = m")
        self.w(f"{mb} = c.nolanes()")
        self.w(f"{fall} = c.nolanes()")
        # lanes matching some case label (for default)
        values = [v for cs in s.cases for v in cs.values if v is not None]
        if values:
            conds = " | ".join(f"({sel} == {self.ex(v)})" for v in values)
            self.w(f"{anym} = R.m_and(c, m, {conds})")
        else:
            self.w(f"{anym} = c.nolanes()")
        dead_before = self.fn.dead
        self.fn.loops.append(_Loop(mb, None))
        for cs in s.cases:
            parts = []
            for v in cs.values:
                if v is None:
                    parts.append(f"R.m_andnot(c, {mentry}, R.active(c, {anym}))")
                else:
                    parts.append(f"R.m_and(c, {mentry}, {sel} == {self.ex(v)})")
            entry = parts[0]
            for p in parts[1:]:
                entry = f"R.m_or({entry}, {p})"
            self.w(f"m = R.m_or({fall}, {entry})")
            self.w("if R.live(m):")
            self.ind += 1
            n = len(self.out)
            for st in cs.body:
                self.stmt(st)
            if len(self.out) == n:
                self.w("pass")
            self.ind -= 1
            self.fn.dead = dead_before
            self.w(f"{fall} = m")
        self.fn.loops.pop()
        self.w(f"m = R.m_or({mb}, {fall})")

    def cond_code(self, e: ast.Expr) -> str:
        code = self.ex(e)
        t = e.type
        if T.is_numeric(t) and not isinstance(t, T.ScalarType):
            code = f"R.first({code}, {rank_of(t)})"
        return code

    # ---------------------------------------------------------------- conversions
    def conv(self, code: str, src: T.Type, dst: T.Type) -> str:
        if src == dst or isinstance(src, ErrorType) or isinstance(dst, ErrorType):
            return code
        if isinstance(dst, T.StructType | T.ArrayType | T.ObjectType) or isinstance(src, T.StructType | T.ArrayType | T.ObjectType):
            if isinstance(dst, T.StructType | T.ArrayType) and T.is_numeric(src) and T.component_count(src) == 1:
                return f"R.cast_struct({self.conv(code, src, T.ScalarType(T.scalar_kind(src)))}, {shape_info_code(shape_info(dst))})"
            if isinstance(dst, T.ArrayType) and T.is_numeric(src):
                return f"R.build([{code}], [{rank_of(src)}], {T.shape_of(dst)!r}, {dt_of(dst)!r})"
            if isinstance(src, T.ArrayType) and T.is_numeric(dst):
                return f"R.build([{code}], [{rank_of(src)}], {T.shape_of(dst)!r}, {dt_of(dst)!r})"
            return code
        sd, dd = dt_of(src), dt_of(dst)
        if code in self.const_values and isinstance(src, T.ScalarType):
            # A literal: convert it now (the value is exact in Python) instead of at run time.
            _, v = self.const_values[code]
            code = self.const(_convert_literal(v, dd), dd)
            sd = dd
            src = T.ScalarType(T.scalar_kind(T.with_kind(src, T.ScalarKind.FLOAT)) if dd in ("f", "d")
                               else T.scalar_kind(dst) or T.ScalarKind.INT)
            if T.shape_of(dst) == ():
                return code
        if sd != dd:
            code = f"O.convert({code}, {_CONV_NAME[dd]!r})"
        elif T.scalar_kind(src) in (T.ScalarKind.LITERAL_FLOAT, T.ScalarKind.LITERAL_INT):
            code = f"O.convert({code}, {_CONV_NAME[dd]!r})"
        ss, ds = T.shape_of(src), T.shape_of(dst)
        if ss == ds:
            return code
        if ss == () or ss == (1,) or ss == (1, 1):
            if ss:
                code = f"O.to_scalar({code}, {len(ss)})"
            if len(ds) == 1:
                return f"O.splat({code}, {ds[0]})"
            if len(ds) == 2:
                return f"O.msplat({code}, {ds[0]}, {ds[1]})"
            return code
        if ds == ():
            return f"O.to_scalar({code}, {len(ss)})"
        if len(ss) == 1 and len(ds) == 1:
            if ds[0] < ss[0]:
                return f"O.truncate({code}, {ds[0]})"
            return code
        if len(ss) == 2 and len(ds) == 2:
            return f"O.mtruncate({code}, {ds[0]}, {ds[1]})"
        if len(ss) == 1 and len(ds) == 2:
            return f"O.vector_to_matrix({code}, {ds[0]}, {ds[1]})"
        if len(ss) == 2 and len(ds) == 1:
            if ds == (1,):
                return f"O.matrix_to_vector({code}, 1)"
            return f"O.matrix_to_vector({code}, {ds[0]})"
        raise CodegenError(f"cannot convert '{src}' to '{dst}'", None)

    # ---------------------------------------------------------------- expressions
    def ex(self, e: ast.Expr, statement: bool = False) -> str:
        if isinstance(e, ast.IntLiteral):
            t = e.type
            return self.const(e.value & 0xFFFFFFFF if dt_of(t) == "u" else _wrap_int(e.value), dt_of(t))
        if isinstance(e, ast.FloatLiteral):
            return self.const(e.value, dt_of(e.type))
        if isinstance(e, ast.BoolLiteral):
            return self.const(e.value, "b")
        if isinstance(e, ast.Name):
            sym = e.symbol
            if isinstance(sym, VarSymbol):
                if sym.value is not None and sym.const and isinstance(sym.type, T.ScalarType) and not isinstance(sym.value, bool):
                    return self.const(sym.value, dt_of(sym.type))
                if sym.kind == "groupshared":
                    return f"R.gs_read(c, {self.var(sym)})"
                return self.var(sym)
            raise CodegenError(f"unresolved name '{e.id}'", e.span)
        if isinstance(e, ast.Binary):
            return self.binary(e)
        if isinstance(e, ast.Unary):
            return self.unary(e, statement)
        if isinstance(e, ast.Postfix):
            return self.incdec(e.operand, e.op, post=True, statement=statement)
        if isinstance(e, ast.Assign):
            return self.assign(e, statement)
        if isinstance(e, ast.Conditional):
            ot = getattr(e, "operand_type", None) or e.type
            ct = getattr(e, "cond_type", None)
            cond = self.ex(e.cond)
            if ct is not None:
                cond = self.conv(cond, e.cond.type, ct)
            else:
                cond = self.conv(cond, e.cond.type, T.with_kind(e.cond.type, T.ScalarKind.BOOL))
            a = self.conv(self.ex(e.then), e.then.type, ot)
            b = self.conv(self.ex(e.otherwise), e.otherwise.type, ot)
            if is_aggregate(ot):
                return f"R.select_agg({cond}, {a}, {b})"
            crank = rank_of(ct) if ct is not None else rank_of(e.cond.type)
            if crank < rank_of(ot):
                cond = f"O.splat({cond}, {T.shape_of(ot)[0]})" if rank_of(ot) == 1 else f"O.msplat({cond}, {T.shape_of(ot)[0]}, {T.shape_of(ot)[1]})"
            return f"O.select({cond}, {a}, {b})"
        if isinstance(e, ast.Cast):
            return self.conv(self.ex(e.operand), e.operand.type, e.type)
        if isinstance(e, ast.Constructor):
            return self.constructor(e)
        if isinstance(e, ast.Call):
            return self.call(e, statement)
        if isinstance(e, ast.MethodCall):
            return self.method(e, statement)
        if isinstance(e, ast.Member):
            return self.member(e)
        if isinstance(e, ast.Index):
            return self.index(e)
        if isinstance(e, ast.Comma):
            for it in e.items[:-1]:
                code = self.ex(it, statement=True)
                if code and code != "None":
                    self.w(code)
            return self.ex(e.items[-1], statement)
        raise CodegenError(f"unsupported expression {type(e).__name__}", e.span)

    def binary(self, e: ast.Binary) -> str:
        ot = getattr(e, "operand_type", None) or e.type
        a = self.conv(self.ex(e.left), e.left.type, ot)
        b = self.conv(self.ex(e.right), e.right.type, ot)
        fn = {"+": "add", "-": "sub", "*": "mul", "/": "div", "%": "mod", "<<": "shl", ">>": "shr",
              "&": "bit_and", "|": "bit_or", "^": "bit_xor", "<": "lt", "<=": "le", ">": "gt",
              ">=": "ge", "==": "eq", "!=": "ne", "&&": "logical_and", "||": "logical_or"}[e.op]
        if e.op in ("&&", "||"):
            bt = T.with_kind(ot, T.ScalarKind.BOOL)
            a = self.conv(a, ot, bt)
            b = self.conv(b, ot, bt)
        return f"O.{fn}({a}, {b})"

    def unary(self, e: ast.Unary, statement: bool) -> str:
        if e.op in ("++", "--"):
            return self.incdec(e.operand, e.op, post=False, statement=statement)
        x = self.conv(self.ex(e.operand), e.operand.type, e.type if e.op != "!" else T.with_kind(e.operand.type, T.ScalarKind.BOOL))
        if e.op == "-":
            return f"O.neg({x})"
        if e.op == "+":
            return f"O.pos({x})"
        if e.op == "!":
            return f"O.logical_not({x})"
        return f"O.bit_not({x})"

    def incdec(self, target: ast.Expr, op: str, *, post: bool, statement: bool) -> str:
        t = target.type
        old = self.tmp()
        self.w(f"{old} = {self.ex(target)}")
        one = self.const(1, dt_of(t)) if dt_of(t) not in ("f", "d") else self.const(1.0, dt_of(t))
        new = f"O.{'add' if op == '++' else 'sub'}({old}, {one})"
        nv = self.tmp()
        self.w(f"{nv} = {new}")
        self.store(target, nv)
        if statement:
            return ""
        return old if post else nv

    def assign(self, e: ast.Assign, statement: bool) -> str:
        tt = e.target.type
        if e.op == "=":
            val = self.conv(self.ex(e.value), e.value.type, tt)
        else:
            ot = getattr(e, "operand_type", None) or tt
            fn = {"+=": "add", "-=": "sub", "*=": "mul", "/=": "div", "%=": "mod", "<<=": "shl",
                  ">>=": "shr", "&=": "bit_and", "|=": "bit_or", "^=": "bit_xor"}[e.op]
            cur = self.conv(self.ex(e.target), tt, ot)
            rhs = self.conv(self.ex(e.value), e.value.type, ot)
            res_t = ot if e.op not in ("<<=", ">>=") else ot
            val = self.conv(f"O.{fn}({cur}, {rhs})", res_t, tt)
        v = self.tmp()
        self.w(f"{v} = {val}")
        self.store(e.target, v)
        return "" if statement else v

    # -- l-values
    def store(self, target: ast.Expr, raw: str) -> None:
        """Emit code that stores ``raw`` into ``target`` for the active lanes."""
        self._store(target, raw, masked=True)

    def _store(self, target: ast.Expr, val: str, masked: bool) -> None:
        t = target.type
        if isinstance(target, ast.Name) and isinstance(target.symbol, VarSymbol) and target.symbol.kind == "groupshared":
            self.w(f"R.gs_put(c, {self.var(target.symbol)}, {val}, {'m' if masked else 'None'})")
            return
        if (isinstance(target, ast.Index) and isinstance(target.object.type, T.ArrayType)
                and _groupshared(target.object) is not None):
            i = self.tmp()
            self.w(f"{i} = {self.ex(target.index)}")
            self.w(f"R.gs_store(c, {self.var(_groupshared(target.object))}, {i}, {val}, {'m' if masked else 'None'})")
            return
        if isinstance(target, ast.Name):
            name = self.ex(target)
            if not masked:
                self.w(f"{name} = {val}")
            elif is_aggregate(t) or isinstance(t, T.ArrayType):
                self.w(f"{name} = R.put_agg(c, {name}, {val}, m, {tinfo_code(tinfo(t))})")
            else:
                self.w(f"{name} = R.put(c, {name}, {val}, m, {rank_of(t)})")
            return
        if isinstance(target, ast.Member):
            obj = target.object
            if (target.kind == "field" and isinstance(obj, ast.Index) and isinstance(obj.object.type, T.ArrayType)
                    and isinstance(obj.object.type.element, T.StructType) and _groupshared(obj.object) is None):
                # a[i].f = v stores into the field's array only (not a read-modify-write of the element)
                arr = obj.object
                i = self.tmp()
                self.w(f"{i} = {self.ex(obj.index)}")
                acode = self.lvalue_read(arr)
                key = field_key(target.name)
                own = self._own_arg(arr)
                leaf = (f"R.put_index(c, {acode}[{key!r}], {i}, {val}, {'m' if masked else 'None'}, "
                        f"{tinfo_code(tinfo(t))}{own})")
                self._store(arr, f"{{**{acode}, {key!r}: {leaf}}}", masked=False)
                return
            ocode = self.lvalue_read(obj)
            if target.kind == "field":
                key = field_key(target.name)
                if masked:
                    leaf = self.tmp()
                    if is_aggregate(t) or isinstance(t, T.ArrayType):
                        self.w(f"{leaf} = R.put_agg(c, {ocode}[{key!r}], {val}, m, {tinfo_code(tinfo(t))})")
                    else:
                        self.w(f"{leaf} = R.put(c, {ocode}[{key!r}], {val}, m, {rank_of(t)})")
                    val = leaf
                self._store(obj, f"{{**{ocode}, {key!r}: {val}}}", masked=False)
                return
            comps = tuple(target.components or ())
            if target.kind == "swizzle":
                if isinstance(obj.type, T.ScalarType):
                    self._store(obj, f"R.put(c, {ocode}, {val}, m, 0)" if masked else val, masked=False)
                    return
                self._store(obj, f"R.put_swz(c, {ocode}, {val}, {comps!r}, {'m' if masked else 'None'})", masked=False)
                return
            self._store(obj, f"R.put_mswz(c, {ocode}, {val}, {comps!r}, {'m' if masked else 'None'})", masked=False)
            return
        if isinstance(target, ast.Index):
            obj = target.object
            ot = obj.type
            if isinstance(ot, T.ObjectType):
                acc = getattr(target, "access", None)
                i = self.conv(self.ex(target.index), target.index.type, acc.index_type if acc else target.index.type)
                self.w(f"{self.ex(obj)}.hlsl_store(c, {'m' if masked else 'None'}, {i}, {val})")
                return
            i = self.tmp()
            self.w(f"{i} = {self.ex(target.index)}")
            ocode = self.lvalue_read(obj)
            mm = "m" if masked else "None"
            if isinstance(ot, T.ArrayType):
                own = self._own_arg(obj)
                self._store(obj, f"R.put_index(c, {ocode}, {i}, {val}, {mm}, {tinfo_code(tinfo(ot.element))}{own})",
                            masked=False)
            elif isinstance(ot, T.VectorType):
                self._store(obj, f"R.put_vindex(c, {ocode}, {i}, {val}, {mm})", masked=False)
            elif isinstance(ot, T.MatrixType):
                self._store(obj, f"R.put_mrow(c, {ocode}, {i}, {val}, {mm})", masked=False)
            else:
                raise CodegenError("cannot assign through this index", target.span)
            return
        raise CodegenError("this expression cannot be assigned", target.span)

    def _own_arg(self, arr: ast.Expr) -> str:
        """``", True"`` (put_index updates in place) when ``arr`` names a private array
        variable of this function (see _private_arrays), else nothing."""
        private = (self.fn is not None and isinstance(arr, ast.Name) and isinstance(arr.symbol, VarSymbol)
                   and arr.symbol.uid in self.fn.private)
        return ", True" if private else ""

    def lvalue_read(self, e: ast.Expr) -> str:
        """Read an l-value's current value into a temporary (its sub-expressions evaluated once)."""
        if isinstance(e, ast.Name):
            return self.ex(e)
        v = self.tmp()
        self.w(f"{v} = {self.ex(e)}")
        return v

    # -- other expressions
    def constructor(self, e: ast.Constructor) -> str:
        t = e.type
        if len(e.args) == 1 and T.component_count(e.args[0].type) == 1:
            return self.conv(self.ex(e.args[0]), e.args[0].type, t)
        parts, ranks = [], []
        for a in e.args:
            at = a.type
            code = self.ex(a)
            target_kind = T.scalar_kind(t) or T.ScalarKind.FLOAT
            if T.is_numeric(at):
                code = self.conv(code, at, T.with_kind(at, target_kind))
            parts.append(code)
            ranks.append(rank_of(at))
        return f"R.build([{', '.join(parts)}], {ranks!r}, {T.shape_of(t)!r}, {dt_of(t)!r})"

    def call(self, e: ast.Call, statement: bool) -> str:
        res = e.resolved
        if isinstance(res, FunctionSymbol):
            args = []
            for a, pt, mode in zip(e.args, res.param_types, res.param_modes, strict=False):
                if mode == "out":
                    args.append(zeros_code(pt))
                else:
                    args.append(self.conv(self.ex(a), a.type, pt))
            # default parameter values
            for p, pt in zip(res.decl.params[len(e.args):], res.param_types[len(e.args):], strict=False):
                if p.init is not None:
                    args.append(self.conv(self.ex(p.init), p.init.type, pt))
            outs = [(a, pt) for a, pt, mode in zip(e.args, res.param_types, res.param_modes, strict=False)
                    if mode in ("out", "inout")]
            call = f"{self.fname(res)}(c, m{''.join(', ' + x for x in args)})"
            if not outs:
                if statement:
                    return call
                v = self.tmp()
                self.w(f"{v} = {call}")
                return v
            v = self.tmp()
            names = [self.tmp() for _ in outs]
            self.w(f"{v}, ({', '.join(names)}{',' if len(names) == 1 else ''}) = {call[:0]}R.split({call})")
            for (a, pt), n in zip(outs, names, strict=True):
                self.store(a, self.conv(n, pt, a.type))
            return "" if statement else v
        return self.intrinsic(e, statement)

    def intrinsic(self, e: ast.Call, statement: bool) -> str:
        m = e.resolved
        name = e.func
        ins = []
        outs = []
        for a, pt, mode in zip(e.args, m.param_types, m.param_modes, strict=False):
            if mode == "out":
                outs.append((a, pt))
                continue
            ins.append(self.conv(self.ex(a), a.type, pt))
            if mode == "inout":
                outs.append((a, pt))
        if name == "clip":
            t = self.tmp()
            self.w(f"{t} = R.clip_mask({ins[0]}, {rank_of(m.param_types[0])})")
            if self.trace:
                self.w(f"c.tracer.event({self.mark(e.span)}, R.m_and(c, m, {t}), 'discard', None)")
            self.w(f"R.discard(c, R.m_and(c, m, {t}))")
            self.w(f"m = R.m_andnot(c, m, {t})")
            return ""
        if name.startswith("Interlocked"):
            return self.atomic(e, statement)
        if name in ("GroupMemoryBarrierWithGroupSync", "GroupMemoryBarrier", "AllMemoryBarrier",
                    "AllMemoryBarrierWithGroupSync", "DeviceMemoryBarrier", "DeviceMemoryBarrierWithGroupSync"):
            return ""
        if name == "noise":
            raise CodegenError("noise() is not supported in shader model 4/5", e.span)
        if name == "mul":
            a_rank, b_rank = rank_of(m.param_types[0]), rank_of(m.param_types[1])
            call = f"O.mul({ins[0]}, {ins[1]}, {a_rank}, {b_rank})"
        elif name in _RANK_INTRINSICS:
            call = f"I.{name}({ins[0]}, rank={rank_of(m.param_types[0])}{', quad=c.quads' if name.startswith(('dd', 'fw')) else ''})"
        else:
            call = f"I.{ident(name)}({', '.join(ins)})"
        if not outs:
            if statement:
                return call
            v = self.tmp()
            self.w(f"{v} = {call}")
            return v
        v = self.tmp()
        names = [self.tmp() for _ in outs]
        if isinstance(m.return_type, T.VoidType):
            self.w(f"({', '.join(names)}{',' if len(names) == 1 else ''}) = {call}")
            self.w(f"{v} = None")
        else:
            self.w(f"{v}, {', '.join(names)} = {call}")
        for (a, pt), n in zip(outs, names, strict=True):
            self.store(a, self.conv(n, pt, a.type))
        return "" if statement else v

    _ATOMIC_OPS = ("Add", "And", "Or", "Xor", "Max", "Min", "Exchange", "CompareExchange", "CompareStore")

    def atomic(self, e: ast.Call, statement: bool) -> str:
        """``InterlockedOp(dest, [compare,] value[, original])`` on a UAV element: applied for the
        active lanes in lane order (the serial order of a GPU), returning each lane's original."""
        m = e.resolved
        op = e.func[len("Interlocked"):]
        if op not in self._ATOMIC_OPS:
            raise CodegenError(f"unknown atomic '{e.func}'", e.span)
        dest = e.args[0]
        fld = None
        node = dest
        if isinstance(node, ast.Member) and node.kind == "field":
            fld = node.name
            node = node.object
        gsym = _groupshared(node.object) if isinstance(node, ast.Index) else _groupshared(node)
        if gsym is not None and fld is None:
            ins = []
            outs = []
            for a, pt, mode in zip(e.args[1:], m.param_types[1:], m.param_modes[1:], strict=False):
                if mode == "out":
                    outs.append((a, pt))
                else:
                    ins.append(self.conv(self.ex(a), a.type, dest.type))
            compare, value = (ins[0], ins[1]) if op in ("CompareExchange", "CompareStore") else ("None", ins[0])
            idx = self.ex(node.index) if isinstance(node, ast.Index) else "0"
            v = self.tmp()
            self.w(f"{v} = R.gs_atomic(c, m, {op!r}, {self.var(gsym)}, {idx}, {value}, {compare})")
            for a, _pt in outs:
                self.store(a, self.conv(v, dest.type, a.type))
            return "" if statement else v
        if not (isinstance(node, ast.Index) and isinstance(node.object.type, T.ObjectType)):
            raise CodegenError(f"'{e.func}' on a groupshared or local destination is not supported yet; "
                               "use a UAV element (RWTexture/RWBuffer/RWStructuredBuffer)", e.span)
        acc = getattr(node, "access", None)
        obj = self.ex(node.object)
        idx = self.conv(self.ex(node.index), node.index.type, acc.index_type if acc else node.index.type)
        ins = []
        outs = []
        for a, pt, mode in zip(e.args[1:], m.param_types[1:], m.param_modes[1:], strict=False):
            if mode == "out":
                outs.append((a, pt))
            else:
                ins.append(self.conv(self.ex(a), a.type, dest.type if T.is_numeric(dest.type) else pt))
        if op in ("CompareExchange", "CompareStore"):
            compare, value = ins[0], ins[1]
        else:
            compare, value = "None", ins[0]
        field_arg = f", field={field_key(fld)[2:]!r}" if fld else ""
        v = self.tmp()
        self.w(f"{v} = {obj}.atomic(c, m, {op!r}, {idx}, {value}, {compare}{field_arg})")
        for a, _pt in outs:
            self.store(a, self.conv(v, dest.type, a.type))
        return "" if statement else v

    def method(self, e: ast.MethodCall, statement: bool) -> str:
        m = e.resolved
        obj = self.ex(e.object)
        ins = []
        outs = []
        for a, pt, mode in zip(e.args, m.param_types, m.param_modes, strict=False):
            if mode == "out":
                outs.append((a, pt))
                continue
            ins.append(self.conv(self.ex(a), a.type, pt))
        call = f"{obj}.hlsl_{ident(e.method)}(c, m{''.join(', ' + x for x in ins)})"
        ot = e.object.type
        rt = m.return_type
        if self.trace and isinstance(ot, T.ObjectType):
            call = self.trace_object_call(e, obj, ins, call)
        if (isinstance(ot, T.ObjectType) and e.method in _TEXEL_METHODS and T.is_numeric(rt)
                and T.component_count(rt) < 4 and _srv_texels(ot)):
            call = f"R.texel({call}, {T.component_count(rt)})"
        if not outs:
            if statement:
                return call
            v = self.tmp()
            self.w(f"{v} = {call}")
            return v
        names = [self.tmp() for _ in outs]
        v = self.tmp()
        self.w(f"{v}, ({', '.join(names)}{',' if len(names) == 1 else ''}) = R.split({call})")
        for (a, pt), n in zip(outs, names, strict=True):
            self.store(a, self.conv(n, pt, a.type))
        return "" if statement else v

    def trace_object_call(self, e: ast.MethodCall, obj: str, ins: list[str], call: str) -> str:
        """Traced variant only: a stream's Append/RestartStrip and a texture read become tracer
        events (the emitted vertex; the read's footprint), recorded at the call's span."""
        ot = e.object.type
        if ot.kind.value.endswith("Stream") and e.method in ("Append", "RestartStrip"):
            if e.method == "Append":
                self.w(f"c.tracer.event({self.mark(e.span)}, m, 'append', {ins[0]}, "
                       f"{tinfo_code(tinfo(e.args[0].type))})")
            else:
                self.w(f"c.tracer.event({self.mark(e.span)}, m, 'restart', None)")
            return call
        if e.method in _FETCH_METHODS and _srv_texels(ot) and ot.kind.value != "Buffer":
            v = self.tmp()
            self.w(f"{v} = {call}")
            self.w(f"c.tracer.fetch(c, {self.mark(e.span)}, m, {obj}, {e.method!r}, "
                   f"({''.join(x + ', ' for x in ins)}), {v})")
            return v
        return call

    def member(self, e: ast.Member) -> str:
        o = e.object
        if (e.kind == "field" and not self.trace and isinstance(o, ast.Index) and isinstance(o.object.type, T.ObjectType)
                and o.object.type.kind in (T.ObjectKind.STRUCTUREDBUFFER, T.ObjectKind.RWSTRUCTUREDBUFFER)
                and isinstance(o.object.type.element, T.StructType)):
            # buf[i].f gathers that member only (the traced variant keeps the whole-record read)
            obj = self.ex(o.object)
            acc = getattr(o, "access", None)
            i = self.conv(self.ex(o.index), o.index.type, acc.index_type if acc else o.index.type)
            v = self.tmp()
            self.w(f"{v} = {obj}.hlsl_load_member(c, m, {i}, {field_key(e.name)!r})")
            return v
        if (e.kind == "field" and isinstance(o, ast.Index) and isinstance(o.object.type, T.ArrayType)
                and isinstance(o.object.type.element, T.StructType) and _groupshared(o.object) is None):
            # a[i].f reads only the field's array, not every field of the element
            arr = self.ex(o.object)
            return f"R.index(c, {arr}[{field_key(e.name)!r}], {self.ex(o.index)}, {tinfo_code(tinfo(e.type))}, m)"
        obj = self.ex(o)
        if e.kind == "field":
            return f"{obj}[{field_key(e.name)!r}]"
        comps = tuple(e.components or ())
        if e.kind == "swizzle":
            if isinstance(e.object.type, T.ScalarType):
                return f"R.sswz({obj}, {len(comps)})"
            return f"R.swz({obj}, {comps!r})"
        return f"R.mswz({obj}, {comps!r})"

    def index(self, e: ast.Index) -> str:
        ot = e.object.type
        obj = self.ex(e.object)
        if isinstance(ot, T.ObjectType):
            acc = getattr(e, "access", None)
            i = self.conv(self.ex(e.index), e.index.type, acc.index_type if acc else e.index.type)
            v = self.tmp()
            load = f"{obj}.hlsl_load(c, m, {i})"
            et = e.type
            if self.trace and ot.kind.value.startswith("Texture"):
                self.w(f"{v} = {load}")
                self.w(f"c.tracer.fetch(c, {self.mark(e.span)}, m, {obj}, 'load', ({i},), {v})")
                load = v
            if T.is_numeric(et) and T.component_count(et) < 4 and _srv_texels(ot):
                load = f"R.texel({load}, {T.component_count(et)})"
            self.w(f"{v} = {load}")
            return v
        gs = _groupshared(e.object)
        if gs is not None and isinstance(ot, T.ArrayType):
            obj = ""
        i = self.ex(e.index)
        if gs is not None and isinstance(ot, T.ArrayType):
            return f"R.gs_index(c, {self.var(gs)}, {i}, {tinfo_code(tinfo(ot.element))})"
        if isinstance(ot, T.ArrayType):
            return f"R.index(c, {obj}, {i}, {tinfo_code(tinfo(ot.element))}, m)"
        if isinstance(ot, T.VectorType):
            return f"R.vindex(c, {obj}, {i})"
        if isinstance(ot, T.MatrixType):
            return f"R.mrow(c, {obj}, {i})"
        raise CodegenError("cannot index this value", e.span)


def _convert_literal(v: Any, dt: str) -> Any:
    if dt in ("f", "d"):
        return float(v)
    if dt == "b":
        return bool(v)
    if isinstance(v, float):
        if math.isnan(v):
            return 0
        v = int(v)  # truncation toward zero, as ftoi
        lo, hi = (0, 0xFFFFFFFF) if dt == "u" else (-(1 << 31), (1 << 31) - 1)
        return min(max(v, lo), hi)
    return v & 0xFFFFFFFF if dt == "u" else _wrap_int(int(v))


def _wrap_int(v: int) -> int:
    v &= 0xFFFFFFFF
    return v - (1 << 32) if v >= 1 << 31 else v


def _srv_texels(ot: T.ObjectType) -> bool:
    """Shader resource views hand back 4-component texels; RW views their element type."""
    return ot.kind.value.startswith("Texture") or ot.kind.value == "Buffer"


def _stream_call(e: ast.Expr) -> bool:
    """``stream.Append(v)`` / ``stream.RestartStrip()`` (the tracer records them as events)."""
    ot = getattr(e.object, "type", None) if isinstance(e, ast.MethodCall) else None
    return isinstance(ot, T.ObjectType) and ot.kind.value.endswith("Stream") and \
        e.method in ("Append", "RestartStrip")


def _groupshared(e: ast.Expr) -> VarSymbol | None:
    """The groupshared variable ``e`` names directly, if it does."""
    if isinstance(e, ast.Name) and isinstance(e.symbol, VarSymbol) and e.symbol.kind == "groupshared":
        return e.symbol
    return None


def _retires(s: ast.Stmt) -> bool:
    """Can running ``s`` retire lanes (return, discard, clip, break, continue inside)?"""
    for n in ast.walk(s):
        if isinstance(n, ast.Return | ast.Discard | ast.Break | ast.Continue):
            return True
        if isinstance(n, ast.Call) and n.func == "clip":
            return True
    return False


def _region_symbols(nodes: list[ast.Stmt]) -> tuple[list[VarSymbol], set[VarSymbol], set[VarSymbol]]:
    used: list[VarSymbol] = []
    seen: set[int] = set()
    written: set[VarSymbol] = set()
    declared: set[VarSymbol] = set()
    for node in nodes:
        for n in ast.walk(node):
            if isinstance(n, ast.Name) and isinstance(n.symbol, VarSymbol):
                if id(n.symbol) not in seen:
                    seen.add(id(n.symbol))
                    used.append(n.symbol)
            elif isinstance(n, ast.VarDecl) and isinstance(n.symbol, VarSymbol):
                declared.add(n.symbol)
            target = None
            if isinstance(n, ast.Assign):
                target = n.target
            elif isinstance(n, ast.Unary | ast.Postfix) and n.op in ("++", "--"):
                target = n.operand
            if target is not None:
                b = _base_name(target)
                if b is not None:
                    written.add(b)
            if isinstance(n, ast.Call | ast.MethodCall) and n.resolved is not None:
                for a, md in zip(n.args, getattr(n.resolved, "param_modes", []), strict=False):
                    if md in ("out", "inout"):
                        b = _base_name(a)
                        if b is not None:
                            written.add(b)
    return used, written, declared


def _private_arrays(body: ast.Stmt) -> frozenset[int]:
    """Array locals and parameters that can be updated in place: every use of the name is
    ``name[i]`` (read or store) or an argument of a user function, so no other variable can
    ever hold the same numpy array, and at least one element is stored.  Their value is copied once (``R.own``) where they get
    it, instead of once per element store."""
    indexed: set[int] = set()
    names: list[ast.Name] = []
    for n in ast.walk(body):
        if isinstance(n, ast.Index) and isinstance(n.object, ast.Name):
            indexed.add(id(n.object))
        elif isinstance(n, ast.Call) and isinstance(n.resolved, FunctionSymbol):
            # a user function never updates its argument in place (its own copy first, R.own);
            # an out/inout result is stored back by R.put_agg, which copies it
            indexed.update(id(a) for a in n.args if isinstance(a, ast.Name))
        elif isinstance(n, ast.Name) and isinstance(n.symbol, VarSymbol):
            names.append(n)
    ok: set[int] = set()
    bad: set[int] = set()
    for n in names:
        sym = n.symbol
        if not isinstance(sym.type, T.ArrayType) or sym.kind not in ("local", "param"):
            continue
        (ok if id(n) in indexed else bad).add(sym.uid)
    _, written, _ = _region_symbols([body])
    return frozenset(u for u in ok - bad if any(w.uid == u for w in written))


def _base_name(e: ast.Expr) -> VarSymbol | None:
    while isinstance(e, ast.Member | ast.Index):
        e = e.object
    if isinstance(e, ast.Name) and isinstance(e.symbol, VarSymbol):
        return e.symbol
    return None
