"""Output merger and its state objects, named after the D3D11.3 functional spec rules they check
(chapter 17 unless noted)."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from hlslpy.pipeline.errors import PipelineError
from hlslpy.pipeline.formats import (
    SRGB_TO_FLOAT_TABLE,
    Format,
    decode,
    encode,
    encode_depth_stencil,
    quantize_depth,
)
from hlslpy.pipeline.output_merger import (
    ClearFlag,
    ColorTarget,
    DepthStencilTarget,
    OutputMergerState,
    PixelFragments,
    apply_write_mask,
    blend,
    blend_range,
    clamp_depth,
    clear_depth_stencil,
    clear_render_target,
    depth_test,
    early_depth_stencil,
    encode_output,
    merge,
    prepare_depth,
    rasterization_layers,
    stencil_test,
    stencil_update,
)
from hlslpy.pipeline.states import (
    Blend,
    BlendDesc,
    BlendOp,
    ColorWriteEnable,
    ComparisonFunc,
    CullMode,
    DepthStencilDesc,
    DepthStencilOpDesc,
    DepthWriteMask,
    FillMode,
    RasterizerDesc,
    RenderTargetBlendDesc,
    StateValueError,
    StencilOp,
)

F32 = np.float32
CF = ComparisonFunc


def rt_blend(**kw) -> RenderTargetBlendDesc:
    return RenderTargetBlendDesc(blend_enable=True, **kw)


def om(blend_rt: RenderTargetBlendDesc | None = None, **kw) -> OutputMergerState:
    if blend_rt is not None:
        kw["blend"] = BlendDesc(render_target=blend_rt)
    return OutputMergerState(**kw)


def frags(xs, ys, zs, colors=(), **kw) -> PixelFragments:
    cols = [None if c is None else np.asarray(c, np.float32).reshape(len(xs), -1) for c in colors]
    return PixelFragments(x=np.asarray(xs), y=np.asarray(ys), z=np.asarray(zs, np.float32),
                          colors=cols, **kw)


NO_DEPTH = DepthStencilDesc(depth_enable=False)


# ============================================================================================
# State objects: CD3D11 defaults, the three spellings, CreateXxxState validation
# ============================================================================================


def test_cd3d11_default_descs():
    r = RasterizerDesc()
    assert (r.fill_mode, r.cull_mode, r.front_counter_clockwise) == (FillMode.SOLID, CullMode.BACK,
                                                                     False)
    assert (r.depth_bias, r.depth_bias_clamp, r.slope_scaled_depth_bias) == (0, 0.0, 0.0)
    assert r.depth_clip_enable and not (r.scissor_enable or r.multisample_enable
                                        or r.antialiased_line_enable)
    d = DepthStencilDesc()
    assert d.depth_enable and d.depth_write_mask is DepthWriteMask.ALL
    assert d.depth_func is CF.LESS and not d.stencil_enable
    assert (d.stencil_read_mask, d.stencil_write_mask) == (0xFF, 0xFF)
    assert d.front_face == d.back_face == DepthStencilOpDesc(StencilOp.KEEP, StencilOp.KEEP,
                                                             StencilOp.KEEP, CF.ALWAYS)
    b = BlendDesc()
    assert not b.alpha_to_coverage_enable and not b.independent_blend_enable
    assert len(b.render_target) == 8
    rt = b.render_target[0]
    assert (rt.blend_enable, rt.src_blend, rt.dest_blend, rt.blend_op) == (False, Blend.ONE,
                                                                           Blend.ZERO, BlendOp.ADD)
    assert (rt.src_blend_alpha, rt.dest_blend_alpha, rt.blend_op_alpha) == (Blend.ONE, Blend.ZERO,
                                                                            BlendOp.ADD)
    assert rt.render_target_write_mask is ColorWriteEnable.ALL
    assert OutputMergerState().blend_factor == (1.0, 1.0, 1.0, 1.0)
    assert OutputMergerState().sample_mask == 0xFFFFFFFF


def test_enum_values_match_d3d11_headers():
    assert (FillMode.WIREFRAME, FillMode.SOLID) == (2, 3)
    assert (CullMode.NONE, CullMode.FRONT, CullMode.BACK) == (1, 2, 3)
    assert [int(s) for s in StencilOp] == list(range(1, 9))
    assert (Blend.ZERO, Blend.SRC_ALPHA_SAT, Blend.BLEND_FACTOR, Blend.INV_SRC1_ALPHA) == (1, 11, 14,
                                                                                          19)
    assert [int(o) for o in BlendOp] == [1, 2, 3, 4, 5]
    assert (ColorWriteEnable.RED, ColorWriteEnable.ALPHA, ColorWriteEnable.ALL) == (1, 8, 15)
    assert (DepthWriteMask.ZERO, DepthWriteMask.ALL) == (0, 1)


@pytest.mark.parametrize("cls, spellings, member", [
    (Blend, ["SRC_ALPHA", "D3D11_BLEND_SRC_ALPHA", "src_alpha", "SrcAlpha", 5], Blend.SRC_ALPHA),
    (Blend, ["INV_SRC1_ALPHA", "D3D11_BLEND_INV_SRC1_ALPHA", "inv_src1_alpha"],
     Blend.INV_SRC1_ALPHA),
    (CullMode, ["NONE", "D3D11_CULL_NONE", "none", 1], CullMode.NONE),
    (FillMode, ["WIREFRAME", "D3D11_FILL_WIREFRAME", "wireframe", "wire"], FillMode.WIREFRAME),
    (StencilOp, ["INCR_SAT", "D3D11_STENCIL_OP_INCR_SAT", "D3D11_STENCILOP_INCRSAT", "incr_sat"],
     StencilOp.INCR_SAT),
    (BlendOp, ["REV_SUBTRACT", "D3D11_BLEND_OP_REV_SUBTRACT", "D3D11_BLEND_OP_REVSUBTRACT",
               "rev_subtract"], BlendOp.REV_SUBTRACT),
    (DepthWriteMask, ["ALL", "D3D11_DEPTH_WRITE_MASK_ALL", "all", True, 1], DepthWriteMask.ALL),
    (ColorWriteEnable, ["ALL", "D3D11_COLOR_WRITE_ENABLE_ALL", "rgba", "red|green|blue|alpha", 15],
     ColorWriteEnable.ALL),
])
def test_enum_parse_accepts_short_d3d11_and_scene_file_names(cls, spellings, member):
    for s in spellings:
        assert cls.parse(s) is member


def test_d3d11_spellings_are_aliases_of_the_short_names():
    assert CullMode.D3D11_CULL_NONE is CullMode.NONE
    assert Blend.D3D11_BLEND_SRC_ALPHA is Blend.SRC_ALPHA
    assert StencilOp.D3D11_STENCIL_OP_DECR is StencilOp.DECR
    assert ColorWriteEnable.D3D11_COLOR_WRITE_ENABLE_RED is ColorWriteEnable.RED
    assert CullMode.BACK.raster_name == "back"


def test_color_write_enable_combinations():
    assert ColorWriteEnable.parse("rgb") == 7
    assert ColorWriteEnable.parse("red|alpha") == 9
    assert ColorWriteEnable.parse("none") == 0
    with pytest.raises(StateValueError, match="least significant bits"):
        ColorWriteEnable.parse(16)


def test_enum_parse_error_lists_valid_names():
    with pytest.raises(StateValueError) as e:
        Blend.parse("src_alfa")
    msg = str(e.value)
    assert "D3D11_BLEND" in msg and "INV_SRC1_ALPHA" in msg and "did you mean SRC_ALPHA" in msg
    assert isinstance(e.value, ValueError) and isinstance(e.value, PipelineError)
    with pytest.raises(StateValueError, match="NONE, FRONT, BACK"):
        CullMode.parse("both")


def test_desc_enum_fields_take_names():
    d = DepthStencilDesc(depth_func="less_equal", depth_write_mask="zero",
                         front_face={"stencil_pass_op": "incr"},
                         back_face=("keep", "decr", "replace", "not_equal"))
    assert d.depth_func is CF.LESS_EQUAL and d.depth_write_mask is DepthWriteMask.ZERO
    assert d.front_face.stencil_pass_op is StencilOp.INCR
    assert d.back_face == DepthStencilOpDesc(StencilOp.KEEP, StencilOp.DECR, StencilOp.REPLACE,
                                             CF.NOT_EQUAL)
    assert RasterizerDesc(cull_mode="none", fill_mode="D3D11_FILL_WIREFRAME").cull_mode is CullMode.NONE


def test_create_rasterizer_state_rejects_nan_depth_bias_clamp_and_slope():
    with pytest.raises(PipelineError, match=r"DepthBiasClamp.*#196: CREATERASTERIZERSTATE_INVALIDDEPTHBIASCLAMP"):
        RasterizerDesc(depth_bias_clamp=float("nan"))
    with pytest.raises(PipelineError, match="#197: CREATERASTERIZERSTATE_INVALIDSLOPESCALEDDEPTHBIAS"):
        RasterizerDesc(slope_scaled_depth_bias=float("nan"))
    with pytest.raises(PipelineError, match=r"CullMode has an unrecognized value \(0x7\).*#195"):
        RasterizerDesc(cull_mode=7)
    with pytest.raises(PipelineError, match="#194: CREATERASTERIZERSTATE_INVALIDFILLMODE"):
        RasterizerDesc(fill_mode="points")
    with pytest.raises(PipelineError, match="DepthBias must be an INT"):
        RasterizerDesc(depth_bias=1.5)


def test_create_depth_stencil_state_message_ids_per_face():
    with pytest.raises(PipelineError, match="#201: CREATEDEPTHSTENCILSTATE_INVALIDDEPTHFUNC"):
        DepthStencilDesc(depth_func=0)
    with pytest.raises(PipelineError, match="#200: CREATEDEPTHSTENCILSTATE_INVALIDDEPTHWRITEMASK"):
        DepthStencilDesc(depth_write_mask=2)
    with pytest.raises(PipelineError, match="FrontFace.StencilFailOp.*#202"):
        DepthStencilDesc(front_face={"stencil_fail_op": 9})
    with pytest.raises(PipelineError, match="BackFace.StencilFunc.*#209: CREATEDEPTHSTENCILSTATE_INVALIDBACKFACESTENCILFUNC"):
        DepthStencilDesc(back_face={"stencil_func": "sometimes"})
    with pytest.raises(PipelineError, match="StencilReadMask must be a UINT8"):
        DepthStencilDesc(stencil_read_mask=0x100)


def test_create_blend_state_alpha_factor_that_manipulates_color_is_invalid():
    with pytest.raises(PipelineError, match=r"SrcBlendAlpha\[ 0 \] is trying to use a D3D11_BLEND "
                                            r"value \(0x3\) that manipulates color.*#215"):
        BlendDesc(render_target=rt_blend(src_blend_alpha=Blend.SRC_COLOR))
    with pytest.raises(PipelineError, match=r"DestBlendAlpha\[ 0 \].*\(0x9\).*#216"):
        BlendDesc(render_target=rt_blend(dest_blend_alpha="dest_color"))
    # only enabled entries are validated, as the runtime does
    BlendDesc(render_target=RenderTargetBlendDesc(src_blend_alpha=Blend.SRC_COLOR))


def test_create_blend_state_dual_source_rules_17_6():
    with pytest.raises(PipelineError, match=r"DestBlend\[ 1 \] is trying to use a dual source"):
        BlendDesc(independent_blend_enable=True,
                  render_target=[RenderTargetBlendDesc(), rt_blend(dest_blend="src1_color")])
    with pytest.raises(PipelineError, match="MIN or MAX are invalid for BlendOp when Dual-Source"):
        BlendDesc(render_target=rt_blend(dest_blend="inv_src1_color", blend_op="max"))
    with pytest.raises(PipelineError, match="MIN or MAX are invalid for BlendOpAlpha"):
        BlendDesc(render_target=rt_blend(dest_blend_alpha="src1_alpha", blend_op_alpha="min"))
    with pytest.raises(PipelineError, match="BlendEnable is set for a RenderTarget above 0"):
        BlendDesc(independent_blend_enable=True,
                  render_target=[rt_blend(dest_blend="src1_color"), rt_blend()])
    assert BlendDesc(render_target=rt_blend(dest_blend="src1_color")).uses_dual_source


def test_create_blend_state_render_target_write_mask_low_4_bits():
    with pytest.raises(PipelineError, match=r"least significant 4 bits set. Value provided is "
                                            r"0x1f.*#218"):
        RenderTargetBlendDesc(render_target_write_mask=0x1F)
    with pytest.raises(PipelineError, match=r"SrcBlend\[ 2 \] has an unrecognized value"):
        BlendDesc(independent_blend_enable=True,
                  render_target=[{}, {}, {"blend_enable": True, "src_blend": "blend_fctor"}])


def test_independent_blend_disabled_uses_entry_0_for_every_target_17_1():
    b = BlendDesc(render_target=[rt_blend(src_blend="src_alpha"), RenderTargetBlendDesc()])
    assert b.for_slot(5) is b.render_target[0]
    b2 = BlendDesc(independent_blend_enable=True, render_target=[rt_blend(), RenderTargetBlendDesc()])
    assert not b2.for_slot(1).blend_enable


def test_states_are_frozen_and_hashable():
    d = DepthStencilDesc()
    with pytest.raises(AttributeError):
        d.depth_enable = False  # type: ignore[misc]
    assert hash(BlendDesc()) == hash(BlendDesc())


# ============================================================================================
# 17.10 Depth Clamp, 17.11 Depth Comparison
# ============================================================================================


@pytest.mark.parametrize("func, expected", [
    # z_frag:      0.25   0.5    0.75   (stored 0.5)
    (CF.NEVER, [False, False, False]),
    (CF.LESS, [True, False, False]),
    (CF.EQUAL, [False, True, False]),
    (CF.LESS_EQUAL, [True, True, False]),
    (CF.GREATER, [False, False, True]),
    (CF.NOT_EQUAL, [True, False, True]),
    (CF.GREATER_EQUAL, [False, True, True]),
    (CF.ALWAYS, [True, True, True]),
])
def test_depth_comparison_every_func_17_11(func, expected):
    z = np.array([0.25, 0.5, 0.75], np.float32)
    assert depth_test(func, z, np.full(3, 0.5)).tolist() == expected
    stored = np.full(3, quantize_depth("D24_UNORM_S8_UINT", F32(0.5)))
    assert depth_test(func.name.lower(), z, stored, format="D24_UNORM_S8_UINT").tolist() == expected


def test_depth_clamp_to_viewport_before_comparison_17_10():
    assert clamp_depth(np.array([-1.0, 0.5, 2.0, np.inf], F32), 0.25, 0.75).tolist() == [
        0.25, 0.5, 0.75, 0.75]
    # z = 0.9 clamped to MaxDepth 0.6 passes LESS against a stored 0.7
    assert depth_test(CF.LESS, F32(0.9), 0.7, max_depth=0.6)
    assert not depth_test(CF.LESS, F32(0.9), 0.7)


def test_nan_depth_clamps_to_min_depth_17_10():
    # min(MaxDepth, max(MinDepth, NaN)) with the 3.1 min/max rules = MinDepth
    assert clamp_depth(F32(np.nan), 0.2, 0.8) == F32(0.2)
    assert depth_test(CF.EQUAL, F32(np.nan), quantize_depth("D16_UNORM", F32(0.2)),
                      format="D16_UNORM", min_depth=0.2, max_depth=0.8)


def test_nan_in_the_depth_buffer_fails_every_func_but_not_equal():
    stored = np.full(1, np.nan)
    for f in CF:
        assert bool(depth_test(f, F32(0.5), stored)[0]) == (f in (CF.NOT_EQUAL, CF.ALWAYS))


def test_depth_conversion_to_d16_precision_before_comparison_17_11():
    stored = quantize_depth("D16_UNORM", F32(0.5))            # code 32768
    assert stored == 32768 / 65535
    z = F32(stored - 0.3 / 65535)                              # less than one D16 step below
    # D16: converted with round to nearest -> the same code, so it is not LESS but EQUAL
    assert not depth_test(CF.LESS, z, stored, format="D16_UNORM")
    assert depth_test(CF.EQUAL, z, stored, format="D16_UNORM")
    assert depth_test(CF.LESS_EQUAL, z, stored, format="D16_UNORM")
    # D32_FLOAT: no conversion, so the fragment is in front
    assert depth_test(CF.LESS, z, stored, format="D32_FLOAT")
    # 0.6 of a step below rounds to the code under it
    assert depth_test(CF.LESS, F32(stored - 0.6 / 65535), stored, format="D16_UNORM")


def test_depth_conversion_to_d24_precision_before_comparison_17_11():
    n = 2**24 - 1
    code = round(0.1 * n)
    stored = code / n
    z = F32((code - 0.25) / n)
    assert quantize_depth("D24_UNORM_S8_UINT", z) == stored
    assert depth_test(CF.EQUAL, z, stored, format="D24_UNORM_S8_UINT")
    assert not depth_test(CF.LESS, z, stored, format="D24_UNORM_S8_UINT")
    assert depth_test(CF.LESS, z, stored, format="D32_FLOAT")


def test_prepare_depth_is_the_stored_value():
    assert prepare_depth(F32(0.5), "D16_UNORM") == 32768 / 65535
    assert prepare_depth(F32(0.3), "D32_FLOAT") == float(F32(0.3))


# ============================================================================================
# Depth/stencil through merge (17.9, 17.12, 17.13)
# ============================================================================================


def test_depth_test_less_keeps_nearest_and_writes_depth():
    ds = DepthStencilTarget.create("D32_FLOAT", 2, 1)
    rt = ColorTarget.create("R8G8B8A8_UNORM", 2, 1)
    f = frags([0, 0, 0, 1], [0, 0, 0, 0], [0.5, 0.7, 0.3, 0.9],
              [[[1, 0, 0, 1], [0, 1, 0, 1], [0, 0, 1, 1], [1, 1, 1, 1]]])
    r = merge([rt], ds, f)
    assert r.depth_passed.tolist() == [True, False, True, True]
    assert ds.depth[0].tolist() == [float(F32(0.3)), float(F32(0.9))]
    assert rt.data[0, 0].tolist() == [0, 0, 255, 255]
    assert r.layer.tolist() == [0, 1, 2, 0]


def test_depth_write_mask_zero_tests_but_does_not_write_17_8():
    ds = DepthStencilTarget.create("D24_UNORM_S8_UINT", 1, 1, depth=0.5)
    rt = ColorTarget.create("R8_UNORM", 1, 1)
    st = OutputMergerState(depth_stencil=DepthStencilDesc(depth_write_mask=DepthWriteMask.ZERO))
    r = merge([rt], ds, frags([0, 0], [0, 0], [0.4, 0.45], [[[0.2], [0.6]]]), st)
    assert r.depth_passed.tolist() == [True, True]          # 0.45 < 0.5 still: nothing written
    assert not r.depth_written.any()
    assert ds.depth[0, 0] == quantize_depth("D24_UNORM_S8_UINT", F32(0.5))
    assert rt.data[0, 0, 0] == round(0.6 * 255)


def test_depth_disable_means_no_test_and_no_write_17_9():
    ds = DepthStencilTarget.create("D32_FLOAT", 1, 1, depth=0.0)
    rt = ColorTarget.create("R8_UNORM", 1, 1)
    r = merge([rt], ds, frags([0], [0], [0.9], [[[1.0]]]), OutputMergerState(depth_stencil=NO_DEPTH))
    assert r.passed.all() and not r.depth_written.any() and ds.depth[0, 0] == 0.0
    assert rt.data[0, 0, 0] == 255


def test_no_depth_buffer_bound_depth_and_stencil_pass_17_11_17_12():
    rt = ColorTarget.create("R8_UNORM", 1, 1)
    st = OutputMergerState(depth_stencil=DepthStencilDesc(depth_func="never", stencil_enable=True))
    r = merge([rt], None, frags([0], [0], [0.5], [[[1.0]]]), st)
    assert r.depth_passed.all() and r.stencil_passed.all() and r.written.all()


def test_depth_disabled_stencil_enabled_sees_depth_pass_17_9():
    ds = DepthStencilTarget.create("D24_UNORM_S8_UINT", 1, 1, depth=0.0, stencil=3)
    st = OutputMergerState(depth_stencil=DepthStencilDesc(
        depth_enable=False, stencil_enable=True,
        front_face=DepthStencilOpDesc(stencil_depth_fail_op="zero", stencil_pass_op="incr")))
    merge([], ds, frags([0], [0], [0.9]), st)        # z 0.9 would fail LESS against 0.0
    assert ds.stencil[0, 0] == 4


def test_format_without_stencil_stencil_test_passes_17_12():
    ds = DepthStencilTarget.create("D32_FLOAT", 1, 1)
    st = OutputMergerState(depth_stencil=DepthStencilDesc(
        stencil_enable=True, front_face=DepthStencilOpDesc(stencil_func="never")))
    r = merge([], ds, frags([0], [0], [0.5]), st)
    assert r.stencil_passed.all() and r.depth_written.all()


def test_read_only_dsv_flags_force_writes_off_17_13():
    ds = DepthStencilTarget.create("D24_UNORM_S8_UINT", 1, 1, depth=0.5, stencil=7)
    ds.read_only_depth = ds.read_only_stencil = True
    st = OutputMergerState(depth_stencil=DepthStencilDesc(
        stencil_enable=True, front_face=DepthStencilOpDesc(stencil_pass_op="zero")))
    r = merge([], ds, frags([0], [0], [0.25]), st)
    assert r.passed.all() and not r.depth_written.any() and not r.stencil_written.any()
    assert ds.stencil[0, 0] == 7 and ds.depth[0, 0] == quantize_depth("D24_UNORM_S8_UINT", F32(0.5))


def test_depth_out_replaces_interpolated_z_and_is_clamped_16_9_2():
    ds = DepthStencilTarget.create("D32_FLOAT", 2, 1)
    f = frags([0, 1], [0, 0], [0.5, 0.5], depth_out=np.array([0.25, 7.0], F32))
    merge([], ds, f, OutputMergerState(max_depth=0.75))
    assert ds.depth[0].tolist() == [0.25, 0.75]


# ============================================================================================
# Stencil (17.8, 17.12)
# ============================================================================================


@pytest.mark.parametrize("op, before, ref, after", [
    (StencilOp.KEEP, 17, 5, 17),
    (StencilOp.ZERO, 17, 5, 0),
    (StencilOp.REPLACE, 17, 5, 5),
    (StencilOp.REPLACE, 17, 0x1AB, 0xAB),          # StencilRef's low 8 bits
    (StencilOp.INCR_SAT, 254, 0, 255),
    (StencilOp.INCR_SAT, 255, 0, 255),              # saturates
    (StencilOp.DECR_SAT, 1, 0, 0),
    (StencilOp.DECR_SAT, 0, 0, 0),                  # saturates
    (StencilOp.INVERT, 0x0F, 0, 0xF0),
    (StencilOp.INCR, 255, 0, 0),                    # wraps
    (StencilOp.DECR, 0, 0, 255),                    # wraps
    (StencilOp.INCR, 41, 0, 42),
    (StencilOp.DECR, 42, 0, 41),
])
def test_stencil_ops_sat_and_wrap(op, before, ref, after):
    assert stencil_update(op, np.array([before]), ref).tolist() == [after]
    assert stencil_update(op.name.lower(), before, ref) == after


def test_stencil_write_mask_merges_bits():
    # (old & ~mask) | (new & mask): REPLACE 0xAB into 0x12 under 0xF0 gives 0xA2
    assert stencil_update(StencilOp.REPLACE, 0x12, 0xAB, write_mask=0xF0) == 0xA2
    # INCR of 0x0F under mask 0x0F: new 0x10, only the low nibble lands -> 0x00
    assert stencil_update(StencilOp.INCR, 0x0F, 0, write_mask=0x0F) == 0x00


def test_stencil_test_masks_both_ref_and_value_17_8():
    # (ref & mask) EQUAL (value & mask): 0x13 & 0x0F == 0x23 & 0x0F
    assert stencil_test(CF.EQUAL, 0x13, np.array([0x23]), read_mask=0x0F).tolist() == [True]
    assert stencil_test(CF.EQUAL, 0x13, np.array([0x23])).tolist() == [False]
    # ref is the left operand: LESS passes when ref < stored
    assert stencil_test(CF.LESS, 2, np.array([1, 2, 3])).tolist() == [False, False, True]
    codes = np.array([int(CF.LESS), int(CF.GREATER), int(CF.ALWAYS)])
    assert stencil_test(codes, 2, np.array([3, 3, 0])).tolist() == [True, False, True]


def test_stencil_fail_depth_fail_pass_ops_select_by_outcome():
    ds = DepthStencilTarget.create("D24_UNORM_S8_UINT", 3, 1, depth=0.5)
    ds.stencil[0] = [0, 1, 1]
    st = OutputMergerState(stencil_ref=1, depth_stencil=DepthStencilDesc(
        stencil_enable=True,
        front_face=DepthStencilOpDesc(stencil_fail_op="replace", stencil_depth_fail_op="incr",
                                      stencil_pass_op="zero", stencil_func="equal")))
    # pixel 0: stencil fails; pixel 1: stencil passes, depth fails; pixel 2: both pass
    r = merge([], ds, frags([0, 1, 2], [0, 0, 0], [0.25, 0.75, 0.25]), st)
    assert ds.stencil[0].tolist() == [1, 2, 0]
    assert r.stencil_passed.tolist() == [False, True, True]
    assert r.depth_passed.tolist() == [True, False, True]
    assert r.depth_written.tolist() == [False, False, True]     # needs both tests passed
    q = quantize_depth("D24_UNORM_S8_UINT", F32(0.5))
    assert ds.depth[0, 0] == q and ds.depth[0, 2] == quantize_depth("D24_UNORM_S8_UINT", F32(0.25))


def test_stencil_front_and_back_face_ops_by_sv_isfrontface():
    ds = DepthStencilTarget.create("D32_FLOAT_S8X24_UINT", 4, 1, stencil=0)
    ds.stencil[0] = [255, 255, 0, 0]
    st = OutputMergerState(depth_stencil=DepthStencilDesc(
        stencil_enable=True,
        front_face=DepthStencilOpDesc(stencil_pass_op="incr"),
        back_face=DepthStencilOpDesc(stencil_pass_op="decr_sat")))
    f = frags([0, 1, 2, 3], [0] * 4, [0.5] * 4,
              front_face=np.array([True, False, True, False]))
    merge([], ds, f, st)
    assert ds.stencil[0].tolist() == [0, 254, 1, 0]     # front INCR wraps, back DECR_SAT saturates


def test_stencil_back_face_func_is_used_for_back_faces():
    ds = DepthStencilTarget.create("D24_UNORM_S8_UINT", 2, 1)
    st = OutputMergerState(depth_stencil=DepthStencilDesc(
        stencil_enable=True,
        front_face=DepthStencilOpDesc(stencil_func="never"),
        back_face=DepthStencilOpDesc(stencil_func="always")))
    r = merge([], ds, frags([0, 1], [0, 0], [0.5, 0.5], front_face=np.array([True, False])), st)
    assert r.stencil_passed.tolist() == [False, True]


def test_stencil_masked_shadow_volume_counting():
    """Several fragments per pixel in order: depth fail INCR (back) / DECR (front), z-fail."""
    ds = DepthStencilTarget.create("D24_UNORM_S8_UINT", 1, 1, depth=0.5)
    st = OutputMergerState(depth_stencil=DepthStencilDesc(
        depth_write_mask="zero", stencil_enable=True,
        front_face=DepthStencilOpDesc(stencil_depth_fail_op="decr"),
        back_face=DepthStencilOpDesc(stencil_depth_fail_op="incr")))
    f = frags([0] * 4, [0] * 4, [0.6, 0.7, 0.8, 0.3],
              front_face=np.array([False, False, True, False]))
    merge([], ds, f, st)
    assert ds.stencil[0, 0] == 1                          # +1 +1 -1, the last passes depth


# ============================================================================================
# 17.1 blend factors and ops, 17.5 precision
# ============================================================================================

SRC = np.array([[0.8, 0.6, 0.4, 0.75]], F32)
DST = np.array([[0.25, 0.5, 0.75, 0.375]], F32)
SRC1 = np.array([[0.5, 0.25, 0.75, 0.125]], F32)
FACTOR = (0.1, 0.2, 0.3, 0.4)

# the factor each D3D11_BLEND gives for SRC, DST, SRC1, FACTOR: (rgb, alpha); alpha None where
# the factor is a color factor, invalid for the alpha channel (17.2)
FACTORS = {
    Blend.ZERO: ((0, 0, 0), 0),
    Blend.ONE: ((1, 1, 1), 1),
    Blend.SRC_COLOR: ((0.8, 0.6, 0.4), None),
    Blend.INV_SRC_COLOR: ((0.2, 0.4, 0.6), None),
    Blend.SRC_ALPHA: ((0.75,) * 3, 0.75),
    Blend.INV_SRC_ALPHA: ((0.25,) * 3, 0.25),
    Blend.DEST_ALPHA: ((0.375,) * 3, 0.375),
    Blend.INV_DEST_ALPHA: ((0.625,) * 3, 0.625),
    Blend.DEST_COLOR: ((0.25, 0.5, 0.75), None),
    Blend.INV_DEST_COLOR: ((0.75, 0.5, 0.25), None),
    Blend.SRC_ALPHA_SAT: ((0.625,) * 3, 1.0),      # f = min(As 0.75, 1 - Ad 0.625); alpha 1
    Blend.BLEND_FACTOR: ((0.1, 0.2, 0.3), 0.4),
    Blend.INV_BLEND_FACTOR: ((0.9, 0.8, 0.7), 0.6),
    Blend.SRC1_COLOR: ((0.5, 0.25, 0.75), None),
    Blend.INV_SRC1_COLOR: ((0.5, 0.75, 0.25), None),
    Blend.SRC1_ALPHA: ((0.125,) * 3, 0.125),
    Blend.INV_SRC1_ALPHA: ((0.875,) * 3, 0.875),
}


def test_every_d3d11_blend_factor_is_covered():
    assert set(FACTORS) == set(Blend)


@pytest.mark.parametrize("factor", list(FACTORS), ids=lambda b: b.name)
def test_blend_factor_as_src_blend_17_1(factor):
    rgb, a = FACTORS[factor]
    desc = rt_blend(src_blend=factor, dest_blend=Blend.ZERO,
                    src_blend_alpha=factor if a is not None else Blend.ONE,
                    dest_blend_alpha=Blend.ZERO)
    out = blend(SRC, DST, desc, FACTOR, SRC1)
    np.testing.assert_allclose(out[0, :3], SRC[0, :3] * np.array(rgb, F32), rtol=1e-6, atol=1e-7)
    np.testing.assert_allclose(out[0, 3], SRC[0, 3] * (a if a is not None else 1), rtol=1e-6)


@pytest.mark.parametrize("factor", list(FACTORS), ids=lambda b: b.name)
def test_blend_factor_as_dest_blend_17_1(factor):
    rgb, a = FACTORS[factor]
    desc = rt_blend(src_blend=Blend.ZERO, dest_blend=factor, src_blend_alpha=Blend.ZERO,
                    dest_blend_alpha=factor if a is not None else Blend.ONE)
    out = blend(SRC, DST, desc, FACTOR, SRC1)
    np.testing.assert_allclose(out[0, :3], DST[0, :3] * np.array(rgb, F32), rtol=1e-6, atol=1e-7)
    np.testing.assert_allclose(out[0, 3], DST[0, 3] * (a if a is not None else 1), rtol=1e-6)


@pytest.mark.parametrize("op, expected", [
    (BlendOp.ADD, [1.05, 1.1, 1.15, 1.125]),
    (BlendOp.SUBTRACT, [0.55, 0.1, -0.35, 0.375]),
    (BlendOp.REV_SUBTRACT, [-0.55, -0.1, 0.35, -0.375]),
    (BlendOp.MIN, [0.25, 0.5, 0.4, 0.375]),
    (BlendOp.MAX, [0.8, 0.6, 0.75, 0.75]),
])
def test_blend_ops_17_1(op, expected):
    desc = rt_blend(src_blend="one", dest_blend="one", blend_op=op, src_blend_alpha="one",
                    dest_blend_alpha="one", blend_op_alpha=op)
    np.testing.assert_allclose(blend(SRC, DST, desc)[0], expected, rtol=1e-6)


@pytest.mark.parametrize("op", [BlendOp.MIN, BlendOp.MAX])
def test_min_max_ignore_blend_factors_17_1(op):
    desc = rt_blend(src_blend="zero", dest_blend="inv_src_alpha", blend_op=op,
                    src_blend_alpha="zero", dest_blend_alpha="zero", blend_op_alpha=op)
    fn = np.minimum if op is BlendOp.MIN else np.maximum
    np.testing.assert_array_equal(blend(SRC, DST, desc)[0], fn(SRC, DST)[0])


def test_min_max_nan_operand_gives_the_other_like_the_min_max_instructions():
    s = np.array([[np.nan, 0.5, 0.5, 0.5]], F32)
    desc = rt_blend(blend_op="min", blend_op_alpha="max")
    assert blend(s, DST, desc)[0].tolist()[:2] == [0.25, 0.5]


def test_separate_alpha_factors_apply_to_alpha_only():
    desc = rt_blend(src_blend="zero", dest_blend="one", src_blend_alpha="one",
                    dest_blend_alpha="zero")
    out = blend(SRC, DST, desc)[0]
    assert out[:3].tolist() == DST[0, :3].tolist() and out[3] == SRC[0, 3]


def test_blend_disabled_passes_the_source_through():
    np.testing.assert_array_equal(blend(SRC, DST, RenderTargetBlendDesc(src_blend="zero")), SRC)


def test_dual_source_factor_needs_src1_17_6():
    with pytest.raises(ValueError, match="SV_Target1"):
        blend(SRC, DST, rt_blend(dest_blend="src1_color"))


def test_nan_propagates_through_zero_weights_17_5():
    s = np.array([[np.nan, 1, 1, 1]], F32)
    out = blend(s, DST, rt_blend(src_blend="zero", dest_blend="one"))
    assert np.isnan(out[0, 0])


def test_signed_zero_is_propagated_17_5():
    s = np.array([[-0.0, 0, 0, 0]], F32)
    d = np.array([[-0.0, 0, 0, 0]], F32)
    out = blend(s, d, rt_blend(src_blend="one", dest_blend="one"))
    assert np.signbit(out[0, 0])


def test_float32_denormals_flush_to_signed_zero_3_1():
    tiny = np.float32(1e-39)                                   # a float32 denormal
    s = np.array([[tiny, -tiny, 1, 1]], F32)
    d = np.array([[-0.0, -0.0, 0, 0]], F32)
    out = blend(s, d, rt_blend(src_blend="one", dest_blend="one"))
    # tiny -> +0, then +0 + -0 = +0; -tiny -> -0, then -0 + -0 = -0
    assert out[0, 0] == 0 and not np.signbit(out[0, 0])
    assert out[0, 1] == 0 and np.signbit(out[0, 1])


def test_blend_range_per_format_17_5():
    assert blend_range(Format.R8G8B8A8_UNORM) == (0.0, 1.0)
    assert blend_range(Format.R8G8B8A8_UNORM_SRGB) == (0.0, 1.0)
    assert blend_range(Format.R16G16_SNORM) == (-1.0, 1.0)
    assert blend_range(Format.R16G16B16A16_FLOAT) == (-np.inf, np.inf)
    assert blend_range(Format.R8G8_UNORM) == (0.0, 1.0)     # missing B, A clamp like R, G


def test_source_values_are_clamped_to_the_unorm_range_before_blending_17_5():
    s = np.array([[2.0, 0, 0, 1]], F32)
    d = np.array([[0.5, 0, 0, 1]], F32)
    desc = rt_blend(src_blend="one", dest_blend="one", blend_op="subtract")
    assert blend(s, d, desc, format="R8G8B8A8_UNORM")[0, 0] == 0.5      # clamp(2) - 0.5
    assert blend(s, d, desc, format="R32G32B32A32_FLOAT")[0, 0] == 1.5   # float: no clamp


def test_blend_factor_is_clamped_to_the_target_range_17_5():
    s = np.array([[0.5, 0.5, 0.5, 0.5]], F32)
    desc = rt_blend(src_blend="blend_factor", dest_blend="zero")
    bf = (2.0, -1.0, 0.5, 1.0)
    np.testing.assert_array_equal(blend(s, DST, desc, bf, format="R8G8B8A8_UNORM")[0, :3],
                                  [0.5, 0.0, 0.25])
    np.testing.assert_array_equal(blend(s, DST, desc, bf, format="R16G16B16A16_FLOAT")[0, :3],
                                  [1.0, -0.5, 0.25])


def test_snorm_intermediate_one_minus_x_is_not_clamped_17_5():
    # SNORM: As = -0.5 gives INV_SRC_ALPHA = 1.5 (not clamped); the stored 0.5 is code 64
    # (64/127), and 64/127 * 1.5 * 127 = 96 (a factor clamped to 1 would leave 64)
    t = ColorTarget(encode("R8G8B8A8_SNORM", np.array([[[0.5, 0, 0, 0]]], F32)), "R8G8B8A8_SNORM")
    st = om(rt_blend(src_blend="zero", dest_blend="inv_src_alpha"))
    merge([t], None, frags([0], [0], [0.5], [[[0, 0, 0, -0.5]]]), st)
    assert t.data[0, 0, 0].view(np.int8) == 96


def test_result_is_clamped_to_the_target_range_after_blending_17_5():
    desc = rt_blend(src_blend="one", dest_blend="one")
    out = blend(np.array([[0.75, 0, 0, 1]], F32), np.array([[0.75, 0, 0, 1]], F32), desc,
                format="R8G8B8A8_UNORM")
    assert out[0, 0] == 1.0


# ============================================================================================
# Blending through merge: format conversion, write masks, MRT, dual source
# ============================================================================================

ALPHA_BLEND = rt_blend(src_blend="src_alpha", dest_blend="inv_src_alpha", blend_op="add",
                       src_blend_alpha="one", dest_blend_alpha="zero", blend_op_alpha="add")


def test_classic_src_alpha_inv_src_alpha_over_an_opaque_background():
    """The book's transparency state: red at alpha 0.5 over opaque blue."""
    t = ColorTarget.create("R8G8B8A8_UNORM", 1, 1, (0, 0, 1, 1))
    merge([t], None, frags([0], [0], [0.5], [[[1, 0, 0, 0.5]]]), om(ALPHA_BLEND))
    assert t.data[0, 0].tolist() == [128, 0, 128, 128]        # 0.5 -> 128 (round half up)


