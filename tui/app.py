"""The debugger a student opens on a lesson: the frame's events, the picture after the selected
event, and a pixel's shader trace and history.

``DebuggerApp(load, name)`` calls ``load()`` (a capture: a lesson rendered now, a scene script
or a .hlslcap) in a worker, lists its events, replays the capture up to the selected event
(:func:`hlslpy.debug.capture.replay`) and shows render target 0.  Picking a pixel traces the
selected draw there with :func:`~hlslpy.debug.pixel.trace_pixel`; only when that draw did not
touch the pixel (or the selected event is no draw) does
:func:`~hlslpy.debug.history.pixel_history` say which earlier draw did.  ``m`` opens the
selected draw's mesh table (:mod:`hlslpy.debug.vertex`); Enter on a row traces its vertex or
its geometry-shader primitive in the same trace view.

Repeated questions are cheap: the pictures of the last few events are kept, one history per
pixel and event, and trace_pixel / trace_vertex keep the replayed state before their draw, so
a second pixel or vertex of the same draw runs that draw only.  Replays and traces run in
thread workers, so the UI stays responsive; the status line says how long each took, and
errors are shown there.
"""

from __future__ import annotations

import threading
import time
from collections import OrderedDict
from collections.abc import Callable
from typing import Any

from rich.text import Text
from textual.app import App, ComposeResult
from textual.binding import Binding
from textual.containers import Horizontal
from textual.widgets import DataTable, Footer, Header, Static

from hlslpy.debug.capture import Capture, replay
from hlslpy.debug.history import PixelHistory, call_label, pixel_history
from hlslpy.debug.pixel import trace_pixel
from hlslpy.debug.vertex import MeshTable, mesh_table, trace_primitive, trace_vertex

from .frame import Picture, target_after
from .frame_view import FrameView
from .history_view import HistoryScreen
from .mesh_view import MeshScreen, mesh_cells
from .trace_view import TraceScreen, fmt

#: hlslpy's compiler and pipeline are not thread-safe, and a superseded worker's thread runs on
#: after Textual cancels it: every worker does its hlslpy work under this lock
HLSLPY = threading.Lock()

#: what a failing load, replay or trace may raise that the student should read, not a traceback
ERRORS = (Exception,)

#: pictures kept (moving up and down the event list shows them again without a replay)
PICTURES = 8


def problem(e: BaseException) -> str:
    """One line for the status bar (compile errors as fxc's first diagnostic)."""
    from hlslpy.lang.diagnostics import CompileError

    if isinstance(e, CompileError) and e.diagnostics:
        return e.diagnostics[0].header()
    text = str(e).strip().splitlines()
    return f"error: {text[0] if text else type(e).__name__}"


