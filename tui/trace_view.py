"""A step-through view of shader traces (time travel with the keyboard).

:class:`TraceScreen` shows one or more traces (the fragments of a pixel: one quad each) with
the HLSL source and the current statement highlighted, the values the step wrote (before →
after), every variable in scope, watch expressions, the step's texture reads and, for a
pixel, what the output merger did with the fragment.  :class:`TraceApp` runs it on its own.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
from rich.syntax import Syntax
from rich.text import Text
from textual.app import App, ComposeResult
from textual.binding import Binding
from textual.containers import Horizontal, Vertical
from textual.screen import Screen
from textual.widgets import DataTable, Footer, Input, Static

from hlslpy.debug.trace import ShaderTrace, _lane
from hlslpy.lang.diagnostics import CompileError


def fmt(v: Any) -> str:
    """Compact value text: vectors as (x, y, z), floats with 4 significant digits."""
    if v is None:
        return "—"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{k[2:] if k.startswith('m_') else k}: {fmt(x)}" for k, x in v.items()) + "}"
    a = np.asarray(v)
    if a.dtype == object:                 # a GS's output stream object: its kind, not its repr
        return f"({type(v).__name__})"
    if a.ndim == 0:
        x = a.item()
        return f"{x:.4g}" if isinstance(x, float) else str(x)
    if a.size > 16:
        return f"[{a.shape} array]"
    if a.ndim == 1:
        return "(" + ", ".join(fmt(x) for x in a) + ")"
    return "[" + ", ".join(fmt(r) for r in a) + "]"


def error_text(e: Exception) -> str:
    """A watch's error as fxc prints it (``<watch>(1,2-4): error X3004: ...``)."""
    if isinstance(e, CompileError):
        return "; ".join(d.header() for d in e.diagnostics if d.is_error) or str(e)
    return str(e).splitlines()[0] if str(e) else type(e).__name__


def fetch_text(fe: Any, lane: int) -> str:
    """One texture read of the traced lane: coordinates, LOD, texels and the result."""
    lf = fe.lanes[lane] if lane < len(fe.lanes) else None
    if lf is None:
        return f"{fe.texture}.{fe.method}: inactive for this lane"
    lod = "" if lf.lod is None else f", lod {lf.lod:.4g}"
    texels = " ".join(f"mip {t.mip} ({t.x},{t.y}) w{t.weight:.3g}" for t in lf.texels[:8])
    more = f" +{len(lf.texels) - 8}" if len(lf.texels) > 8 else ""
    return f"{fe.texture}.{fe.method}({fmt(lf.coords)}){lod}: texels {texels}{more} → {fmt(lf.result)}"