def test_oit_resolve_one_src_alpha():
    """The book's OIT resolve: color + background * remaining transmittance (ONE, SRC_ALPHA)."""
    t = ColorTarget(np.array([[[51, 102, 153, 255]]], np.uint8), "R8G8B8A8_UNORM")
    st = om(rt_blend(src_blend="one", dest_blend="src_alpha", src_blend_alpha="one",
                     dest_blend_alpha="src_alpha"))
    merge([t], None, frags([0], [0], [0.5], [[[0.3, 0.12, 0.05, 0.5]]]), st)
    # r 0.3 + 0.2 * 0.5 = 0.4 -> 102; g 0.12 + 0.2 = 0.32 -> 82; b 0.05 + 0.3 = 0.35 -> 89;
    # a 0.5 + 1 * 0.5 = 1 -> 255
    assert t.data[0, 0].tolist() == [102, 82, 89, 255]


def test_unorm_blend_result_half_rounds_to_128_and_round_trips():
    t = ColorTarget.create("R8G8B8A8_UNORM", 1, 1, (0, 0, 0, 0))
    st = om(rt_blend(src_blend="src_alpha", dest_blend="zero", src_blend_alpha="one"))
    merge([t], None, frags([0], [0], [0.5], [[[1, 1, 1, 0.5]]]), st)
    assert t.data[0, 0].tolist() == [128, 128, 128, 128]
    # an ONE/ZERO blend of the decoded texel writes back the same bytes
    before = t.data.copy()
    dst = decode("R8G8B8A8_UNORM", before[0])
    merge([t], None, PixelFragments(x=[0], y=[0], z=[0.5], colors=[dst]),
          om(rt_blend()))
    np.testing.assert_array_equal(t.data, before)


