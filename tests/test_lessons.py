"""Every lesson with a scene renders at a small size and matches its golden image.

Tolerance: at most 0.5% of the pixels may differ by more than 2/255 in any channel (renders
are deterministic; the margin absorbs last-bit float differences between machines), and no
pixel by more than 64/255.  Golden images are only rewritten on purpose:
``python3 -m pytest tests/test_lessons.py --regen-golden``.
"""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

from hlslpy import tutorial as tut

LESSONS = [les for les in tut.lessons() if les.has_scene]


@pytest.mark.parametrize("les", LESSONS, ids=[les.id for les in LESSONS])
def test_lesson_matches_its_golden_image(les, request):
    w, h = les.golden_size
    images = les.render(width=w, height=h, time=1.0 if les.animated else 0.0)
    assert images, f"lesson {les.id} rendered nothing"
    for name, img in images.items():
        assert img.shape == (h, w, 4)
        assert img[..., :3].std() > 2, f"{les.id}/{name}: the picture is flat (a broken render)"
        golden = les.folder / "golden" / f"{name}.png"
        if request.config.getoption("--regen-golden") or not golden.exists():
            if not request.config.getoption("--regen-golden"):
                pytest.fail(f"{golden} is missing; create it with --regen-golden after looking at the picture")
            tut.save_png(img, golden)
            continue
        ref = np.asarray(Image.open(golden).convert("RGBA"))
        assert ref.shape == img.shape, f"{golden}: size {ref.shape} != {img.shape}"
        diff = np.abs(ref.astype(np.int16) - img.astype(np.int16)).max(axis=-1)
        assert (diff > 2).mean() <= 0.005 and diff.max() <= 64, (
            f"{les.id}/{name}: {(diff > 2).sum()} pixels differ by more than 2/255 (max {diff.max()})")


def test_every_listing_is_used_by_a_lesson():
    import json
    cat = json.loads((tut.ROOT / "book" / "catalog.json").read_text())
    used = {name for les in tut.lessons() for name in les.listings}
    assert {e["id"] for e in cat} <= used


def test_tutorial_cli_list_show_run(tmp_path, capsys):
    from hlslpy.cli import main
    assert main(["tutorial", "list"]) == 0
    assert "2.6" in capsys.readouterr().out
    assert main(["tutorial", "show", "2.6"]) == 0
    assert "ch2_05_vs_passthrough" in capsys.readouterr().out
    assert main(["tutorial", "run", "2.6", "--out", str(tmp_path), "--size", "64x48"]) == 0
    path = capsys.readouterr().out.strip().splitlines()[-1]
    assert path.endswith("triangle.png") and np.asarray(Image.open(path)).shape == (48, 64, 4)
    assert main(["tutorial", "run", "nope"]) == 1
    assert main(["tutorial", "run", "2.6", "--size", "big"]) == 1


def test_lessons_show_the_books_mistakes_before_using_a_corrected_copy():
    lines = tut.lesson("4.3b").book_mistakes()
    assert any("X3004: undeclared identifier 'inv_veiw_proj'" in line for line in lines)
    assert lines[-1].endswith("app6_ps_ssao.fixed.hlsl")
    frag = tut.lesson("3.4").book_mistakes()
    assert any("GGX_Distribution" in line for line in frag)
    assert tut.lesson("2.6").book_mistakes() == []


def test_tutorial_run_gif_writes_a_deterministic_animation(tmp_path, capsys):
    from hlslpy.cli import main
    args = ["tutorial", "run", "2.8", "--gif", "--frames", "4", "--size", "64x48"]
    assert main(args + ["--out", str(tmp_path / "a")]) == 0
    path = capsys.readouterr().out.strip().splitlines()[-1]
    assert path.endswith("2.8/triangle.gif")
    assert main(args + ["--out", str(tmp_path / "b")]) == 0
    assert (tmp_path / "a/2.8/triangle.gif").read_bytes() == (tmp_path / "b/2.8/triangle.gif").read_bytes()
    gif = Image.open(path)
    assert gif.n_frames == 4 and gif.info["duration"] == 50 and gif.info["loop"] == 0
    frames = []
    for k in range(4):
        gif.seek(k)
        frames.append(np.asarray(gif.convert("RGB"), np.int16))
    # the colours change over time (2.8's time constant), the frames are the lesson's renders
    assert np.abs(frames[0] - frames[3]).max() > 8
    first = tut.lesson("2.8").render(width=64, height=48, time=0.0)["triangle"][..., :3]
    assert np.abs(frames[0] - first).mean() < 8
    assert main(["tutorial", "run", "3.3", "--gif", "--out", str(tmp_path)]) == 1
    assert "3.3 is not animated" in capsys.readouterr().err


