"""Section 2.9, end: the ellipse of Example4 showing the texture multiplied by the vertex
colours, Fig. 2.17.

The frame is Example4's rectangle (the chapter's ``example4.py``: the book's C++ set-up in the
book's order, the C++ method names in snake_case); this file chooses the pixel shader.  The
author's Example4 loads a brick wall from ``Brick_D.dds``; this lesson generates a stone wall
of the same kind (``hlslpy.assets.stone``) instead of reading a file.  The vertex colours are
the time-dependent ones of Sect. 2.8: ``time`` is the moment of the animation in seconds
(frame ``time*60`` of a 60-frames-per-second run).
"""

from __future__ import annotations

import numpy as np

import hlslpy


def render(lesson, *, width: int = 800, height: int = 600, time: float = 0.0) -> dict[str, np.ndarray]:
    frame = lesson.helper("example4").create(lesson, width, height)
    # 2.9: the ellipse shader with its last line changed to colour x texture (t0, s0), the sampler
    # and the texture
    ps = frame.device.create_pixel_shader(hlslpy.compile(lesson.listing("ch2_09_ps_texture_color_full"),
                                                         profile="ps_5_0"))
    frame.stone_texture()
    return {"ellipse": frame.draw(ps, time)}
