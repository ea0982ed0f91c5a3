"""`hlslpy trace` prints the annotated source: highlighted lines, the lane's values, branches,
loop iterations, other lanes of the quad, truncation, plain text when piped."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from rich.console import Console

from hlslpy import tutorial as tut
from hlslpy.cli import main
from hlslpy.debug.capture import capture
from hlslpy.debug.pixel import trace_pixel
from hlslpy.debug.trace import _lane
from hlslpy.debug.trace_view import MAX_STEPS, format_value, highlight, trace_rows

ROOT = Path(__file__).resolve().parents[1]


def _saved(tmp_path_factory: pytest.TempPathFactory, lesson: str) -> tuple[str, object, int]:
    cap = capture(lambda: tut.lesson(lesson).render(width=800, height=600))
    path = tmp_path_factory.mktemp("cap") / f"{lesson}.hlslcap"
    cap.save(path)
    draw = [e.id for e in cap.events if e.call.startswith("draw")][-1]
    return str(path), cap, draw


@pytest.fixture(scope="module")
def phong(tmp_path_factory):
    return _saved(tmp_path_factory, "3.3")


@pytest.fixture(scope="module")
def oit(tmp_path_factory):
    return _saved(tmp_path_factory, "4.5")


def test_highlighter_styles_keywords_types_numbers_and_comments():
    t = highlight("for (int k = 1; k < 0x10; k++) { float3 x = 0.5f; NodeData n; } // done",
                  frozenset({"NodeData"}))
    styled = {t.plain[s.start:s.end]: str(s.style) for s in t.spans}
    assert styled["for"] == "bold magenta" and styled["int"] == styled["float3"] == styled["NodeData"] == "cyan"
    assert styled["1"] == styled["0x10"] == styled["0.5f"] == "bright_blue"
    assert styled["// done"] == "green" and "k" not in styled


def test_values_are_compact():
    assert format_value(np.float32(0.123456)) == "0.1235"
    assert format_value(np.array([1.0, 2.5, 3.0], np.float32)) == "(1, 2.5, 3)"
    assert format_value(np.eye(2, dtype=np.float32)) == "((1, 0), (0, 1))"
    assert format_value({"m_a": np.uint32(7), "m_b": np.array([True, False])}) == "{a: 7, b: (true, false)}"


def test_phong_trace_shows_the_lines_and_the_pixels_values(phong, capsys):
    path, cap, draw = phong
    assert main(["trace", path, "--pixel", "380,280"]) == 0
    out = capsys.readouterr().out
    assert "\x1b" not in out                                  # captured output is not a terminal
    f = trace_pixel(cap, draw, 380, 280).fragments[0]
    step = next(s for s in f.trace.steps if s.line == 18)
    n = format_value(_lane(step.writes[0].after, f.lane))
    assert f"  18       float3 N = normalize(input.normal);   N = {n}" in out
    assert "main(input = {position: (380.5, 280.5" in out
    rt = format_value(_lane(f.trace.outputs["SV_TARGET"], f.lane))
    assert f"return float4(ambient+diffuse+specular,1.0);   → {rt}" in out and f"SV_TARGET = {rt}" in out
    # on a terminal the same rows carry colour: the line number, the highlighted source, the values
    con = Console(record=True, force_terminal=True, color_system="truecolor", width=200)
    for row in trace_rows(f.trace, f.lane):
        con.print(row)
    ansi = con.export_text(styles=True, clear=False)
    assert "\x1b[36mfloat3\x1b[0m N = normalize(input.normal);   \x1b[1;32mN = " in ansi
    assert con.export_text().count("float3 N = normalize") == 1


def test_oit_resolve_shows_the_insertion_sort_iterations_and_the_final_colour(oit, capsys):
    """App. 9's resolve at a pixel covered by the three quads: the list walk, the insertion
    sort's `for (int k ...)` and `while` iterations inside insertionSort, the blended colour."""
    path, cap, draw = oit
    assert main(["trace", path, "--pixel", "400,300"]) == 0
    out = capsys.readouterr().out
    lines = out.splitlines()
    assert any(ln.strip().startswith("insertionSort(startIndex = ") for ln in lines)
    for_k = [ln.split()[1] for ln in lines if "for (int k = 1; k < MAX_FRAGMENTS; k++)" in ln and "↻" in ln]
    assert for_k[:4] == ["↻1", "↻2", "↻3", "↻4"] and len(for_k) == 15
    whiles = [ln.split()[1] for ln in lines if "while (sortedFragments[j - 1].depth < t.depth)" in ln]
    assert whiles == ["↻2.1", "↻2.2"]                        # inside the for loop's second iteration
    assert "→ taken" in out and "→ not taken" in out
    assert "sortedFragments = [16 × {…}]; [0] ← {packedColor: " in out
    f = trace_pixel(cap, draw, 400, 300).fragments[0]
    final = format_value(_lane(f.trace.outputs["SV_TARGET0"], f.lane))
    assert f"outputs: SV_TARGET0 = {final}" in out and "(inactive)" not in out


