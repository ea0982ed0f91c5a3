"""The debugger engine: frame capture and replay, shader traces, pixel traces and pixel
history, as plain data (see docs/architecture.md, "A question's way")."""

from .history import PixelHistory, pixel_history
from .uav_history import UAVAccess

__all__ = ["PixelHistory", "UAVAccess", "pixel_history"]
