"""Section 2.10: the rotating cube of Example5 with a depth buffer, Figs. 2.19, a and 2.20.

The frame is Example5's (the chapter's ``example5.py``: the book's C++ set-up in the book's
order, the C++ method names in snake_case, ``hlslpy.xmath`` for DirectXMath); this file chooses
the pixel shader.  ``time`` is the moment of the animation
in seconds: the frame counter ``time0`` of Example5 is ``time*60``.

The book prints one face of the cube; the other five follow its pattern, with the author's
colours (``hlslpy.assets.cube``: +z red, -x green, -z yellow, +x magenta, +y blue, -y cyan)
and the printed index order 0, 1, 2, 2, 3, 0 on every face.
"""

from __future__ import annotations

import numpy as np

import hlslpy


def render(lesson, *, width: int = 800, height: int = 600, time: float = 0.0) -> dict[str, np.ndarray]:
    frame = lesson.helper("example5").create(lesson, width, height, time=time)
    # 2.10: the pixel shader without texturing (returns the face colour)
    ps = frame.device.create_pixel_shader(hlslpy.compile(lesson.listing("ch2_10_ps_color"), profile="ps_5_0"))
    return {"cube": frame.draw(ps)}
