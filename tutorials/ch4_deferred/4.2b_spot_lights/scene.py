"""Section 4.2: a spot light in deferred lighting (the cone of Sect. 3.1, Fig. 3.1).

The passes are those of lesson 4.2 (the chapter's ``gbuffer.py`` and ``light_volumes.py``: the
G-buffer pass of lesson 4.1, then the light volume's three stencil passes, ONE + ONE blending), for one spot light
pointing straight down at an open part of the floor - outer angle 30 degrees, inner 20, falloff
1 - with the lighting shader ``ch4_02_ps_spot_cone.lesson.hlsl`` (``variants.json``: lesson 4.2's
Cook-Torrance point light times the cone factor Sp, summed into the sRGB back buffer).  The spot's volume is the point light's sphere of its range (the book's
volume for every light), set up in the LIGHT struct of Sect. 3.1: colour, position, direction
(normalised) and parametrs = (type, cos(phi), cos(theta), falloff).

Pictures: ``spot`` with the corrected copy ``ch4_02_ps_spot_cone.fixed.hlsl`` - a round pool,
full inside the inner cone, a soft ring out to the outer cone, dark outside; ``as_printed`` with
the book's listing (AS_PRINTED) - the inverted spot: dark inside the cone, lit around it up to
the sphere.
"""

from __future__ import annotations

import math

import numpy as np

from hlslpy import xmath as xm

# lesson 4.2's POINT_LIGHT (b1) with Sect. 3.1's direction and parametrs of the spot
LIGHT = np.dtype([("light_pos", "<f4", 4), ("light_color", "<f4", 4), ("l_param", "<f4", 4), ("view_pos", "<f4", 4),
                  ("direction", "<f4", 4), ("parametrs", "<f4", 4)])
SPOT_POS = (-1.7, 1.8, -1.5)             # above the open floor between the big and the low cube
OUTER, INNER, FALLOFF = 30.0, 20.0, 1.0  # degrees, degrees, the shaping exponent
RANGE = 2.5                              # 1.8 / cos(30) = 2.08 reaches the pool's edge; the camera stays outside
SPOT_COLOR = (4.0, 3.8, 3.3)             # warm white; the cone's focusing gain (pi / (phi + theta))^2 adds ~3.6x


def render(lesson, *, width: int = 800, height: int = 600, time: float = 0.0) -> dict[str, np.ndarray]:
    gbuffer, volumes = lesson.helper("gbuffer"), lesson.helper("light_volumes")
    gb, _items = gbuffer.render(lesson, width, height, gbuffer.chapter_scene, time=time)
    light = np.zeros((), LIGHT)
    light["light_pos"] = (*SPOT_POS, 1.0)
    light["light_color"] = (*SPOT_COLOR, 1.0)
    light["l_param"] = (0.1, RANGE, 0.0, 0.0)                    # l_min, l_max = the volume's radius
    light["view_pos"] = (*gb.camera.eye, 1.0)
    light["direction"] = xm.XMVector3Normalize(xm.XMVectorSet(0.0, -1.0, 0.0, 0.0))
    light["parametrs"] = (2.0, math.cos(math.radians(OUTER)), math.cos(math.radians(INNER)), FALLOFF)
    lights = [(SPOT_POS, RANGE, light)]
    ps = "ch4_02_ps_spot_cone.lesson.hlsl"
    return volumes.draw(lesson, gb, {
        "spot": (lesson.compile_variant(ps, profile="ps_5_0"), lights),
        "as_printed": (lesson.compile_variant(ps, profile="ps_5_0", defines={"AS_PRINTED": "1"}), lights),
    })
