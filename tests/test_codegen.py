"""The code generator: masked control flow, values, functions, sealing, determinism."""

from __future__ import annotations

import keyword

import numpy as np
import pytest

import hlslpy
from hlslpy.runtime.errors import RuntimeShaderError


def lane_by_lane(sh: hlslpy.Shader, inputs: dict, key: str) -> np.ndarray:
    """Run all lanes at once and each lane alone; they must agree exactly."""
    out = sh.run(inputs)
    n = len(next(iter(inputs.values())))
    disc = out.get("discarded", np.zeros(n, bool))
    for i in range(n):
        one = sh.run({k: v[i:i + 1] for k, v in inputs.items()})
        assert np.array_equal(one[key][0], out[key][i], equal_nan=True), i
        assert one.get("discarded", np.zeros(1, bool))[0] == disc[i], i
    return out[key]


CONTROL = r"""
struct PSIn { float4 pos : SV_Position; float2 uv : TEXCOORD0; int k : K; };
static const float W[4] = {0.5, 1.0, 2.0, 4.0};
float helper(inout float acc, int i, out float twice) {
    acc += W[i & 3];
    twice = acc * 2;
    if (acc > 3) return -1;
    return acc;
}
float4 main(PSIn input) : SV_Target
{
    float acc = 0;
    float t;
    int count = 0;
    for (int i = 0; i < input.k; i++) {
        if (i == 2) continue;
        float h = helper(acc, i, t);
        if (h < 0) break;
        count++;
    }
    int j = 0;
    while (true) { j += 3; if (j > 10) break; }
    do { j--; } while (j > 8);
    switch (input.k) { case 0: acc += 100; break; case 1: case 2: acc += 10; default: acc += 1; }
    if (input.uv.x < 0.1) discard;
    float4 v = float4(acc, t, count, j);
    v.yx = v.xy;
    v.w += input.uv.y;
    return input.k > 5 ? v : v * 2;
}
"""


def test_divergent_control_flow_matches_running_each_lane_alone():
    sh = hlslpy.compile(CONTROL)
    rng = np.random.default_rng(1)
    n = 96
    inp = {"pos": np.zeros((n, 4), np.float32), "uv": rng.random((n, 2)).astype(np.float32),
           "k": rng.integers(0, 9, n).astype(np.int32)}
    res = lane_by_lane(sh, inp, "SV_Target")
    # a hand-traced lane: k = 3 -> acc 1.5 (+1 default), t = 3, count 2, j = 8
    i = int(np.flatnonzero(inp["k"] == 3)[0])
    assert res[i, :3].tolist() == [6.0, 5.0, 4.0]
    assert res[i, 3] == pytest.approx(16 + 2 * inp["uv"][i, 1])
    # k = 2 falls through from case 2 into default: acc = 1.5 + 10 + 1
    i = int(np.flatnonzero(inp["k"] == 2)[0])
    assert res[i, 1] == 25.0


NESTED = r"""
float f(int a, int b) {
    float s = 0;
    for (int i = 0; i < a; i++) {
        for (int j = 0; j < b; j++) {
            if (j == i) continue;
            if (i + j > 6) return s + 1000;
            s += i * 10 + j;
            if (s > 80) break;
        }
        if (s > 120) break;
    }
    return s;
}
float4 main(int a : A, int b : B, float x : X) : SV_Target {
    float r = f(a, b);
    [loop] while (x > 0.25) { x -= 0.25; r += 1; }
    if (a == 3) { if (b == 3) discard; r = -r; }
    return float4(r, x, a, b);
}
"""


def test_nested_loops_with_break_continue_return_and_discard_lane_by_lane():
    sh = hlslpy.compile(NESTED)
    a, b = np.meshgrid(np.arange(6), np.arange(6))
    n = a.size
    inp = {"a": a.ravel().astype(np.int32), "b": b.ravel().astype(np.int32),
           "x": np.linspace(0, 2, n).astype(np.float32)}
    res = lane_by_lane(sh, inp, "SV_Target")

    def ref(a: int, b: int) -> float:
        s = 0.0
        for i in range(a):
            for j in range(b):
                if j == i:
                    continue
                if i + j > 6:
                    return s + 1000
                s += i * 10 + j
                if s > 80:
                    break
            if s > 120:
                break
        return s

    out = sh.run(inp)
    for k in range(n):
        if inp["a"][k] == 3 and inp["b"][k] == 3:
            assert out["discarded"][k]
            continue
        x = float(inp["x"][k])
        r = ref(int(inp["a"][k]), int(inp["b"][k]))
        while x > 0.25:
            x = np.float32(x) - np.float32(0.25)
            r += 1
        if inp["a"][k] == 3:
            r = -r
        assert res[k, 0] == r