def test_unorm_conversion_nan_becomes_zero():
    t = ColorTarget.create("R8G8B8A8_UNORM", 1, 1, (1, 1, 1, 1))
    merge([t], None, frags([0], [0], [0.5], [[[np.nan, 0.5, 2.0, -1.0]]]))
    assert t.data[0, 0].tolist() == [0, 128, 255, 0]


def test_float32_target_stores_blended_nan_17_5():
    t = ColorTarget.create("R32G32B32A32_FLOAT", 1, 1, (0.5, 0.5, 0.5, 0.5))
    merge([t], None, frags([0], [0], [0.5], [[[np.nan, 0, 0, 0]]]),
          om(rt_blend(src_blend="zero", dest_blend="one")))
    assert np.isnan(t.decoded()[0, 0, 0])


def test_srgb_target_blends_in_linear_space_17_4():
    t = ColorTarget(np.array([[[188, 188, 188, 255]]], np.uint8), "R8G8B8A8_UNORM_SRGB")
    linear = SRGB_TO_FLOAT_TABLE[188]
    merge([t], None, frags([0], [0], [0.5], [[[0, 0, 0, 0.5]]]), om(ALPHA_BLEND))
    expected = encode("R8G8B8A8_UNORM_SRGB", np.array([[linear * F32(0.5)] * 3 + [0.5]], F32))
    assert t.data[0, 0].tolist() == expected[0].tolist()
    assert t.data[0, 0, 0] != 94                               # not 188 * 0.5 in sRGB space
    assert 130 < t.data[0, 0, 0] < 145


