"""The frame panel: a render target drawn with half blocks, a pixel cursor, clicks pick pixels."""

from __future__ import annotations

from rich.segment import Segment
from rich.style import Style
from textual import events
from textual.binding import Binding
from textual.message import Message
from textual.reactive import reactive
from textual.strip import Strip
from textual.widget import Widget

from .frame import Layout, Picture

UPPER = "▀"


def _hex(c: object) -> str:
    r, g, b = (int(v) for v in c)  # type: ignore[attr-defined]
    return f"#{r:02x}{g:02x}{b:02x}"


class FrameView(Widget, can_focus=True):
    """Shows a :class:`Picture`; arrows move the cursor by one shown pixel (shift: 8), Enter or a click
    picks the pixel (a click's lower half picks the lower pixel where the terminal reports
    the pointer's position inside the cell)."""

    BINDINGS = [
        Binding("up", "move(0, -1)", "cursor", show=False),
        Binding("down", "move(0, 1)", "cursor", show=False),
        Binding("left", "move(-1, 0)", "cursor", show=False),
        Binding("right", "move(1, 0)", "cursor", show=False),
        Binding("shift+up", "move(0, -8)", "cursor x8", show=False),
        Binding("shift+down", "move(0, 8)", "cursor x8", show=False),
        Binding("shift+left", "move(-8, 0)", "cursor x8", show=False),
        Binding("shift+right", "move(8, 0)", "cursor x8", show=False),
        Binding("enter", "pick", "trace pixel"),
        Binding("z", "zoom", "zoom 1:1"),
    ]

    cursor: reactive[tuple[int, int]] = reactive((0, 0))

    class Moved(Message):
        """The cursor is on pixel (x, y)."""

        def __init__(self, x: int, y: int) -> None:
            super().__init__()
            self.x, self.y = x, y

    class Picked(Message):
        """Pixel (x, y) was picked (Enter or a click)."""

        def __init__(self, x: int, y: int) -> None:
            super().__init__()
            self.x, self.y = x, y

    def __init__(self, **kwargs: object) -> None:
        super().__init__(**kwargs)  # type: ignore[arg-type]
        self.picture: Picture | None = None
        self.message_text = "no picture yet"
        self.zoomed = False

    # -- data
    def show_picture(self, picture: Picture | None, message: str = "") -> None:
        self.picture = picture
        self.message_text = message
        if picture is not None:
            x, y = self.cursor
            self.cursor = (min(x, picture.width - 1), min(y, picture.height - 1))
        self.refresh()

    @property
    def layout_(self) -> Layout | None:
        if self.picture is None:
            return None
        w, h, cols, rows = self.picture.width, self.picture.height, self.size.width, self.size.height
        if self.zoomed:
            return Layout.zoom(w, h, cols, rows, *self.cursor)
        return Layout.fit(w, h, cols, rows)

    # -- keys and mouse
    def action_move(self, dx: int, dy: int) -> None:
        lay = self.layout_
        if lay is None:
            return
        x, y = self.cursor
        x = min(max(x - x % lay.k + dx * lay.k, 0), lay.width - 1)
        y = min(max(y - y % lay.k + dy * lay.k, 0), lay.height - 1)
        self.cursor = (x - x % lay.k, y - y % lay.k)

    def action_zoom(self) -> None:
        """Toggle a 1:1 window around the cursor (at 1:k only every k-th pixel is reachable)."""
        self.zoomed = not self.zoomed
        self.refresh()
        self.post_message(self.Moved(*self.cursor))

    def action_pick(self) -> None:
        if self.picture is not None:
            self.post_message(self.Picked(*self.cursor))

    def on_click(self, event: events.Click) -> None:
        lay = self.layout_
        if lay is None:
            return
        off = event.get_content_offset(self)
        if off is None:
            return
        half = 1 if event.pointer_y - int(event.pointer_y) >= 0.5 else 0
        p = lay.pixel(off.x, off.y, half)
        if p is None:
            return
        self.cursor = p
        self.post_message(self.Picked(*p))

    def watch_cursor(self, value: tuple[int, int]) -> None:
        self.post_message(self.Moved(*value))
        self.refresh()

    # -- drawing
    def render_line(self, y: int) -> Strip:
        lay = self.layout_
        if lay is None or self.picture is None:
            text = self.message_text if y == 0 else ""
            return Strip([Segment(text)]).extend_cell_length(self.size.width)
        shown = lay.shown(self.picture.rgb)
        if y >= shown.shape[0] // 2:
            return Strip.blank(self.size.width)
        top, bottom = shown[2 * y], shown[2 * y + 1]
        ccx, ccy, chalf = lay.cell(*self.cursor)
        segs = []
        for cx in range(top.shape[0]):           # one segment per cell of a terminal row
            fg, bg = _hex(top[cx]), _hex(bottom[cx])
            if cx == ccx and y == ccy and self.has_focus:
                if chalf == 0:
                    fg = _hex(255 - top[cx])
                else:
                    bg = _hex(255 - bottom[cx])
            segs.append(Segment(UPPER, Style(color=fg, bgcolor=bg)))
        return Strip(segs, len(segs)).extend_cell_length(self.size.width)