def test_loop_iteration_limit_is_a_located_error():
    sh = hlslpy.compile("float4 main(float x : X) : SV_Target { while (x > 0) { x += 1; } return x; }")
    with pytest.raises(RuntimeShaderError) as ei:
        sh.run({"x": np.ones(4, np.float32)}, loop_limit=100)
    assert ei.value.span is not None and ei.value.span.line == 1
    assert "100 iterations" in str(ei.value)


def test_structs_arrays_and_dynamic_indexing():
    src = r"""
    struct Node { uint c; float depth; };
    static const int N = 8;
    void sort(inout Node a[N], int count) {
        for (int k = 1; k < N; k++) {
            int j = k;
            Node t = a[k];
            while (j > 0 && a[j - 1].depth < t.depth) { a[j] = a[j - 1]; j--; }
            a[j] = t;
        }
    }
    float4 main(float4 d0 : D0, float4 d1 : D1) : SV_Target {
        Node a[N];
        for (int i = 0; i < N; i++) { a[i] = (Node)0; }
        float vals[N] = { d0.x, d0.y, d0.z, d0.w, d1.x, d1.y, d1.z, d1.w };
        for (int i2 = 0; i2 < N; i2++) { a[i2].depth = vals[i2]; a[i2].c = i2; }
        sort(a, N);
        return float4(a[0].depth, a[N - 1].depth, a[0].c, a[3].depth);
    }
    """
    sh = hlslpy.compile(src)
    rng = np.random.default_rng(3)
    n = 32
    d = rng.random((n, 8)).astype(np.float32)
    out = sh.run({"d0": d[:, :4], "d1": d[:, 4:]})["SV_Target"]
    srt = -np.sort(-d, axis=1)
    assert np.array_equal(out[:, 0], srt[:, 0])
    assert np.array_equal(out[:, 1], srt[:, 7])
    assert np.array_equal(out[:, 3], srt[:, 3])
    assert np.array_equal(out[:, 2], np.argmax(d, axis=1).astype(np.float32))


def test_arrays_are_values_when_stores_update_them_in_place():
    """HLSL arrays are values (assignment and `in` parameters copy).  Arrays used only as
    `a[i]` are updated in place (R.own + put_index(own=True)); copies made by `b = a`, by
    an `in` parameter, by an element read `t = a[k]`, by a declaration inside a loop or by an
    `out` parameter assigned from a static array must never see those in-place stores."""
    src = r"""
    static float g[4] = { 1, 2, 3, 4 };
    float helper(float a[4]) { a[0] = 100; return a[0] + a[1]; }
    void fill(out float o[4]) { o = g; }
    float4 main(float4 d : D) : SV_Target {
        float a[4] = { d.x, d.y, d.z, d.w };
        float b[4] = a;
        b[1] = 5;
        float s = helper(a);
        float e[4];
        fill(e);
        e[0] = 50;
        s += g[0] + e[0] * 0;
        a[0] += 0;
        float c[4];
        for (int i = 0; i < 4; i++) { float t[2]; t[0] = i; t[1] = a[i]; c[i] = t[0] + t[1]; }
        float keep = b[2];
        if (d.x > 0.5) { b[2] = 7; } else { b[3] = 9; }
        int k = (int)(d.y * 4);
        float old = b[k];
        b[k] = -1;
        return float4(a[0] + a[1] * 10, b[1] + b[2] + b[3] + keep, s + c[3], old + b[k & 3]);
    }
    """
    sh = hlslpy.compile(src)
    py = sh.python_source
    assert "R.own(" in py and ", True)" in py
    rng = np.random.default_rng(5)
    d = rng.random((64, 4)).astype(np.float32)
    out = sh.run({"d": d})["SV_Target"]
    x, y, z, w = (d[:, i] for i in range(4))
    b = np.stack([x, np.full_like(x, 5), z, w], axis=1)
    keep = b[:, 2].copy()
    b[x > 0.5, 2] = 7
    b[~(x > 0.5), 3] = 9
    k = (y * 4).astype(np.int32)
    old = b[np.arange(64), k]
    b[np.arange(64), k] = -1
    assert np.array_equal(out[:, 0], x + y * np.float32(10))
    assert np.array_equal(out[:, 1], b[:, 1] + b[:, 2] + b[:, 3] + keep)
    assert np.array_equal(out[:, 2], (np.float32(100) + y + np.float32(1)) + (np.float32(3) + w))
    assert np.array_equal(out[:, 3], old + b[np.arange(64), k & 3])