class DebuggerApp(App):
    """Event list, frame and status; Enter/click traces a pixel, h its history, q quits."""

    CSS_PATH = "app.tcss"
    TITLE = "hlslpy debugger"
    BINDINGS = [
        Binding("h", "history", "history"),
        Binding("m", "mesh", "mesh"),
        Binding("tab", "focus_next", "events/frame", show=False),
        Binding("q", "quit", "quit"),
    ]

    def __init__(self, load: Callable[[], Capture], name: str):
        super().__init__()
        self.load = load
        self.source_name = name
        self.capture: Capture | None = None
        self.event_id: int | None = None
        self.picture: Picture | None = None
        self.picked: tuple[int, int] | None = None
        self.histories: OrderedDict[tuple[int, int, int], PixelHistory] = OrderedDict()
        self.pictures: OrderedDict[int, Picture | None] = OrderedDict()
        self.trace_screen: TraceScreen | None = None
        self.mesh_screen: MeshScreen | None = None
        self.status_text = ""
        self.took = 0.0
        self.last_took = ""
        self.replayed = False
        self._focus_frame = False

    def compose(self) -> ComposeResult:
        yield Header(show_clock=False)
        with Horizontal(id="top"):
            yield DataTable(id="events", cursor_type="row")
            yield FrameView(id="frame")
        yield Static(id="status")
        yield Footer()

    def on_mount(self) -> None:
        self.sub_title = self.source_name
        self.query_one("#events", DataTable).add_columns("id", "call")
        self.query_one("#frame", FrameView).loading = True
        self.set_status(f"capturing {self.source_name} ...")
        self._load()

    # ---------------------------------------------------------------- status
    def set_status(self, text: str | Text) -> None:
        self.status_text = str(text)
        self.query_one("#status", Static).update(text)

    @property
    def timing(self) -> str:
        """The last question's cost for the status line ("  traced in 0.31 s")."""
        return f"  {self.last_took}" if self.last_took else ""

    def _pixel_status(self, x: int, y: int) -> None:
        pic = self.picture
        if pic is None or not (0 <= x < pic.width and 0 <= y < pic.height):
            return
        frame = self.query_one("#frame", FrameView)
        lay = frame.layout_
        scale = ("  zoom 1:1 (z: fit)" if frame.zoomed else
                 f"  1:{lay.k} (z: zoom 1:1)" if lay is not None and lay.k > 1 else "")
        ev = self.capture.events[self.event_id] if self.capture and self.event_id is not None else None
        where = f"after event {ev.id} {call_label(ev.name, ev.args)}" if ev is not None else ""
        self.set_status(f"pixel ({x}, {y}) = {fmt(pic.values[y, x])}   {pic.label} {where}{scale}"
                        f"   Enter/click: trace  h: history  m: mesh{self.timing}")

    # ---------------------------------------------------------------- loading and replaying
    def _background(self, group: str, job: Callable[[], Any], done: Callable[[Any], None],
                    fail: Callable[[str], None]) -> None:
        """Run ``job`` in a thread worker under HLSLPY, then ``done(result)`` or ``fail(text)``
        on the UI thread (a new job of the group supersedes the running one); ``self.took``
        is then the job's time in seconds."""
        def run() -> None:
            try:
                with HLSLPY:
                    t0 = time.perf_counter()
                    result = job()
                    took = time.perf_counter() - t0
            except ERRORS as e:  # a bad lesson id, a failing script or capture, no covering draw
                self.call_from_thread(fail, problem(e))
                return
            self.call_from_thread(self._done, done, result, took)

        self.run_worker(run, thread=True, exclusive=True, group=group)

    def _done(self, done: Callable[[Any], None], result: Any, took: float) -> None:
        self.took = took
        done(result)

    def _load(self) -> None:
        self._background("load", self.load, self._loaded, self._failed)

    def _failed(self, text: str) -> None:
        frame = self.query_one("#frame", FrameView)
        frame.loading = False
        frame.show_picture(None, text)
        self.set_status(Text(text, style="bold red"))

    def _loaded(self, cap: Capture) -> None:
        self.capture = cap
        self._focus_frame = True                           # arrows move the pixel cursor first
        table = self.query_one("#events", DataTable)
        for ev in cap.events:
            label = "  " * len(ev.group) + call_label(ev.name, ev.args)
            draw = ev.call.startswith("draw") or ev.call == "dispatch"
            table.add_row(str(ev.id), Text(label, style="bold yellow" if draw else "dim"), key=str(ev.id))
        draws = [e.id for e in cap.events if e.call.startswith("draw")]
        if not cap.events:
            self._failed(f"{self.source_name}: the capture has no events")
            return
        table.move_cursor(row=draws[-1] if draws else len(cap.events) - 1)
        self.select_event(draws[-1] if draws else len(cap.events) - 1)

    def on_data_table_row_highlighted(self, event: DataTable.RowHighlighted) -> None:
        table = event.data_table          # only the student's moves (not filling the table) replay:
        stale = event.cursor_row != table.cursor_row     # the table's first row, highlighted while filling
        if (table.id == "events" and table.has_focus and not stale and self.capture is not None
                and event.row_key.value is not None):
            ev = int(event.row_key.value)
            if ev != self.event_id:
                self.select_event(ev)

    def select_event(self, event_id: int) -> None:
        self.event_id = event_id
        if event_id in self.pictures:                      # shown before: no replay
            self.pictures.move_to_end(event_id)
            self.took = 0.0
            self._show(event_id, self.pictures[event_id], replayed=False)
            return
        frame = self.query_one("#frame", FrameView)
        frame.loading = True
        self.set_status(f"replaying up to event {event_id} ...")
        self._replay(event_id)

    def _replay(self, event_id: int) -> None:
        def job() -> tuple[bool, Picture | None]:
            if event_id != self.event_id:                  # superseded while waiting
                return False, None
            return True, target_after(replay(self.capture, until=event_id))

        self._background("replay", job, lambda res: self._replayed(event_id, *res), self._failed)

    def _replayed(self, event_id: int, ran: bool, pic: Picture | None) -> None:
        if not ran:
            return
        self.pictures[event_id] = pic
        self.pictures.move_to_end(event_id)
        while len(self.pictures) > PICTURES:
            self.pictures.popitem(last=False)
        self._show(event_id, pic)

    def _show(self, event_id: int, pic: Picture | None, replayed: bool = True) -> None:
        if event_id != self.event_id:
            return
        self.replayed = replayed
        frame = self.query_one("#frame", FrameView)
        frame.loading = False
        self.picture = pic
        if pic is None:
            frame.show_picture(None, f"no render target is bound after event {event_id}")
            self.set_status(f"event {event_id}: no render target bound")
            return
        frame.show_picture(pic)
        self.last_took = f"replayed in {self.took:.2f} s" if replayed else "picture kept (no replay)"
        if self._focus_frame:
            self._focus_frame = False
            self.call_after_refresh(frame.focus)
        self._pixel_status(*frame.cursor)
        self.call_after_refresh(lambda: self._pixel_status(*frame.cursor))   # the panel's scale, once sized

    # ---------------------------------------------------------------- picking
    def on_frame_view_moved(self, message: FrameView.Moved) -> None:
        self._pixel_status(message.x, message.y)

    def on_frame_view_picked(self, message: FrameView.Picked) -> None:
        self.pick(message.x, message.y)

    def pick(self, x: int, y: int) -> None:
        """Trace pixel (x, y) of the selected draw, or of the last draw up to the selected event
        that covers it."""
        if self.capture is None or self.event_id is None:
            return
        self.picked = (x, y)
        self.set_status(f"tracing pixel ({x}, {y}) ...")
        self.query_one("#frame", FrameView).loading = True
        self._trace(x, y, self.event_id)

    def _history_of(self, x: int, y: int, until: int) -> PixelHistory:
        """One history per pixel and event (a few kept): asked again, it is not replayed."""
        key = (x, y, until)
        if key not in self.histories:
            self.histories[key] = pixel_history(self.capture, x, y, until=until)
            while len(self.histories) > PICTURES:
                self.histories.popitem(last=False)
        self.histories.move_to_end(key)
        return self.histories[key]

    def _trace(self, x: int, y: int, until: int) -> None:
        self._background("trace", lambda: self._trace_of(x, y, until), self._traced, self._trace_failed)

    def _trace_of(self, x: int, y: int, until: int) -> Any:
        """The selected draw's fragments at (x, y) if it touched the pixel, else the last
        covering draw's (pixel_history says which draws did).  The selected draw is traced
        first: its fragments are the ones the history would name, and a second pixel of the
        same draw then costs one draw, not a replay of the frame."""
        if self.capture.events[until].call.startswith("draw"):
            pt = trace_pixel(self.capture, until, x, y)
            if pt.fragments:
                return pt
        ph = self._history_of(x, y, until)
        covering = [ev.id for ev in ph.events if ev.kind == "draw" and ev.fragments]
        if not covering:
            raise LookupError(f"no draw up to event {until} covers pixel ({x}, {y})")
        draw = until if until in covering else covering[-1]
        return trace_pixel(self.capture, draw, x, y)

    def _trace_failed(self, text: str) -> None:
        self.query_one("#frame", FrameView).loading = False
        self.set_status(Text(text, style="bold red"))

    def _traced(self, pt: Any) -> None:
        self.query_one("#frame", FrameView).loading = False
        frags = [f for f in pt.fragments if f.trace is not None]
        if not frags:
            self._trace_failed(f"event {pt.event}: no pixel-shader invocation covers pixel ({pt.x}, {pt.y}) "
                               "(the draw has no pixel shader, or its fragments were clipped)")
            return
        ev = self.capture.events[pt.event]
        title = f"pixel ({pt.x}, {pt.y})  event {ev.id} {call_label(ev.name, ev.args)}"
        outcomes = [f"primitive {f.primitive}: {f.outcome.outcome}" if f.outcome
                    else f"primitive {f.primitive}: helper lane (not covered; writes nothing)" if not f.covered
                    else f"primitive {f.primitive}" for f in frags]
        # the fragment the picture shows: the last one written (else the last one)
        shown = max((k for k, f in enumerate(frags) if f.outcome is not None and f.outcome.outcome == "written"),
                    default=max((k for k, f in enumerate(frags) if f.covered), default=len(frags) - 1))
        self.last_took = f"traced in {self.took:.2f} s"
        self.trace_screen = TraceScreen([f.trace for f in frags], f"{title}  {self.last_took}", outcomes,
                                        start=shown)
        self._pixel_status(pt.x, pt.y)
        self.push_screen(self.trace_screen)

    # ---------------------------------------------------------------- history
    def action_history(self) -> None:
        if self.capture is None or self.event_id is None:
            return
        x, y = self.picked if self.picked is not None else self.query_one("#frame", FrameView).cursor
        self.set_status(f"pixel history of ({x}, {y}) ...")
        self._history(x, y, self.event_id)

    def _history(self, x: int, y: int, until: int) -> None:
        self._background("history", lambda: self._history_of(x, y, until), self._history_shown,
                         self._trace_failed)

    def _history_shown(self, ph: PixelHistory) -> None:
        self.last_took = f"history in {self.took:.2f} s"
        self.set_status(f"pixel history of ({ph.x}, {ph.y}){self.timing}")
        self.push_screen(HistoryScreen(ph))

    # ---------------------------------------------------------------- mesh and vertex traces
    def action_mesh(self) -> None:
        """The selected draw's mesh table (VS and GS vertices)."""
        if self.capture is None or self.event_id is None:
            return
        ev = self.capture.events[self.event_id]
        if not ev.call.startswith("draw"):
            self.set_status(Text(f"event {ev.id} is {call_label(ev.name, ev.args)}, not a draw: "
                                 "select a Draw* event for its mesh", style="bold red"))
            return
        self.set_status(f"mesh of event {ev.id} ...")
        event_id = ev.id

        def job() -> tuple[MeshTable, dict[str, Any]]:
            mesh = mesh_table(self.capture, event_id)
            return mesh, mesh_cells(mesh)

        self._background("mesh", job, lambda res: self._mesh_shown(*res), self._trace_failed)

    def _mesh_shown(self, mesh: MeshTable, cells: dict[str, Any]) -> None:
        ev = self.capture.events[mesh.event]
        self.last_took = f"mesh in {self.took:.2f} s"
        self.mesh_screen = MeshScreen(mesh, f"event {ev.id} {call_label(ev.name, ev.args)}", cells)
        self.mesh_screen.note(self.last_took)
        self.set_status(f"mesh of event {ev.id}{self.timing}")
        self.push_screen(self.mesh_screen)

    def on_mesh_screen_open(self, message: MeshScreen.Open) -> None:
        mesh, cols = message.mesh, (message.mesh.gs if message.stage == "gs" else message.mesh.vs).columns
        r = message.row
        inst = int(cols["instance"][r])
        ev = self.capture.events[mesh.event]
        if message.stage == "vs":
            vert = int(cols["vertex"][r])
            title = f"vertex {vert} instance {inst}  event {ev.id} {call_label(ev.name, ev.args)}"
            job = lambda: trace_vertex(self.capture, mesh.event, vert, inst)  # noqa: E731
        else:
            prim = int(cols["primitive"][r])
            gsi = int(cols["gs_instance"][r]) if "gs_instance" in cols else 0
            title = (f"primitive {prim} instance {inst}{f' GS instance {gsi}' if 'gs_instance' in cols else ''}"
                     f"  event {ev.id} {call_label(ev.name, ev.args)}")
            job = lambda: trace_primitive(self.capture, mesh.event, prim, inst, gsi)  # noqa: E731
        if self.mesh_screen is not None:
            self.mesh_screen.note("tracing ...")
        self._background("trace", job, lambda tr: self._shader_traced(tr, title), self._mesh_failed)

    def _mesh_failed(self, text: str) -> None:
        if self.mesh_screen is not None:
            self.mesh_screen.note(text)
        self._trace_failed(text)

    def _shader_traced(self, tr: Any, title: str) -> None:
        self.last_took = f"traced in {self.took:.2f} s"
        if self.mesh_screen is not None:
            self.mesh_screen.note(self.last_took)
        self.trace_screen = TraceScreen([tr], f"{title}  {self.last_took}")
        self.push_screen(self.trace_screen)
