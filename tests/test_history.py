"""Pixel history on the book's lessons: every event that touched a pixel, each fragment's
depth/stencil/blend outcome, exact against the replayed frame."""

from __future__ import annotations

import io
import json
from functools import cache

import numpy as np
import pytest

from hlslpy import tutorial as tut
from hlslpy.debug import history as hist
from hlslpy.debug.capture import Capture, CaptureError, capture, replay
from hlslpy.debug.history import pixel_history
from hlslpy.debug.pixel import trace_pixel
from hlslpy.pipeline.formats import Format, decode, encode
from hlslpy.pipeline.output_merger import stencil_update
from hlslpy.shader import Shader

W, H = 64, 48


@cache
def _lesson(lid: str, w: int = W, h: int = H) -> tuple[Capture, dict[str, np.ndarray]]:
    les = tut.lesson(lid)
    images: dict[str, np.ndarray] = {}
    cap = capture(lambda: images.update(les.render(width=w, height=h, time=1.0 if les.animated else 0.0)))
    return cap, images


def _draws(ph):
    return [ev for ev in ph.events if ev.kind == "draw"]


def _final_rtv0(ph):
    """The back buffer texel after the frame: the last draw's RTV0."""
    last = [t for ev in _draws(ph) for t in ev.texels if t.role == "RTV0"][-1]
    return ph.final()[(last.resource, last.slice)]


