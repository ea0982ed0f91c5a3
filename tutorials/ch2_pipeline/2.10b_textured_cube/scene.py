"""Section 2.10, end: the rotating cube of Example5 textured (Fig. 2.19, b) and with texture and
face colour mixed (Fig. 2.19, c).

The frame is Example5's (the chapter's ``example5.py``: the book's C++ set-up in the book's
order, the C++ method names in snake_case, ``hlslpy.xmath`` for DirectXMath); this file chooses
the pixel shader.  ``time`` is the moment of the animation
in seconds: the frame counter ``time0`` of Example5 is ``time*60``.

The book prints one face of the cube; the other five follow its pattern, with the author's
colours (``hlslpy.assets.cube``: +z red, -x green, -z yellow, +x magenta, +y blue, -y cyan)
and the printed index order 0, 1, 2, 2, 3, 0 on every face.  The texture: the author loads a
DDS file; this lesson generates a stone wall (``hlslpy.assets.stone``) instead, as in 2.9b.
"""

from __future__ import annotations

import numpy as np

import hlslpy


def render(lesson, *, width: int = 800, height: int = 600, time: float = 0.0) -> dict[str, np.ndarray]:
    frame = lesson.helper("example5").create(lesson, width, height, time=time)
    device = frame.device
    # the pixel shaders: the texture shader of Sect. 2.9 (Fig. 2.19, b) and the 3D pixel shader
    # with main changed to face colour x texture (Fig. 2.19, c)
    ps_texture = device.create_pixel_shader(hlslpy.compile(lesson.listing("ch2_09_ps_texture"), profile="ps_5_0"))
    ps_texture_color = device.create_pixel_shader(hlslpy.compile(lesson.listing("ch2_10_ps_texture_color_full"),
                                                                 profile="ps_5_0"))
    # 2.9: the sampler (trilinear, WRAP) in s0 and the texture in t0, as in lesson 2.9b
    lesson.helper("example4").bind_stone_texture(device, frame.context)
    return {"textured": frame.draw(ps_texture), "textured_coloured": frame.draw(ps_texture_color)}