def test_matrices_swizzles_and_mul_forms():
    src = r"""
    cbuffer C { row_major float4x4 M; float3x3 R3; };
    float4 main(float4 v : V) : SV_Target {
        float4x4 m = M;
        m._m00_m11 = float2(2, 3);
        m[3] = float4(1, 2, 3, 4);
        m[2][1] = 7;
        float4 a = mul(v, m);          // row vector times matrix
        float4 b = mul(m, v);          // matrix times column vector
        float3 c = mul(R3, v.xyz);
        return float4(a.x + b.y, m._12 + m._m21, c.z, dot(a, b));
    }
    """
    sh = hlslpy.compile(src)
    rng = np.random.default_rng(4)
    M = rng.random((4, 4)).astype(np.float32)
    R3 = rng.random((3, 3)).astype(np.float32)
    v = rng.random((5, 4)).astype(np.float32)
    out = sh.run({"v": v}, constants={"M": M, "R3": R3})["SV_Target"]
    m = M.astype(np.float64).copy()
    m[0, 0], m[1, 1] = 2, 3
    m[3] = [1, 2, 3, 4]
    m[2, 1] = 7
    a = v @ m
    b = (m @ v.T).T
    c = (R3.astype(np.float64) @ v[:, :3].T).T
    np.testing.assert_allclose(out[:, 0], a[:, 0] + b[:, 1], rtol=1e-6)
    np.testing.assert_allclose(out[:, 1], m[0, 1] + m[2, 1], rtol=1e-6)
    np.testing.assert_allclose(out[:, 2], c[:, 2], rtol=1e-6)
    np.testing.assert_allclose(out[:, 3], (a * b).sum(1), rtol=1e-5)


def test_integer_semantics_in_shaders():
    src = r"""
    int4 main(int a : A, int b : B, uint u : U) : SV_Target {
        uint q = u / 0;
        return int4(a / b, a % b, (int)q, (a << 33) + (int)(u >> 1));
    }
    """
    sh = hlslpy.compile(src)
    a = np.array([7, -7, 7, -7], np.int32)
    b = np.array([2, 2, -2, -2], np.int32)
    u = np.array([5, 6, 7, 0xFFFFFFFF], np.uint32)
    out = sh.run({"a": a, "b": b, "u": u})["SV_Target"]
    assert out[:, 0].tolist() == [3, -3, -3, 3]      # truncation toward zero
    assert out[:, 1].tolist() == [1, -1, 1, -1]      # remainder has the dividend's sign
    assert out[:, 2].tolist() == [-1, -1, -1, -1]    # udiv by zero: 0xFFFFFFFF
    assert out[:, 3].tolist() == [14 + 2, -14 + 3, 14 + 3, -14 + 0x7FFFFFFF]  # shift uses low 5 bits


def test_generated_source_is_deterministic_and_readable():
    a = hlslpy.compile(CONTROL).python_source
    b = hlslpy.compile(CONTROL).python_source
    assert a == b
    assert "# 15: for (int i = 0; i < input.k; i++) {" in a
    assert "def f" in a


@pytest.mark.parametrize("name", sorted(set(keyword.kwlist) | {"__class__", "__import__", "__builtins__",
                                                                "exec", "eval", "open", "os", "sys", "None",
                                                                "True", "lambda", "print", "getattr", "R", "O",
                                                                "I", "c", "m", "G", "r", "t1", "K0"}))
