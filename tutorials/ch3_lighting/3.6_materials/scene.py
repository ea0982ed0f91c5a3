"""Section 3.6: materials in one constant buffer - a grid of identical spheres, metalness 0 to 1
from left to right and roughness 0.2 to 0.6 from bottom to top, Fig. 3.14.

The vertex shader, camera and light are those of Example9 (lesson 3.4d, the chapter's
``example9.py``: the C++ set-up in snake_case), over the whole window; the
pixel shader is ``app3_ps_cook_torrance.lesson.hlsl`` (``variants.json``): Appendix 3 reading its
material from the buffer MATERIALS (b1) at the index the object's buffer OBJECT (b2) gives.
The materials are written once; before each sphere's draw only its world matrix and its
material index change.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from hlslpy import xmath as xm
from hlslpy.pipeline.clip import Viewport
from hlslpy.pipeline.resources import BufferDesc, SubresourceData
from hlslpy.tutorial import rgba8

HERE = Path(__file__).resolve().parent
METALNESS = (0.0, 0.25, 0.5, 0.75, 1.0)          # columns, left to right
ROUGHNESS = (0.2, 0.4, 0.6)                      # rows, bottom to top

# 3.6: struct MAT - albedo (a: roughness), F0 (a: metalness), emission, ambient, ssao: 5 XMFLOAT4,
# 80 bytes; cbuffer MATERIALS holds 819 of them (65520 bytes), cbuffer OBJECT the index
MAT = np.dtype([("albedo", "<f4", 4), ("F0", "<f4", 4), ("emission", "<f4", 4), ("ambient", "<f4", 4),
                ("ssao", "<f4", 4)])
OBJECT = np.dtype([("m_index", "<u4"), ("padding", "<u4", 3)])


def render(lesson, *, width: int = 800, height: int = 600, time: float = 0.0) -> dict[str, np.ndarray]:
    # Example9's frame with AspectRatio = the window's width/height: the grid fills the window
    example9 = lesson.helper("example9")
    frame = example9.create(lesson, width, height, time=time, aspect=width / height)
    device, context = frame.device, frame.context
    context.rs_set_viewports([Viewport(0, 0, width, height, 0.0, 1.0)])
    ps = device.create_pixel_shader(lesson.compile_variant("app3_ps_cook_torrance.lesson.hlsl", profile="ps_5_0"))

    # App. 3: Texture t0 - a white texel (the spheres differ only by their materials) - and the
    # sampler of Sect. 2.9 in s0: MIN_MAG_MIP_LINEAR, WRAP
    context.ps_set_shader_resources(0, 1, [frame.white_texture()])
    context.ps_set_samplers(0, 1, [frame.linear_sampler()])

    # 3.6: the materials of the scene, written once into one constant buffer of 819 MAT: Appendix
    # 3's albedo (0.6, 0.48, 0.36), F0 0.04 and ambient, with the grid's roughness and metalness
    materials = np.zeros(819, MAT)
    for row, roughness in enumerate(ROUGHNESS):
        for column, km in enumerate(METALNESS):
            m = materials[row * len(METALNESS) + column]
            m["albedo"] = (0.6, 0.48, 0.36, roughness)
            m["F0"] = (0.04, 0.04, 0.04, km)
            m["ambient"] = (0.004, 0.0032, 0.0024, 0.0)
    material_buffer = device.create_buffer(
        BufferDesc(byte_width=materials.nbytes, usage="D3D11_USAGE_DEFAULT", bind_flags="D3D11_BIND_CONSTANT_BUFFER",
                   cpu_access_flags=0, misc_flags=0, structure_byte_stride=0),
        SubresourceData(materials))
    # and the small per-object buffer with the material index, updated before every draw
    object_buffer = device.create_buffer(
        BufferDesc(byte_width=OBJECT.itemsize, usage="D3D11_USAGE_DYNAMIC", bind_flags="D3D11_BIND_CONSTANT_BUFFER",
                   cpu_access_flags="D3D11_CPU_ACCESS_WRITE", misc_flags=0, structure_byte_stride=0))

    # the frame: bind once, then for every sphere Map its world matrix (a quarter-size sphere at
    # its place in the grid; this camera shows world +x on the left, so metalness grows towards
    # -x) and its material index, and DrawIndexed(4800, 0, 0)
    frame.clear()
    context.ps_set_shader(ps)
    context.ps_set_constant_buffers(1, 2, [material_buffer, object_buffer])
    spacing = 0.62
    for row in range(len(ROUGHNESS)):
        for column in range(len(METALNESS)):
            world = xm.XMMatrixMultiply(xm.XMMatrixScaling(0.25, 0.25, 0.25), xm.XMMatrixTranslation(
                (2 - column) * spacing, (row - 1) * spacing, 0.0))
            frame.constants["wmatrix"] = xm.XMStoreFloat4x4(world)
            frame.update(frame.cbuffer0, frame.constants)
            index = np.zeros((), OBJECT)
            index["m_index"] = row * len(METALNESS) + column
            frame.update(object_buffer, index)
            context.draw_indexed(frame.index_count, 0, 0)
    return {"materials": rgba8(frame.back_buffer)}