def test_thick_lines_show_every_edge_at_golden_size():
    les = tut.lesson("2.7")
    img = les.render(width=les.golden_size[0], height=les.golden_size[1])["thick_lines"][..., :3]
    lit = img.max(axis=-1) > 0
    rows = lit.sum(axis=1)
    assert rows.max() > les.golden_size[0] // 2, "the base edge (a horizontal 0.01-wide line) is missing"


def test_every_variant_applies_to_its_listing():
    # (each variant is compiled and run by its lesson's render, checked against the golden images)
    names = []
    for les in tut.lessons():
        for name in les.variant_names():
            v = les.variant(name)
            assert "[lesson]" in v.text, (les.id, name)
            if v.base.is_file():                             # not another lesson's variant
                assert v.text != v.base.read_text(encoding="utf-8"), (les.id, name)
            names.append(f"{les.id}:{name}")
    assert "4.2:app4_ps_ws_position.lesson.hlsl" in names and len(names) >= 10


def test_a_variant_compiles_under_its_own_name():
    sh = tut.lesson("4.2").compile_variant("app4_ps_ws_position.lesson.hlsl", profile="ps_5_0")
    assert sh.origin["name"] == "tutorials/ch4_deferred/4.2_light_volumes/app4_ps_ws_position.lesson.hlsl"


def test_variant_edits_keep_the_listings_line_numbers_and_fail_on_a_bad_anchor():
    v = tut.lesson("3.3").variant("app2_ps_phong.lesson.hlsl")
    book = v.base.read_text(encoding="utf-8").split("\n")
    lines = v.text.split("\n")
    assert len(lines) == len(book) and lines[24].startswith("    float3 R = reflect(-L, N);")   # line 25
    with pytest.raises(tut.TutorialError, match=r"edit 1: the anchor 'no such line' is not"):
        tut.apply_edits("a\nb", [{"at": "no such line", "delete": True}], where="x", base="b.hlsl")
    with pytest.raises(tut.TutorialError, match=r"stands on lines 1, 2"):
        tut.apply_edits("ab\nab", [{"at": "ab", "replace": "c"}], where="x", base="b.hlsl")
    text = tut.apply_edits("a\nb", [{"at": "b", "insert_before": {"listing": "ch2_06_ps_color", "lines": [1, 1]}}],
                           where="x", base="b.hlsl", listing=tut.lesson("2.6").listing)
    assert text.split("\n")[1].startswith("// Source:")
    block = tut.apply_edits("a\nb\nc\nd", [{"at": "b", "until": "d", "replace_lines": ["x"]}], where="x", base="b.hlsl")
    assert block == "a\nx\nd"
    with pytest.raises(tut.TutorialError, match=r"'until' 'zz' stands on no line"):
        tut.apply_edits("a\nb", [{"at": "a", "until": "zz", "replace_lines": []}], where="x", base="b.hlsl")
    vs = tut.lesson("3.8").variant("ch3_08_vs_normalmap_structs.lesson.hlsl").text
    assert "float3 tangent: TANGENT;" in vs and vs.count("struct INPUT") == 1      # Appendix 2's structs replaced


def test_phong_as_printed_has_no_highlight_on_the_lit_side():
    img = tut.lesson("3.3").render(width=160, height=120)
    lit_side = (slice(30, 56), slice(50, 76))                # up-left on the sphere: the highlight
    rim = (slice(80, 100), slice(100, 120))                  # the lower-right rim, away from the light
    assert img["blinn_phong"][lit_side][..., 1].max() > 180 and img["phong"][lit_side][..., 1].max() > 180
    assert img["phong_as_printed"][lit_side][..., 1].max() < 120     # no highlight: only the diffuse purple
    assert img["phong_as_printed"][rim][..., 1].max() > 130          # the grey crescent
    assert img["blinn_phong"][rim][..., 1].max() < 60


def test_variants_with_includes_compile_from_any_working_directory(tmp_path, monkeypatch):
    """A variant's #include "../x.fixed.hlsl" is relative to its lesson folder, not to where
    hlslpy was started (4.2b's spot cone, 4.4c's PCF filters)."""
    monkeypatch.chdir(tmp_path)
    for lid in ("4.2b", "4.4c"):
        les = tut.lesson(lid)
        for name in les.variant_names():
            if "#include" in les.variant(name).text:
                assert les.compile_variant(name, profile="ps_5_0") is not None
