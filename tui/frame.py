"""The picture the debugger shows: a render target after an event, and how terminal cells map
to its pixels.

A cell shows two pixels with the half block "▀": the foreground colour is the upper pixel,
the background the lower one.  A picture larger than the panel is shown at an integer
downscale ``k`` (every k-th pixel, nearest, no filtering), so every shown colour is a real
pixel and the cell → pixel mapping is exact: cell (cx, cy), half h (0 upper, 1 lower) shows
pixel (ox + cx·k, oy + (2·cy + h)·k).  Zoomed (``Layout.zoom``), k is 1 and the window's
origin (ox, oy) follows the cursor, so every pixel can be reached.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from hlslpy.pipeline.formats import Format, encode, format_info


@dataclass
class Picture:
    """A render target's contents: decoded values (H, W, 4) float32 and the colours shown."""

    values: np.ndarray
    rgb: np.ndarray
    label: str

    @property
    def width(self) -> int:
        return int(self.values.shape[1])

    @property
    def height(self) -> int:
        return int(self.values.shape[0])


def picture_of(view: Any, label: str) -> Picture:
    """The view's first subresource, coloured the way a swap chain would present it (UNORM
    and sRGB codes as stored, float formats clamped to [0, 1], integer formats as 0..255,
    depth as grey)."""
    vals = np.asarray(view.to_numpy(), np.float32)
    if vals.ndim == 2:                                   # depth: grey, alpha 1
        vals = np.stack([vals, vals, vals, np.ones_like(vals)], axis=-1)
    info = format_info(view.format)
    if info.shader_type in ("uint", "int"):
        rgb = np.clip(vals[..., :3], 0, 255).astype(np.uint8)
    else:
        enc = Format.R8G8B8A8_UNORM_SRGB if info.is_srgb else Format.R8G8B8A8_UNORM
        rgb = np.asarray(encode(enc, np.nan_to_num(vals)), np.uint8)[..., :3]
    return Picture(vals, np.ascontiguousarray(rgb), label)


def target_after(rep: Any) -> Picture | None:
    """Render target 0 (or the first bound one) of a replay's output merger, else None."""
    state = rep.context.state
    for slot, rtv in enumerate(state.render_targets):
        if rtv is not None:
            tex = rtv.resource
            return picture_of(rtv, f"RT{slot} {tex.width}x{tex.height} {rtv.format.dxgi_name}")
    return None


@dataclass(frozen=True)
class Layout:
    """An integer downscale ``k`` of a width x height picture into a panel of cols x rows cells,
    from pixel (ox, oy): the whole picture fitted, or a 1:1 window (zoom) around a pixel."""

    width: int
    height: int
    k: int
    ox: int = 0
    oy: int = 0
    panel: tuple[int, int] = (1 << 30, 1 << 30)

    @staticmethod
    def fit(width: int, height: int, cols: int, rows: int) -> Layout:
        cols, rows = max(cols, 1), max(rows, 1)
        k = max(1, -(-width // cols), -(-height // (2 * rows)))
        return Layout(width, height, k, panel=(cols, rows))

    @staticmethod
    def zoom(width: int, height: int, cols: int, rows: int, x: int, y: int) -> Layout:
        """1:1 around pixel (x, y): the window keeps it near the middle, inside the picture."""
        cols, rows = max(cols, 1), max(rows, 1)
        ox = min(max(x - cols // 2, 0), max(width - cols, 0))
        oy = min(max(y - rows, 0), max(height - 2 * rows, 0))
        return Layout(width, height, 1, ox, oy, (cols, rows))

    @property
    def cols(self) -> int:
        """Cells across (the last may show the picture's last column)."""
        return min(-(-(self.width - self.ox) // self.k), self.panel[0])

    @property
    def rows(self) -> int:
        return min(-(-(self.height - self.oy) // (2 * self.k)), self.panel[1])

    def pixel(self, cx: int, cy: int, half: int = 0) -> tuple[int, int] | None:
        """The pixel cell (cx, cy)'s upper (half 0) or lower (1) half shows, None off the picture."""
        if not (0 <= cx < self.cols and 0 <= cy < self.rows):
            return None
        x, y = self.ox + cx * self.k, self.oy + (2 * cy + half) * self.k
        return (x, y) if x < self.width and y < self.height else None

    def cell(self, x: int, y: int) -> tuple[int, int, int]:
        """(cx, cy, half) of the cell that shows the block containing pixel (x, y)."""
        sy = (y - self.oy) // self.k
        return (x - self.ox) // self.k, sy // 2, sy % 2

    def shown(self, rgb: np.ndarray) -> np.ndarray:
        """The shown pixels (rows x cols cells, two pixel rows a cell; a missing lower half of
        the last row is black)."""
        sub = rgb[self.oy:: self.k, self.ox:: self.k][: 2 * self.rows, : self.cols]
        if sub.shape[0] % 2:
            sub = np.concatenate([sub, np.zeros((1,) + sub.shape[1:], sub.dtype)], axis=0)
        return sub
