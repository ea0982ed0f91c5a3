"""ID3D11Device::Create*View validation: every rule's debug-layer message, exactly.

One case per check of resources.py's view validators (bind flags, formats, dimensions, mip
and array ranges, buffer element ranges, raw/structured/typed buffer views, UAV flags), so a
change of the validators cannot change what a student reads."""

from __future__ import annotations

import pytest

from hlslpy.pipeline.errors import PipelineError
from hlslpy.pipeline.resources import (
    Buffer,
    BufferDesc,
    DepthStencilView,
    DepthStencilViewDesc,
    RenderTargetView,
    RenderTargetViewDesc,
    ShaderResourceView,
    ShaderResourceViewDesc,
    Texture2D,
    Texture2DDesc,
    Texture3D,
    Texture3DDesc,
    UnorderedAccessView,
    UnorderedAccessViewDesc,
)


def tex2d(bind="SHADER_RESOURCE", fmt="R8G8B8A8_UNORM", array=1, mips=1, misc=0, size=8):
    return Texture2D(Texture2DDesc(size, size, mips, array, fmt, bind_flags=bind, misc_flags=misc))


def tex3d(bind="UNORDERED_ACCESS | RENDER_TARGET"):
    return Texture3D(Texture3DDesc(4, 4, 4, 1, "R32_FLOAT", bind_flags=bind))


def buf(bind="SHADER_RESOURCE", misc=0, stride=0, size=64):
    return Buffer(BufferDesc(size, bind_flags=bind, misc_flags=misc, structure_byte_stride=stride))


SRV, RTV, DSV, UAV = (ShaderResourceView, ShaderResourceViewDesc), (RenderTargetView, RenderTargetViewDesc), \
    (DepthStencilView, DepthStencilViewDesc), (UnorderedAccessView, UnorderedAccessViewDesc)
RAW = "BUFFER_ALLOW_RAW_VIEWS"
ST = "BUFFER_STRUCTURED"