def test_branch_the_lane_did_not_take_is_dim(oit):
    """Pixel (382, 300): lanes 1 and 3 of its quad hold a third fragment, lane 0 does not, so
    lane 0 sees the third `if (index != 0xffffffff)` not taken and its body greyed."""
    _, cap, draw = oit
    f = trace_pixel(cap, draw, 382, 300).fragments[0]
    rows = list(trace_rows(f.trace, f.lane))
    branch = [i for i, r in enumerate(rows) if "if (index != 0xffffffff)" in r.plain and "↻3" in r.plain][0]
    assert rows[branch].plain.endswith("→ not taken")
    body = rows[branch + 1]
    assert "sortedFragments[counter].packedColor" in body.plain and body.plain.endswith("(inactive)")
    assert any(str(s.style) == "dim" and s.start == 0 and s.end == len(body) for s in body.spans)
    other = list(trace_rows(f.trace, 1))                      # lane 1 takes it and writes
    assert [r for r in other if "↻3" in r.plain and "if (index != 0xffffffff)" in r.plain][0].plain.endswith("→ taken")


def test_lane_option_shows_a_helper_lanes_values(phong, capsys):
    """(188, 280) is a helper of a quad whose other lanes a triangle covers: --lane prints the
    helper's own values (16.2: helpers run the shader on their interpolated inputs)."""
    path, cap, draw = phong
    helper = next(f for f in trace_pixel(cap, draw, 188, 280).fragments if not f.covered)
    qx, qy = 188 & ~1, 280 & ~1
    covered = None
    for lane in range(4):
        px, py = qx + (lane & 1), qy + (lane >> 1)
        covered = next((g for g in trace_pixel(cap, draw, px, py).fragments
                        if g.primitive == helper.primitive and g.covered), None)
        if covered is not None:
            break
    assert covered is not None and covered.lane != helper.lane
    assert main(["trace", path, "--pixel", f"{px},{py}", "--lane", str(helper.lane)]) == 0
    out = capsys.readouterr().out
    assert f"as lane {helper.lane} of the quad saw it: pixel (188, 280), a helper (not covered" in out
    step = next(s for s in covered.trace.steps if s.line == 18)
    mine, theirs = (format_value(_lane(step.writes[0].after, ln)) for ln in (helper.lane, covered.lane))
    assert mine != theirs and f"N = {mine}" in out


def test_a_fragment_where_the_pixel_is_a_helper_is_printed_with_its_steps(phong, capsys):
    """(188, 280) is only a helper lane of a triangle's quad: the fragment is listed as "helper:
    not covered", with no output-merger outcome (16.13: a helper writes nothing) and the steps
    as the pixel's lane computed them."""
    path, cap, draw = phong
    frags = trace_pixel(cap, draw, 188, 280).fragments
    k, helper = next((k, f) for k, f in enumerate(frags) if not f.covered)
    assert helper.outcome is None and helper.trace is not None
    assert main(["trace", path, "--pixel", "188,280"]) == 0
    out = capsys.readouterr().out
    head = f"fragment {k}: primitive {helper.primitive}, lane {helper.lane} of its quad (helper: not covered)"
    assert head + "\n" in out
    step = next(s for s in helper.trace.steps if s.line == 18)
    mine = format_value(_lane(step.writes[0].after, helper.lane))
    assert f"N = {mine}" in out.split(head)[1].split("fragment ")[0]


def test_lane_outside_the_quad_is_a_usage_error(capsys):
    with pytest.raises(SystemExit) as e:
        main(["trace", "2.6", "--pixel", "3,3", "--lane", "4"])
    assert e.value.code == 2
    assert "argument --lane: invalid lane '4': a quad has lanes 0-3" in capsys.readouterr().err
    assert main(["trace", "2.6", "--vertex", "0", "--lane", "1", "--size", "64x48"]) == 2
    assert "--lane goes with --pixel" in capsys.readouterr().err


def test_max_steps_stops_printing_with_a_note(oit, capsys):
    path, cap, draw = oit
    assert main(["trace", path, "--pixel", "400,300", "--max-steps", "10"]) == 0
    out = capsys.readouterr().out
    f = trace_pixel(cap, draw, 400, 300).fragments[0]
    rows = [r.plain for r in trace_rows(f.trace, f.lane, MAX_STEPS)]
    printed = [r for r in rows if r[:4].strip().isdigit()]
    assert f"… {len(printed) - 10} more steps not shown (--max-steps 10" in out
    assert sum(1 for ln in out.splitlines() if ln[:4].strip().isdigit()) == 10


def test_piped_output_has_no_escape_codes(tmp_path):
    cmd = [sys.executable, "-m", "hlslpy.cli", "trace", "3.3", "--pixel", "40,30", "--size", "80x60"]
    run = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert run.returncode == 0 and "outputs:" in run.stdout and "\x1b" not in run.stdout
    env = {"FORCE_COLOR": "1", "PATH": "/usr/bin:/bin"}
    coloured = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=120, env=env)
    assert "\x1b[" in coloured.stdout                        # forced colour is colour ...
    plain = subprocess.run(cmd + ["--no-color"], cwd=ROOT, capture_output=True, text=True, timeout=120, env=env)
    assert plain.returncode == 0 and "\x1b" not in plain.stdout   # ... unless --no-color