def test_srgb_target_unblended_write_converts_linear_to_srgb():
    t = ColorTarget.create("B8G8R8A8_UNORM_SRGB", 1, 1)
    merge([t], None, frags([0], [0], [0.5], [[[0.5, 0, 0, 1]]]))
    assert t.decoded()[0, 0, 0] == SRGB_TO_FLOAT_TABLE[188]
    assert t.data[0, 0].tolist() == [0, 0, 188, 255]          # BGRA byte order, alpha linear


def test_write_mask_limits_writes_only_17_15():
    t = ColorTarget(np.array([[[10, 20, 30, 40]]], np.uint8), "R8G8B8A8_UNORM")
    st = om(RenderTargetBlendDesc(render_target_write_mask="red|alpha"))
    r = merge([t], None, frags([0], [0], [0.5], [[[1, 1, 1, 1]]]), st)
    assert t.data[0, 0].tolist() == [255, 20, 30, 255] and r.written.all()


def test_write_mask_zero_writes_nothing():
    t = ColorTarget(np.array([[[10, 20, 30, 40]]], np.uint8), "R8G8B8A8_UNORM")
    r = merge([t], None, frags([0], [0], [0.5], [[[1, 1, 1, 1]]]),
              om(RenderTargetBlendDesc(render_target_write_mask=0)))
    assert t.data[0, 0].tolist() == [10, 20, 30, 40]
    assert r.passed.all() and not r.written.any()


