"""The debugger engine: frame capture and replay, shader traces, pixel traces and pixel
history, as plain data (see docs/architecture.md, "A question's way")."""

from .history import PixelHistory, pixel_history

__all__ = ["PixelHistory", "pixel_history"]
