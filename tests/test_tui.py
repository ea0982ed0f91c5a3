"""The terminal trace view: stepping forward and back shows each statement's values."""

from __future__ import annotations

import asyncio
from pathlib import Path

import numpy as np

import hlslpy
from hlslpy.debug.trace import trace_run
from tui import TraceApp

L = Path(__file__).resolve().parent.parent / "tutorials" / "book" / "listings"


def test_trace_view_steps_through_the_phong_shader():
    sh = hlslpy.compile(L / "app2_ps_phong.hlsl")
    rng = np.random.default_rng(0)
    inp = {"position": np.zeros((4, 4), np.float32), "normal": rng.normal(size=(4, 3)).astype(np.float32),
           "tex": np.zeros((4, 2), np.float32), "V": rng.normal(size=(4, 3)).astype(np.float32),
           "L": rng.normal(size=(4, 3)).astype(np.float32)}
    tr = trace_run(sh, inp, lane=1)
    app = TraceApp(tr)

    async def run() -> None:
        async with app.run_test() as pilot:
            assert tr.steps[app.index].line == 13              # the first statement
            for _ in range(7):
                await pilot.press("n")
            step = tr.steps[app.index]
            assert step.line == 21 and step.writes[0].name == "diffuse"
            table = app.trace_screen.query_one("#values")
            assert table.row_count == 1
            await pilot.press("p")
            assert tr.steps[app.index].line == 20
            await pilot.press("colon")
            for ch in "dot(N, L)":
                await pilot.press(ch if ch != " " else "space")
            await pilot.press("enter")
            assert app.watches == ["dot(N, L)"]
            vars_table = app.trace_screen.query_one("#vars")
            assert any("watch: dot(N, L)" in str(vars_table.get_row_at(i)[0]) for i in range(vars_table.row_count))

    asyncio.run(run())


# ---------------------------------------------------------------- the debugger on real lessons

import contextlib  # noqa: E402
import io  # noqa: E402

import pytest  # noqa: E402
from rich.console import Console  # noqa: E402
from textual import events  # noqa: E402

from hlslpy.cli import _load_capture  # noqa: E402
from hlslpy.debug.capture import replay  # noqa: E402
from tui import DebuggerApp  # noqa: E402
from tui.frame import Layout, target_after  # noqa: E402
from tui.frame_view import FrameView  # noqa: E402
from tui.history_view import HistoryScreen  # noqa: E402
from tui.trace_view import TraceScreen, fmt  # noqa: E402

SIZE = (120, 40)          # the terminal: the frame panel is 72 x 35 cells, a 64x48 picture is 1:1


@pytest.fixture(scope="module")
def cap33():
    return _load_capture("3.3", "64x48")


@pytest.fixture(scope="module")
def cap26():
    return _load_capture("2.6", "64x48")


async def _until(pilot, cond, what: str, limit: float = 30.0) -> None:
    """Let the workers run until ``cond()`` holds (bounded: a hang fails the test)."""
    waited = 0.0
    while not cond():
        await pilot.pause(0.05)
        waited += 0.05
        assert waited < limit, f"timed out waiting for {what}: {pilot.app.status_text}"
    await pilot.pause()                       # the loading indicator goes, focus settles


@contextlib.asynccontextmanager
async def _started(cap, name: str, size: tuple[int, int] = SIZE):
    """The debugger on ``cap``, once its picture is shown: (app, pilot, frame panel)."""
    app = DebuggerApp(lambda: cap, name)
    async with app.run_test(size=size) as pilot:
        await _until(pilot, lambda: app.picture is not None, "the picture")
        yield app, pilot, app.query_one("#frame", FrameView)


def _cells(frame: FrameView, y: int) -> list[tuple[str, tuple[int, int, int], tuple[int, int, int]]]:
    """(character, foreground RGB, background RGB) of each cell of a picture row."""
    out = []
    for seg in frame.render_line(y):
        if seg.text == "▀":
            fg, bg = seg.style.color.triplet, seg.style.bgcolor.triplet
            out.append((seg.text, tuple(fg), tuple(bg)))
    return out


