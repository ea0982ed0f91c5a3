"""The history panel: every event that touched the picked pixel, with before → after swatches
and the fragments' depth/stencil/blend outcome (hlslpy.debug.history_view's table)."""

from __future__ import annotations

from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import VerticalScroll
from textual.screen import Screen
from textual.widgets import Footer, Static

from hlslpy.debug.history import PixelHistory
from hlslpy.debug.history_view import history_table


class HistoryScreen(Screen):
    """The pixel history of one pixel; Esc goes back."""

    BINDINGS = [Binding("escape,h", "app.pop_screen", "back")]

    def __init__(self, history: PixelHistory):
        super().__init__()
        self.history = history

    def compose(self) -> ComposeResult:
        ph = self.history
        with VerticalScroll():
            if ph.events:
                yield Static(history_table(ph), id="history")
            else:
                yield Static(f"no event touched pixel ({ph.x}, {ph.y})", id="history")
        yield Footer()
