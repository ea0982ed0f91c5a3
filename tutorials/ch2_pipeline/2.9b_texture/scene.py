"""Section 2.9, second part: the rectangle of Example4 covered by a texture, Fig. 2.16.

The frame is Example4's rectangle (the chapter's ``example4.py``: the book's C++ set-up in the
book's order, the C++ method names in snake_case); this file chooses the pixel shader.  The
author's Example4 loads a brick wall from ``Brick_D.dds``; this lesson generates a stone wall
of the same kind (``hlslpy.assets.stone``) instead of reading a file.
"""

from __future__ import annotations

import numpy as np

import hlslpy


def render(lesson, *, width: int = 800, height: int = 600, time: float = 0.0) -> dict[str, np.ndarray]:
    frame = lesson.helper("example4").create(lesson, width, height)
    # 2.9: the texture-sampling pixel shader (Texture2D at t0, SamplerState at s0), the sampler
    # and the texture (the vertex colours the time animates are not used by this pixel shader)
    ps = frame.device.create_pixel_shader(hlslpy.compile(lesson.listing("ch2_09_ps_texture"), profile="ps_5_0"))
    frame.stone_texture()
    return {"texture": frame.draw(ps, time)}