@pytest.mark.parametrize("lid", ["2.10", "2.11", "3.3", "4.2", "4.4b", "4.5"])
def test_the_history_final_texels_equal_the_replayed_frame_bit_for_bit(lid):
    cap, _ = _lesson(lid)
    r = replay(cap)
    for x, y in [(W // 2, H // 2), (10, 12), (40, 30)]:
        ph = pixel_history(cap, x, y)
        final = ph.final()
        assert final
        for (oid, sl), texel in final.items():
            tex = r.objects[oid]
            raw = tex.subresources[tex.subresource_index(0, sl)][y, x].tobytes()
            assert raw == texel.raw, f"lesson {lid} pixel ({x}, {y}) resource {oid} slice {sl}"
        # inside a draw each fragment starts from the texel the previous one left
        # (per render-target array slice: 4.4b draws the six cube faces at once)
        for ev in _draws(ph):
            for slot, sl in {(s, f.slice) for f in ev.fragments for s in f.targets}:
                chain = [f.targets[slot] for f in ev.fragments if slot in f.targets and f.slice == sl]
                for a, b in zip(chain, chain[1:], strict=False):
                    assert a.after == b.before
                tex = next(t for t in ev.texels if t.role == f"RTV{slot}" and t.slice == sl)
                assert chain[0].before == tex.before.color and chain[-1].after == tex.after.color


def test_two_faces_of_the_2_10_cube_at_one_pixel_show_the_depth_test_of_each():
    cap, images = _lesson("2.10", 80, 60)
    x, y = 40, 30
    ph = pixel_history(cap, x, y)
    (draw,) = _draws(ph)
    frags = draw.fragments
    assert len(frags) == 2                         # the front face and the face behind it
    near, far = frags
    assert near.primitive != far.primitive
    assert near.outcome == "written" and near.depth.passed and near.depth.write
    assert far.outcome == "depth test failed" and not far.depth.passed
    for f in frags:                                # the comparison really is LESS on these values
        assert f.depth.func == "LESS"
        assert f.depth.passed == (f.depth.fragment < f.depth.stored)
    assert far.depth.stored == near.depth.after == near.depth.fragment
    rendered = images["cube"][y, x]
    assert _final_rtv0(ph).raw[:3] == rendered[:3].tobytes()


def test_the_2_11_quad_shows_blend_inputs_factors_and_the_rendered_result():
    cap, images = _lesson("2.11")
    x, y = W // 2, H // 2
    ph = pixel_history(cap, x, y)
    blended = [f for f in ph.fragments if any(t.blend for t in f.targets.values())]
    assert len(blended) == 1
    f = blended[0]
    t = f.targets[0]
    b = t.blend
    assert (b.src_blend, b.dest_blend, b.op) == ("SRC_ALPHA", "INV_SRC_ALPHA", "ADD")
    src, dest = np.float32(b.src), np.float32(b.dest)
    assert np.array_equal(np.float32(b.src_factor)[:3], np.repeat(src[3], 3))
    assert np.array_equal(np.float32(b.dest_factor)[:3], np.repeat(np.float32(1) - src[3], 3))
    assert b.dest == t.before                      # the destination is the texel before
    # 17.1 in float32: src * SrcBlend + dest * DestBlend
    expect = src[:3] * np.float32(b.src_factor)[:3] + dest[:3] * np.float32(b.dest_factor)[:3]
    assert np.array_equal(np.float32(b.result)[:3], expect)
    stored = encode(Format.R8G8B8A8_UNORM, np.float32(b.result)[None])[0]
    assert tuple(decode(Format.R8G8B8A8_UNORM, stored)) == t.after
    assert stored[:3].tobytes() == images["transparent"][y, x][:3].tobytes()
    assert f.shader_out[0] == b.src                # UNORM range: the shader's output unclamped


def test_stencil_light_volumes_of_4_2_show_the_stencil_test_and_op():
    cap, _ = _lesson("4.2")
    ph = pixel_history(cap, W // 2, H // 2)
    tests = [f for f in ph.fragments if f.stencil is not None]
    assert tests
    ops = {f.stencil.op for f in tests}
    assert ops - {"KEEP"}                          # the volume passes change the stencil
    assert any(not f.stencil.passed for f in tests) and any(f.stencil.passed for f in tests)
    for f in tests:
        st = f.stencil
        assert st.after == int(stencil_update(st.op, st.stored, st.ref, st.write_mask))
        ok = (st.ref & st.read_mask, st.stored & st.read_mask)
        if st.func == "EQUAL":
            assert st.passed == (ok[0] == ok[1])
        if not st.passed:
            assert f.outcome == "stencil test failed"
    # the DSV texel of each event ends where its last fragment left the stencil
    for ev in _draws(ph):
        ds = [t for t in ev.texels if t.role == "DSV"]
        last = [f for f in ev.fragments if f.stencil is not None]
        if ds and last:
            assert ds[0].after.stencil == last[-1].stencil.after


def test_clears_show_up_with_the_cleared_values():
    cap, _ = _lesson("2.10")
    ph = pixel_history(cap, 3, 3)
    clears = [ev for ev in ph.events if ev.kind == "clear"]
    names = [ev.call for ev in clears]
    assert names[:2] == ["clear_render_target_view", "clear_depth_stencil_view"]
    rtv = clears[0].texels[0]
    assert rtv.role == "RTV" and rtv.after.color == (0.0, 0.0, 0.0, 1.0)
    dsv = clears[1].texels[0]
    assert dsv.role == "DSV" and dsv.after.depth == 1.0 and dsv.after.stencil == 0
    assert clears[0].label.startswith("ClearRenderTargetView(#")


def test_the_2_9_ellipse_discard_shows_a_discarded_fragment():
    cap, images = _lesson("2.9")
    inside_rect = (images["rectangle"][..., :3] != images["ellipse"][..., :3]).any(-1)
    y, x = (int(v) for v in np.argwhere(inside_rect)[0])
    ph = pixel_history(cap, x, y)
    rect, ellipse = _draws(ph)
    assert [f.outcome for f in rect.fragments] == ["written"]
    (f,) = ellipse.fragments
    assert f.discarded and f.outcome == "discarded" and not f.survived
    assert f.shader_out == {} and not f.targets[0].written
    assert f.targets[0].before == f.targets[0].after
    assert _final_rtv0(ph).raw[:3] == images["ellipse"][y, x][:3].tobytes()


def test_early_depth_stencil_fragments_of_the_4_5_oit_fill_and_their_uav_texel():
    cap, _ = _lesson("4.5")
    ph = pixel_history(cap, W // 2, H // 2)
    early = [f for f in ph.fragments if f.early_depth_stencil]
    assert early and all(f.depth is not None for f in early)
    heads = [t for ev in _draws(ph) for t in ev.texels if t.role.startswith("UAV")]
    assert any(t.before.raw != t.after.raw for t in heads)     # the head pointer at the pixel


def test_pixel_traces_say_whether_each_fragment_survived_depth_and_stencil():
    cap, _ = _lesson("2.10", 80, 60)
    draw = [e.id for e in cap.events if e.call.startswith("draw")][-1]
    pt = trace_pixel(cap, draw, 40, 30)
    real = [f for f in pt.fragments if f.covered]
    assert [f.survived for f in real] == [True, False]
    assert real[1].outcome.outcome == "depth test failed"
    assert all(f.survived is None for f in pt.fragments if not f.covered)


def test_only_the_pixels_fragments_are_recorded_and_the_capture_replays_once(monkeypatch):
    cap, _ = _lesson("2.11")
    x, y = W // 2, H // 2
    recorded, replays = [], []
    real_merge, real_replay = hist.merge, hist.replay

    def merge(targets, ds, fr, state, **kw):
        if kw.get("record"):
            recorded.append(len(fr))
            assert (fr.x == x).all() and (fr.y == y).all()
        return real_merge(targets, ds, fr, state, **kw)

    def replay_(*a, **kw):
        replays.append(1)
        return real_replay(*a, **kw)

    monkeypatch.setattr(hist, "merge", merge)
    monkeypatch.setattr(hist, "replay", replay_)
    pixel_history(cap, x, y)
    assert replays == [1] and recorded and max(recorded) <= 4


def test_cli_history_table_and_json(tmp_path, capsys):
    from hlslpy.cli import main

    assert main(["history", "2.11", "--pixel", "32,24", "--size", "64x48"]) == 0
    text = capsys.readouterr().out
    for word in ("ClearRenderTargetView", "DrawIndexed(4, 36, 0)", "SRC_ALPHA", "INV_SRC_ALPHA",
                 "depth test failed", "written", "< 1: pass", "→"):
        assert word in text, word
    path = tmp_path / "q.hlslcap"
    assert main(["capture", "2.11", "-o", str(path), "--size", "64x48"]) == 0
    capsys.readouterr()
    assert main(["history", str(path), "--pixel", "32,24", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["pixel"] == [32, 24]
    kinds = [e["kind"] for e in doc["events"]]
    assert kinds[:2] == ["clear", "clear"] and kinds.count("draw") == 2
    frag = doc["events"][-1]["fragments"][0]
    blend = frag["targets"]["0"]["blend"]
    assert blend["src_blend"] == "SRC_ALPHA" and len(blend["result"]) == 4
    assert frag["depth"]["func"] == "LESS" and frag["outcome"] == "written"
    assert frag["draw"] == "DrawIndexed(4, 36, 0)" and frag["event"] == doc["events"][-1]["id"]
    texel = doc["events"][-1]["texels"][0]
    assert texel["role"] == "RTV0" and len(bytes.fromhex(texel["after"]["raw"])) == 4


def test_cli_table_paints_colour_swatches():
    from rich.console import Console

    from hlslpy.debug.history_view import history_table

    cap, images = _lesson("2.11")
    x, y = W // 2, H // 2
    con = Console(record=True, force_terminal=True, color_system="truecolor", width=200)
    con.print(history_table(pixel_history(cap, x, y)))
    ansi = con.export_text(styles=True)
    assert "\x1b[48;2;0;0;0m" in ansi              # the clear colour (0, 0, 0) as a background
    r, g, b = (int(c) for c in images["transparent"][y, x][:3])
    assert f"\x1b[48;2;{r};{g};{b}m" in ansi        # the blended result, as rendered


def test_errors_name_the_pixel_the_event_and_the_argument(capsys):
    from hlslpy.cli import main

    cap, _ = _lesson("2.10")
    with pytest.raises(CaptureError, match=r"pixel \(64, 5\) lies outside every render target .*64x48"):
        pixel_history(cap, 64, 5)
    with pytest.raises(CaptureError, match="pixel x must be a non-negative integer, got -1"):
        pixel_history(cap, -1, 5)
    with pytest.raises(CaptureError, match=r"event 999 does not exist \(the capture has \d+ events"):
        pixel_history(cap, 1, 1, until=999)
    assert main(["history", "2.10", "--pixel", "900,5", "--size", "64x48"]) == 1
    assert "lies outside every render target" in capsys.readouterr().err
    assert main(["history", "2.10", "--pixel", "5", "--size", "64x48"]) == 2
    assert "--pixel '5': expected X,Y" in capsys.readouterr().err
    assert main(["history", "2.10", "--pixel", "1,1", "--size", "64x48", "--event", "999"]) == 1
    assert "event 999 does not exist" in capsys.readouterr().err


def test_cli_trace_says_what_became_of_each_fragment(capsys):
    from hlslpy.cli import main

    assert main(["trace", "2.10", "--pixel", "40,30", "--size", "80x60"]) == 0
    text = capsys.readouterr().out
    assert "— written" in text and "— depth test failed" in text
    assert main(["trace", "2.10", "--pixel", "40,30", "--size", "80x60", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    fates = [f["outcome"]["outcome"] for f in doc["fragments"] if f["covered"]]
    assert fates == ["written", "depth test failed"]


def test_history_until_an_event_matches_the_replay_up_to_it():
    cap, _ = _lesson("4.2")
    x, y = W // 2, H // 2
    full = pixel_history(cap, x, y)
    middle = _draws(full)[len(_draws(full)) // 2].id
    part = pixel_history(cap, x, y, until=middle)
    assert [e.id for e in part.events] == [e.id for e in full.events if e.id <= middle]
    r = replay(cap, until=middle)
    for (oid, sl), texel in part.final().items():
        tex = r.objects[oid]
        assert tex.subresources[tex.subresource_index(0, sl)][y, x].tobytes() == texel.raw


# --------------------------------------------------------------------------------------------
# UAV accesses of the pixel's invocations


def _oit_fill_fragments(ph):
    """The fill pass's fragments at the pixel that reached the shader, in rasterization order."""
    return [f for f in ph.fragments if f.uav]


def test_4_5_oit_fill_accesses_per_fragment_form_the_pixels_linked_list():
    """Appendix 9's fill at a pixel covered by the three squares: each invocation increments
    the node counter, exchanges its node index into the head pointer at its pixel (getting the
    previous fragment's node back) and stores the node there -- as the replayed buffer holds."""
    cap, _ = _lesson("4.5")
    x, y = W // 2, H // 2
    ph = pixel_history(cap, x, y)
    frags = _oit_fill_fragments(ph)
    assert len(frags) == 3 and len({f.event for f in frags}) == 3       # one per square's draw
    r = replay(cap)
    nodes = heads = None
    prev = 0xFFFFFFFF                                                 # ClearUnorderedAccessViewUint
    counters = []
    for f in frags:
        assert [a.kind for a in f.uav] == ["IncrementCounter", "atomic", "store"]
        inc, xchg, store = f.uav
        assert (inc.view, xchg.view, store.view) == ("fragmentsList", "headBuffer", "fragmentsList")
        assert inc.slot == store.slot == 2 and xchg.slot == 1           # uav_start_slot 1, u1/u2
        counters.append(inc.returned)
        # InterlockedExchange(headBuffer[upos], newHeadBufferValue, previosHeadBufferValue)
        assert xchg.op == "Exchange" and xchg.texel == (x, y) and xchg.value == inc.returned
        assert xchg.returned == xchg.before == prev and xchg.after == inc.returned
        # fragmentsList[newHeadBufferValue] = node, node.next = the previous head
        assert store.element == inc.returned and store.value["next"] == prev
        nodes = r.objects[store.resource].data.view(np.uint32).reshape(-1, 3)
        heads = r.objects[xchg.resource]
        assert [int(v) for v in nodes[store.element]] == [store.value[k] for k in
                                                          ("packedColor", "depthAndMatterial", "next")]
        assert store.after == store.value and store.before == {"packedColor": 0, "depthAndMatterial": 0,
                                                                "next": 0}
        prev = inc.returned
    # the counter hands out increasing values in rasterization order (other pixels' fragments
    # take the values in between)
    assert counters == sorted(counters) and len(set(counters)) == 3
    # the list as the resolve pass walks it: head -> last fragment's node -> ... -> 0xffffffff
    head = int(heads.subresources[0][y, x].view(np.uint32)[0])
    walk = []
    while head != 0xFFFFFFFF:
        walk.append(head)
        head = int(nodes[head][2])
    assert walk == counters[::-1]
    doc = json.loads(json.dumps(ph.to_json()))
    jf = [f for e in doc["events"] for f in e["fragments"] if f["uav"]]
    assert [a["kind"] for a in jf[1]["uav"]] == ["IncrementCounter", "atomic", "store"]
    assert jf[1]["uav"][1]["texel"] == [x, y] and jf[1]["uav"][1]["returned"] == counters[0]
    assert jf[1]["uav"][2]["value"]["next"] == counters[0]


def test_uav_attribution_survives_tiny_chunks(monkeypatch):
    """Shader.run re-splits pixel batches into chunks (65,536 lanes; 64 here, so the pixel's
    lanes fall in later chunks of every draw): the accesses found for the pixel are the same."""
    cap, _ = _lesson("4.5")
    x, y = W // 2 + 3, H // 2 - 2
    want = [(f.event, f.primitive, [a.to_json() for a in f.uav]) for f in pixel_history(cap, x, y).fragments]
    assert sum(len(u) for _, _, u in want) >= 6
    monkeypatch.setattr(Shader, "chunk_lanes", 64)
    got = [(f.event, f.primitive, [a.to_json() for a in f.uav]) for f in pixel_history(cap, x, y).fragments]
    assert got == want


_ACCESS_PS = r"""
struct Hit { uint prim; float2 pos; };
RWBuffer<uint> counts : register(u1);
RWByteAddressBuffer raw : register(u2);
RWTexture2D<float4> img : register(u3);
AppendStructuredBuffer<Hit> hits : register(u4);
ConsumeStructuredBuffer<uint> todo : register(u5);
RWStructuredBuffer<Hit> tally : register(u6);
float4 main(float4 pos : SV_Position, uint prim : SV_PrimitiveID) : SV_Target
{
    uint orig, bits;
    InterlockedAdd(counts[0], 5, orig);
    raw.Store2(8, uint2(prim, orig));
    img[uint2(pos.xy)] = float4(prim, orig, ddx(pos.x), 1);
    Hit h;
    h.prim = prim;
    h.pos = pos.xy;
    hits.Append(h);
    uint job = todo.Consume();
    InterlockedOr(tally[1].prim, 1u << (prim + job), bits);
    InterlockedMax(counts[9], job);
    return float4(1, 1, 1, 1);
}
"""


def _access_capture():
    """Two small triangles over pixel (2, 2) in one draw of an 8x8 target: two real invocations
    at (2, 2) and helper lanes at (3, 2), (2, 3), (3, 3) of their quad."""
    import hlslpy
    from hlslpy.pipeline.clip import Viewport
    from hlslpy.pipeline.resources import (
        BufferDesc,
        SubresourceData,
        Texture2DDesc,
        UnorderedAccessViewDesc,
    )
    from hlslpy.pipeline.states import RasterizerDesc

    def run():
        dev, ctx = hlslpy.create_device()
        rt = dev.create_texture2d(Texture2DDesc(8, 8, format="R8G8B8A8_UNORM", bind_flags="RENDER_TARGET"))
        rtv = dev.create_render_target_view(rt)
        counts = dev.create_buffer(BufferDesc(16, bind_flags="UNORDERED_ACCESS"))
        counts_uav = dev.create_unordered_access_view(
            counts, UnorderedAccessViewDesc("R32_UINT", "BUFFER", 0, 0, 0, 0, 4))
        raw = dev.create_buffer(BufferDesc(32, bind_flags="UNORDERED_ACCESS",
                                           misc_flags="BUFFER_ALLOW_RAW_VIEWS"))
        raw_uav = dev.create_unordered_access_view(
            raw, UnorderedAccessViewDesc("R32_TYPELESS", "BUFFER", 0, 0, 0, 0, 8, flags="RAW"))
        img = dev.create_texture2d(Texture2DDesc(8, 8, format="R32G32B32A32_FLOAT",
                                                 bind_flags="UNORDERED_ACCESS"))
        img_uav = dev.create_unordered_access_view(img, None)
        hits = dev.create_buffer(BufferDesc(16 * 12, bind_flags="UNORDERED_ACCESS",
                                            misc_flags="BUFFER_STRUCTURED", structure_byte_stride=12))
        hits_uav = dev.create_unordered_access_view(hits, UnorderedAccessViewDesc(
            "UNKNOWN", "BUFFER", first_element=0, num_elements=16, flags="APPEND"))
        todo = dev.create_buffer(BufferDesc(16, bind_flags="UNORDERED_ACCESS", misc_flags="BUFFER_STRUCTURED",
                                            structure_byte_stride=4),
                                 SubresourceData(np.array([7, 8, 9, 10], np.uint32)))
        todo_uav = dev.create_unordered_access_view(todo, UnorderedAccessViewDesc(
            "UNKNOWN", "BUFFER", first_element=0, num_elements=4, flags="APPEND"))
        tally = dev.create_buffer(BufferDesc(2 * 12, bind_flags="UNORDERED_ACCESS",
                                             misc_flags="BUFFER_STRUCTURED", structure_byte_stride=12))
        tally_uav = dev.create_unordered_access_view(tally, UnorderedAccessViewDesc(
            "UNKNOWN", "BUFFER", first_element=0, num_elements=2))
        ctx.clear_unordered_access_view_uint(counts_uav, [100, 0, 0, 0])
        ctx.om_set_render_targets_and_unordered_access_views(
            1, [rtv], None, 1, 6, [counts_uav, raw_uav, img_uav, hits_uav, todo_uav, tally_uav],
            [0, 0, 0, 0, 4, 0])
        ctx.rs_set_viewports([Viewport(0, 0, 8, 8)])
        vs = dev.create_vertex_shader(hlslpy.compile(
            "float4 main(float2 p : POSITION) : SV_Position { return float4(p, 0.5, 1); }"))
        ctx.ia_set_input_layout(dev.create_input_layout([("POSITION", 0, "R32G32_FLOAT", 0, 0)], vs))
        tris = [[(2.25, 2.25), (3.0, 2.25), (2.25, 3.0)], [(2.75, 2.75), (2.0, 2.75), (2.75, 2.0)]]
        v = np.array([(x / 8 * 2 - 1, 1 - y / 8 * 2) for t in tris for x, y in t], np.float32)
        ctx.ia_set_vertex_buffers(0, [dev.create_buffer(BufferDesc(v.nbytes, bind_flags="VERTEX_BUFFER"),
                                                        SubresourceData(v))], [8], [0])
        ctx.ia_set_primitive_topology("TRIANGLELIST")
        ctx.vs_set_shader(vs)
        ctx.ps_set_shader(dev.create_pixel_shader(hlslpy.compile(_ACCESS_PS)))
        ctx.rs_set_state(dev.create_rasterizer_state(RasterizerDesc(cull_mode="D3D11_CULL_NONE")))
        ctx.draw(6, 0)

    return capture(run)


def test_typed_raw_structured_and_append_accesses_of_two_fragments_in_one_draw():
    """Both fragments at (2, 2) run in one shader call: the second's "before" is what the first
    left (lane order is rasterization order), wherever the address is."""
    cap = _access_capture()
    ph = pixel_history(cap, 2, 2)
    (draw,) = _draws(ph)
    a, b = draw.fragments
    assert (a.primitive, b.primitive) == (0, 1)
    for f in (a, b):
        assert [(u.kind, u.view) for u in f.uav] == [("atomic", "counts"), ("store", "raw"),
                                                     ("store", "img"), ("Append", "hits"),
                                                     ("Consume", "todo"), ("atomic", "tally"),
                                                     ("atomic", "counts")]
    (add_a, raw_a, img_a, app_a, job_a, or_a, max_a), (add_b, raw_b, img_b, app_b, job_b, or_b, max_b) = a.uav, b.uav
    assert (add_a.op, add_a.texel, add_a.value) == ("Add", (0,), 5)
    assert (add_a.returned, add_a.after) == (100, 105) and (add_b.returned, add_b.after) == (105, 110)
    assert raw_a.offset == 8 and raw_a.value == [0, 100] and raw_a.before == [0, 0]
    assert raw_b.value == [1, 105] and raw_b.before == raw_a.value          # the first lane's words
    assert img_a.texel == (2, 2) and img_a.before == [0.0, 0.0, 0.0, 0.0]
    assert img_b.before == img_a.value == [0.0, 100.0, 1.0, 1.0]             # ddx over the helpers
    assert (app_a.element, app_b.element) == (0, 1) and app_b.returned == 1
    assert app_a.value == {"prim": 0, "pos": [2.5, 2.5]} and app_b.before == {"prim": 0, "pos": [0.0, 0.0]}
    # Consume hands out the counter's value after each decrement: elements 3, then 2
    assert (job_a.element, job_a.returned, job_b.element, job_b.returned) == (3, 10, 2, 9)
    # an atomic on a struct member of a structured element: the address names the member
    assert (or_a.op, or_a.element, or_a.member, or_a.address) == ("Or", 1, "prim", "[1].prim")
    assert (or_a.value, or_a.before, or_a.after) == (1 << 10, 0, 1 << 10)
    assert (or_b.value, or_b.before, or_b.after) == (1 << 10, 1 << 10, 1 << 10)
    # 5.3.3: out of bounds -- nothing written, 0 returned
    for m in (max_a, max_b):
        assert m.texel == (9,) and not m.in_bounds and m.returned == 0 and m.before is m.after is None
    assert (max_a.value, max_b.value) == (10, 9)
    r = replay(cap)
    raw = r.objects[raw_b.resource].data.view(np.uint32)
    assert raw[2:4].tolist() == raw_b.value
    hits = r.objects[app_b.resource].data.view(np.uint32).reshape(-1, 3)
    assert hits[:2, 0].tolist() == [0, 1]


def test_helper_lanes_and_other_pixels_make_no_accesses(monkeypatch):
    """(3, 3) is a helper lane of both triangles' quad: it runs (ddx needs it) but its UAV
    accesses have no effect (16.12.2), so the history shows no fragment and no access there."""
    cap = _access_capture()
    recorders, watched = [], []
    real_fragments, real_watch = hist._DrawRecorder.fragments, hist._DrawRecorder.watch

    def fragments(self):
        recorders.append(self)
        return real_fragments(self)

    def watch(self, fr, shader, resources):
        keys = real_watch(self, fr, shader, resources)
        watched.extend(int(k) for k in keys if k >= 0)
        return keys

    monkeypatch.setattr(hist._DrawRecorder, "fragments", fragments)
    monkeypatch.setattr(hist._DrawRecorder, "watch", watch)
    ph = pixel_history(cap, 3, 3)
    assert ph.fragments == []
    (rec,) = recorders
    helpers = [ln for ln in rec.lanes if not ln.covered]
    assert len(helpers) == 2 and {ln.key for ln in helpers} <= set(watched)  # watched, yet silent
    assert rec.access.accesses == {}
    ph2 = pixel_history(cap, 2, 2)
    assert sum(len(f.uav) for f in ph2.fragments) == 14


def test_a_compute_dispatch_is_not_attributed_to_pixels():
    """A compute thread has no pixel: the dispatch shows the UAV texel before/after only."""
    import hlslpy
    from hlslpy.pipeline.resources import Texture2DDesc

    def run():
        dev, ctx = hlslpy.create_device()
        tex = dev.create_texture2d(Texture2DDesc(8, 8, format="R32_UINT", bind_flags="UNORDERED_ACCESS"))
        uav = dev.create_unordered_access_view(tex, None)
        cs = dev.create_compute_shader(hlslpy.compile(
            "RWTexture2D<uint> t : register(u0);\n"
            "[numthreads(8, 8, 1)] void main(uint3 id : SV_DispatchThreadID) "
            "{ InterlockedAdd(t[id.xy], id.x + 10 * id.y); }"))
        ctx.cs_set_shader(cs)
        ctx.cs_set_unordered_access_views(0, [uav], [0])
        ctx.dispatch(1, 1, 1)

    ph = pixel_history(capture(run), 3, 2)
    (ev,) = ph.events
    assert ev.kind == "dispatch" and ev.fragments == []
    (t,) = ev.texels
    assert t.role == "UAV0" and np.frombuffer(t.after.raw, np.uint32)[0] == 23


def test_cli_history_lists_each_fragments_uav_accesses(capsys):
    from rich.console import Console

    from hlslpy.cli import main
    from hlslpy.debug.history_view import history_table

    cap, _ = _lesson("4.5")
    con = Console(record=True, width=240, file=io.StringIO())
    con.print(history_table(pixel_history(cap, 32, 24)))
    text = con.export_text()
    for word in ("u2 fragmentsList.IncrementCounter()", "u1 headBuffer[32, 24] InterlockedExchange(",
                 "0xffffffff → ", "store", "next 0 → "):
        assert word in text, word
    assert main(["history", "4.5", "--pixel", "32,24", "--size", "64x48", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    acc = [a for e in doc["events"] for f in e["fragments"] for a in f["uav"]]
    assert [a["kind"] for a in acc] == ["IncrementCounter", "atomic", "store"] * 3
    assert all(a["resource"] is not None and a["uav"] is not None for a in acc)


def test_4_5_a_fragment_behind_the_cube_fails_early_depth_and_appends_no_node():
    """[earlydepthstencil]: the red square's fragment behind the cube fails the depth test
    before the shader, so its invocation has no UAV side effects (16.9.3, 16.12.2); the square
    in front of the cube appends the pixel's only node."""
    cap, _ = _lesson("4.5")
    ph = pixel_history(cap, 38, 25)
    fill = [f for f in ph.fragments if f.early_depth_stencil]
    assert [(f.outcome, len(f.uav)) for f in fill] == [("depth test failed", 0), ("passed", 3)]
    assert fill[1].uav[1].before == 0xFFFFFFFF                   # the list was empty


def test_counters_report_the_value_each_watched_invocation_got():
    """IncrementCounter hands out the value before, DecrementCounter the value after each
    lane's own step, in lane order; lanes that are not live (helpers) or not watched are not
    reported, and a view without a recorder reports nothing."""
    from hlslpy.debug.uav_history import AccessRecorder
    from hlslpy.runtime.core import Context
    from hlslpy.runtime.uav import RWStructuredBufferView

    view = RWStructuredBufferView(np.zeros(8, np.uint32), counter=5, name="list")
    rec = AccessRecorder([], lambda obj: None)
    view._recorder = rec
    rec._slots[id(view)] = (3, "list")
    c = Context(n=4, live=np.array([True, False, True, True]), watch=np.array([10, 11, -1, 13]))
    assert view.hlsl_IncrementCounter(c, None).tolist() == [5, 0, 6, 7]
    assert view.hlsl_DecrementCounter(c, None).tolist() == [7, 0, 6, 5]
    got = {k: [(a.kind, a.returned, a.slot, a.view) for a in v] for k, v in rec.accesses.items()}
    assert got == {10: [("IncrementCounter", 5, 3, "list"), ("DecrementCounter", 7, 3, "list")],
                   13: [("IncrementCounter", 7, 3, "list"), ("DecrementCounter", 5, 3, "list")]}
    rec.detach()
    view._recorder = None
    view.hlsl_IncrementCounter(c, None)
    assert sum(len(v) for v in rec.accesses.values()) == 4


def test_a_full_frame_pass_attributes_accesses_of_a_lane_past_the_first_65536_lane_chunk():
    """512x512 full-screen quad: every invocation takes a ticket from a counter; those of the
    bottom rows (a branch few lanes take, calling a function: the runtime runs it on compacted
    lanes) count themselves and store the ticket at their pixel.  The pixel near the end runs in a later chunk of
    Shader.run; its ticket, as the history reports it, is the one the replayed texture holds."""
    import hlslpy
    from hlslpy.pipeline.clip import Viewport
    from hlslpy.pipeline.resources import (
        BufferDesc,
        SubresourceData,
        Texture2DDesc,
        UnorderedAccessViewDesc,
    )

    n = 512

    def run():
        dev, ctx = hlslpy.create_device()
        rt = dev.create_texture2d(Texture2DDesc(n, n, format="R8G8B8A8_UNORM", bind_flags="RENDER_TARGET"))
        counts = dev.create_buffer(BufferDesc(8, bind_flags="UNORDERED_ACCESS"))
        counts_uav = dev.create_unordered_access_view(
            counts, UnorderedAccessViewDesc("R32_UINT", "BUFFER", 0, 0, 0, 0, 2))
        ids = dev.create_texture2d(Texture2DDesc(n, n, format="R32_UINT", bind_flags="UNORDERED_ACCESS"))
        ctx.om_set_render_targets_and_unordered_access_views(
            1, [dev.create_render_target_view(rt)], None, 1, 2,
            [counts_uav, dev.create_unordered_access_view(ids, None)], [0, 0])
        ctx.rs_set_viewports([Viewport(0, 0, n, n)])
        vs = dev.create_vertex_shader(hlslpy.compile(
            "float4 main(float2 p : POSITION) : SV_Position { return float4(p, 0.5, 1); }"))
        ctx.ia_set_input_layout(dev.create_input_layout([("POSITION", 0, "R32G32_FLOAT", 0, 0)], vs))
        v = np.array([(-1, 1), (1, 1), (-1, -1), (-1, -1), (1, 1), (1, -1)], np.float32)
        ctx.ia_set_vertex_buffers(0, [dev.create_buffer(BufferDesc(v.nbytes, bind_flags="VERTEX_BUFFER"),
                                                        SubresourceData(v))], [8], [0])
        ctx.ia_set_primitive_topology("TRIANGLELIST")
        ctx.vs_set_shader(vs)
        ctx.ps_set_shader(dev.create_pixel_shader(hlslpy.compile(r"""
            RWBuffer<uint> counts : register(u1);
            RWTexture2D<uint> ids : register(u2);
            void mark(uint2 p, uint ticket)
            {
                uint late;
                InterlockedAdd(counts[1], 1, late);
                ids[p] = ticket;
            }
            float4 main(float4 pos : SV_Position) : SV_Target
            {
                uint ticket;
                InterlockedAdd(counts[0], 1, ticket);
                if (pos.y >= 500)
                    mark(uint2(pos.xy), ticket);
                return float4(1, 1, 1, 1);
            }""")))
        ctx.draw(6, 0)

    cap = capture(run)
    x, y = 500, 501
    (f,) = pixel_history(cap, x, y).fragments
    add, late, store = f.uav
    assert add.returned > Shader.chunk_lanes                # lanes before it: a later chunk
    assert late.texel == (1,) and 0 < late.returned < 12 * n
    assert store.texel == (x, y) and store.value == add.returned and store.before == 0
    r = replay(cap)
    ids = next(o for o in r.objects.values() if getattr(o, "width", 0) == n and o.format.dxgi_name == "R32_UINT")
    assert int(ids.subresources[0][y, x].view(np.uint32)[0]) == add.returned


def test_a_pixel_covered_by_two_overlapping_cubes_shows_a_fragment_of_each_cube_with_its_depth_test():
    """Two of Example5's cubes (Sect. 2.10), the second smaller and nearer the camera, drawn
    after the first: at a pixel both cover, the history holds both draws, each with its front
    face and the face behind it, and every depth test is LESS on the values it shows."""
    import hlslpy
    from hlslpy.tutorial import rgba8
    from hlslpy.xmath import (
        XMMatrixMultiply,
        XMMatrixRotationY,
        XMMatrixScaling,
        XMMatrixTranslation,
    )

    les = tut.lesson("2.10")
    w, h = 80, 60
    out: dict[str, np.ndarray] = {}

    def two_cubes() -> None:
        frame = les.helper("example5").create(les, w, h)             # CBUFFER0 holds cube 1's world
        ps = frame.device.create_pixel_shader(hlslpy.compile(les.listing("ch2_10_ps_color"),
                                                             profile="ps_5_0"))
        frame.draw(ps)                                                 # clears, draws cube 1
        near = XMMatrixMultiply(XMMatrixMultiply(XMMatrixScaling(0.5, 0.5, 0.5), XMMatrixRotationY(0.6)),
                                XMMatrixTranslation(0.1, 0.1, 1.2))
        frame.update_world(near)
        frame.context.draw_indexed(36, 0, 0)                          # cube 2, in front of cube 1
        out["image"] = rgba8(frame.back_buffer)

    cap = capture(two_cubes)
    x, y = w // 2, h // 2
    ph = pixel_history(cap, x, y)
    first, second = _draws(ph)
    assert len(first.fragments) == 2 and len(second.fragments) == 2
    for d in (first, second):
        front, behind = sorted(d.fragments, key=lambda f: f.depth.fragment)
        assert front.primitive != behind.primitive
        assert front.outcome == "written" and behind.outcome == "depth test failed"
        for f in d.fragments:
            assert f.depth.func == "LESS" and f.depth.passed == (f.depth.fragment < f.depth.stored)
    cube1_front = min(f.depth.fragment for f in first.fragments)
    cube2_front = min(f.depth.fragment for f in second.fragments)
    assert cube2_front < cube1_front                                  # the nearer cube wins the pixel
    assert _final_rtv0(ph).raw[:3] == out["image"][y, x, :3].tobytes()
    rt1 = next(t for t in first.texels if t.role == "RTV0")
    rt2 = next(t for t in second.texels if t.role == "RTV0")
    assert rt2.before.raw == rt1.after.raw != rt2.after.raw          # cube 2's face replaces cube 1's