def test_layout_maps_cells_to_pixels_exactly_at_1_1_and_2_1():
    lay = Layout.fit(64, 48, 72, 35)
    assert lay.k == 1 and lay.pixel(5, 7, 0) == (5, 14) and lay.pixel(5, 7, 1) == (5, 15)
    assert lay.cell(5, 15) == (5, 7, 1) and lay.pixel(64, 0) is None
    lay2 = Layout.fit(160, 120, 112, 47)                   # hlslpy debug 3.3 --size 160x120
    assert lay2.k == 2 and (lay2.cols, lay2.rows) == (80, 30)
    assert lay2.pixel(10, 3, 1) == (20, 14) and lay2.cell(21, 15) == (10, 3, 1)
    rgb = np.arange(160 * 120 * 3, dtype=np.uint32).reshape(120, 160, 3)
    zoom = Layout.zoom(160, 120, 112, 47, 101, 77)          # 1:1 around pixel (101, 77)
    assert zoom.k == 1 and (zoom.ox, zoom.oy) == (45, 26) and (zoom.cols, zoom.rows) == (112, 47)
    assert zoom.pixel(*zoom.cell(101, 77)) == (101, 77) and zoom.cell(101, 77)[2] == 1
    assert Layout.zoom(160, 120, 112, 47, 0, 119).oy == 26 and zoom.pixel(112, 0) is None
    for lay in (lay2, zoom):
        shown = lay.shown(rgb)
        assert shown.shape[:2] == (2 * lay.rows, lay.cols)
        for cx, cy, half in ((0, 0, 0), (lay.cols - 1, lay.rows - 1, 1), (10, 3, 1)):
            x, y = lay.pixel(cx, cy, half)
            assert (shown[2 * cy + half, cx] == rgb[y, x]).all()


def test_debugger_shows_the_events_and_the_picture_of_3_3(cap33):
    expected = target_after(replay(cap33))

    async def run() -> None:
        async with _started(cap33, "3.3") as (app, pilot, frame):
            events = app.query_one("#events")
            assert events.row_count == len(cap33.events) == 40
            assert app.event_id == 39                         # the last draw is selected
            draw_row = events.get_row_at(39)
            assert "DrawIndexed(4800, 0, 0)" in str(draw_row[1]) and "yellow" in str(draw_row[1].style)
            assert frame.layout_.k == 1
            assert (app.picture.rgb == expected.rgb).all() and expected.rgb.max() > 100   # the sphere is lit
            assert (frame.layout_.cols, frame.layout_.rows) == (64, 24)
            _assert_cells_show(frame, expected.rgb)           # every cell's colours are the pixels
            assert "pixel (0, 0) = (0, 0, 0, 1)" in app.status_text
            # an earlier event: after the first draw's Clear the target is black again
            events.focus()
            events.move_cursor(row=30)
            await _until(pilot, lambda: app.event_id == 30 and not frame.loading, "the replay to 30")
            assert app.picture.rgb[..., :3].max() == 0

    asyncio.run(run())


def _assert_cells_show(frame: FrameView, rgb: np.ndarray) -> None:
    """Every picture cell's colours are the pixels the layout maps it to (but the cursor's)."""
    lay = frame.layout_
    cursor = lay.cell(*frame.cursor)[:2]
    for cy in range(lay.rows):
        cells = _cells(frame, cy)
        assert len(cells) == lay.cols
        for cx, (_, fg, bg) in enumerate(cells):
            if (cx, cy) == cursor:
                continue                                  # drawn inverted
            assert fg == tuple(rgb[lay.pixel(cx, cy, 0)[::-1]])
            bottom = lay.pixel(cx, cy, 1)
            assert bg == (tuple(rgb[bottom[::-1]]) if bottom else (0, 0, 0))


