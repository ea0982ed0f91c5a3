"""A shader trace as annotated, highlighted source (``hlslpy trace``).

One row per executed statement of a :class:`~hlslpy.debug.trace.ShaderTrace`, as one lane saw
it: the line number, the loop iteration in the margin (``↻3``), the source line highlighted
and indented by call depth, then what the step did for the lane — the values it wrote
(``N = (0.05438, 0.05438, 0.997)``), whether a branch was taken, the vertex an ``Append``
emitted, the value a ``return`` returned.  Steps where the lane was inactive (the statements of
a branch it did not take, everything after it was discarded) are dim and marked
``(inactive)`` so that plain text says it too.  Entering a user function prints a header with
the arguments.  The view only renders the trace; it computes nothing.
"""

from __future__ import annotations

import re
from collections.abc import Iterator
from typing import Any

import numpy as np
from rich.text import Text

from ..lang.source import Span
from ..lang.types import ArrayType, MatrixType, ObjectType, StructType, Type
from .trace import ShaderTrace, Step, _lane

#: the default of ``hlslpy trace --max-steps``: an OIT resolve's insertion sort fits
MAX_STEPS = 2000

_KEYWORDS = frozenset("""if else for while do switch case default break continue return discard struct
cbuffer tbuffer in out inout uniform static const register packoffset typedef true false""".split())
_TYPES = re.compile(r"(?:bool|int|uint|dword|half|float|double|min16float|min10float|min16int|min12int|min16uint)"
                    r"(?:[1-4](?:x[1-4])?)?|void|matrix|vector|string|SamplerState|SamplerComparisonState"
                    r"|(?:RW)?(?:Texture[123]D(?:Array)?|TextureCube(?:Array)?|Texture2DMS(?:Array)?|Buffer"
                    r"|StructuredBuffer|ByteAddressBuffer)|AppendStructuredBuffer|ConsumeStructuredBuffer"
                    r"|(?:Point|Line|Triangle)Stream")
_TOKEN = re.compile(r"(?P<comment>//.*|/\*.*?(?:\*/|$))|(?P<attr>^\s*\[\w+(?:\([^)]*\))?\])"
                    r"|(?P<number>\b(?:0[xX][0-9a-fA-F]+[uUlL]?|(?:\d+\.\d*|\.\d+|\d+)(?:[eE][+-]?\d+)?[fFhHuUlL]?)\b)"
                    r"|(?P<word>\b[A-Za-z_]\w*\b)")
_ATTRS = re.compile(r"\s*(\[\w+(\([^)]*\))?\]\s*)+")
STYLES = {"keyword": "bold magenta", "type": "cyan", "number": "bright_blue", "comment": "green", "attr": "yellow",
          "struct": "cyan", "lineno": "bright_black", "loop": "yellow", "value": "bold green",
          "taken": "bold green", "not_taken": "bold red", "header": "bold", "note": "italic bright_black",
          "fetch": "bright_black", "tag": "magenta"}


def highlight(line: str, structs: frozenset[str] = frozenset()) -> Text:
    """One HLSL source line as Rich text: keywords, types (and the shader's struct names),
    numbers, comments, attributes like ``[unroll]``."""
    text = Text(line)
    for m in _TOKEN.finditer(line):
        kind = m.lastgroup
        if kind == "word":
            w = m.group()
            kind = ("keyword" if w in _KEYWORDS else "type" if _TYPES.fullmatch(w)
                    else "struct" if w in structs else None)
        if kind is not None:
            text.stylize(STYLES[kind], m.start(), m.end())
    return text


# ------------------------------------------------------------------------------- values
def _num(x: Any) -> str:
    if isinstance(x, (bool, np.bool_)):
        return "true" if x else "false"
    if isinstance(x, (float, np.floating)):
        return f"{float(x):.4g}"
    if isinstance(x, (int, np.integer)):
        return str(int(x))
    return type(x).__name__                      # an object (a GS stream): no value to show