def test_write_mask_does_not_limit_what_blending_reads_17_15():
    t = ColorTarget(np.array([[[0, 0, 0, 255]]], np.uint8), "R8G8B8A8_UNORM")
    st = om(rt_blend(src_blend="dest_alpha", dest_blend="zero", render_target_write_mask="red"))
    merge([t], None, frags([0], [0], [0.5], [[[0.5, 0.5, 0.5, 0.5]]]), st)
    assert t.data[0, 0].tolist() == [128, 0, 0, 255]


def test_write_mask_keeps_unwritten_channels_bit_exact():
    # SNORM -128 (0x80) and -127 both decode to -1.0; a masked-out channel must keep 0x80
    old = np.array([[[0x10, 0x80, 0x80, 0x7F]]], np.uint8)
    t2 = ColorTarget(old.copy(), "R8G8B8A8_SNORM")
    merge([t2], None, frags([0], [0], [0.5], [[[1, 1, 1, 1]]]),
          om(RenderTargetBlendDesc(render_target_write_mask="red")))
    assert t2.data[0, 0].tolist() == [0x7F, 0x80, 0x80, 0x7F]


def test_apply_write_mask_on_packed_formats():
    old = encode("R10G10B10A2_UNORM", np.array([[0, 1, 0, 1]], F32))
    new = encode("R10G10B10A2_UNORM", np.array([[1, 0, 1, 0]], F32))
    out = apply_write_mask(old, new, "R10G10B10A2_UNORM", ColorWriteEnable.RED)
    assert decode("R10G10B10A2_UNORM", out)[0].tolist() == [1, 1, 0, 1]
    # B8G8R8X8: the X byte is never written
    old = np.array([[1, 2, 3, 99]], np.uint8)
    assert apply_write_mask(old, np.zeros((1, 4), np.uint8), "B8G8R8X8_UNORM", 15).tolist() == [
        [0, 0, 0, 99]]


