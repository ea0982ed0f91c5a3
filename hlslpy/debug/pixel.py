"""Pixel traces of captured frames: the pixel-shader invocations of one draw at one pixel.

``trace_pixel(capture, event_id, x, y)`` replays the capture up to the draw, runs the draw
again with a probe that records, for every quad covering (x, y), the interpolated inputs the
rasterizer produced for its 4 lanes (in rasterization order: primitive order), and runs those
quads with the traced shader variant; their outputs go on through the draw's output merger, so
the shader runs once per question (``PixelProbe.shade``; a shader with UAVs runs in the draw
and its quads are traced afterwards).  Each result is a ShaderTrace of the quad,
with ``lane`` the pixel's lane, so the debugger shows the pixel and its helper lanes; quads
where the pixel itself is a helper lane (its primitive covers another pixel of the 2x2 quad)
are traced too (``Fragment.covered`` False).  The same
draw runs with the pixel history's recorder (hlslpy.debug.history), so every fragment also
says what the output merger did with it (``outcome``: depth/stencil tests, blend, written).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .capture import Capture, probe_draw
from .history import FragmentOutcome, _DrawRecorder
from .trace import ShaderTrace, trace_run


@dataclass
class Fragment:
    """One pixel-shader invocation at the traced pixel (a quad and the pixel's lane in it).

    ``covered`` False: the primitive covers other pixels of the quad only, and the pixel's lane
    is a helper, run for the quad's derivatives; its outputs are discarded (D3D11.3 16.13), so
    ``outcome`` is None, but its trace shows what it computed."""

    primitive: int
    lane: int
    covered: bool
    inputs: dict[str, np.ndarray]
    trace: ShaderTrace | None = None
    #: what the output merger did with it (None for a helper lane)
    outcome: FragmentOutcome | None = None

    @property
    def survived(self) -> bool | None:
        """Passed the depth and stencil tests and was not discarded (None: a helper lane)."""
        return None if self.outcome is None else self.outcome.survived


@dataclass
class PixelProbe:
    """Installed as ``PipelineState.probe`` during one draw."""

    x: int
    y: int
    fragments: list[Fragment] = field(default_factory=list)
    shader: Any = None
    cbuffer_data: Any = None
    resources: Any = None

    #: (quad index in the chunk, fragment) of the last chunk record() saw
    _chunk: list[tuple[int, Fragment]] = field(default_factory=list)

    def record(self, stage: Any, fr: Any, inputs: dict[str, Any], covered: np.ndarray) -> None:
        xs = np.asarray(fr.x)
        ys = np.asarray(fr.y)
        hit = np.argwhere((xs == self.x) & (ys == self.y))
        cov = np.asarray(covered).reshape(-1, 4)
        prims = np.asarray(fr.prim)
        self._chunk = []
        for q, lane in hit:
            sl = slice(4 * int(q), 4 * int(q) + 4)
            quad = {k: np.array(np.asarray(v)[sl]) for k, v in inputs.items()}
            f = Fragment(int(prims[q]), int(lane), bool(cov[q, lane]), quad)
            self.fragments.append(f)
            self._chunk.append((int(q), f))
        self.shader = stage.shader
        self.cbuffer_data = stage.bindings.cbuffer_data
        self.resources = stage.bindings.resources

    def shade(self, stage: Any, inputs: dict[str, Any], n: int) -> dict[str, Any]:
        """The pixel shader's outputs for the chunk record() just saw, for the draw to merge:
        the quads at the pixel (covered there or with the pixel a helper lane) run traced (their
        traces are the fragments'), the others untraced together.  A quad's results depend on its own 4 lanes only (derivatives are
        within the quad, 16.8), so these are the bits a whole-chunk run gives."""
        from ..shader import _concat

        parts, order = [], []
        for q, f in self._chunk:
            f.trace = trace_run(self.shader, f.inputs, quads=True, lane=f.lane, constants=None,
                                resources=self.resources, cbuffer_data=self.cbuffer_data)
            parts.append(f.trace.outputs)
            order.append(np.arange(4 * q, 4 * q + 4))
        rest = np.setdiff1d(np.arange(n), np.concatenate(order)) if order else np.arange(n)
        if len(rest):
            sub = {k: (np.asarray(v)[rest] if np.ndim(v) and np.shape(v)[0] == n else v) for k, v in inputs.items()}
            parts.append(stage.shader.run(sub, cbuffer_data=self.cbuffer_data, resources=self.resources,
                                          lanes=len(rest), quads=True))
            order.append(rest)
        outs = _concat(parts)
        back = np.empty(n, np.int64)
        back[np.concatenate(order)] = np.arange(n)
        return {k: np.asarray(v)[back] for k, v in outs.items()}


@dataclass
class PixelTrace:
    """Every pixel-shader invocation of the draw at (x, y), in rasterization order."""

    event: int
    x: int
    y: int
    fragments: list[Fragment]

    @property
    def traces(self) -> list[ShaderTrace]:
        return [f.trace for f in self.fragments if f.trace is not None]


def trace_pixel(capture: Capture, event_id: int, x: int, y: int) -> PixelTrace:
    """Trace the pixel shader of draw ``event_id`` at pixel (x, y) (see the module docstring)."""
    probe = PixelProbe(int(x), int(y))
    recorder = _DrawRecorder(int(x), int(y), capture.events[event_id] if 0 <= event_id < len(capture.events) else None)
    qx, qy = int(x) & ~1, int(y) & ~1                 # the 2x2 quad of the pixel (16.2)
    probe_draw(capture, event_id, probe, "pixel traces", scissor=(qx, qy, qx + 2, qy + 2), history=recorder)
    # both saw the quads at the pixel in rasterization order; the recorder also without a PS
    if probe.fragments:
        for f, ln in zip(probe.fragments, recorder.lanes, strict=True):
            f.outcome = ln.outcome
    for f in probe.fragments:
        if f.trace is None:                         # a PS with UAVs: the draw ran it untraced
            f.trace = trace_run(probe.shader, f.inputs, quads=True, lane=f.lane,
                                constants=None, resources=probe.resources, cbuffer_data=probe.cbuffer_data)
    return PixelTrace(event_id, int(x), int(y), probe.fragments)
