"""The ``hlslpy`` command.

``hlslpy compile FILE`` behaves like fxc: diagnostics as ``file(line,col): error X3004: ...``
with the source line and a caret, exit status 0 on success (warnings allowed), 1 on compile
errors, 2 on usage errors.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from rich.console import Console
from rich.table import Table

from .lang.diagnostics import CompileError, Diagnostic
from .lang.reflection import Reflection


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # usage errors: exit 2 with a hint, like fxc
        self.print_usage(sys.stderr)
        print(f"{self.prog}: error: {message}", file=sys.stderr)
        raise SystemExit(2)


def _define(text: str) -> tuple[str, str]:
    name, _, value = text.partition("=")
    if not name or not name.replace("_", "a").isalnum() or name[0].isdigit():
        raise argparse.ArgumentTypeError(f"invalid macro name in -D '{text}' (expected NAME or NAME=VALUE)")
    return name, value or "1"


def _lane_arg(text: str) -> int:
    if text.strip().isdigit() and 0 <= int(text) <= 3:
        return int(text)
    raise argparse.ArgumentTypeError(f"invalid lane {text!r}: a quad has lanes 0-3 (0 top-left, 1 top-right, "
                                     "2 bottom-left, 3 bottom-right)")


def _positive(text: str) -> int:
    if text.strip().isdigit() and int(text) > 0:
        return int(text)
    raise argparse.ArgumentTypeError(f"invalid count {text!r}: expected a positive integer")


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(prog="hlslpy", description="HLSL for learning Direct3D 11: compile, run, debug.")
    sub = p.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    c = sub.add_parser("compile", help="check an HLSL file like fxc and print diagnostics or reflection")
    c.add_argument("file", help="HLSL source file")
    c.add_argument("-E", dest="entry", default="main", help="entry point (default: main)")
    c.add_argument("-T", dest="profile", default=None,
                   help="profile: vs_5_0, ps_5_0, gs_5_0, cs_5_0 (or 4_0/4_1); inferred when omitted")
    c.add_argument("-D", dest="defines", action="append", type=_define, default=[], metavar="NAME[=VAL]",
                   help="define a macro")
    c.add_argument("-I", dest="include_dirs", action="append", default=[], metavar="DIR",
                   help="add an include directory")
    c.add_argument("--reflect", action="store_true", help="print the reflection as tables")
    c.add_argument("--ast", action="store_true", help="print the syntax tree")
    c.add_argument("--json", action="store_true", help="machine-readable diagnostics and reflection")
    r = sub.add_parser("render", help="render a scene file (docs/scene-format.md) with the reference pipeline")
    r.add_argument("scene", help="scene JSON file")
    r.add_argument("-o", "--out", required=True, help="PNG file for the first render target")
    r.add_argument("--npy", default=None, help="also save the decoded target as a float32 .npy")
    r.add_argument("--time", type=int, default=0, metavar="N",
                   help="render N more frames and print the median and minimum frame time (ms) as JSON")
    t = sub.add_parser("tutorial", help="the book's lessons: list, show, run")
    tsub = t.add_subparsers(dest="tutorial_command", metavar="ACTION", parser_class=_Parser)
    tsub.add_parser("list", help="the chapters and lessons with their section numbers")
    ts = tsub.add_parser("show", help="print a lesson's text and its listings")
    ts.add_argument("lesson", help="lesson id, e.g. 3.3")
    tr = tsub.add_parser("run", help="render a lesson's pictures (PNG) and print where they are")
    tr.add_argument("lesson", help="lesson id (e.g. 3.3) or 'all'")
    tr.add_argument("--out", default="out", help="output folder (default: ./out)")
    tr.add_argument("--size", default="800x600", help="WIDTHxHEIGHT (default 800x600)")
    g = tr.add_mutually_exclusive_group()
    g.add_argument("--frame", type=int, default=None, help="animated lessons: frame number at 60 frames/s")
    g.add_argument("--time", type=float, default=None, help="animated lessons: time in seconds")
    tr.add_argument("--frames", type=int, default=None,
                    help="animated lessons: write this many frames (a PNG sequence; with --gif 40 by default)")
    tr.add_argument("--gif", action="store_true",
                    help="animated lessons: write the frames as one animated GIF per picture instead of PNG files")
    tr.add_argument("--fps", type=float, default=None,
                    help="frames per second of the sequence (default 60; with --gif 20, 50 ms a frame)")
    tp = sub.add_parser("trace", help="trace the pixel shader of a captured draw at one pixel")
    tp.add_argument("source", help="a capture (.hlslcap), a Python scene script or a lesson id (3.3) to capture first")
    tp.add_argument("--event", type=int, default=None, help="the draw's event id (default: the last draw)")
    what = tp.add_mutually_exclusive_group(required=True)
    what.add_argument("--pixel", help="X,Y: the pixel-shader invocations covering the pixel")
    what.add_argument("--vertex", type=int, help="N: the vertex shader for the draw's vertex N (0..count-1)")
    what.add_argument("--primitive", type=int, help="N: the geometry shader for input primitive N (SV_PrimitiveID)")
    tp.add_argument("--instance", type=int, default=0, help="with --vertex/--primitive: the draw instance (0)")
    tp.add_argument("--lane", type=_lane_arg, default=None, metavar="L",
                    help="with --pixel: show lane L (0-3) of the pixel's quad, helpers included (default: the pixel's)")
    tp.add_argument("--max-steps", type=_positive, default=2000, metavar="K",
                    help="print at most K steps of each trace (2000), then say how many were left out")
    tp.add_argument("--no-color", action="store_true", help="plain text (also when NO_COLOR is set or piped)")
    tp.add_argument("--json", action="store_true", help="the documented trace format")
    tp.add_argument("--size", default="800x600", help="a lesson's picture size, WIDTHxHEIGHT (800x600)")
    hp = sub.add_parser("history", help="every event of a captured frame that touched one pixel")
    hp.add_argument("source", help="a capture (.hlslcap), a Python scene script or a lesson id (2.11) to capture first")
    hp.add_argument("--pixel", required=True, help="X,Y")
    hp.add_argument("--event", type=int, default=None, help="stop after this event id (default: the whole frame)")
    hp.add_argument("--json", action="store_true", help="the documented history format")
    hp.add_argument("--size", default="800x600", help="a lesson's picture size, WIDTHxHEIGHT (800x600)")
    mp = sub.add_parser("mesh", help="the vertices of a captured draw: VS inputs/outputs, GS outputs, positions")
    mp.add_argument("source", help="a capture (.hlslcap), a Python scene script or a lesson id (3.3) to capture first")
    mp.add_argument("--event", type=int, default=None, help="the draw's event id (default: the last draw)")
    mp.add_argument("--stage", choices=("vs", "gs"), default="vs", help="which stage's vertices (vs)")
    mp.add_argument("--limit", type=int, default=None, metavar="K", help="print the first K rows only")
    mp.add_argument("--json", action="store_true", help="the table as JSON")
    mp.add_argument("--size", default="800x600", help="a lesson's picture size, WIDTHxHEIGHT (800x600)")
    cp = sub.add_parser("capture", help="run a Python scene script and capture its device calls")
    cp.add_argument("script", help="a script that draws with hlslpy.create_device(), or a lesson id (3.3)")
    cp.add_argument("-o", "--out", required=True, help="capture file to write (.hlslcap)")
    cp.add_argument("--size", default="800x600", help="a lesson's picture size, WIDTHxHEIGHT (800x600)")
    dp = sub.add_parser("debug", help="the terminal debugger: a frame's events, its picture, a pixel's trace")
    dp.add_argument("source", help="a capture (.hlslcap), a Python scene script or a lesson id (3.3) to capture first")
    dp.add_argument("--size", default="800x600", help="a lesson's picture size, WIDTHxHEIGHT (800x600)")
    return p


def main(argv: Sequence[str] | None = None) -> int:
    try:
        return _main(argv)
    except BrokenPipeError:        # `hlslpy ... | head`: the reader left; not an error of ours
        import os
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 0
    except KeyboardInterrupt:
        return 130


def _main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help()
        return 2
    if args.command == "compile":
        return _compile(args)
    if args.command == "render":
        return _render(args)
    if args.command == "capture":
        return _capture(args)
    if args.command == "tutorial":
        return _tutorial(args)
    if args.command == "trace":
        return _trace(args)
    if args.command == "history":
        return _history(args)
    if args.command == "mesh":
        return _mesh(args)
    if args.command == "debug":
        return _debug(args)
    return 2  # pragma: no cover - argparse rejects unknown commands


def _debug(args: argparse.Namespace) -> int:
    """The Textual debugger; it captures the source itself, in a worker, with a progress line."""
    from tui.app import DebuggerApp

    DebuggerApp(lambda: _load_capture(args.source, args.size), args.source).run()
    return 0


def _compile(args: argparse.Namespace) -> int:
    from .shader import compile as hlsl_compile

    out = _console(stderr=False)
    err = _console(stderr=True)
    try:
        # A Path, so that a file of any name is read as a file, never taken for HLSL text.
        shader = hlsl_compile(Path(args.file), entry=args.entry, profile=args.profile,
                              defines=dict(args.defines), include_dirs=args.include_dirs)
    except FileNotFoundError as e:
        if args.json:
            print(json.dumps({"ok": False, "diagnostics": [], "error": str(e)}))
        else:
            err.print(str(e), markup=False)
        return 1
    except CompileError as e:
        if args.json:
            print(json.dumps({"ok": False, "diagnostics": [d.to_json() for d in e.diagnostics]}, indent=2))
        else:
            for d in e.diagnostics:
                _print_diag(err, d, e.sources)
            err.print("compilation failed; no code produced", markup=False)
        return 1
    if args.json:
        doc: dict[str, Any] = {"ok": True, "diagnostics": [d.to_json() for d in shader.warnings],
                               "reflection": shader.reflection.to_json()}
        if args.ast:
            doc["ast"] = _ast_json(shader.program.unit)
        print(json.dumps(doc, indent=2))
        return 0
    for d in shader.warnings:
        _print_diag(err, d, shader.sources)
    if args.ast:
        out.print(_ast_text(shader.program.unit), markup=False)
    if args.reflect:
        print_reflection(out, shader.reflection)
    else:
        out.print(f"compilation succeeded: {shader.entry} ({shader.profile})", markup=False)
    return 0


def _render(args: argparse.Namespace) -> int:
    import statistics

    from .lang.diagnostics import CompileError as _CE
    from .pipeline.errors import PipelineError
    from .scene import SceneError, load, render, save_target_png

    err = _console(stderr=True)
    if args.time < 0:
        err.print("hlslpy render: error: --time needs a number of frames >= 0", markup=False)
        return 2
    try:
        scene = load(args.scene)
        result = render(scene, frames=1 + args.time)
        save_target_png(result, 0, args.out)
        if args.npy:
            import numpy as np
            np.save(args.npy, result.targets[0])
    except SceneError as e:
        err.print(str(e), markup=False)
        return 1
    except _CE as e:
        for d in e.diagnostics:
            _print_diag(err, d, e.sources)
        return 1
    except (PipelineError, OSError) as e:
        err.print(f"error: {e}", markup=False)
        return 1
    print(args.out)
    if args.time:
        times = result.frame_ms[1:]
        print(json.dumps({"frames": len(times), "median_ms": round(statistics.median(times), 3),
                          "min_ms": round(min(times), 3)}))
    return 0


def _tutorial(args: argparse.Namespace) -> int:
    from pathlib import Path

    from rich.markdown import Markdown
    from rich.progress import Progress
    from rich.syntax import Syntax

    from . import tutorial as tut

    out = _console(stderr=False)
    err = _console(stderr=True)
    action = args.tutorial_command
    try:
        if action is None or action == "list":
            for chapter, items in tut.chapters():
                out.print(f"[bold]Chapter {chapter}[/bold]")
                for les in items:
                    mark = "" if les.has_scene else "  (text only)"
                    figs = f"  [{', '.join(les.figures)}]" if les.figures else ""
                    out.print(f"  {les.id:6s} {les.title}{figs}{mark}", markup=False)
            return 0
        if action == "show":
            les = tut.lesson(args.lesson)
            if les.text_path.is_file():
                out.print(Markdown(les.text_path.read_text(encoding="utf-8")))
            mistakes = les.book_mistakes()
            if mistakes:
                out.rule("the book's mistakes, as the compiler reports them")
                for line in mistakes:
                    out.print(line, markup=False)
            for name in les.listings:
                path = les.listing(name)
                out.rule(str(path))
                out.print(Syntax(path.read_text(encoding="utf-8"), "hlsl", line_numbers=True))
            for name in les.variant_names():
                v = les.variant(name)
                out.rule(f"{v.path} (the lesson's edit of {v.base.name})")
                if v.why:
                    out.print(v.why, markup=False)
                out.print(Syntax(v.text, "hlsl", line_numbers=True))
            return 0
        if action == "run":
            w, h = tut.parse_size(args.size)
            todo = tut.lessons() if args.lesson == "all" else [tut.lesson(args.lesson)]
            todo = [les for les in todo if les.has_scene] if args.lesson == "all" else todo
            if args.gif:
                todo = [les for les in todo if les.animated] if args.lesson == "all" else todo
                still = [les.id for les in todo if not les.animated]
                if still:
                    raise tut.TutorialError(f"--gif: lesson {still[0]} is not animated (its picture does not "
                                            "change over time); the animated lessons are: "
                                            + ", ".join(les.id for les in tut.lessons() if les.animated))
            frames = args.frames if args.frames is not None else (40 if args.gif else 1)
            fps = args.fps if args.fps is not None else (20.0 if args.gif else 60.0)
            if frames < 1 or not fps > 0:
                raise tut.TutorialError(f"--frames {frames} / --fps {fps:g}: both must be positive")
            t0 = args.time if args.time is not None else (args.frame or 0) / 60.0
            written: list[Path] = []
            with Progress(console=err, transient=True) as bar:
                task = bar.add_task("rendering", total=len(todo) * frames)
                for les in todo:
                    for line in les.book_mistakes():
                        err.print(line, markup=False)
                    sequences: dict[str, list] = {}
                    for k in range(frames):
                        for name, img in les.render(width=w, height=h, time=t0 + k / fps).items():
                            if args.gif:
                                sequences.setdefault(name, []).append(img)
                                continue
                            suffix = f"_{k:04d}" if frames > 1 else ""
                            path = Path(args.out) / les.id / f"{name}{suffix}.png"
                            tut.save_png(img, path)
                            written.append(path)
                        bar.advance(task)
                    for name, imgs in sequences.items():
                        path = Path(args.out) / les.id / f"{name}.gif"
                        tut.save_gif(imgs, path, fps)
                        written.append(path)
            for p in written:
                print(p)
            return 0
    except tut.TutorialError as e:
        err.print(f"error: {e}", markup=False)
        return 1
    except CompileError as e:
        for d in e.diagnostics:
            _print_diag(err, d, e.sources)
        return 1
    return 2


def _trace(args: argparse.Namespace) -> int:
    from .debug.pixel import trace_pixel

    out = _console(stderr=False, color=not args.no_color)
    err = _console(stderr=True)
    if args.vertex is not None or args.primitive is not None:
        if args.lane is not None:
            err.print("hlslpy trace: error: --lane goes with --pixel (a vertex or primitive is one lane)",
                      markup=False)
            return 2
        return _trace_vertex(args, out, err)
    if args.instance:
        err.print("hlslpy trace: error: --instance goes with --vertex or --primitive (a pixel's "
                  "fragments of every instance are traced)", markup=False)
        return 2
    pixel = _pixel_arg("trace", args.pixel, err)
    if pixel is None:
        return 2
    x, y = pixel

    def run() -> tuple[Any, int, Any]:
        cap, event = _draw_of(args)
        return cap, event, trace_pixel(cap, event, x, y)

    got, rc = _guarded(err, run)
    if rc:
        return rc
    cap, event, pt = got
    if args.json:
        print(json.dumps({"event": event, "pixel": [x, y],
                          "fragments": [{"primitive": f.primitive, "lane": f.lane, "covered": f.covered,
                                         "outcome": f.outcome.to_json() if f.outcome else None,
                                         "trace": f.trace.to_json() if f.trace else None}
                                        for f in pt.fragments]}, indent=1))
        return 0
    if not pt.fragments:
        out.print(f"event {event}: no pixel-shader invocation covers pixel ({x}, {y})")
        return 0
    from .debug.trace_view import print_trace

    qx, qy = x & ~1, y & ~1
    there: list[Any] | None = None          # the fragments at lane --lane's pixel, to tell helpers
    for k, f in enumerate(pt.fragments):
        fate = f" — {f.outcome.outcome}" if f.outcome is not None else ""
        out.print(f"[bold]fragment {k}[/bold]: primitive {f.primitive}, lane {f.lane} of its quad"
                  f"{'' if f.covered else ' (helper: not covered)'}{fate}")
        lane = f.lane if args.lane is None else args.lane
        if lane != f.lane and f.trace is not None:   # lanes TL, TR, BL, BR of the 2x2 quad (D3D11.3 16.2)
            lx, ly = qx + (lane & 1), qy + (lane >> 1)
            if there is None:
                there = trace_pixel(cap, event, lx, ly).fragments     # one draw scissored to the quad
            helper = not any(g.primitive == f.primitive and g.covered for g in there)
            out.print(f"  as lane {lane} of the quad saw it: pixel ({lx}, {ly})"
                      f"{', a helper (not covered by the primitive)' if helper else ''}", markup=False)
        if f.trace is not None:
            print_trace(out, f.trace, lane, args.max_steps)
    return 0


def _pixel_arg(command: str, text: str, err: Console) -> tuple[int, int] | None:
    """--pixel X,Y as two integers, or None after printing the usage error."""
    try:
        x, y = (int(v) for v in text.split(","))
    except ValueError:
        err.print(f"hlslpy {command}: error: --pixel {text!r}: expected X,Y (two integers)", markup=False)
        return None
    return x, y


def _load_capture(source: str, size: str) -> Any:
    """A capture file, or a script or lesson captured now."""
    from .debug.capture import Capture

    src = Path(source)
    if src.suffix == ".hlslcap" or (src.is_file() and src.suffix != ".py"):
        return Capture.load(src)
    return _record(source, size)


def _history(args: argparse.Namespace) -> int:
    from .debug.history import pixel_history

    err = _console(stderr=True)
    pixel = _pixel_arg("history", args.pixel, err)
    if pixel is None:
        return 2
    ph, rc = _guarded(err, lambda: pixel_history(_load_capture(args.source, args.size), pixel[0], pixel[1],
                                                 until=args.event))
    if rc:
        return rc
    if args.json:
        print(json.dumps(ph.to_json(), indent=1))
        return 0
    from .debug.history_view import history_table

    out = _console(stderr=False)
    if not ph.events:
        out.print(f"no event touched pixel ({ph.x}, {ph.y})")
        return 0
    out.print(history_table(ph))
    return 0


def _guarded(err: Console, fn: Any) -> tuple[Any, int]:
    """``(fn(), 0)``, or ``(None, 1)`` after printing what went wrong: a compile error's
    diagnostics, or the message of a capture, pipeline, lesson or file error (never a traceback)."""
    from . import tutorial as tut
    from .debug.capture import CaptureError
    from .pipeline.errors import PipelineError

    try:
        return fn(), 0
    except CompileError as e:
        for d in e.diagnostics:
            _print_diag(err, d, e.sources)
    except (CaptureError, OSError, PipelineError, tut.TutorialError) as e:
        err.print(f"error: {e}", markup=False)
    return None, 1


def _draw_of(args: argparse.Namespace) -> tuple[Any, int]:
    """The capture named by ``args.source`` (loaded, or recorded from a script or lesson) and the
    draw ``args.event`` (default: the last draw)."""
    from .debug.capture import CaptureError

    cap = _load_capture(args.source, args.size)
    if args.event is not None:
        return cap, args.event
    draws = [e.id for e in cap.events if e.call.startswith("draw")]
    if not draws:
        raise CaptureError(f"{args.source} has no draw calls")
    return cap, draws[-1]


def _trace_vertex(args: argparse.Namespace, out: Console, err: Console) -> int:
    from .debug.trace import _lane
    from .debug.vertex import trace_primitive, trace_vertex

    def run() -> tuple[int, Any, str]:
        cap, event = _draw_of(args)
        if args.vertex is not None:
            return (event, trace_vertex(cap, event, args.vertex, args.instance),
                    f"[bold]vertex {args.vertex}[/bold], instance {args.instance} (event {event})")
        return (event, trace_primitive(cap, event, args.primitive, args.instance),
                f"[bold]primitive {args.primitive}[/bold], instance {args.instance} (event {event})")

    got, rc = _guarded(err, run)
    if rc:
        return rc
    event, tr, head = got
    if args.json:
        what = {"vertex": args.vertex} if args.vertex is not None else {"primitive": args.primitive}
        print(json.dumps({"event": event, **what, "instance": args.instance, "trace": tr.to_json()}, indent=1))
        return 0
    out.print(head)
    ins = {k: _fmt(_lane(v, 0)) for k, v in tr.inputs.items()} if args.vertex is not None else None
    if ins:
        out.print(f"  inputs (as the input assembler fetched them): {ins}", markup=False)
    from .debug.trace_view import print_trace

    print_trace(out, tr, 0, args.max_steps)
    return 0


def _mesh(args: argparse.Namespace) -> int:
    from rich.table import Table

    from .debug.vertex import mesh_table

    out = _console(stderr=False)
    err = _console(stderr=True)
    if args.limit is not None and args.limit < 0:
        err.print(f"hlslpy mesh: error: --limit {args.limit}: expected a count >= 0", markup=False)
        return 2
    def run() -> tuple[int, Any]:
        cap, event = _draw_of(args)
        return event, mesh_table(cap, event)

    got, rc = _guarded(err, run)
    if rc:
        return rc
    event, mt = got
    st = mt.vs if args.stage == "vs" else mt.gs
    if st is None:
        err.print(f"error: event {event} has no geometry shader bound; its vertices are the VS's (--stage vs)",
                  markup=False)
        return 1
    k = st.rows if args.limit is None else min(args.limit, st.rows)
    if args.json:
        data = mt.to_json()
        for name in ("vs", "gs"):
            t = data[name]
            if t is not None and args.limit is not None:
                t["columns"] = {c: v[:args.limit] for c, v in t["columns"].items()}
                t["clip"] = None if t["clip"] is None else t["clip"][:args.limit]
                t["screen"] = None if t["screen"] is None else t["screen"][:args.limit]
        print(json.dumps(data, indent=1))
        return 0
    table = Table(title=f"event {event}: {args.stage.upper()} {'inputs and outputs' if args.stage == 'vs' else 'outputs'}"
                        f" ({st.rows} vertices, {mt.topology})")
    # the clip-space position is the SV_Position output column already; screen = x, y, z in the target
    names = list(st.columns) + (["screen"] if st.screen is not None else [])
    for n in names:
        table.add_column(n, justify="right" if n in ("vertex", "instance", "index", "primitive") else "left")
    for r in range(k):
        row = [_fmt(st.columns[n][r]) for n in st.columns]
        if st.screen is not None:
            row.append(_fmt(st.screen[r][:3]))
        table.add_row(*row)
    out.print(table)
    if k < st.rows:
        out.print(f"({st.rows - k} more rows; --limit to change)")
    return 0


def _fmt(v: Any) -> str:
    import numpy as np
    a = np.asarray(v) if not isinstance(v, dict) else v
    if isinstance(a, dict):
        return "{" + ", ".join(f"{k}: {_fmt(x)}" for k, x in a.items()) + "}"
    if a.ndim == 0:
        x = a.item()
        return f"{x:.4g}" if isinstance(x, float) else str(x)
    return "(" + ", ".join(_fmt(x) for x in a.reshape(-1)[:16]) + ")"


def _record(source: str, size: str) -> Any:
    """Capture a Python scene script (run as __main__) or a lesson's render at ``size``.

    A lesson's scene.py only defines render(); run as a script it draws nothing, so a lesson is
    named by its id and rendered the way `hlslpy tutorial run` does.
    """
    import runpy
    from pathlib import Path

    from . import tutorial as tut
    from .debug.capture import Capture

    path = Path(source)
    if path.suffix == ".py":
        if not path.is_file():
            raise tut.TutorialError(f"no such script: {path}")
        with Capture() as cap:
            runpy.run_path(str(path), run_name="__main__")
        return cap
    if path.exists():
        raise tut.TutorialError(f"{path}: expected a .py scene script, a .hlslcap capture or a lesson id")
    les = tut.lesson(source)               # TutorialError lists the lesson ids
    w, h = tut.parse_size(size)
    with Capture() as cap:
        les.render(width=w, height=h)
    return cap


def _capture(args: argparse.Namespace) -> int:

    err = _console(stderr=True)
    script = args.script
    def run() -> Any:
        cap = _record(script, args.size)
        cap.save(args.out)
        return cap

    cap, rc = _guarded(err, run)
    if rc:
        return rc
    if not cap.events:
        err.print(f"error: {script} made no device calls (does it use hlslpy.create_device()?)", markup=False)
        return 1
    print(f"{args.out}: {len(cap.events)} events")
    return 0


def _console(stderr: bool, color: bool = True) -> Console:
    """Colour on a terminal unless NO_COLOR is set (Rich reads it) or ``color`` is off; plain
    text without escape codes when piped.  Tables stay readable when the output is piped (no
    terminal width to follow)."""
    kw: dict[str, Any] = {} if color else {"color_system": None}
    c = Console(stderr=stderr, highlight=False, soft_wrap=True, **kw)
    if not c.is_terminal:
        c = Console(stderr=stderr, highlight=False, soft_wrap=True, width=160, **kw)
    return c


def _print_diag(console: Console, d: Diagnostic, sources: Any) -> None:
    text = d.render(sources)
    style = "bold red" if d.is_error else "yellow"
    lines = text.splitlines()
    console.print(lines[0], style=style, markup=False)
    for line in lines[1:]:
        console.print(line, markup=False)


def print_reflection(console: Console, r: Reflection) -> None:
    """Reflection as Rich tables: signatures, constant buffers, bound resources."""
    console.print(f"[bold]{r.entry}[/bold]  {r.profile}  ({r.stage} shader)")
    extra = []
    if r.max_vertex_count:
        extra.append(f"maxvertexcount {r.max_vertex_count}")
    if r.gs_input_primitive:
        extra.append(f"input primitive {r.gs_input_primitive}")
    if r.gs_output_stream:
        extra.append(f"output {r.gs_output_stream}")
    if r.num_threads:
        extra.append("numthreads({}, {}, {})".format(*r.num_threads))
    if r.early_depth_stencil:
        extra.append("earlydepthstencil")
    if extra:
        console.print("  " + ", ".join(extra))
    for title, sig in (("Input signature", r.inputs), ("Output signature", r.outputs)):
        t = Table(title=title, title_justify="left")
        for col in ("Name", "Index", "Mask", "Register", "SysValue", "Format", "Type", "Source"):
            t.add_column(col)
        for e in sig:
            t.add_row(e.name, str(e.index), e.mask, str(e.register), e.system_value or "NONE",
                      e.component_type, str(e.type), ".".join(e.path))
        console.print(t)
    for cb in r.cbuffers:
        t = Table(title=f"cbuffer {cb.name}  ({cb.kind}, {'b' + str(cb.slot) if cb.slot is not None else 'unbound'}, "
                  f"size {cb.size}{'' if cb.used else ', unused'})", title_justify="left")
        for col in ("Member", "Type", "Offset", "Size", "Layout", "Used"):
            t.add_column(col)
        for v in cb.variables:
            _cb_rows(t, v, "")
        console.print(t)
    t = Table(title="Resource bindings", title_justify="left")
    for col in ("Name", "Type", "Register", "Space", "Count", "Bound"):
        t.add_column(col)
    for b in r.bindings:
        t.add_row(b.name, b.type, b.register, str(b.space), str(b.count), "explicit" if b.explicit else "automatic")
    console.print(t)


def _cb_rows(t: Table, v: Any, indent: str) -> None:
    layout = ("row_major" if v.row_major else "column_major") if "x" in v.type.split("[")[0][-3:] else ""
    t.add_row(indent + v.name, v.type, str(v.offset), str(v.size), layout, "yes" if v.used else "no")
    for m in v.members:
        _cb_rows(t, m, indent + "  ")


def _ast_json(node: Any) -> Any:
    if dataclasses.is_dataclass(node) and not isinstance(node, type):
        d: dict[str, Any] = {"node": type(node).__name__}
        for f in dataclasses.fields(node):
            if not f.compare:
                continue
            d[f.name] = _ast_json(getattr(node, f.name))
        return d
    if isinstance(node, list | tuple):
        return [_ast_json(x) for x in node]
    if isinstance(node, str | int | float | bool) or node is None:
        return node
    return str(node)


def _ast_text(node: Any, indent: int = 0) -> str:
    pad = "  " * indent
    if dataclasses.is_dataclass(node) and not isinstance(node, type):
        name = type(node).__name__
        if name == "Span":
            return f"{pad}{node.line}:{node.column}"
        parts = [f"{pad}{name}"]
        span = getattr(node, "span", None)
        if span is not None:
            parts[0] += f"  @{span.line}:{span.column}"
        for f in dataclasses.fields(node):
            if not f.compare or f.name == "span":
                continue
            v = getattr(node, f.name)
            if v is None or v == [] or v == "":
                continue
            if dataclasses.is_dataclass(v) or (isinstance(v, list) and v and dataclasses.is_dataclass(v[0])):
                parts.append(f"{pad}  {f.name}:")
                items = v if isinstance(v, list) else [v]
                parts.extend(_ast_text(x, indent + 2) for x in items)
            else:
                parts.append(f"{pad}  {f.name}: {v!r}")
        return "\n".join(parts)
    return f"{pad}{node!r}"


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