def test_mrt_with_independent_blend_17_3():
    a = ColorTarget.create("R8G8B8A8_UNORM", 1, 1, (0.25, 0.25, 0.25, 0.25))
    b = ColorTarget.create("R8G8B8A8_UNORM", 1, 1, (0.25, 0.25, 0.25, 0.25))
    add = rt_blend(src_blend="one", dest_blend="one", src_blend_alpha="one", dest_blend_alpha="one")
    src = [[[0.5, 0.5, 0.5, 0.5]]]
    st = OutputMergerState(blend=BlendDesc(independent_blend_enable=True,
                                           render_target=[add, RenderTargetBlendDesc()]))
    merge([a, b], None, frags([0], [0], [0.5], src + src), st)
    assert a.data[0, 0].tolist() == [191] * 4          # 64/255 + 0.5 -> 191
    assert b.data[0, 0].tolist() == [128] * 4          # no blending
    # without independent blend, entry 0 drives both
    a2 = ColorTarget.create("R8G8B8A8_UNORM", 1, 1, (0.25,) * 4)
    b2 = ColorTarget.create("R8G8B8A8_UNORM", 1, 1, (0.25,) * 4)
    merge([a2, b2], None, frags([0], [0], [0.5], src + src),
          OutputMergerState(blend=BlendDesc(render_target=[add, RenderTargetBlendDesc()])))
    assert a2.data[0, 0].tolist() == b2.data[0, 0].tolist() == [191] * 4


def test_mrt_mixed_formats_clamp_per_target_17_5():
    u = ColorTarget.create("R8G8B8A8_UNORM", 1, 1)
    f = ColorTarget.create("R16G16B16A16_FLOAT", 1, 1)
    st = om(rt_blend(src_blend="one", dest_blend="one"))
    merge([u, f], None, frags([0], [0], [0.5], [[[3, -2, 0.5, 1]], [[3, -2, 0.5, 1]]]), st)
    assert u.data[0, 0].tolist() == [255, 0, 128, 255]
    assert f.decoded()[0, 0].tolist() == [3, -2, 0.5, 1]


def test_slot_without_shader_output_is_not_modified_16_9_1():
    a = ColorTarget.create("R8_UNORM", 1, 1, (0.2, 0, 0, 0))
    b = ColorTarget.create("R8_UNORM", 1, 1, (0.2, 0, 0, 0))
    r = merge([a, b], None, frags([0], [0], [0.5], [None, [[1.0]]]))
    assert a.data[0, 0, 0] == 51 and b.data[0, 0, 0] == 255
    assert r.color_written.tolist() == [[False, True]]


def test_dual_source_color_blending_uses_o1_17_6():
    t = ColorTarget(np.array([[[128, 128, 128, 255]]], np.uint8), "R8G8B8A8_UNORM")
    st = om(rt_blend(src_blend="one", dest_blend="src1_color", src_blend_alpha="one",
                     dest_blend_alpha="zero"))
    merge([t], None, frags([0], [0], [0.5], [[[0.25, 0, 0, 1]], [[0.5, 1, 0, 0]]]), st)
    d = 128 / 255
    assert t.data[0, 0].tolist() == [round((0.25 + d * 0.5) * 255), 128, 0, 255]


def test_dual_source_with_a_target_above_slot_0_is_error_377():
    t0 = ColorTarget.create("R8G8B8A8_UNORM", 1, 1)
    t1 = ColorTarget.create("R8G8B8A8_UNORM", 1, 1)
    st = om(rt_blend(dest_blend="src1_color"))
    f = frags([0], [0], [0.5], [[[1, 1, 1, 1]], [[1, 1, 1, 1]]])
    with pytest.raises(PipelineError, match="#377"):
        merge([t0, t1], None, f, st)
    merge([t0, t1], None, f, st, strict=False)
    assert t1.data[0, 0].tolist() == [0, 0, 0, 0]


def test_integer_target_does_not_blend_376():
    t = ColorTarget.create("R8G8B8A8_UINT", 1, 1)
    f = PixelFragments(x=[0], y=[0], z=[0.5], colors=[np.array([[300, 7, 0, 1]], np.uint32)])
    st = om(rt_blend(src_blend="one", dest_blend="one"))
    with pytest.raises(PipelineError, match="#376: DEVICE_DRAW_OM_RENDER_TARGET_DOES_NOT_SUPPORT"):
        merge([t], None, f, st)
    merge([t], None, f, st, strict=False)
    merge([t], None, f, st, strict=False)                  # not accumulated: written as is
    assert t.data[0, 0].tolist() == [255, 7, 0, 1]         # 300 clamps to 255 (3.2.3.13)


def test_sint_target_clamps_and_reinterprets_mismatched_types():
    t = ColorTarget.create("R16G16_SINT", 1, 1)
    merge([t], None, PixelFragments(x=[0], y=[0], z=[0.5],
                                    colors=[np.array([[-40000, 5]], np.int32)]))
    assert t.decoded()[0, 0, :2].tolist() == [-32768, 5]
    # float outputs to an integer target: the register's bits are read as an integer
    assert encode_output("R32_UINT", np.array([[1.0]], F32)).view(np.uint32)[0, 0] == 0x3F800000


def test_r11g11b10_destination_alpha_reads_one_19_3_4():
    t = ColorTarget.create("R11G11B10_FLOAT", 1, 1, (0.5, 0.5, 0.5, 0))
    st = om(rt_blend(src_blend="zero", dest_blend="dest_alpha"))
    merge([t], None, frags([0], [0], [0.5], [[[1, 1, 1, 1]]]), st)
    assert t.decoded()[0, 0, :3].tolist() == [0.5, 0.5, 0.5]


def test_float16_target_result_rounds_to_zero():
    t = ColorTarget.create("R16_FLOAT", 1, 1)
    merge([t], None, frags([0], [0], [0.5], [[[70000.0]]]))
    assert t.decoded()[0, 0, 0] == 65504.0                 # 3.2.2: round to zero, no INF


# ============================================================================================
# Coverage: SampleMask, SV_Coverage, alpha-to-coverage (17.17, 16.9.4, 17.18)
# ============================================================================================


def test_sample_mask_bit_0_masks_single_sample_rendering_17_17():
    t = ColorTarget.create("R8_UNORM", 1, 1)
    ds = DepthStencilTarget.create("D32_FLOAT", 1, 1)
    r = merge([t], ds, frags([0], [0], [0.5], [[[1.0]]]), OutputMergerState(sample_mask=0xFFFFFFFE))
    assert not r.tested.any() and t.data[0, 0, 0] == 0 and ds.depth[0, 0] == 1.0


def test_sv_coverage_bit_0_masks_the_fragment_16_9_4():
    t = ColorTarget.create("R8_UNORM", 2, 1)
    r = merge([t], None, frags([0, 1], [0, 0], [0.5, 0.5], [[[1.0], [1.0]]],
                               coverage_out=np.array([0, 1], np.uint32)))
    assert r.tested.tolist() == [False, True] and t.data[0, :, 0].tolist() == [0, 255]


def test_alpha_to_coverage_single_sample_17_18():
    t = ColorTarget.create("R8G8B8A8_UNORM", 4, 1)
    ds = DepthStencilTarget.create("D32_FLOAT", 4, 1)
    st = OutputMergerState(blend=BlendDesc(alpha_to_coverage_enable=True))
    alphas = [0.0, 0.3, 0.7, np.nan]
    r = merge([t], ds, frags([0, 1, 2, 3], [0] * 4, [0.5] * 4, [[[1, 1, 1, a] for a in alphas]]),
              st)
    assert r.tested.tolist() == [False, False, True, False]
    assert ds.depth[0].tolist() == [1.0, 1.0, 0.5, 1.0]        # masked samples write no depth
    # SV_Coverage written: alpha-to-coverage is off (17.18)
    r2 = merge([t], None, frags([0], [0], [0.5], [[[1, 1, 1, 0.0]]],
                                coverage_out=np.array([1], np.uint32)), st)
    assert r2.tested.all()