def _field(v: dict[str, Any], name: str) -> Any:
    return v.get("m_" + name, v.get(name))


def _element(v: Any, i: int) -> Any:
    """Element ``i`` of an array value (an array of structs is a dict of member arrays)."""
    if isinstance(v, dict):
        return {k: _element(x, i) for k, x in v.items()}
    return np.asarray(v)[i]


def _changed(before: Any, after: Any, n: int) -> np.ndarray:
    """Which of the ``n`` elements of an array value differ (NaN equals NaN), vectorized."""
    if isinstance(after, dict):
        out = np.zeros(n, bool)
        for k, x in after.items():
            out |= _changed(before.get(k) if isinstance(before, dict) else None, x, n)
        return out
    a, b = np.asarray(after), None if before is None else np.asarray(before)
    if b is None or b.shape != a.shape:
        return np.ones(n, bool)
    same = (a == b) | ((a != a) & (b != b)) if a.dtype.kind == "f" else a == b
    return ~same.reshape(n, -1).all(axis=1)


def _length(v: Any) -> int:
    if isinstance(v, dict):
        return next((_length(x) for x in v.values()), 0)
    a = np.asarray(v)
    return a.shape[0] if a.ndim else 0


def format_value(v: Any, t: Type | None = None) -> str:
    """A lane's value, compact: 4 significant digits, vectors in parentheses, matrices as rows,
    structs as ``{a: .., b: ..}``, arrays as ``[16 × {…}]`` (their elements are shown by
    :func:`format_write` where a step wrote them)."""
    if isinstance(t, ObjectType):
        return str(t)
    if isinstance(t, ArrayType):
        inner = "{…}" if isinstance(t.element, StructType) else str(t.element)
        return f"[{_length(v)} × {inner}]"
    if isinstance(v, dict):
        if isinstance(t, StructType):
            parts = [(f.name, _field(v, f.name), f.type) for f in t.fields]
        else:
            parts = [(k[2:] if k.startswith("m_") else k, x, None) for k, x in v.items()]
        return "{" + ", ".join(f"{n}: {format_value(x, ft)}" for n, x, ft in parts if x is not None) + "}"
    a = np.asarray(v)
    if a.ndim == 0:
        return _num(a.item())
    if a.ndim == 2 or isinstance(t, MatrixType):
        return "(" + ", ".join(format_value(r) for r in a.reshape(a.shape[0], -1)) + ")"
    flat = a.reshape(-1)
    more = f", … {flat.size - 16} more" if flat.size > 16 else ""
    return "(" + ", ".join(_num(x) for x in flat[:16].tolist()) + more + ")"


def format_write(name: str, before: Any, after: Any, t: Type | None) -> str:
    """``name = value``; for an array, its size and the elements the step changed
    (``sortedFragments = [16 × {…}]; [2] ← {packedColor: 4280687232, depth: 0.9805}``), or
    without a value before (a declaration, a parameter) the elements of an array of up to 4."""
    head = f"{name} = {format_value(after, t)}"
    if not isinstance(t, ArrayType):
        return head
    n = _length(after)
    if before is None:
        if n > 4:
            return head
        changed = list(range(n))
    else:
        changed = np.flatnonzero(_changed(before, after, n)).tolist()
    shown = "; ".join(f"[{i}] ← {format_value(_element(after, i), t.element)}" for i in changed[:4])
    more = f"; … {len(changed) - 4} more" if len(changed) > 4 else ""
    return head + (f"; {shown}{more}" if changed else "; unchanged")