CASES = {
    "srv_not_a_resource": (SRV, lambda: "texture", None),
    "srv_bind_flag": (SRV, lambda: tex2d("RENDER_TARGET"), None),
    "srv_typeless_unknown": (SRV, lambda: tex2d(fmt="R8G8B8A8_TYPELESS"), {}),
    "srv_format_cast": (SRV, lambda: tex2d(), {"format": "R32_FLOAT"}),
    "srv_dimension": (SRV, lambda: tex2d(), {"view_dimension": "TEXTURE3D"}),
    "srv_cube_of_plain": (SRV, lambda: tex2d(array=6), {"view_dimension": "TEXTURECUBE"}),
    "srv_mips": (SRV, lambda: tex2d(mips=2), {"most_detailed_mip": 2}),
    "srv_cube_range": (SRV, lambda: tex2d(array=6, misc="TEXTURECUBE"),
                       {"view_dimension": "TEXTURECUBE", "first_array_slice": 1}),
    "srv_cube_array_range": (SRV, lambda: tex2d(array=12, misc="TEXTURECUBE"),
                             {"view_dimension": "TEXTURECUBEARRAY", "first_array_slice": 6, "array_size": 2}),
    "srv_array_range": (SRV, lambda: tex2d(array=4), {"view_dimension": "TEXTURE2DARRAY",
                                                      "first_array_slice": 2, "array_size": 3}),
    "srv_single_slice": (SRV, lambda: tex2d(array=4), {"view_dimension": "TEXTURE2D", "array_size": 2}),
    "srv_buffer_dimension": (SRV, lambda: buf(), {"format": "R32_FLOAT", "view_dimension": "TEXTURE2D",
                                                  "num_elements": 4}),
    "srv_raw_without_allow": (SRV, lambda: buf(), {"format": "R32_TYPELESS", "view_dimension": "BUFFEREX",
                                                   "num_elements": 4, "flags": "RAW"}),
    "srv_raw_flag_on_buffer": (SRV, lambda: buf(misc=RAW), {"format": "R32_TYPELESS", "view_dimension": "BUFFER",
                                                            "num_elements": 4, "flags": "RAW"}),
    "srv_buffer_null_desc": (SRV, lambda: buf(), None),
    "srv_structured_format": (SRV, lambda: buf(misc=ST, stride=16), {"format": "R32_FLOAT", "num_elements": 4}),
    "srv_typed_unknown": (SRV, lambda: buf(), {"view_dimension": "BUFFER", "num_elements": 4}),
    "srv_typed_typeless": (SRV, lambda: buf(), {"format": "R32_TYPELESS", "view_dimension": "BUFFER",
                                                "num_elements": 4}),
    "srv_elements": (SRV, lambda: buf(), {"format": "R32_FLOAT", "view_dimension": "BUFFER",
                                          "first_element": 10, "num_elements": 8}),
    "rtv_of_buffer": (RTV, lambda: buf(), {}),
    "rtv_bind_flag": (RTV, lambda: tex2d(), {}),
    "rtv_typeless_unknown": (RTV, lambda: tex2d("RENDER_TARGET", "R8G8B8A8_TYPELESS"), {}),
    "rtv_format_cast": (RTV, lambda: tex2d("RENDER_TARGET"), {"format": "R8G8B8A8_UNORM_SRGB"}),
    "rtv_3d": (RTV, lambda: tex3d(), {}),
    "rtv_mip": (RTV, lambda: tex2d("RENDER_TARGET"), {"mip_slice": 1}),
    "rtv_array_range": (RTV, lambda: tex2d("RENDER_TARGET", array=2),
                        {"view_dimension": "TEXTURE2DARRAY", "first_array_slice": 1, "array_size": 2}),
    "dsv_bind_flag": (DSV, lambda: tex2d(fmt="R24G8_TYPELESS"), {"format": "D24_UNORM_S8_UINT"}),
    "dsv_read_only_stencil": (DSV, lambda: tex2d("DEPTH_STENCIL", "D32_FLOAT"), {"flags": "READ_ONLY_STENCIL"}),
    "dsv_slice": (DSV, lambda: tex2d("DEPTH_STENCIL", "D32_FLOAT", array=2),
                  {"view_dimension": "TEXTURE2D", "first_array_slice": 2}),
    "uav_not_a_resource": (UAV, lambda: 3, None),
    "uav_bind_flag": (UAV, lambda: buf(), {}),
    "uav_buffer_dimension": (UAV, lambda: buf("UNORDERED_ACCESS"), {"format": "R32_FLOAT",
                                                                  "view_dimension": "TEXTURE2D"}),
    "uav_buffer_null_desc": (UAV, lambda: buf("UNORDERED_ACCESS"), None),
    "uav_append_and_counter": (UAV, lambda: buf("UNORDERED_ACCESS", ST, 16), {"flags": 6}),
    "uav_raw_format": (UAV, lambda: buf("UNORDERED_ACCESS", RAW), {"format": "R32_UINT", "num_elements": 4,
                                                                  "flags": 1}),
    "uav_raw_counter": (UAV, lambda: buf("UNORDERED_ACCESS", RAW), {"format": "R32_TYPELESS",
                                                                   "num_elements": 4, "flags": 5}),
    "uav_structured_format": (UAV, lambda: buf("UNORDERED_ACCESS", ST, 16), {"format": "R32_FLOAT",
                                                                            "num_elements": 4}),
    "uav_typed_append": (UAV, lambda: buf("UNORDERED_ACCESS"), {"format": "R32_FLOAT", "num_elements": 4,
                                                               "flags": 2}),
    "uav_typed_typeless": (UAV, lambda: buf("UNORDERED_ACCESS"), {"format": "R32_TYPELESS",
                                                                 "num_elements": 4}),
    "uav_typed_format_support": (UAV, lambda: buf("UNORDERED_ACCESS"), {"format": "R8G8B8A8_UNORM_SRGB",
                                                                       "num_elements": 4}),
    "uav_elements": (UAV, lambda: buf("UNORDERED_ACCESS", ST, 16), {"first_element": 3, "num_elements": 2}),
    "uav_texture_typeless_unknown": (UAV, lambda: tex2d("UNORDERED_ACCESS", "R32_TYPELESS"), {}),
    "uav_texture_flags": (UAV, lambda: tex2d("UNORDERED_ACCESS", "R32_FLOAT"), {"flags": 1}),
    "uav_texture_dimension": (UAV, lambda: tex2d("UNORDERED_ACCESS", "R32_FLOAT"),
                              {"view_dimension": "TEXTURE3D"}),
    "uav_texture_mip": (UAV, lambda: tex2d("UNORDERED_ACCESS", "R32_FLOAT"), {"mip_slice": 3}),
    "uav_texture3d_w_range": (UAV, lambda: tex3d(), {"view_dimension": "TEXTURE3D", "first_array_slice": 3,
                                                    "array_size": 2}),
    "uav_texture_array_range": (UAV, lambda: tex2d("UNORDERED_ACCESS", "R32_FLOAT", array=2),
                                {"view_dimension": "TEXTURE2DARRAY", "first_array_slice": 0, "array_size": 3}),
}


