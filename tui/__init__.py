"""The terminal debugger (Textual).  It only renders hlslpy.debug objects; it computes nothing.

``tui.DebuggerApp(load, name)`` is ``hlslpy debug``: a captured frame's events, the picture
after the selected event, a picked pixel's shader trace and pixel history.

``tui.TraceApp(trace)`` steps through a :class:`hlslpy.debug.trace.ShaderTrace`: the HLSL
source with the current statement highlighted, the values every step wrote (before and after),
all variables at the current step, and watch expressions evaluated in its scope.
"""

from .app import DebuggerApp
from .trace_view import TraceApp, TraceScreen

__all__ = ["DebuggerApp", "TraceApp", "TraceScreen"]