def fetch_text(fe: Any, lf: Any) -> str:
    """A texture read of one lane: coordinates, LOD before and after clamps, mips, texels with
    their filter weights, the filtered result."""
    lod = "" if lf.lod is None else f" lod {lf.lod:.4g} -> {lf.clamped_lod:.4g}"
    mips = ", ".join(f"mip {m} x{w:.4g}" for m, w in lf.mips)
    texels = " ".join(f"[{'face' if fe.dimension == 'cube' else 'slice'} {t.slice} mip {t.mip} ({t.x},{t.y}"
                      f"{',' + str(t.z) if fe.dimension == '3d' else ''}) w {t.weight:.4g}"
                      f"{' border' if t.border else ''}]" for t in lf.texels[:16])
    more = f" ... {len(lf.texels) - 16} more" if len(lf.texels) > 16 else ""
    probes = f" {lf.probes} probes" if lf.probes > 1 else ""
    oob = " out of bounds: 0" if lf.out_of_bounds else ""
    return (f"{fe.texture}.{fe.method} at {format_value(lf.coords)}{lod}{probes}; {mips}{oob}; texels {texels}{more}"
            f" -> {format_value(lf.result)}")


# ------------------------------------------------------------------------------- rows
def _inside(span: Span, loop: Span) -> bool:
    return (loop.line, loop.column) <= (span.line, span.column) and (span.end_line, span.end_column) <= (
        loop.end_line, loop.end_column)


class _View:
    def __init__(self, tr: ShaderTrace, lane: int):
        self.tr = tr
        self.lane = lane
        self.sources = tr.shader.sources
        self.symbols = tr.module.symbols
        prog = getattr(tr.shader, "program", None)
        self.structs = frozenset(getattr(prog, "structs", {}) or {})
        self.loops: list[tuple[Span, int, int]] = []      # (loop statement, iteration, depth)

    def source(self, span: Span, header: bool = False) -> tuple[int, str]:
        """The span's first line and its number; a loop's header past its attribute lines
        (``[unroll]``)."""
        line = span.line
        text = self.sources.line(span.file, line) or ""
        while header and line < span.end_line and _ATTRS.fullmatch(text):
            line += 1
            text = self.sources.line(span.file, line) or ""
        return line, text.strip()

    def margin(self, s: Step) -> str:
        if s.kind == "iteration" and s.span is not None:
            while self.loops and (self.loops[-1][2] > s.depth or (self.loops[-1][2] == s.depth and (
                    self.loops[-1][0] == s.span or not _inside(s.span, self.loops[-1][0])))):
                self.loops.pop()
            self.loops.append((s.span, int(s.iteration or 0), s.depth))
        elif s.span is not None:
            while self.loops and (self.loops[-1][2] > s.depth or (
                    self.loops[-1][2] == s.depth and not _inside(s.span, self.loops[-1][0]))):
                self.loops.pop()
        here = [str(it) for _, it, d in self.loops if d == s.depth]    # outer loops first: ↻2.1
        return "↻" + ".".join(here) if here else ""

    def row(self, s: Step) -> Text | None:
        if s.span is None or s.kind == "leave":
            return None
        lane = self.lane
        active = bool(np.asarray(s.active)[lane])
        if s.kind == "enter":
            args = ", ".join(format_write(w.name, None, _lane(w.after, lane), self._type(w.var_id))
                             for w in s.writes) if active else "…"
            head = Text.assemble(("       " + "  " * max(s.depth, 0), ""), (f"{s.function}({args})", STYLES["header"]),
                                 (f"   line {s.span.line}", STYLES["lineno"]))
            if not active:
                head.append("   (inactive)", STYLES["note"])
                head.stylize("dim")
            return head
        if s.kind == "discard" and not active:
            return None                                  # the lane was not discarded there
        loop = self.margin(s)
        number, source = self.source(s.span, header=s.kind == "iteration")
        text = Text.assemble((f"{number:4d} ", STYLES["lineno"]), (f"{loop:>5} ", STYLES["loop"]),
                             "  " * max(s.depth - 1, 0))
        code = highlight(source, self.structs) if active else Text(source)      # greyed: no colours
        raw = self.sources.line(s.span.file, number) or ""
        lo, hi = s.span.column - 1 - (len(raw) - len(raw.lstrip())), len(source)
        if s.span.end_line == number:
            hi = s.span.end_column - 1 - (len(raw) - len(raw.lstrip()))
        if active and s.span.line == number and (lo > 0 or hi < len(source)):   # one statement of several
            code.stylize("underline", max(lo, 0), max(hi, 0))
        text.append_text(code)
        note = self._note(s, active)
        if note is not None:
            text.append("   ")
            text.append_text(note)
        if not active:
            text.append("   (inactive)", STYLES["note"])
            text.stylize("dim")
        return text

    def _type(self, var_id: int) -> Type | None:
        sym = self.symbols.get(var_id)
        return getattr(sym, "type", None)

    def _note(self, s: Step, active: bool) -> Text | None:
        lane = self.lane
        if s.kind == "branch" and s.taken is not None and active:
            taken = bool(np.asarray(s.taken)[lane])
            return Text("→ taken" if taken else "→ not taken", STYLES["taken" if taken else "not_taken"])
        if s.kind == "discard":
            return Text("→ discarded", STYLES["not_taken"])
        tag = Text(f"[{s.kind}]", STYLES["tag"]) if s.kind in ("append", "restart") else None
        if not active:
            return tag
        if s.kind == "append" and s.value is not None:
            vals = f"emits {format_value(_lane(s.value, lane))}"
        elif s.kind == "return" and s.value is not None:
            vals = f"→ {format_value(_lane(s.value, lane))}"
        else:
            vals = ", ".join(format_write(w.name, None if w.before is None else _lane(w.before, lane),
                                          _lane(w.after, lane), self._type(w.var_id)) for w in s.writes)
        if not vals:
            return tag
        out = Text()
        if tag is not None:
            out.append_text(tag)
            out.append(" ")
        out.append(vals, STYLES["value"])
        return out