class TraceScreen(Screen):
    """Step through ShaderTraces: n/p (→/←) step, w next write of the selected variable,
    l run to a line, : add a watch expression, f next fragment, Esc back."""

    CSS_PATH = "trace_view.tcss"
    BINDINGS = [
        Binding("n,right,space", "step(1)", "next"),
        Binding("p,left", "step(-1)", "back"),
        Binding("home", "goto(0)", "first", show=False),
        Binding("end", "goto(-1)", "last", show=False),
        Binding("w", "next_write", "next write"),
        Binding("l", "prompt('line')", "run to line"),
        Binding("colon", "prompt('watch')", "watch"),
        Binding("f", "fragment(1)", "fragment"),
        Binding("escape", "back", "back"),
    ]

    def __init__(self, traces: list[ShaderTrace], title: str = "", outcomes: list[str] | None = None,
                 *, start: int = -1, can_go_back: bool = True):
        super().__init__()
        self.can_go_back = can_go_back
        self.traces = traces
        self.outcomes = outcomes or [""] * len(traces)
        self.title_text = title
        self.fragment = start % len(traces)
        self.index = 0
        self.watches: list[str] = []
        self.prompt_kind = "watch"
        self.message = ""

    @property
    def trace(self) -> ShaderTrace:
        return self.traces[self.fragment]

    def compose(self) -> ComposeResult:
        yield Static(id="info")
        with Horizontal(id="main"):
            yield Static(id="source")
            with Vertical(id="side"):
                yield DataTable(id="values", cursor_type="none")
                yield DataTable(id="vars", cursor_type="row")
                yield Static(id="fetches")
        yield Input(placeholder="", id="prompt")
        yield Footer()

    def on_mount(self) -> None:
        self.query_one("#values", DataTable).add_columns("written", "before", "after")
        self.query_one("#vars", DataTable).add_columns("variable", "value (traced lane)")
        self.query_one("#prompt", Input).display = False
        self._first()
        self.call_after_refresh(self._refill)

    def on_resize(self) -> None:
        self._refill()

    def _refill(self) -> None:
        """Show the current step again once the source panel has its size (more lines fit)."""
        if self.trace.steps and self.is_mounted:
            self.show(self.index)

    def _first(self) -> None:
        self.show(next((s.index for s in self.trace.steps if s.kind not in ("enter", "leave")), 0))

    # -- actions
    def action_step(self, delta: int) -> None:
        self.show(min(max(self.index + delta, 0), len(self.trace.steps) - 1))

    def action_goto(self, index: int) -> None:
        self.show(index % max(1, len(self.trace.steps)))

    def action_fragment(self, delta: int) -> None:
        if len(self.traces) > 1:
            self.fragment = (self.fragment + delta) % len(self.traces)
            self._first()

    def action_back(self) -> None:
        prompt = self.query_one("#prompt", Input)
        if prompt.display:
            prompt.display = False
            return
        if self.can_go_back:
            self.app.pop_screen()

    def action_next_write(self) -> None:
        table = self.query_one("#vars", DataTable)
        if table.row_count == 0:
            return
        name = str(table.get_row_at(table.cursor_row)[0])
        if name.startswith("watch: "):
            self.message = "select a variable (not a watch) to run to its next write"
        else:
            nxt = self.trace.next_write(name, self.index)
            if nxt is None:
                self.message = f"'{name}' is not written again"
            else:
                self.message = ""
                self.show(nxt, keep_row=name)
                return
        self.show(self.index)

    def action_prompt(self, kind: str) -> None:
        self.prompt_kind = kind
        prompt = self.query_one("#prompt", Input)
        prompt.placeholder = ("watch expression (HLSL), Enter to add" if kind == "watch"
                              else "run to line: a line number of the source, Enter")
        prompt.display = True
        prompt.focus()

    def on_input_submitted(self, event: Input.Submitted) -> None:
        text = event.value.strip()
        event.input.value = ""
        event.input.display = False
        self.query_one("#vars", DataTable).focus()
        if not text:
            return
        if self.prompt_kind == "watch":
            self.watches.append(text)
            self.show(self.index)
            return
        try:
            line = int(text)
        except ValueError:
            self.message = f"run to line: {text!r} is not a line number"
            self.show(self.index)
            return
        at = self.trace.run_to_line(line, self.index)
        if at is None:
            at = self.trace.run_to_line(line)           # not after here: from the start
        self.message = "" if at is not None else f"line {line} does not run for the traced lane"
        self.show(self.index if at is None else at)

    # -- rendering the current step
    def show(self, index: int, keep_row: str | None = None) -> None:
        self.index = index
        tr = self.trace
        info = self.query_one("#info", Static)
        if not tr.steps:
            info.update("the trace has no steps")
            return
        step = tr.steps[index]
        lane = tr.lane
        frag = f"fragment {self.fragment + 1}/{len(self.traces)}  " if len(self.traces) > 1 else ""
        outcome = self.outcomes[self.fragment]
        head = Text(f"{self.title_text}  {frag}" if self.title_text else frag)
        if outcome:
            head.append(outcome, style="green" if outcome.endswith(("written", "passed")) else "red")
            head.append("  ")
        head.append(f"step {index + 1}/{len(tr.steps)}  {step.kind}  {step.function}  line {step.line or '-'}"
                    f"  lane {lane}{'' if step.active[lane] else '  (inactive for this lane)'}")
        if tr.truncated:
            head.append("  (trace truncated)", style="yellow")
        if self.message:
            head.append(f"\n{self.message}", style="yellow")
        info.update(head)
        src = self.query_one("#source", Static)
        text = self._source_text(step)
        src.update(text if text is not None else Text("(no source)"))
        vals = self.query_one("#values", DataTable)
        vals.clear()
        for w in step.writes:
            vals.add_row(w.name, fmt(_lane(w.before, lane) if w.before is not None else None),
                         fmt(_lane(w.after, lane)))
        if step.kind == "branch" and step.taken is not None:
            vals.add_row("(branch taken)", "", str(bool(step.taken[lane])))
        if step.kind == "iteration":
            vals.add_row("(iteration)", "", str(step.iteration))
        if step.kind in ("return", "append") and step.value is not None:
            vals.add_row(f"({step.kind})", "", fmt(_lane(step.value, lane)))
        var = self.query_one("#vars", DataTable)
        old = keep_row
        if old is None and var.row_count:
            old = str(var.get_row_at(min(var.cursor_row, var.row_count - 1))[0])
        var.clear()
        names = sorted(tr.values_at(index).items())
        for name, v in names:
            var.add_row(name, fmt(_lane(v, lane)))
        for w in self.watches:
            try:
                val = fmt(_lane(np.asarray(tr.evaluate(index, w)), lane))
            except Exception as e:  # noqa: BLE001 - a watch error is shown, not raised
                val = error_text(e)
            var.add_row(f"watch: {w}", val)
        rows = [n for n, _ in names] + [f"watch: {w}" for w in self.watches]
        if old in rows:
            var.move_cursor(row=rows.index(old))
        fetches = [fetch_text(fe, lane) for fe in step.fetches]
        self.query_one("#fetches", Static).update("\n".join(fetches) if fetches else "no texture reads in this step")

    def _source_text(self, step: Any) -> Syntax | None:
        span = step.span
        if span is None:
            return None
        lines = []
        n = 1
        while True:
            line = self.trace.shader.sources.line(span.file, n)
            if line is None:
                break
            lines.append(line)
            n += 1
        if not lines:
            return None
        half = max(6, (self.query_one("#source", Static).size.height - 1) // 2)   # fill the panel
        return Syntax("\n".join(lines), "hlsl", line_numbers=True, highlight_lines={span.line},
                      line_range=(max(1, span.line - half), span.line + half))


class TraceApp(App):
    """The trace view on its own (``python -m tui SHADER.hlsl``); q quits."""

    TITLE = "hlslpy shader trace"
    BINDINGS = [Binding("q", "quit", "quit")]

    def __init__(self, trace: ShaderTrace):
        super().__init__()
        self.trace_screen = TraceScreen([trace], can_go_back=False)

    def on_mount(self) -> None:
        self.push_screen(self.trace_screen)

    @property
    def index(self) -> int:
        return self.trace_screen.index

    @property
    def watches(self) -> list[str]:
        return self.trace_screen.watches


def main(argv: list[str] | None = None) -> int:  # pragma: no cover - interactive
    """``python -m tui SHADER.hlsl``: trace a pixel shader on one quad of random inputs."""
    import sys

    import hlslpy
    from hlslpy.debug.trace import trace_run

    args = argv if argv is not None else sys.argv[1:]
    if not args:
        print("usage: python -m tui SHADER.hlsl", file=sys.stderr)
        return 2
    sh = hlslpy.compile(Path(args[0]))
    rng = np.random.default_rng(0)
    inputs = {}
    for e in sh.reflection.inputs:
        k = len(e.mask)
        size = (4, k) if k > 1 else (4,)
        inputs[e.path[-1]] = rng.normal(size=size).astype(np.float32)
    TraceApp(trace_run(sh, inputs, quads=sh.stage == "ps")).run()
    return 0