def message(name: str) -> str:
    (view, desc_cls), resource, desc = CASES[name]
    with pytest.raises(PipelineError) as e:
        view(resource(), None if desc is None else desc_cls(**desc))
    return str(e.value)


EXPECTED = {
    'srv_not_a_resource':
        'ID3D11Device::CreateShaderResourceView: pResource must be a Buffer or a texture, not str',
    'srv_bind_flag':
        'ID3D11Device::CreateShaderResourceView: A ShaderResourceView cannot be created of a '
        'Resource that did not specify the D3D11_BIND_SHADER_RESOURCE BindFlag. [ STATE_CREATION '
        'ERROR #129: CREATESHADERRESOURCEVIEW_INVALIDRESOURCE ]',
    'srv_typeless_unknown':
        'ID3D11Device::CreateShaderResourceView: The Format (0x0, UNKNOWN) is invalid for a view '
        'of the typeless Resource (0x1b, R8G8B8A8_TYPELESS); a fully typed member of its family '
        'is needed. [ STATE_CREATION ERROR #127: CREATESHADERRESOURCEVIEW_INVALIDFORMAT ]',
    'srv_format_cast':
        'ID3D11Device::CreateShaderResourceView: The Format (0x29, R32_FLOAT) is invalid, when '
        'creating a View; it is not a fully qualified Format castable from the Format of the '
        'Resource (0x1c, R8G8B8A8_UNORM). [ STATE_CREATION ERROR #127: '
        'CREATESHADERRESOURCEVIEW_INVALIDFORMAT ]',
    'srv_dimension':
        'ID3D11Device::CreateShaderResourceView: ViewDimension TEXTURE3D does not match the '
        'Texture2D. [ STATE_CREATION ERROR #126: CREATESHADERRESOURCEVIEW_INVALIDDESC ]',
    'srv_cube_of_plain':
        'ID3D11Device::CreateShaderResourceView: ViewDimension TEXTURECUBE does not match the '
        'Texture2D (not created with D3D11_RESOURCE_MISC_TEXTURECUBE). [ STATE_CREATION ERROR '
        '#126: CREATESHADERRESOURCEVIEW_INVALIDDESC ]',
    'srv_mips':
        'ID3D11Device::CreateShaderResourceView: The mip range [2, 2) is invalid; the resource '
        'has 2. [ STATE_CREATION ERROR #128: CREATESHADERRESOURCEVIEW_INVALIDDIMENSIONS ]',
    'srv_cube_range':
        'ID3D11Device::CreateShaderResourceView: The array slice range [1, 7) is invalid; the '
        'resource has 6. [ STATE_CREATION ERROR #128: CREATESHADERRESOURCEVIEW_INVALIDDIMENSIONS '
        ']',
    'srv_cube_array_range':
        'ID3D11Device::CreateShaderResourceView: The array slice range [6, 18) is invalid; the '
        'resource has 12. [ STATE_CREATION ERROR #128: '
        'CREATESHADERRESOURCEVIEW_INVALIDDIMENSIONS ]',
    'srv_array_range':
        'ID3D11Device::CreateShaderResourceView: The array slice range [2, 5) is invalid; the '
        'resource has 4. [ STATE_CREATION ERROR #128: CREATESHADERRESOURCEVIEW_INVALIDDIMENSIONS '
        ']',
    'srv_single_slice':
        'ID3D11Device::CreateShaderResourceView: A TEXTURE2D view has one array slice, got 2. [ '
        'STATE_CREATION ERROR #128: CREATESHADERRESOURCEVIEW_INVALIDDIMENSIONS ]',
    'srv_buffer_dimension':
        'ID3D11Device::CreateShaderResourceView: ViewDimension TEXTURE2D does not match the '
        'Buffer (use D3D11_SRV_DIMENSION_BUFFER or D3D11_SRV_DIMENSION_BUFFEREX). [ '
        'STATE_CREATION ERROR #126: CREATESHADERRESOURCEVIEW_INVALIDDESC ]',
    'srv_raw_without_allow':
        'ID3D11Device::CreateShaderResourceView: A raw ShaderResourceView '
        '(D3D11_BUFFEREX_SRV_FLAG_RAW) needs Format DXGI_FORMAT_R32_TYPELESS and a Buffer '
        'created with D3D11_RESOURCE_MISC_BUFFER_ALLOW_RAW_VIEWS. [ STATE_CREATION ERROR #126: '
        'CREATESHADERRESOURCEVIEW_INVALIDDESC ]',
    'srv_raw_flag_on_buffer':
        'ID3D11Device::CreateShaderResourceView: D3D11_BUFFEREX_SRV_FLAG_RAW needs ViewDimension '
        'D3D11_SRV_DIMENSION_BUFFEREX. [ STATE_CREATION ERROR #126: '
        'CREATESHADERRESOURCEVIEW_INVALIDDESC ]',
    'srv_buffer_null_desc':
        'ID3D11Device::CreateShaderResourceView: A Buffer ShaderResourceView needs a description '
        '(Format, FirstElement, NumElements) unless the Buffer is structured. [ STATE_CREATION '
        'ERROR #126: CREATESHADERRESOURCEVIEW_INVALIDDESC ]',
    'srv_structured_format':
        'ID3D11Device::CreateShaderResourceView: A view of a structured Buffer must use Format '
        'UNKNOWN. [ STATE_CREATION ERROR #127: CREATESHADERRESOURCEVIEW_INVALIDFORMAT ]',
    'srv_typed_unknown':
        'ID3D11Device::CreateShaderResourceView: A typed Buffer view needs a Format. [ '
        'STATE_CREATION ERROR #127: CREATESHADERRESOURCEVIEW_INVALIDFORMAT ]',
    'srv_typed_typeless':
        'ID3D11Device::CreateShaderResourceView: A typed Buffer view needs a fully typed Format, '
        'got (0x27, R32_TYPELESS) (a raw view is BUFFEREX with D3D11_BUFFEREX_SRV_FLAG_RAW). [ '
        'STATE_CREATION ERROR #127: CREATESHADERRESOURCEVIEW_INVALIDFORMAT ]',
    'srv_elements':
        'ID3D11Device::CreateShaderResourceView: The element range [10, 18) is invalid for a '
        'Buffer of 16 elements of 4 bytes. [ STATE_CREATION ERROR #128: '
        'CREATESHADERRESOURCEVIEW_INVALIDDIMENSIONS ]',
    'rtv_of_buffer':
        'ID3D11Device::CreateRenderTargetView: A RenderTargetView of a Buffer is not supported. '
        '[ STATE_CREATION ERROR #138: CREATERENDERTARGETVIEW_INVALIDRESOURCE ]',
    'rtv_bind_flag':
        'ID3D11Device::CreateRenderTargetView: A RenderTargetView cannot be created of a '
        'Resource that did not specify the D3D11_BIND_RENDER_TARGET BindFlag. [ STATE_CREATION '
        'ERROR #138: CREATERENDERTARGETVIEW_INVALIDRESOURCE ]',
    'rtv_typeless_unknown':
        'ID3D11Device::CreateRenderTargetView: The Format (0x0, UNKNOWN) is invalid for a view '
        'of the typeless Resource (0x1b, R8G8B8A8_TYPELESS); a fully typed member of its family '
        'is needed. [ STATE_CREATION ERROR #136: CREATERENDERTARGETVIEW_INVALIDFORMAT ]',
    'rtv_format_cast':
        'ID3D11Device::CreateRenderTargetView: The Format (0x1d, R8G8B8A8_UNORM_SRGB) is '
        'invalid, when creating a View; it is not a fully qualified Format castable from the '
        'Format of the Resource (0x1c, R8G8B8A8_UNORM). [ STATE_CREATION ERROR #136: '
        'CREATERENDERTARGETVIEW_INVALIDFORMAT ]',
    'rtv_3d':
        'ID3D11Device::CreateRenderTargetView: RenderTargetViews of Texture3D are not supported '
        'yet. [ STATE_CREATION ERROR #135: CREATERENDERTARGETVIEW_INVALIDDESC ]',
    'rtv_mip':
        'ID3D11Device::CreateRenderTargetView: MipSlice (1) is invalid; the resource has 1 mip '
        'level(s). [ STATE_CREATION ERROR #137: CREATERENDERTARGETVIEW_INVALIDDIMENSIONS ]',
    'rtv_array_range':
        'ID3D11Device::CreateRenderTargetView: The array slice range [1, 3) is invalid; the '
        'resource has 2. [ STATE_CREATION ERROR #137: CREATERENDERTARGETVIEW_INVALIDDIMENSIONS ]',
    'dsv_bind_flag':
        'ID3D11Device::CreateDepthStencilView: A DepthStencilView cannot be created of a '
        'Resource that did not specify the D3D11_BIND_DEPTH_STENCIL BindFlag. [ STATE_CREATION '
        'ERROR #146: CREATEDEPTHSTENCILVIEW_INVALIDRESOURCE ]',
    'dsv_read_only_stencil':
        'ID3D11Device::CreateDepthStencilView: D3D11_DSV_READ_ONLY_STENCIL is invalid for (0x28, '
        'D32_FLOAT), which has no stencil. [ STATE_CREATION ERROR #2097153: '
        'CREATEDEPTHSTENCILVIEW_INVALIDFLAGS ]',
    'dsv_slice':
        'ID3D11Device::CreateDepthStencilView: The array slice range [2, 3) is invalid; the '
        'resource has 2. [ STATE_CREATION ERROR #145: CREATEDEPTHSTENCILVIEW_INVALIDDIMENSIONS ]',
    'uav_not_a_resource':
        'ID3D11Device::CreateUnorderedAccessView: pResource must be a Buffer or a texture, not '
        'int',
    'uav_bind_flag':
        'ID3D11Device::CreateUnorderedAccessView: An UnorderedAccessView cannot be created of a '
        'Resource that did not specify the D3D11_BIND_UNORDERED_ACCESS BindFlag. [ '
        'STATE_CREATION ERROR #2097341: CREATEUNORDEREDACCESSVIEW_INVALIDRESOURCE ]',
    'uav_buffer_dimension':
        'ID3D11Device::CreateUnorderedAccessView: ViewDimension TEXTURE2D is invalid for a '
        'Buffer (D3D11_UAV_DIMENSION_BUFFER). [ STATE_CREATION ERROR #2097342: '
        'CREATEUNORDEREDACCESSVIEW_INVALIDDESC ]',
    'uav_buffer_null_desc':
        'ID3D11Device::CreateUnorderedAccessView: A Buffer UnorderedAccessView needs a '
        'description (Format, FirstElement, NumElements, Flags) unless the Buffer is structured. '
        '[ STATE_CREATION ERROR #2097342: CREATEUNORDEREDACCESSVIEW_INVALIDDESC ]',
    'uav_append_and_counter':
        'ID3D11Device::CreateUnorderedAccessView: D3D11_BUFFER_UAV_FLAG_APPEND and '
        'D3D11_BUFFER_UAV_FLAG_COUNTER cannot be combined. [ STATE_CREATION ERROR #2097342: '
        'CREATEUNORDEREDACCESSVIEW_INVALIDDESC ]',
    'uav_raw_format':
        'ID3D11Device::CreateUnorderedAccessView: A raw UnorderedAccessView '
        '(D3D11_BUFFER_UAV_FLAG_RAW) needs Format DXGI_FORMAT_R32_TYPELESS and a Buffer created '
        'with D3D11_RESOURCE_MISC_BUFFER_ALLOW_RAW_VIEWS. [ STATE_CREATION ERROR #2097342: '
        'CREATEUNORDEREDACCESSVIEW_INVALIDDESC ]',
    'uav_raw_counter':
        'ID3D11Device::CreateUnorderedAccessView: A raw view cannot have a hidden counter '
        '(APPEND/COUNTER flags are for structured Buffers). [ STATE_CREATION ERROR #2097342: '
        'CREATEUNORDEREDACCESSVIEW_INVALIDDESC ]',
    'uav_structured_format':
        'ID3D11Device::CreateUnorderedAccessView: A view of a structured Buffer must use Format '
        'UNKNOWN. [ STATE_CREATION ERROR #2097343: CREATEUNORDEREDACCESSVIEW_INVALIDFORMAT ]',
    'uav_typed_append':
        'ID3D11Device::CreateUnorderedAccessView: D3D11_BUFFER_UAV_FLAG_APPEND/COUNTER need a '
        'structured Buffer (D3D11_RESOURCE_MISC_BUFFER_STRUCTURED). [ STATE_CREATION ERROR '
        '#2097342: CREATEUNORDEREDACCESSVIEW_INVALIDDESC ]',
    'uav_typed_typeless':
        'ID3D11Device::CreateUnorderedAccessView: A typed Buffer view needs a fully typed '
        'Format, got (0x27, R32_TYPELESS) (a raw view is R32_TYPELESS with '
        'D3D11_BUFFER_UAV_FLAG_RAW). [ STATE_CREATION ERROR #2097343: '
        'CREATEUNORDEREDACCESSVIEW_INVALIDFORMAT ]',
    'uav_typed_format_support':
        'ID3D11Device::CreateUnorderedAccessView: The format (0x1d, R8G8B8A8_UNORM_SRGB) cannot '
        'be used with a UnorderedAccess view. [ STATE_CREATION ERROR #2097343: '
        'CREATEUNORDEREDACCESSVIEW_INVALIDFORMAT ]',
    'uav_elements':
        'ID3D11Device::CreateUnorderedAccessView: The element range [3, 5) is invalid for a '
        'Buffer of 4 elements of 16 bytes. [ STATE_CREATION ERROR #2097344: '
        'CREATEUNORDEREDACCESSVIEW_INVALIDDIMENSIONS ]',
    'uav_texture_typeless_unknown':
        'ID3D11Device::CreateUnorderedAccessView: The Format (0x0, UNKNOWN) is invalid for a '
        'view of the typeless Resource (0x27, R32_TYPELESS); a fully typed member of its family '
        'is needed. [ STATE_CREATION ERROR #2097343: CREATEUNORDEREDACCESSVIEW_INVALIDFORMAT ]',
    'uav_texture_flags':
        'ID3D11Device::CreateUnorderedAccessView: D3D11_BUFFER_UAV_FLAGs are for Buffer views. [ '
        'STATE_CREATION ERROR #2097342: CREATEUNORDEREDACCESSVIEW_INVALIDDESC ]',
    'uav_texture_dimension':
        'ID3D11Device::CreateUnorderedAccessView: ViewDimension TEXTURE3D does not match the '
        'Texture2D. [ STATE_CREATION ERROR #2097342: CREATEUNORDEREDACCESSVIEW_INVALIDDESC ]',
    'uav_texture_mip':
        'ID3D11Device::CreateUnorderedAccessView: MipSlice (3) is invalid; the resource has 1 '
        'mip level(s). [ STATE_CREATION ERROR #2097344: '
        'CREATEUNORDEREDACCESSVIEW_INVALIDDIMENSIONS ]',
    'uav_texture3d_w_range':
        'ID3D11Device::CreateUnorderedAccessView: The w slice range [3, 5) is invalid; the '
        'resource has 4. [ STATE_CREATION ERROR #2097344: '
        'CREATEUNORDEREDACCESSVIEW_INVALIDDIMENSIONS ]',
    'uav_texture_array_range':
        'ID3D11Device::CreateUnorderedAccessView: The array slice range [0, 3) is invalid; the '
        'resource has 2. [ STATE_CREATION ERROR #2097344: '
        'CREATEUNORDEREDACCESSVIEW_INVALIDDIMENSIONS ]',
}


@pytest.mark.parametrize("name", list(CASES))
def test_create_view_rule_message(name):
    assert message(name) == EXPECTED[name]


def test_every_case_has_its_expected_message():
    assert set(CASES) == set(EXPECTED)