def test_helper_and_discarded_lanes_do_nothing():
    t = ColorTarget.create("R8_UNORM", 1, 1)
    ds = DepthStencilTarget.create("D24_UNORM_S8_UINT", 1, 1)
    st = OutputMergerState(depth_stencil=DepthStencilDesc(
        stencil_enable=True, front_face=DepthStencilOpDesc(stencil_pass_op="incr")))
    r = merge([t], ds, frags([0], [0], [0.5], [[[1.0]]], covered=np.array([False])), st)
    assert not r.tested.any() and r.layer[0] == -1
    assert t.data[0, 0, 0] == 0 and ds.stencil[0, 0] == 0 and ds.depth[0, 0] == 1.0


# ============================================================================================
# Rasterization order: layers equal the serial order (4.2 rasterization order)
# ============================================================================================


def test_rasterization_layers_one_fragment_per_pixel_in_order():
    x = np.array([0, 1, 0, 0, 1])
    y = np.zeros(5, int)
    order = np.array([5, 1, 3, 9, 0])
    layers = list(rasterization_layers(x, y, order, np.ones(5, bool), 2))
    assert [sorted(lay.tolist()) for lay in layers] == [[2, 4], [0, 1], [3]]


def _serial_reference(rt: ColorTarget, ds: DepthStencilTarget, fr: PixelFragments,
                      st: OutputMergerState):
    """The fragments one at a time, in rasterization order, with the same primitives."""
    data, depth, sten = rt.data.copy(), ds.depth.copy(), ds.stencil.copy() \
        if ds.stencil is not None else None
    n = len(fr)
    dpass, spass, written = np.zeros(n, bool), np.zeros(n, bool), np.zeros(n, bool)
    d = st.depth_stencil
    rtd = st.blend.for_slot(0)
    z = fr.depth_out if fr.depth_out is not None else fr.z
    for i in np.argsort(fr.order, kind="stable"):
        if not fr.covered[i]:
            continue
        y, x = fr.y[i], fr.x[i]
        zq = prepare_depth(z[i:i + 1], ds.format, st.min_depth, st.max_depth)[0]
        dp = bool(d.depth_func.apply(zq, depth[y, x])) if d.depth_enable else True
        sp = True
        if d.stencil_enable and sten is not None:
            face = d.face(bool(fr.front_face[i]))
            sp = bool(stencil_test(face.stencil_func, st.stencil_ref, sten[y, x],
                                   d.stencil_read_mask))
            sten[y, x] = stencil_update(face.op_for(sp, dp), sten[y, x], st.stencil_ref,
                                        d.stencil_write_mask)
        dpass[i], spass[i] = dp, sp
        if not (dp and sp):
            continue
        if d.depth_enable and d.depth_write_mask is DepthWriteMask.ALL:
            depth[y, x] = zq
        src = np.asarray(fr.colors[0][i:i + 1], F32)
        old = data[y, x][None]
        out = blend(src, decode(rt.format, old), rtd, st.blend_factor, format=rt.format)
        data[y, x] = apply_write_mask(old, encode(rt.format, out), rt.format,
                                      rtd.render_target_write_mask)[0]
        written[i] = True
    return data, depth, sten, dpass, spass, written


@pytest.mark.parametrize("rt_format, ds_format, blend_rt, use_depth_out", [
    ("R8G8B8A8_UNORM", "D24_UNORM_S8_UINT", ALPHA_BLEND, False),
    ("R16G16B16A16_FLOAT", "D16_UNORM",
     rt_blend(src_blend="one", dest_blend="one", src_blend_alpha="one", dest_blend_alpha="one",
              render_target_write_mask="rgb"), True),
    ("R8G8B8A8_UNORM_SRGB", "D32_FLOAT_S8X24_UINT",
     rt_blend(src_blend="src_alpha_sat", dest_blend="inv_src_color", blend_op="rev_subtract",
              src_blend_alpha="dest_alpha", dest_blend_alpha="one", blend_op_alpha="max"), False),
])
def test_layered_resolution_equals_serial_reference_random(rt_format, ds_format, blend_rt,
                                                           use_depth_out):
    rng = np.random.default_rng(1234)
    n, w, h = 2500, 7, 5
    rt = ColorTarget.create(rt_format, w, h, (0.2, 0.4, 0.6, 0.8))
    ds = DepthStencilTarget.create(ds_format, w, h, depth=0.9, stencil=128)
    st = OutputMergerState(
        stencil_ref=int(rng.integers(0, 256)),
        depth_stencil=DepthStencilDesc(
            depth_func=CF.LESS, stencil_enable=True, stencil_read_mask=0xF7,
            stencil_write_mask=0x7F,
            front_face=DepthStencilOpDesc("invert", "decr", "incr_sat", "less_equal"),
            back_face=DepthStencilOpDesc("replace", "incr", "decr_sat", "greater")),
        blend=BlendDesc(render_target=blend_rt), blend_factor=(0.3, 0.6, 0.9, 0.5))
    # coarse depths so that ties (EQUAL after quantization) and reorderings both happen
    z = (rng.integers(0, 40, n) / 40).astype(F32)
    fr = PixelFragments(
        x=rng.integers(0, w, n), y=rng.integers(0, h, n), z=z,
        front_face=rng.random(n) < 0.6, covered=rng.random(n) < 0.9,
        order=rng.permutation(n) * 3 + 7,
        colors=[rng.random((n, 4)).astype(F32) * 1.2 - 0.1],
        depth_out=(z * F32(0.97) + F32(0.01)) if use_depth_out else None)
    ref_data, ref_depth, ref_sten, dpass, spass, written = _serial_reference(rt, ds, fr, st)
    r = merge([rt], ds, fr, st)
    np.testing.assert_array_equal(rt.data, ref_data)
    np.testing.assert_array_equal(ds.depth, ref_depth)
    np.testing.assert_array_equal(ds.stencil, ref_sten)
    np.testing.assert_array_equal(r.depth_passed, dpass)
    np.testing.assert_array_equal(r.stencil_passed, spass)
    np.testing.assert_array_equal(r.written, written)
    assert r.layer.max() > 50                      # many fragments per pixel were resolved


# ============================================================================================
# Per-fragment outcomes (pixel history)
# ============================================================================================


def test_per_fragment_outcomes_and_before_after_values():
    rt = ColorTarget.create("R8G8B8A8_UNORM", 2, 1, (0, 0, 0, 1))
    ds = DepthStencilTarget.create("D16_UNORM", 2, 1, depth=0.5)
    f = frags([0, 0, 1, 1], [0] * 4, [0.25, 0.75, 0.5, 0.125],
              [[[1, 0, 0, 1], [0, 1, 0, 1], [0, 0, 1, 1], [1, 1, 1, 1]]],
              covered=np.array([True, True, True, False]))
    r = merge([rt], ds, f, record=True)
    assert r.tested.tolist() == [True, True, True, False]
    assert r.depth_passed.tolist() == [True, False, False, False]    # 0.5 LESS 0.5 fails
    assert r.passed.tolist() == [True, False, False, False]
    assert r.depth_written.tolist() == [True, False, False, False]
    assert r.written.tolist() == [True, False, False, False]
    assert r.color_written.shape == (4, 1)
    assert r.depth_before[0] == 32768 / 65535 and r.depth_after[0] == 16384 / 65535
    assert r.depth_before[1] == r.depth_after[1] == 16384 / 65535     # sees the first one's write
    assert r.color_before[0][0].tolist() == [0, 0, 0, 1]
    assert r.color_after[0][0].tolist() == [1, 0, 0, 1]
    assert np.isnan(r.color_before[0][1]).all() and np.isnan(r.depth_before[3])


# ============================================================================================
# 16.12.1 ForceEarlyDepthStencil
# ============================================================================================


def test_early_depth_stencil_then_merge_ignores_sv_depth_16_12_1():
    ds = DepthStencilTarget.create("D32_FLOAT", 2, 1, depth=0.5)
    rt = ColorTarget.create("R8_UNORM", 2, 1)
    f = frags([0, 1], [0, 0], [0.25, 0.75], [[[1.0], [1.0]]],
              depth_out=np.array([0.9, 0.1], F32))
    early = early_depth_stencil(ds, f)
    assert early.passed.tolist() == [True, False]
    assert ds.depth[0].tolist() == [0.25, 0.5]                 # interpolated z, not SV_Depth
    late = PixelFragments(x=f.x, y=f.y, z=f.z, covered=early.passed, colors=f.colors,
                          depth_out=f.depth_out)
    r = merge([rt], ds, late, depth_stencil_done=True)
    assert r.written.tolist() == [True, False]
    assert ds.depth[0].tolist() == [0.25, 0.5]
    assert rt.data[0, :, 0].tolist() == [255, 0]


# ============================================================================================
# Clears, buffers, fragments
# ============================================================================================


