"""The mesh view: every vertex of one draw (hlslpy.debug.vertex.mesh_table) in a table.

Rows are the VS's vertices (inputs, outputs, clip and screen positions) or, after ``g`` on a
draw with a geometry shader, the GS's emitted vertices with their source primitive.  Enter
posts :class:`MeshScreen.Open` for the row; the app traces that vertex or primitive.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from textual.app import ComposeResult
from textual.binding import Binding
from textual.message import Message
from textual.screen import Screen
from textual.widgets import DataTable, Footer, Static

from hlslpy.debug.vertex import MeshTable, StageTable

from .trace_view import fmt

#: rows in the table at a time: Textual's DataTable takes seconds for thousands of rows, and a
#: sphere's draw has 4800 vertices; [ and ] show the previous / next page
PAGE = 500


def stage_rows(t: StageTable) -> tuple[list[str], list[list[str]]]:
    """Column names and cell texts of one stage: its columns, then clip and screen positions."""
    cols: dict[str, Any] = dict(t.columns)
    if t.clip is not None:
        cols["clip"] = t.clip
    if t.screen is not None:
        cols["screen"] = t.screen
    rows = [[fmt(np.asarray(v)[r]) for v in cols.values()] for r in range(t.rows)]
    return list(cols), rows


def mesh_cells(mesh: MeshTable) -> dict[str, tuple[list[str], list[list[str]]]]:
    """:func:`stage_rows` of the VS and (if any) the GS table."""
    return {t.stage: stage_rows(t) for t in (mesh.vs, mesh.gs) if t is not None}


class MeshScreen(Screen):
    """One draw's mesh table; Enter traces the row's vertex (GS rows: its primitive), g toggles
    VS/GS rows, Esc goes back."""

    BINDINGS = [
        Binding("g", "toggle_stage", "VS/GS rows"),
        Binding("left_square_bracket", "page(-1)", "prev rows"),
        Binding("right_square_bracket", "page(1)", "next rows"),
        Binding("escape,m", "app.pop_screen", "back"),
    ]

    class Open(Message):
        """Enter on a row: trace ``stage`` ("vs" or "gs") row ``row`` of the mesh table."""

        def __init__(self, mesh: MeshTable, stage: str, row: int):
            super().__init__()
            self.mesh, self.stage, self.row = mesh, stage, row

    def __init__(self, mesh: MeshTable, title: str = "",
                 cells: dict[str, tuple[list[str], list[list[str]]]] | None = None):
        """``cells``: :func:`mesh_cells` of ``mesh`` when already made (in a worker: thousands
        of vertices take a while to format)."""
        super().__init__()
        self.mesh = mesh
        self.cells = cells if cells is not None else mesh_cells(mesh)
        self.title_text = title
        self.stage = "vs"
        self.start = 0                    # the first row shown (a multiple of PAGE)
        self.message = ""

    @property
    def table(self) -> StageTable:
        return self.mesh.gs if self.stage == "gs" and self.mesh.gs is not None else self.mesh.vs

    def compose(self) -> ComposeResult:
        yield Static(id="mesh-info")
        yield DataTable(id="mesh", cursor_type="row", zebra_stripes=True)
        yield Footer()

    def on_mount(self) -> None:
        self.fill()
        self.query_one("#mesh", DataTable).focus()

    def fill(self) -> None:
        t = self.table
        names, rows = self.cells[t.stage]
        table = self.query_one("#mesh", DataTable)
        table.clear(columns=True)
        table.add_columns(*names)
        self.start = min(self.start, max(0, (len(rows) - 1) // PAGE * PAGE))
        for r in range(self.start, min(len(rows), self.start + PAGE)):
            table.add_row(*rows[r], key=str(r))
        self.fill_info()

    def note(self, text: str) -> None:
        """Show ``text`` (a trace's progress, timing or error) under the title."""
        self.message = text
        if self.is_mounted:
            self.fill_info()

    def fill_info(self) -> None:
        t = self.table
        what = "GS output vertices (Enter: trace the source primitive)" if t.stage == "gs" \
            else "VS vertices (Enter: trace the vertex)"
        gs = "  g: GS rows" if self.mesh.gs is not None and t.stage == "vs" else \
            "  g: VS rows" if t.stage == "gs" else "  (no geometry shader)"
        note = f"\n{self.message}" if self.message else ""
        page = (f"  rows {self.start}..{min(t.rows, self.start + PAGE) - 1} ([ ]: other rows)"
                if t.rows > PAGE else "")
        self.query_one("#mesh-info", Static).update(
            f"{self.title_text}  {self.mesh.topology}  {t.rows} {what}{gs}{page}{note}")

    def action_toggle_stage(self) -> None:
        if self.mesh.gs is None:
            self.note("this draw has no geometry shader: there are no GS rows")
            return
        self.stage = "vs" if self.stage == "gs" else "gs"
        self.start = 0
        self.fill()

    def action_page(self, delta: int) -> None:
        start = self.start + delta * PAGE
        if 0 <= start < self.table.rows:
            self.start = start
            self.fill()

    def on_data_table_row_selected(self, event: DataTable.RowSelected) -> None:
        event.stop()
        self.post_message(self.Open(self.mesh, self.table.stage, int(event.row_key.value)))
