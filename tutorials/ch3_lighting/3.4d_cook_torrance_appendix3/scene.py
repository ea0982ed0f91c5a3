"""Section 3.4 and Appendix 3: the complete Cook-Torrance pixel shader on the sphere of
Example9, Fig. 3.11.

The frame is Example9's (the chapter's ``example9.py``: the book's C++ set-up in the book's
order, the C++ method names in snake_case) in the window's centred square viewport.  Both
shaders are the book's listings as printed: Appendix 2's vertex shader and Appendix 3's pixel
shader with its own material (albedo (0.6, 0.48, 0.36), F0 0.04, Km 0, roughness 0.3, a faint
ambient).  The author's texture wood2.dds is not in the book; ``example9.wood_texture`` makes a
wood-like stand-in from a formula.
"""

from __future__ import annotations

import numpy as np

import hlslpy
from hlslpy.pipeline.resources import Texture

# 3.1: the constant buffer CBUFFER0 as the C++ fills it - time0, the two matrices, struct LIGHT
# {color, position, direction, parametrs} and the camera position: 14 XMFLOAT4, 224 bytes
CBUFFER0 = np.dtype([("time0", "<f4", 4), ("vpmatrix", "<f4", (4, 4)), ("wmatrix", "<f4", (4, 4)),
                     ("l_color", "<f4", 4), ("l_pos", "<f4", 4), ("l_dir", "<f4", 4),
                     ("l_param", "<f4", 4), ("view_pos", "<f4", 4)])


def render(lesson, *, width: int = 800, height: int = 600, time: float = 0.0) -> dict[str, np.ndarray]:
    example9 = lesson.helper("example9")
    frame = example9.create(lesson, width, height, time=time)
    device, context = frame.device, frame.context
    # the viewport: the window's centred square, because the projection's AspectRatio is 1.0f
    # as the book prints it (a 4:3 viewport would stretch the sphere by 4/3 horizontally)
    ((square,),) = example9.panel_grid(width, height, 1)

    # App. 3: the Cook-Torrance pixel shader
    ps = device.create_pixel_shader(hlslpy.compile(lesson.listing("app3_ps_cook_torrance"), profile="ps_5_0"))
    # 2.9 / App. 3: the texture in t0 (LoadFromDDSFile("wood2.dds") + CreateShaderResourceView,
    # with its mip chain) and the sampler of Sect. 2.9 in s0: MIN_MAG_MIP_LINEAR, WRAP
    texture = Texture.from_image(example9.wood_texture(), format="DXGI_FORMAT_R8G8B8A8_UNORM", mips=0)
    context.ps_set_shader(ps)
    context.ps_set_shader_resources(0, 1, [device.create_shader_resource_view(texture)])
    context.ps_set_samplers(0, 1, [frame.linear_sampler()])

    # the frame: clear, DrawIndexed(4800, 0, 0)
    frame.clear()
    return {"cook_torrance": frame.draw_panels(None, [(square, None)])}
