"""Section 4.3 with Appendix 6: screen-space ambient occlusion, Fig. 4.11, b.

First the G-buffer pass of lesson 4.1 (the chapter's ``gbuffer.py``) over a corridor with the
chapter-4 objects standing in it; then the SSAO pass (the chapter's ``ssao.py``): a full-window
quad with the corrected Appendix 6 shader (``app6_ps_ssao.fixed.hlsl``) into one more render
target.  Pictures: ``ambient_occlusion`` - Appendix 6 as printed, with its constant parameters
ssao = (0.05, 0.05, 5.0, 1.0): faint, only the creases darken; and
``ambient_occlusion_stronger_0.3_0.05_5_3`` - not the book's values: six times the radius and three
times the intensity, through this lesson's variant that reads the parameters from cbuffer Null
(``variants.json``), so that the occlusion the method finds is easy to see.
"""

from __future__ import annotations

import numpy as np

STRONGER = (0.3, 0.05, 5.0, 3.0)           # radius x6, intensity x3: the lesson's, not the book's


def render(lesson, *, width: int = 800, height: int = 600, time: float = 0.0) -> dict[str, np.ndarray]:
    gbuffer, ssao = lesson.helper("gbuffer"), lesson.helper("ssao")
    gb, _items = gbuffer.render(lesson, width, height, gbuffer.corridor_scene, time=time)
    book, stronger = ssao.draw(lesson, gb, [(ssao.book_shader(lesson), ssao.APPENDIX_6),
                                            (ssao.parameter_shader(), STRONGER)])
    return {"ambient_occlusion": book, "ambient_occlusion_stronger_0.3_0.05_5_3": stronger}
