"""Chapter 4's full-window quad: "draw a quadrilateral the size of the screen" (4.2-4.6).

The book never prints its vertex shader; the pass-through shader of 2.9 with texture coordinates
(``ch2_09_vs_tex_full``: SV_POSITION, COLOR0, TEXCOORD0, its cbuffer TIME in b0) fits the pixel
shaders of SSAO and FXAA.  ``create`` makes the shader, its 2D layout and the quad's buffers;
``bind`` sets them on the input assembler and the vertex stage; ``draw`` is one DrawIndexed.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

import hlslpy
from hlslpy import assets
from hlslpy.pipeline.ia import APPEND_ALIGNED_ELEMENT, InputElementDesc
from hlslpy.pipeline.resources import BufferDesc, SubresourceData


@dataclass
class ScreenQuad:
    vs: Any
    layout: Any
    vbuffer: Any
    stride: int
    ibuffer: Any
    index_count: int
    time_buffer: Any

    def bind(self, context) -> None:
        context.ia_set_input_layout(self.layout)
        context.ia_set_vertex_buffers(0, 1, [self.vbuffer], [self.stride], [0])
        context.ia_set_index_buffer(self.ibuffer, "DXGI_FORMAT_R32_UINT", 0)
        context.ia_set_primitive_topology("D3D11_PRIMITIVE_TOPOLOGY_TRIANGLELIST")
        context.vs_set_shader(self.vs)
        context.vs_set_constant_buffers(0, 1, [self.time_buffer])

    def draw(self, context) -> None:
        context.draw_indexed(self.index_count, 0, 0)


def create(lesson, device) -> ScreenQuad:
    vs = device.create_vertex_shader(hlslpy.compile(lesson.listing("ch2_09_vs_tex_full"), profile="vs_5_0"))
    elements_2d = [
        InputElementDesc("POSITION", 0, "DXGI_FORMAT_R32G32_FLOAT", 0, 0, "D3D11_INPUT_PER_VERTEX_DATA", 0),
        InputElementDesc("COLOR", 0, "DXGI_FORMAT_R32G32B32A32_FLOAT", 0, APPEND_ALIGNED_ELEMENT,
                         "D3D11_INPUT_PER_VERTEX_DATA", 0),
        InputElementDesc("TEXCOORD", 0, "DXGI_FORMAT_R32G32_FLOAT", 0, APPEND_ALIGNED_ELEMENT,
                         "D3D11_INPUT_PER_VERTEX_DATA", 0),
    ]
    layout = device.create_input_layout(elements_2d, vs)
    quad = assets.quad()
    vertices = quad.interleaved(elements_2d)
    vbuffer = device.create_buffer(
        BufferDesc(byte_width=len(vertices), usage="D3D11_USAGE_DEFAULT", bind_flags="D3D11_BIND_VERTEX_BUFFER"),
        SubresourceData(vertices))
    indices = np.asarray(quad.indices, np.uint32)
    ibuffer = device.create_buffer(
        BufferDesc(byte_width=indices.nbytes, usage="D3D11_USAGE_DEFAULT", bind_flags="D3D11_BIND_INDEX_BUFFER"),
        SubresourceData(indices))
    time_buffer = device.create_buffer(
        BufferDesc(byte_width=16, usage="D3D11_USAGE_DEFAULT", bind_flags="D3D11_BIND_CONSTANT_BUFFER"),
        SubresourceData(np.zeros(4, np.float32)))
    return ScreenQuad(vs, layout, vbuffer, len(vertices) // quad.vertex_count, ibuffer, len(indices), time_buffer)
