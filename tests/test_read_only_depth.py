"""Read-only depth-stencil views (17.13) and the runtime's read/write hazard rule.

D3D11 lets a texture be the output merger's depth buffer and a shader resource at once when
the DSV is created with D3D11_DSV_READ_ONLY_DEPTH (depth plane) / READ_ONLY_STENCIL (stencil
plane): depth and stencil tests still run, nothing is written.  A *writable* DSV over the same
subresource is a hazard: the runtime forces the SRV slot to NULL with
DEVICE_OMSETRENDERTARGETS_HAZARD (and refuses to bind such an SRV while the DSV is bound)."""

from __future__ import annotations

import numpy as np
import pytest

import hlslpy
from hlslpy.pipeline.context import PipelineWarning
from hlslpy.pipeline.errors import PipelineError
from hlslpy.pipeline.resources import (
    DepthStencilViewDesc,
    ShaderResourceViewDesc,
    Texture2DDesc,
)
from hlslpy.pipeline.states import DepthStencilDesc

W = H = 8
PS = r"""
Texture2D<float> depth : register(t0);
float4 main(float4 p : SV_Position, out float d : SV_Depth) : SV_Target {
    d = p.z + 0.1;                            // a depth write the read-only view must drop
    return float4(depth.Load(int3(p.xy, 0)), p.z, 0, 1);
}
"""


def _scene(flags="READ_ONLY_DEPTH", array=1):
    dev, ctx = hlslpy.create_device()
    tex = dev.create_texture2d(Texture2DDesc(W, H, 1, array, "R24G8_TYPELESS",
                                             bind_flags="DEPTH_STENCIL | SHADER_RESOURCE"))
    writable = dev.create_depth_stencil_view(tex, DepthStencilViewDesc("D24_UNORM_S8_UINT", "TEXTURE2D"))
    ctx.clear_depth_stencil_view(writable, "DEPTH", 0.75, 0)
    ro = dev.create_depth_stencil_view(tex, DepthStencilViewDesc("D24_UNORM_S8_UINT", "TEXTURE2D",
                                                                 flags=flags))
    srv = dev.create_shader_resource_view(tex, ShaderResourceViewDesc("R24_UNORM_X8_TYPELESS", "TEXTURE2D"))
    return dev, ctx, tex, writable, ro, srv


def _draw(dev, ctx, dsv, srv, z=0.5):
    vs = dev.create_vertex_shader(hlslpy.compile(f"""
        float4 main(uint id : SV_VertexID) : SV_Position {{
            float2 p = float2(id == 2 ? 3 : -1, id == 1 ? 3 : -1);
            return float4(p, {z}, 1);
        }}""", profile="vs_5_0"))
    ps = dev.create_pixel_shader(hlslpy.compile(PS, profile="ps_5_0"))
    rt = dev.create_texture2d(Texture2DDesc(W, H, format="R32G32B32A32_FLOAT", bind_flags="RENDER_TARGET"))
    ctx.om_set_render_targets([dev.create_render_target_view(rt)], dsv)
    ctx.ps_set_shader_resources(0, [srv])
    ctx.om_set_depth_stencil_state(DepthStencilDesc(depth_enable=True, depth_write_mask="ALL",
                                                    depth_func="LESS"))
    ctx.rs_set_viewports([(0, 0, W, H, 0, 1)])
    ctx.ia_set_primitive_topology("TRIANGLELIST")
    ctx.vs_set_shader(vs)
    ctx.ps_set_shader(ps)
    ctx.draw(3, 0)
    return rt.to_numpy()


def test_read_only_depth_dsv_and_depth_srv_bound_together_17_13(recwarn):
    dev, ctx, tex, _, ro, srv = _scene()
    img = _draw(dev, ctx, ro, srv)
    assert not [w for w in recwarn if issubclass(w.category, PipelineWarning)]
    assert ctx.state.stages["ps"].shader_resources[0] is srv       # still bound
    assert np.allclose(img[..., 0], 0.75, atol=1 / (1 << 24)) and np.all(img[..., 1] == 0.5)
    # the depth test ran (SV_Depth 0.6 < 0.75 passed), neither the fixed-function write (mask ALL) nor
    # SV_Depth reached the read-only plane
    assert np.allclose(tex.to_numpy(format="R24_UNORM_X8_TYPELESS")[..., 0], 0.75, atol=1 / (1 << 24))
    img = _draw(dev, ctx, ro, srv, z=0.9)           # SV_Depth 1.0 fails the test against 0.75
    assert not img.any()


def test_writable_dsv_unbinds_an_srv_of_the_same_subresource_with_the_hazard_warning():
    dev, ctx, _, writable, _, srv = _scene()
    ctx.ps_set_shader_resources(0, [srv])
    with pytest.warns(PipelineWarning, match="OM DepthStencil is still bound on input .PS slot 0.*"
                                             "DEVICE_OMSETRENDERTARGETS_HAZARD"):
        ctx.om_set_render_targets([], writable)
    assert ctx.state.stages["ps"].shader_resources[0] is None
    with pytest.warns(PipelineWarning, match="still bound on output! Forcing to NULL"):
        ctx.ps_set_shader_resources(0, [srv])
    assert ctx.state.stages["ps"].shader_resources[0] is None


def test_read_only_depth_alone_still_writes_stencil_so_a_stencil_srv_is_a_hazard():
    dev, ctx, tex, _, ro, _ = _scene()
    stencil = dev.create_shader_resource_view(tex, ShaderResourceViewDesc("X24_TYPELESS_G8_UINT", "TEXTURE2D"))
    ctx.om_set_render_targets([], ro)
    with pytest.warns(PipelineWarning, match="Forcing to NULL"):
        ctx.ps_set_shader_resources(1, [stencil])
    both = dev.create_depth_stencil_view(tex, DepthStencilViewDesc(
        "D24_UNORM_S8_UINT", "TEXTURE2D", flags="READ_ONLY_DEPTH | READ_ONLY_STENCIL"))
    ctx.om_set_render_targets([], both)
    ctx.ps_set_shader_resources(1, [stencil])
    assert ctx.state.stages["ps"].shader_resources[1] is stencil


def test_hazards_are_per_subresource_other_array_slices_stay_bound(recwarn):
    dev, ctx, tex, writable, _, _ = _scene(array=2)
    other = dev.create_shader_resource_view(tex, ShaderResourceViewDesc(
        "R24_UNORM_X8_TYPELESS", "TEXTURE2D", first_array_slice=1))
    ctx.ps_set_shader_resources(0, [other])
    ctx.om_set_render_targets([], writable)                         # slice 0 only
    assert ctx.state.stages["ps"].shader_resources[0] is other
    assert not [w for w in recwarn if issubclass(w.category, PipelineWarning)]


def test_clearing_a_read_only_plane_is_the_debug_layers_error():
    dev, ctx, _, _, ro, _ = _scene()
    with pytest.raises(PipelineError, match="CLEARDEPTHSTENCILVIEW_DEPTH_READONLY"):
        ctx.clear_depth_stencil_view(ro, "DEPTH", 1.0, 0)
    ctx.clear_depth_stencil_view(ro, "STENCIL", 1.0, 3)             # the stencil plane is writable