def test_a_160x120_frame_at_2_1_and_zoomed_1_1():
    cap = _load_capture("3.3", "160x120")

    async def run() -> None:
        async with _started(cap, "3.3", size=(130, 40)) as (app, pilot, frame):
            # the layout and the status line follow once the panel has its size
            await _until(pilot, lambda: frame.layout_ is not None and frame.layout_.k == 2
                         and "1:2 (z: zoom 1:1)" in app.status_text, "the 1:2 layout")
            rgb = app.picture.rgb
            assert frame.layout_.k == 2 and (frame.layout_.cols, frame.layout_.rows) == (80, 30)
            _assert_cells_show(frame, rgb)
            assert "1:2 (z: zoom 1:1)" in app.status_text
            await pilot.press(*["shift+right"] * 5, *["shift+down"] * 3)
            assert frame.cursor == (80, 48)                   # 8 shown pixels = 16 pixels a press
            await pilot.press("z", "right", "down")
            assert frame.zoomed and frame.layout_.k == 1 and frame.cursor == (81, 49)
            lay = frame.layout_
            assert (lay.ox, lay.oy) == (81 - lay.panel[0] // 2, 49 - lay.panel[1]) and lay.pixel(*lay.cell(81, 49)) == (81, 49)
            _assert_cells_show(frame, rgb)
            assert "pixel (81, 49)" in app.status_text and "zoom 1:1" in app.status_text

    asyncio.run(run())


def test_clicking_the_sphere_traces_that_pixel_and_steps_through_phong(cap33):
    async def run() -> None:
        async with _started(cap33, "3.3") as (app, pilot, frame):
            # cell (32, 12) of the panel (offset +1 for its border) shows pixel (32, 24)
            assert frame.layout_.pixel(32, 12) == (32, 24)
            # a pointer in the cell's lower half (terminals that report pixel positions, mode
            # 1016, which Textual enables) is the lower pixel: the cursor goes there
            r = frame.region
            frame.on_click(events.Click(frame, 33, 13.6, 0, 0, 1, False, False, False,
                                        screen_x=r.x + 33, screen_y=r.y + 13.6))
            assert frame.cursor == (32, 25)
            await _until(pilot, lambda: isinstance(app.screen, TraceScreen), "the lower pixel's trace")
            assert app.screen.title_text.startswith("pixel (32, 25)")
            await pilot.press("escape")
            await pilot.click("#frame", offset=(33, 13))
            assert app.picked == (32, 24) and frame.cursor == (32, 24)
            await _until(pilot, lambda: isinstance(app.screen, TraceScreen), "the trace view")
            ts = app.screen
            assert "pixel (32, 24)  event 39 DrawIndexed" in ts.title_text
            assert ts.outcomes[ts.fragment].endswith("written")
            tr = ts.trace
            assert "app2_ps_phong" in tr.steps[ts.index].span.file
            # the fragment's output is the picture's pixel (UNORM: within one code)
            out = np.asarray(tr.outputs["SV_TARGET"])[tr.lane]
            assert np.abs(out - app.picture.values[24, 32]).max() <= 1 / 255 + 1e-6
            first_line = tr.steps[ts.index].line
            await pilot.press("n")
            await pilot.press("n")
            assert tr.steps[ts.index].line != first_line
            syn = ts.query_one("#source").content           # the listing, this step's line highlighted
            assert "normalize(input.normal)" in syn.code and syn.highlight_lines == {tr.steps[ts.index].line}
            await pilot.press("p", "p")
            assert tr.steps[ts.index].line == first_line
            # run to line 21 (diffuse), its value is shown
            await pilot.press("l", "2", "1", "enter")
            assert tr.steps[ts.index].line == 21
            vals = ts.query_one("#values")
            assert vals.row_count == 1 and str(vals.get_row_at(0)[0]) == "diffuse"
            # a watch expression and a bad one (fxc's words)
            await pilot.press("colon", *"dot(N,L)", "enter")
            await pilot.press("colon", *"foo+1", "enter")
            var = ts.query_one("#vars")
            rows = {str(var.get_row_at(i)[0]): str(var.get_row_at(i)[1]) for i in range(var.row_count)}
            want = float(np.asarray(tr.evaluate(ts.index, "dot(N,L)"))[tr.lane])
            assert rows["watch: dot(N,L)"] == f"{want:.4g}"
            assert "error X3004: undeclared identifier 'foo'" in rows["watch: foo+1"]
            # next write of the selected variable (specular is written once, later)
            names = [str(var.get_row_at(i)[0]) for i in range(var.row_count)]
            var.focus()
            var.move_cursor(row=names.index("L"))
            await pilot.press("w")
            assert "is not written again" in ts.message
            # Esc back to the frame, h: the history lists the draw's fragment
            await pilot.press("escape")
            assert not isinstance(app.screen, TraceScreen)
            await pilot.press("h")
            await _until(pilot, lambda: isinstance(app.screen, HistoryScreen), "the history")
            ph = app.screen.history
            draws = [ev for ev in ph.events if ev.kind == "draw"]
            assert [ev.id for ev in draws] == [29, 34, 39]
            assert draws[-1].fragments[0].outcome == "written"
            con = Console(width=200, record=True, file=io.StringIO())
            con.print(app.screen.query_one("#history").content)
            text = con.export_text()
            assert "DrawIndexed(4800, 0, 0)" in text and "written" in text and "depth test failed" in text

    asyncio.run(run())


def test_arrow_keys_and_enter_pick_a_pixel_of_2_6(cap26):
    async def run() -> None:
        async with _started(cap26, "2.6") as (app, pilot, frame):
            assert app.event_id == 23
            assert app.focused is frame
            await pilot.press(*["shift+right"] * 6, "shift+down", "right", "left")   # into the triangle
            assert frame.cursor == (48, 8)
            assert f"pixel (48, 8) = {fmt(app.picture.values[8, 48])}" in app.status_text
            await pilot.press("enter")
            await _until(pilot, lambda: isinstance(app.screen, TraceScreen) or "error" in app.status_text
                         or "no draw" in app.status_text, "the trace")
            assert isinstance(app.screen, TraceScreen), app.status_text
            assert app.picked == (48, 8) and len(app.screen.traces) == 1
            tr = app.screen.trace
            out = np.asarray(tr.outputs["SV_TARGET"])[tr.lane]
            assert np.abs(out - app.picture.values[8, 48]).max() <= 1 / 255 + 1e-6

    asyncio.run(run())


def test_a_pixel_no_draw_covers_and_a_bad_lesson_are_shown_in_the_app(cap33):
    async def run() -> None:
        async with _started(cap33, "3.3") as (app, pilot, frame):
            await pilot.click("#frame", offset=(1, 1))          # pixel (0, 0): background
            await _until(pilot, lambda: "no draw" in app.status_text, "the message")
            assert "no draw up to event 39 covers pixel (0, 0)" in app.status_text
            assert not isinstance(app.screen, TraceScreen)

    asyncio.run(run())

    from hlslpy import tutorial as tut

    bad = DebuggerApp(lambda: _load_capture("9.99", "64x48"), "9.99")

    async def run_bad() -> None:
        async with bad.run_test(size=SIZE) as pilot:
            await _until(pilot, lambda: "error" in bad.status_text, "the error")
            with pytest.raises(tut.TutorialError) as e:
                _load_capture("9.99", "64x48")
            assert str(e.value).splitlines()[0] in bad.status_text

    asyncio.run(run_bad())


def test_the_trace_shows_the_texture_reads_of_a_step_in_2_9b():
    cap = _load_capture("2.9b", "64x48")

    async def run() -> None:
        async with _started(cap, "2.9b") as (app, pilot, frame):
            app.pick(32, 24)
            await _until(pilot, lambda: isinstance(app.screen, TraceScreen), "the trace view")
            ts = app.screen
            tr = ts.trace
            step = tr.steps[ts.index]
            assert step.line == 13 and len(step.fetches) == 1      # the Sample of the listing
            lf = step.fetches[0].lanes[tr.lane]
            text = str(ts.query_one("#fetches").content)
            assert text.startswith(f"Texture.Sample({fmt(lf.coords)}), lod {lf.lod:.4g}: texels mip ")
            assert text.endswith(f"→ {fmt(lf.result)}")
            # the sampled colour is what the pixel shows (within one UNORM code)
            assert np.abs(np.asarray(lf.result) - app.picture.values[24, 32]).max() <= 1 / 255 + 1e-6
            await pilot.press("n")
            if not tr.steps[ts.index].fetches:
                assert str(ts.query_one("#fetches").content) == "no texture reads in this step"

    asyncio.run(run())


def test_hlslpy_debug_runs_the_app_on_the_lesson_it_names(monkeypatch):
    from hlslpy.cli import main

    seen = {}

    def run(self):                                   # instead of taking over the terminal
        seen["name"] = self.source_name
        seen["capture"] = self.load()

    monkeypatch.setattr(DebuggerApp, "run", run)
    assert main(["debug", "2.6", "--size", "32x24"]) == 0
    cap = seen["capture"]
    assert seen["name"] == "2.6" and any(e.call == "draw_indexed" for e in cap.events)
    w = next(e for e in cap.events if e.call == "create_texture2d").args[0]["fields"]["width"]
    assert w == 32


# ---------------------------------------------------------------- cheap repeated questions, the mesh view

from textual.widgets import DataTable  # noqa: E402

import hlslpy.debug.capture as capture_mod  # noqa: E402
from hlslpy.debug.vertex import mesh_table  # noqa: E402
from tui.mesh_view import MeshScreen, stage_rows  # noqa: E402


def _counting(monkeypatch) -> list[int | None]:
    """Every replay of the frame (pictures, histories, the state before a probed draw)."""
    calls: list[int | None] = []
    real = capture_mod.replay

    def counted(cap, until=None, **kw):
        calls.append(until)
        return real(cap, until, **kw)

    monkeypatch.setattr(capture_mod, "replay", counted)
    monkeypatch.setattr("tui.app.replay", counted)
    capture_mod._BEFORE.clear()                   # no state kept from an earlier test's draw
    return calls


def test_a_second_pixel_of_the_same_draw_is_traced_without_replaying_the_frame(cap33, monkeypatch):
    calls = _counting(monkeypatch)

    async def run() -> None:
        async with _started(cap33, "3.3") as (app, pilot, frame):
            assert calls == [39]                              # the picture after the last draw
            for x, y in ((32, 24), (30, 20)):                 # two pixels of the sphere
                app.pick(x, y)
                await _until(pilot, lambda: isinstance(app.screen, TraceScreen), "the trace")
                assert app.screen.title_text.startswith(f"pixel ({x}, {y})  event 39")
                assert "traced in" in app.screen.title_text and "traced in" in app.status_text
                await pilot.press("escape")
            # the first trace replayed up to the draw (its state before it is kept, no pixel
            # history: the selected draw touched the pixel); the second ran the draw only
            assert calls == [39, 38]

    asyncio.run(run())


def test_the_picture_cache_shows_the_same_cells_without_a_replay(cap33, monkeypatch):
    calls = _counting(monkeypatch)

    async def run() -> None:
        async with _started(cap33, "3.3") as (app, pilot, frame):
            first = [_cells(frame, y) for y in range(frame.layout_.rows)]
            app.select_event(29)
            await _until(pilot, lambda: app.picture is not None and app.event_id == 29
                         and not frame.loading, "event 29's picture")
            assert (app.picture.rgb == target_after(replay(cap33, until=29)).rgb).all()
            assert "replayed in" in app.status_text
            app.select_event(39)                              # shown again from the cache
            assert calls == [39, 29]                          # no third replay
            assert app.replayed is False and "picture kept (no replay)" in app.status_text
            await pilot.pause()
            assert [_cells(frame, y) for y in range(frame.layout_.rows)] == first

    asyncio.run(run())


async def _mesh_view(app, pilot) -> tuple[MeshScreen, DataTable]:
    """``m`` on the selected draw: the mesh view once it is shown, and its table."""
    await pilot.press("m")
    await _until(pilot, lambda: isinstance(app.screen, MeshScreen), "the mesh view")
    return app.screen, app.screen.query_one("#mesh", DataTable)


def test_the_mesh_view_of_2_6_lists_its_vertices_and_enter_traces_one(cap26):
    mesh = mesh_table(cap26, 23)

    async def run() -> None:
        async with _started(cap26, "2.6") as (app, pilot, frame):
            ms, table = await _mesh_view(app, pilot)
            names, rows = stage_rows(mesh.vs)
            assert table.row_count == 3 and [str(c.label) for c in table.columns.values()] == names
            for r in range(3):
                cells = [str(c) for c in table.get_row_at(r)]
                assert cells == rows[r]
                assert cells[names.index("clip")] == fmt(mesh.vs.clip[r])
                assert cells[names.index("screen")] == fmt(mesh.vs.screen[r])
            assert fmt(mesh.vs.screen[1]) == "(48, 24, 0, 1)"           # the triangle's apex
            await pilot.press("g")                                    # no GS in 2.6
            assert "no geometry shader" in app.screen.message
            await pilot.press("down", "enter")
            await _until(pilot, lambda: isinstance(app.screen, TraceScreen), "the vertex trace")
            ts = app.screen
            assert ts.title_text.startswith("vertex 1 instance 0  event 23")
            tr = ts.trace
            for k, v in tr.outputs.items():                           # bit for bit the mesh's row
                want = mesh.vs.columns[f"out.{k}"][1]
                assert np.array_equal(np.asarray(v)[0], want), k
            assert any(s.writes for s in tr.steps)
            await pilot.press("colon", *"1+1", "enter")                # watches work the same
            var = ts.query_one("#vars")
            assert any(str(var.get_row_at(i)[0]) == "watch: 1+1" for i in range(var.row_count))
            await pilot.press("escape")
            assert isinstance(app.screen, MeshScreen) and "traced in" in app.screen.message

    asyncio.run(run())


def test_2_7s_gs_rows_open_a_primitive_trace_with_its_appends():
    cap = _load_capture("2.7", "64x48")
    mesh = mesh_table(cap, 25)

    async def run() -> None:
        async with _started(cap, "2.7") as (app, pilot, frame):
            assert app.event_id == 25
            ms, table = await _mesh_view(app, pilot)
            await pilot.press("g")
            assert ms.stage == "gs" and table.row_count == mesh.gs.rows == 18
            names = [str(c.label) for c in table.columns.values()]
            row = 7                                                   # a vertex of primitive 1
            assert str(table.get_row_at(row)[names.index("primitive")]) == str(mesh.gs.columns["primitive"][row])
            table.move_cursor(row=row)
            await pilot.press("enter")
            await _until(pilot, lambda: isinstance(app.screen, TraceScreen), "the primitive trace")
            ts = app.screen
            prim = int(mesh.gs.columns["primitive"][row])
            assert ts.title_text.startswith(f"primitive {prim} instance 0  event 25")
            appends = [s for s in ts.trace.steps if s.kind == "append"]
            assert len(appends) == 6                                  # the thick line's two triangles
            ts.show(appends[0].index)
            vals = ts.query_one("#values")
            assert str(vals.get_row_at(vals.row_count - 1)[0]) == "(append)"
            shown = str(vals.get_row_at(vals.row_count - 1)[2])      # the emitted vertex
            assert f"position: {fmt(appends[0].value['m_position'][0])}" in shown
            var = ts.query_one("#vars")
            cells = {str(var.get_row_at(i)[0]): str(var.get_row_at(i)[1]) for i in range(var.row_count)}
            assert cells["ThickLineStream"] == "(StreamCollector)"       # the stream, not a Python repr
            # the vertices it emitted are the mesh's GS rows of this primitive, in order
            rows = np.flatnonzero(mesh.gs.columns["primitive"] == prim)
            assert np.array_equal(np.asarray(ts.trace.outputs["position"]), mesh.gs.columns["out.SV_POSITION"][rows])

    asyncio.run(run())


def test_the_mesh_of_an_event_that_is_no_draw_is_refused_in_words(cap26):
    async def run() -> None:
        async with _started(cap26, "2.6") as (app, pilot, frame):
            app.select_event(0)
            await _until(pilot, lambda: app.event_id == 0 and not frame.loading, "event 0")
            await pilot.press("m")
            assert "not a draw: select a Draw* event for its mesh" in app.status_text
            assert not isinstance(app.screen, MeshScreen)

    asyncio.run(run())


def test_the_mesh_view_of_3_3s_sphere_pages_its_4800_vertices(cap33):
    from tui.mesh_view import PAGE

    mesh = mesh_table(cap33, 39)

    async def run() -> None:
        async with _started(cap33, "3.3") as (app, pilot, frame):
            ms, table = await _mesh_view(app, pilot)
            assert mesh.vs.rows == 4800 and table.row_count == PAGE
            await pilot.press("right_square_bracket")
            assert ms.start == PAGE and table.row_count == PAGE
            names, rows = stage_rows(mesh.vs)
            assert [str(c) for c in table.get_row_at(0)] == rows[PAGE]
            await pilot.press("enter")                               # row 500 of the table
            await _until(pilot, lambda: isinstance(app.screen, TraceScreen), "the vertex trace")
            vert = int(mesh.vs.columns["vertex"][PAGE])
            assert app.screen.title_text.startswith(f"vertex {vert} instance 0  event 39")
            for k, v in app.screen.trace.outputs.items():
                assert np.array_equal(np.asarray(v)[0], mesh.vs.columns[f"out.{k}"][PAGE]), k

    asyncio.run(run())