def test_clear_render_target_converts_per_format():
    t = ColorTarget.create("R8G8B8A8_UNORM", 2, 2, (0.5, 0.0, 1.0, 0.25))
    assert (t.data == np.array([128, 0, 255, 64], np.uint8)).all()
    s = ColorTarget.create("R8G8B8A8_UNORM_SRGB", 1, 1, (SRGB_TO_FLOAT_TABLE[188], 0, 0, 1))
    assert s.data[0, 0].tolist() == [188, 0, 0, 255]
    u = ColorTarget.create("R32G32_UINT", 1, 1, (3.7, -2.0, 0, 0))
    assert u.decoded()[0, 0, :2].tolist() == [3, 0]
    f = ColorTarget.create("R32_FLOAT", 1, 1, (1e-40, 0, 0, 0))
    assert f.decoded()[0, 0, 0] == 0.0                          # denormal flushed
    clear_render_target(t, (1, 1, 1, 1))
    assert (t.data == 255).all()


@pytest.mark.parametrize("fmt", ["R8_UNORM", "R8G8_UNORM", "R16G16B16A16_FLOAT", "R32G32B32_FLOAT",
                                 "R32G32B32A32_FLOAT", "B8G8R8A8_UNORM_SRGB"])
def test_clear_fills_every_texel_with_the_encoded_colour(fmt):
    # The word-per-texel fill equals the texel broadcast over the target, for 1- to 16-byte texels.
    color = (0.3, 0.6, 0.9, 0.5)
    t = ColorTarget.create(fmt, 5, 3)
    clear_render_target(t, color)
    texel = encode(fmt, np.asarray(color, F32)[None, :])[0]
    assert np.array_equal(t.data, np.broadcast_to(texel, t.data.shape))


def test_clear_depth_stencil_flags_and_range():
    ds = DepthStencilTarget.create("D24_UNORM_S8_UINT", 2, 1, depth=0.25, stencil=9)
    clear_depth_stencil(ds, ClearFlag.STENCIL, depth=1.0, stencil=0x1FF)
    assert ds.stencil[0].tolist() == [0xFF, 0xFF]
    assert ds.depth[0, 0] == quantize_depth("D24_UNORM_S8_UINT", F32(0.25))
    clear_depth_stencil(ds, ClearFlag.D3D11_CLEAR_DEPTH, depth=0.5)
    assert ds.depth[0, 0] == round(0.5 * (2**24 - 1)) / (2**24 - 1)
    with pytest.raises(PipelineError, match="between 0.0 and 1.0"):
        clear_depth_stencil(ds, ClearFlag.DEPTH, depth=1.5)


@pytest.mark.parametrize("fmt", ["D16_UNORM", "D24_UNORM_S8_UINT", "D32_FLOAT",
                                 "D32_FLOAT_S8X24_UINT"])
def test_depth_stencil_target_bytes_round_trip(fmt):
    rng = np.random.default_rng(5)
    depth = rng.random((3, 4)).astype(F32)
    stencil = rng.integers(0, 256, (3, 4))
    raw = encode_depth_stencil(fmt, depth, stencil)
    t = DepthStencilTarget.from_bytes(fmt, raw)
    np.testing.assert_array_equal(t.depth, quantize_depth(fmt, depth))
    if t.stencil is not None:
        np.testing.assert_array_equal(t.stencil, stencil)
    np.testing.assert_array_equal(t.to_bytes(), raw)


def test_targets_must_share_dimensions_17_14():
    with pytest.raises(PipelineError, match="same dimensions"):
        merge([ColorTarget.create("R8_UNORM", 2, 2)], DepthStencilTarget.create("D32_FLOAT", 3, 2),
              frags([0], [0], [0.5], [[[1.0]]]))


def test_fragments_outside_the_target_are_rejected():
    with pytest.raises(ValueError, match="outside"):
        merge([ColorTarget.create("R8_UNORM", 2, 2)], None, frags([2], [0], [0.5], [[[1.0]]]))


def test_pixel_fragments_from_rasterizer_quads():
    quads = SimpleNamespace(
        x=np.array([[0, 1, 0, 1]]), y=np.array([[0, 0, 1, 1]]),
        coverage=np.array([[True, False, True, True]]), front_face=np.array([False]),
        z=np.array([[0.1, 0.2, 0.3, 0.4]], F32))
    f = PixelFragments.from_quads(quads, [np.ones((4, 4), F32)], order_offset=10)
    assert f.covered.tolist() == [True, False, True, True]
    assert f.order.tolist() == [10, 11, 12, 13] and not f.front_face.any()
    t = ColorTarget.create("R8_UNORM", 2, 2)
    merge([t], None, f)
    assert t.data[..., 0].tolist() == [[255, 0], [255, 255]]


# --------------------------------------------------------------------------------------------
# Fast paths (no blending, full write mask, no stencil, record=False) equal the general path
# --------------------------------------------------------------------------------------------


def _fast_case(seed: int, fmt: str, ds_fmt: str | None, dup: bool, fortran: bool,
               every: bool = False):
    rng = np.random.default_rng(seed)
    w, h, n = 7, 5, 60
    if dup:
        x, y = rng.integers(0, w, n), rng.integers(0, h, n)
    else:
        p = rng.permutation(w * h)[:30]
        x, y, n = p % w, p // w, 30
    colors = rng.uniform(-0.2, 1.2, (n, 4)).astype(F32)
    if fortran:
        colors = np.asfortranarray(colors)
    fr = PixelFragments(x=x, y=y, z=rng.uniform(0, 1, n).astype(F32),
                        covered=(rng.uniform(size=n) < 0.9) | every, colors=[colors])
    t = ColorTarget.create(fmt, w, h, (0.25, 0.5, 0.75, 1.0))
    if "UNORM" in fmt:                                  # random bytes; float ones may be NaN
        t.data[...] = rng.integers(0, 256, t.data.shape, dtype=np.uint8)
    ds = None
    if ds_fmt is not None:
        ds = DepthStencilTarget.create(ds_fmt, w, h)
        ds.depth[...] = quantize_depth(ds_fmt, rng.uniform(0, 1, (h, w)).astype(F32))
    return fr, t, ds


@pytest.mark.parametrize("fmt", ["R8G8B8A8_UNORM", "B8G8R8X8_UNORM", "R16G16B16A16_FLOAT",
                                 "R32G32B32A32_FLOAT", "R10G10B10A2_UNORM"])
@pytest.mark.parametrize("ds_fmt", [None, "D32_FLOAT", "D24_UNORM_S8_UINT"])
@pytest.mark.parametrize("dup", [False, True])
@pytest.mark.parametrize("fortran", [False, True])
@pytest.mark.parametrize("depth", [DepthStencilDesc(), NO_DEPTH,
                                   DepthStencilDesc(depth_func="GREATER_EQUAL")])
@pytest.mark.parametrize("every", [False, True])        # True: every fragment covered, no gathers
def test_fast_paths_match_recording_path(fmt, ds_fmt, dup, fortran, depth, every):
    state = OutputMergerState(depth_stencil=depth)
    outs = []
    for record in (False, True):                        # record=True takes the general path
        fr, t, ds = _fast_case(7, fmt, ds_fmt, dup, fortran, every)
        res = merge([t], ds, fr, state, record=record)
        outs.append((t.data.copy(), None if ds is None else ds.depth.copy(), res))
    (d0, z0, r0), (d1, z1, r1) = outs
    assert np.array_equal(d0, d1)
    if z0 is not None:
        assert np.array_equal(z0, z1)
    for name in ("tested", "depth_passed", "stencil_passed", "passed", "depth_written",
                 "stencil_written", "color_written", "written", "layer"):
        assert np.array_equal(getattr(r0, name), getattr(r1, name)), name


def test_fast_path_overwrites_without_reading_destination():
    # Unique pixels, opaque, full mask: the bytes equal encode_output of the shader values.
    x = np.array([0, 1, 2, 0])
    y = np.array([0, 0, 0, 1])
    c = np.asfortranarray(np.array([[0.5, 0, 1, 1], [0.7, 2, -1, 0.25], [1, 1, 1, 1],
                                    [0.2, 0.4, 0.6, 0.8]], F32))
    t = ColorTarget.create("R8G8B8A8_UNORM", 3, 2, (0.1, 0.2, 0.3, 0.4))
    before = t.data.copy()
    res = merge([t], None, PixelFragments(x=x, y=y, z=np.zeros(4, F32), colors=[c]))
    assert np.array_equal(t.data[y, x], encode_output("R8G8B8A8_UNORM", c))
    assert np.array_equal(t.data[1, 1:], before[1, 1:])
    assert res.written.all() and (res.layer == 0).all()


def test_fast_depth_path_keeps_rasterization_order():
    # Two fragments at one pixel under LESS with D32: the nearer, later one wins; the first
    # one's depth is written first and then replaced (two layers).
    fr = PixelFragments(x=np.array([0, 0]), y=np.array([0, 0]),
                        z=np.array([0.5, 0.25], F32),
                        colors=[np.array([[1, 0, 0, 1], [0, 1, 0, 1]], F32)])
    t = ColorTarget.create("R8G8B8A8_UNORM", 1, 1)
    ds = DepthStencilTarget.create("D32_FLOAT", 1, 1)
    res = merge([t], ds, fr)
    assert res.layer.tolist() == [0, 1] and res.depth_written.tolist() == [True, True]
    assert t.data[0, 0].tolist() == [0, 255, 0, 255] and ds.depth[0, 0] == np.float32(0.25)
