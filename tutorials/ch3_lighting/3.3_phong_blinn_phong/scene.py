"""Section 3.3 with Appendix 2: Phong and Blinn-Phong shading of the sphere, Example8, Fig. 3.5.

The frame is Example8's, the same as Example9's (the chapter's ``example9.py``: the book's C++
set-up in the book's order, the C++ method names in snake_case), in the window's centred square
viewport.  Three
pictures with the vertex shader of Appendix 2: ``blinn_phong`` with its pixel shader as printed
(Fig. 3.5, b), ``phong`` with the commented-out Phong lines enabled and L negated for Appendix
2's direction of L (Fig. 3.5, a), and ``phong_as_printed`` with the Phong lines enabled exactly
as printed (the edits are in ``variants.json`` next to this file).  Blinn-Phong is drawn last,
so a trace of the last draw shows the book's shader as printed.
"""

from __future__ import annotations

import numpy as np

import hlslpy


def render(lesson, *, width: int = 800, height: int = 600, time: float = 0.0) -> dict[str, np.ndarray]:
    # App. 2's vertex shader (N, V and L = normalize(l_pos - vpos) per vertex), CBUFFER0 with the
    # camera at (0, 0, 3), FovLH(XM_PIDIV4, 1.0f, 0.1f, 100.0f), and the point light at (1.8, 1.8, 3.0)
    example9 = lesson.helper("example9")
    frame = example9.create(lesson, width, height, time=time)
    device, context = frame.device, frame.context
    # the viewport: the window's centred square, because the projection's AspectRatio is 1.0f
    # as the book prints it (a 4:3 viewport would stretch the sphere by 4/3 horizontally)
    ((square,),) = example9.panel_grid(width, height, 1)

    # App. 2: the pixel shader as printed (Blinn-Phong) and with the Phong lines enabled
    ps_blinn_phong = device.create_pixel_shader(hlslpy.compile(lesson.listing("app2_ps_phong"), profile="ps_5_0"))
    ps_phong = device.create_pixel_shader(lesson.compile_variant("app2_ps_phong.lesson.hlsl", profile="ps_5_0"))
    ps_phong_as_printed = device.create_pixel_shader(
        lesson.compile_variant("app2_ps_phong_as_printed.lesson.hlsl", profile="ps_5_0"))

    # the frame, once per pixel shader: clear, bind, DrawIndexed(4800, 0, 0)
    pictures = {"blinn_phong": None, "phong": None, "phong_as_printed": None}     # in the book's order
    for name, ps in (("phong_as_printed", ps_phong_as_printed), ("phong", ps_phong), ("blinn_phong", ps_blinn_phong)):
        frame.clear()
        context.ps_set_shader(ps)
        pictures[name] = frame.draw_panels(None, [(square, None)])
    return pictures