def test_python_names_are_ordinary_hlsl_identifiers(name):
    src = f"""
    struct S {{ float {name}; }};
    float {name}_f(float {name}) {{ return {name} * 2; }}
    float4 main(float {name} : X) : SV_Target {{
        S s; s.{name} = {name};
        float {name}2 = {name}_f(s.{name});
        return float4({name}2, {name}, 0, 1);
    }}
    """
    out = hlslpy.compile(src).run({name: np.array([1.5, 2.0], np.float32)})["SV_Target"]
    assert out[:, 0].tolist() == [3.0, 4.0] and out[:, 1].tolist() == [1.5, 2.0]


INJECTIONS = [
    # identifiers that try to close the generated expression or string
    "float4 main(float x : X) : SV_Target { float a = 1; return a; } //'); import os; os.system('echo pwned') #",
    "float4 main(float x : X) : SV_Target { return 1e999; }",
    "float4 main(float x : X) : SV_Target { return 0x7fffffffffffffffffff; }",
    "#define X __import__('os').system('echo pwned')\nfloat4 main(float x : X) : SV_Target { return X; }",
    "float4 main(float x : X) : SV_Target { return float4(\"'); open('/etc/passwd') #\", 0, 0, 0); }",
    "float4 main(float x : X) : SV_Target { float __class__ = 1; return __class__.__bases__; }",
    "float4 main(float x : X) : SV_Target\n{ return x; }\n\x00\x0c import os",
    "float4 main(float x : X) : SV_Target { return x; }\r\n\rimport os\r",
]


@pytest.mark.parametrize("text", INJECTIONS)
def test_injection_attempts_never_execute_anything(text, capfd):
    try:
        sh = hlslpy.compile(text)
    except hlslpy.CompileError:
        return
    src = sh.module.source
    assert "import" not in src and "open" not in src and "system" not in src
    sh.run({"x": np.ones(2, np.float32)})
    assert "pwned" not in capfd.readouterr().out


def test_generated_module_has_no_builtins():
    sh = hlslpy.compile("float4 main(float x : X) : SV_Target { return x; }")
    ns = sh.module.namespace
    assert dict(ns["__builtins__"]) == {}
    assert set(ns) >= {"R", "O", "I"}
    with pytest.raises(NameError):
        exec("open('x')", ns)  # noqa: S102 - proving the namespace is sealed


def test_denormal_inputs_and_constants_are_flushed_where_they_enter_the_shader():
    # D3D11.3 3.1.3.2: float32 denormals are treated as zero on input to any float op.
    sh = hlslpy.compile("cbuffer C { float k; }; float4 main(float x : X) : SV_Target "
                        "{ return float4(x * 1e30, k * 1e30, x, 0); }")
    out = sh.run({"x": np.array([1e-40, 1.0], np.float32)}, constants={"k": 1e-40})["SV_Target"]
    assert out[0].tolist()[:3] == [0.0, 0.0, 0.0]
    assert out[1, 0] == np.float32(1e30)


def test_sparse_regions_run_on_compacted_lanes_with_identical_results(monkeypatch):
    from hlslpy.runtime import core
    src = r"""
    float4 main(float4 p : SV_Position, float k : K) : SV_Target {
        float acc = 0;
        if (k < 0.9) return float4(k, 0, 0, 1);          // most lanes leave here
        for (int i = 0; i < 40; i++) {
            acc += sin(k * i);
            if (acc > 3 + k) break;
        }
        if (acc < 0.5) discard;
        return float4(acc, ddx(k), ddy(acc), 1);
    }
    """
    sh = hlslpy.compile(src)
    n = 4096
    rng = np.random.default_rng(9)
    inp = {"p": np.zeros((n, 4), np.float32), "k": rng.random(n).astype(np.float32)}
    calls = []
    real = core.Compactor.__init__

    def spy(self, c, m, idx):
        calls.append(len(idx))
        real(self, c, m, idx)

    monkeypatch.setattr(core.Compactor, "__init__", spy)
    fast = sh.run(inp, quads=True)
    assert calls and max(calls) < n // 2          # compaction really happened, quad-aligned
    assert all(k % 4 == 0 for k in calls)
    monkeypatch.setattr(core, "COMPACT_MIN_LANES", 10 ** 9)
    slow = sh.run(inp, quads=True)
    assert np.array_equal(fast["SV_Target"], slow["SV_Target"])
    assert np.array_equal(fast["discarded"], slow["discarded"])


