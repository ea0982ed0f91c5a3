"""Section 4.2: a spot light in deferred lighting (the cone of Sect. 3.1, Fig. 3.1).

The passes are those of lesson 4.2 (the chapter's ``gbuffer.py`` and ``light_volumes.py``: the
G-buffer pass of lesson 4.1, then the light volume's three stencil passes, ONE + ONE blending), for one spot light
pointing straight down at an open part of the floor - outer angle 30 degrees, inner 20, falloff
1 - with the lighting shader ``ch4_02_ps_spot_cone.lesson.hlsl`` (lesson 4.2's point light times
the cone factor Sp).  The spot's volume is the point light's sphere of its range (the book's
volume for every light), set up in the LIGHT struct of Sect. 3.1: colour, position, direction
(normalised) and parametrs = (type, cos(phi), cos(theta), falloff).

Pictures: ``spot`` with the corrected copy ``ch4_02_ps_spot_cone.fixed.hlsl`` - a round pool,
full inside the inner cone, a soft ring out to the outer cone, dark outside; ``as_printed`` with
the book's listing (AS_PRINTED) - the inverted spot: dark inside the cone, lit around it up to
the sphere.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

import hlslpy
from hlslpy import xmath as xm

HERE = Path(__file__).resolve().parent
# 3.1: struct LIGHT {color, position, direction, parametrs} and the volume's range (l_min, l_max)
LIGHT = np.dtype([("l_color", "<f4", 4), ("l_pos", "<f4", 4), ("direction", "<f4", 4),
                  ("parametrs", "<f4", 4), ("l_range", "<f4", 4)])
SPOT_POS = (-1.7, 1.8, -1.5)             # above the open floor between the big and the low cube
OUTER, INNER, FALLOFF = 30.0, 20.0, 1.0  # degrees, degrees, the shaping exponent
RANGE = 2.5                              # 1.8 / cos(30) = 2.08 reaches the pool's edge; the camera stays outside


def render(lesson, *, width: int = 800, height: int = 600, time: float = 0.0) -> dict[str, np.ndarray]:
    light = np.zeros((), LIGHT)
    light["l_color"] = (0.6, 0.57, 0.5, 1.0)
    light["l_pos"] = (*SPOT_POS, 1.0)
    light["direction"] = xm.XMVector3Normalize(xm.XMVectorSet(0.0, -1.0, 0.0, 0.0))
    light["parametrs"] = (2.0, math.cos(math.radians(OUTER)), math.cos(math.radians(INNER)), FALLOFF)
    light["l_range"] = (0.1, RANGE, 0.0, 0.0)
    lights = [(SPOT_POS, RANGE, light)]
    ps = HERE / "ch4_02_ps_spot_cone.lesson.hlsl"
    gbuffer, volumes = lesson.helper("gbuffer"), lesson.helper("light_volumes")
    gb, _items = gbuffer.render(lesson, width, height, gbuffer.chapter_scene, time=time)
    return volumes.draw(lesson, gb, {
        "spot": (hlslpy.compile(ps, profile="ps_5_0"), lights),
        "as_printed": (hlslpy.compile(ps, profile="ps_5_0", defines={"AS_PRINTED": "1"}), lights),
    }, back_buffer_format="DXGI_FORMAT_R8G8B8A8_UNORM")