def _printed(s: Step, lane: int) -> bool:
    """Whether ``s`` is a source row of the view (counted by ``max_steps``)."""
    return s.span is not None and s.kind not in ("enter", "leave") and (
        s.kind != "discard" or bool(np.asarray(s.active)[lane]))


def trace_rows(tr: ShaderTrace, lane: int, max_steps: int = MAX_STEPS) -> Iterator[Text]:
    """The rows of :func:`print_trace`: the steps (at most ``max_steps`` source rows, then a note
    of how many were left out), the texture reads under their lines, the outputs."""
    view = _View(tr, lane)
    shown = 0
    for i, s in enumerate(tr.steps):
        if shown >= max_steps:
            left = sum(1 for t in tr.steps[i:] if _printed(t, lane))
            if left:
                yield Text(f"  … {left} more steps not shown (--max-steps {max_steps}; raise it to see them)",
                           STYLES["note"])
                break
        row = view.row(s)
        if row is None:
            continue
        if s.kind != "enter":
            shown += 1
        yield row
        if bool(np.asarray(s.active)[lane]):
            for fe in s.fetches:
                lf = fe.lanes[lane] if lane < len(fe.lanes) else None
                if lf is not None:
                    yield Text("           " + "  " * max(s.depth - 1, 0) + fetch_text(fe, lf), STYLES["fetch"])
    if tr.truncated:
        yield Text("  the recording stopped early: the shader ran more steps than the tracer keeps", STYLES["note"])
    if getattr(tr, "emitted", None) is not None:       # a GS invocation: its emitted vertices
        n = next((len(v) for v in tr.outputs.values()), 0)
        yield Text(f"  emitted {n} vertices:", STYLES["header"])
        for i in range(n):
            yield Text(f"    {i}: " + ", ".join(f"{k} = {format_value(v[i])}" for k, v in tr.outputs.items()))
        return
    out = Text("  outputs: ", STYLES["header"])
    out.append(", ".join(f"{k} = {format_value(_lane(v, lane))}" for k, v in tr.outputs.items()), STYLES["value"])
    yield out


def print_trace(console: Any, tr: ShaderTrace, lane: int, max_steps: int = MAX_STEPS) -> None:
    """Print the annotated source of ``tr`` as lane ``lane`` saw it (see the module docstring)."""
    console.print(Text("\n").join(trace_rows(tr, lane, max_steps)))   # one print: a third of the time