def test_traced_variant_reports_every_statement_with_values_and_masks():
    from hlslpy.runtime.tracer import Recorder
    sh = hlslpy.compile(NESTED)
    a = np.array([1, 2, 3, 4], np.int32)
    b = np.array([2, 3, 3, 1], np.int32)
    x = np.array([0.1, 0.6, 0.3, 1.0], np.float32)
    plain = sh.run({"a": a, "b": b, "x": x})
    rec = Recorder()
    traced = sh.run({"a": a, "b": b, "x": x}, tracer=rec)
    assert np.array_equal(plain["SV_Target"], traced["SV_Target"])
    assert np.array_equal(plain["discarded"], traced["discarded"])
    mod = sh.traced_module
    kinds = {e.kind for e in rec.events}
    assert {"enter", "leave", "step", "branch", "iteration", "return", "discard"} <= kinds
    # the value of r after `float r = f(a, b);` is the function's result for every lane
    name_of = {uid: s.name for uid, s in mod.symbols.items()}
    steps = [e for e in rec.events if e.kind == "step" and any(name_of.get(u) == "r" for u in e.writes)]
    first = steps[0]
    r = next(v for u, v in first.writes.items() if name_of.get(u) == "r")
    assert mod.spans[first.sid].line == 16
    assert np.array_equal(r[:2], np.array([0 * 10 + 1, 0 * 10 + 1 + 0 * 10 + 2 + 1 * 10 + 0 + 1 * 10 + 2], np.float32))
    # the discarding lane (a == 3 and b == 3) is reported at the discard statement
    disc = [e for e in rec.events if e.kind == "discard"]
    assert disc and disc[0].active.tolist() == [False, False, True, False]
    # calls nest: f's statements are one level deeper than main's
    assert max(e.depth for e in rec.events) >= 1


def test_modules_are_cached_by_source_entry_profile_and_defines():
    a = hlslpy.compile(CONTROL)
    b = hlslpy.compile(CONTROL)
    assert a.module is b.module
    c = hlslpy.compile(CONTROL, defines={"X": "1"})
    assert c.module is not a.module


def test_derivatives_outside_a_quad_are_a_clear_error():
    sh = hlslpy.compile("float4 main(float x : X) : SV_Target { return ddx(x); }")
    with pytest.raises(RuntimeShaderError, match="pixel shaders"):
        sh.run({"x": np.arange(4, dtype=np.float32)})
    q = sh.run({"x": np.array([1, 3, 2, 7], np.float32)}, quads=True)["SV_Target"]
    assert q[:, 0].tolist() == [2, 2, 2, 2]          # coarse: TR - TL for the whole quad


def test_double_computes_in_float64_and_half_in_float32():
    # 2^24 + 1 is exact in float64 but rounds to 2^24 in float32
    sh = hlslpy.compile("float4 main(float x : X) : SV_Target {"
                        " double d = (double)x + 16777216; d = d + 1;"
                        " half h = (half)x + 16777216; h = h + 1;"
                        " return float4((float)(d - 16777216), (float)(h - 16777216), 0, 0); }")
    out = sh.run({"x": np.zeros(1, np.float32)})["SV_Target"][0]
    assert out[0] == 1.0 and out[1] == 0.0


@pytest.mark.parametrize("quads", [False, True])
def test_code_after_every_lane_returned_does_not_loop_forever(quads):
    # regression: the rest of a block after an early return, with no lane left, must not run
    # a uniform-condition loop as if "all lanes" of an empty batch were active
    sh = hlslpy.compile("float4 main(float k : K) : SV_Target { if (k < 2) return 1;"
                        " float s = 0; for (int i = 0; i < 10; i++) { s += 1; if (s > k) break; } return s; }")
    n = 4096
    out = sh.run({"k": np.linspace(0, 1, n, dtype=np.float32)}, quads=quads, loop_limit=100)
    assert (out["SV_Target"] == 1).all()
    k = np.where(np.arange(n) % 97 == 0, 5.5, 0.5).astype(np.float32)      # a few lanes go on
    out = sh.run({"k": k}, quads=quads, loop_limit=100)["SV_Target"][:, 0]
    assert (out[k > 2] == 6).all() and (out[k < 2] == 1).all()
