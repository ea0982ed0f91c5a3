"""Section 2.9, first part: the rectangle of Example4 with texture coordinates (Fig. 2.14) and
the same rectangle cut to an ellipse by ``discard`` (Fig. 2.15).

The frame is Example4's rectangle (the chapter's ``example4.py``: the book's C++ set-up in the
book's order, the C++ method names in snake_case); this file chooses the pixel shader.  The
colours are the time-dependent ones of Sect. 2.8: ``time`` is the moment of the animation in
seconds (frame ``time*60`` of a 60-frames-per-second run).
"""

from __future__ import annotations

import numpy as np

import hlslpy


def render(lesson, *, width: int = 800, height: int = 600, time: float = 0.0) -> dict[str, np.ndarray]:
    frame = lesson.helper("example4").create(lesson, width, height)
    # the pixel shaders: the one of Sect. 2.6 (Fig. 2.14) and the ellipse cut with discard (Fig. 2.15)
    ps_color = frame.device.create_pixel_shader(hlslpy.compile(lesson.listing("ch2_06_ps_color"), profile="ps_5_0"))
    ps_ellipse = frame.device.create_pixel_shader(hlslpy.compile(lesson.listing("ch2_09_ps_ellipse_discard"),
                                                                 profile="ps_5_0"))
    return {"rectangle": frame.draw(ps_color, time), "ellipse": frame.draw(ps_ellipse, time)}
