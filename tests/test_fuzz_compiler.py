"""Fuzzing the compiler front end with mutated book listings.

Every mutant of a listing must give either a :class:`hlslpy.Shader` or a
:class:`hlslpy.CompileError` whose diagnostics all point at a real place (a file name,
line >= 1, column >= 1), never another exception, and every compile must finish within
``TIME_LIMIT`` seconds.  Mutations: token deletion, insertion (from a pool of HLSL tokens,
keywords, punctuation and odd characters), duplication, swap of neighbours, truncation,
random characters and raw bytes (non-ASCII, NUL, invalid UTF-8), and deep nesting (thousands
of brackets, long operator chains, hundreds of nested macro calls).

The runs are derandomized (same examples every time) and use no example database; together
the tests below compile 2100 mutants (700 + 600 + 400 + 400), plus the unmutated listings and
the inputs that once crashed or hung the compiler (``REGRESSIONS``).
"""

from __future__ import annotations

import json
import re
import signal
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import hlslpy
from hlslpy.lang.diagnostics import CompileError, Diagnostic
from hlslpy.lang.fragment import MARKER, compile_fragment
from hlslpy.lang.source import Span

pytestmark = pytest.mark.slow

ROOT = Path(__file__).resolve().parent.parent
BOOK = ROOT / "tutorials" / "book"
HARNESS = ROOT / "tests" / "harness"
TIME_LIMIT = 2.0  # CPU seconds for one compile of one mutant (CPU time: a loaded machine
# must not fail the test, a hang still does)


@dataclass(frozen=True)
class Listing:
    name: str
    text: str
    entry: str
    profile: str | None
    harness: Path | None  # fragments are compiled inside their harness when there is one


def _listings() -> list[Listing]:
    out = []
    for e in json.loads((BOOK / "catalog.json").read_text(encoding="utf-8")):
        path = BOOK / e["file"]
        harness = HARNESS / path.name
        use_harness = (not e["complete"] and harness.is_file()
                       and f"{MARKER};" in harness.read_text(encoding="utf-8"))
        out.append(Listing(path.name, path.read_text(encoding="utf-8"), e["entry"] or "main",
                           e["profile"], harness if use_harness else None))
    return out


LISTINGS = _listings()

# Build the grammar and the intrinsic tables once, outside every timed compile.
hlslpy.compile("float4 main() : SV_Target { return 1; }\n")

POOL = [
    # punctuation and operators
    "(", ")", "[", "]", "{", "}", "<", ">", ";", ",", ":", "::", "?", ".", "->", "...",
    "+", "-", "*", "/", "%", "=", "+=", "-=", "<<=", ">>=", "==", "!=", "&&", "||", "!", "~",
    "^", "|", "&", "++", "--", "<<", ">>",
    # preprocessor
    "#", "##", "\\", "\n#define", "\n#define X", "\n#define F(x) x\n", "\n#undef", "\n#if",
    "\n#if 0\n", "\n#ifdef X\n", "\n#else\n", "\n#elif\n", "\n#endif\n", "\n#include\n",
    '\n#include "nope.h"\n', "\n#include <x>\n", "\n#line 0\n", '\n#line 7 "x.hlsl"\n',
    "\n#pragma pack_matrix(row_major)\n", "\n#pragma\n", "\n#error\n", "\n#warning w\n",
    "defined", "__LINE__", "__FILE__", "__VA_ARGS__",
    # comments and literals
    "/*", "*/", "//", '"', "'", '"str"', "0", "1", "-1", "1.0f", ".5", "1e39", "1e-50",
    "0x7fffffff", "0xffffffff", "4294967296", "99999999999999999999", "07", "09", "1.#INF",
    "1u", "1h", "1l", "true", "false", "NULL",
    # keywords and modifiers
    "struct", "typedef", "cbuffer", "tbuffer", "register(b0)", "register(t99)",
    ": register(s0)", "packoffset(c0)", ": packoffset(c1.y)", "static", "const", "uniform",
    "extern", "volatile", "inline", "precise", "groupshared", "shared", "in", "out", "inout",
    "row_major", "column_major", "nointerpolation", "linear", "centroid", "noperspective",
    "sample", "snorm", "unorm", "point", "line", "triangle", "lineadj", "triangleadj",
    "return", "if", "else", "for", "while", "do", "switch", "case", "default", "break",
    "continue", "discard", "[unroll]", "[loop]", "[branch]", "[flatten]",
    "[numthreads(8,8,1)]", "[maxvertexcount(3)]", "[earlydepthstencil]",
    # types and objects
    "void", "bool", "int", "uint", "dword", "half", "float", "double", "min16float",
    "float2", "float3", "float4", "int4", "bool2", "float3x3", "float4x4", "float1x1",
    "vector", "matrix", "vector<float, 4>", "matrix<float, 4, 4>", "vector<float, 5>",
    "Texture2D", "Texture2D<float4>", "TextureCube", "Texture2DArray", "Texture2DMS<float4>",
    "SamplerState", "SamplerComparisonState", "Buffer<float4>", "StructuredBuffer<float4>",
    "RWTexture2D<float4>", "RWStructuredBuffer<int>", "AppendStructuredBuffer<float4>",
    "ConsumeStructuredBuffer<float4>", "ByteAddressBuffer", "TriangleStream<float4>",
    "PointStream<float4>", "InputPatch", "sampler", "texture", "string", "technique11",
    "class", "interface", "namespace", "template", "sizeof", "unsigned",
    # semantics, members, intrinsics, methods
    ": SV_Position", ": SV_Target", ": SV_Target9", ": SV_Depth", ": SV_VertexID",
    ": TEXCOORD0", ": COLOR", "SV_Position", "main", "mul", "lerp", "saturate", "dot",
    "normalize", "tex2D", "clip", "ddx", "abs", "Sample", "SampleCmpLevelZero", "Load",
    "GetDimensions", "Append", "RestartStrip", ".xyzw", ".rgba", ".xxxxx", "._m00_m11",
    "._11", ".x", "[0]", "[-1]", "[4294967295]", "[4096]", "[4097]", "[65536]",
    "[65536][65536]", "[2][3][4]",
    # odd characters
    "\x00", "\x01", "\x7f", "\t", "\r", "\r\n", "\f", "\v", "\u00e9", "\u00a0", "\u2028",
    "\u200b", "\ufeff", "\U0001f600", "@", "$", "`", "\\\n", "\\\r\n",
]

# Same-kind replacements keep a mutant parseable, so that it reaches the checker.
WORDS = sorted({t for t in POOL if re.fullmatch(r"[A-Za-z_]\w*", t)} | {
    "float", "float2", "float3", "float4", "float4x4", "float3x3", "int", "int2", "uint",
    "uint3", "bool", "bool4", "half3", "double", "double2", "min16float2", "matrix", "vector",
    "Texture2D", "TextureCube", "SamplerState", "x", "xy", "xyz", "w", "position", "normal",
    "abs", "sqrt", "rsqrt", "length", "distance", "cross", "reflect", "pow", "exp", "log",
    "max", "min", "clamp", "step", "smoothstep", "frac", "floor", "sign", "transpose",
    "determinant", "any", "all", "asuint", "asfloat", "f32tof16", "countbits", "firstbithigh",
    "InterlockedAdd", "GroupMemoryBarrierWithGroupSync", "SampleLevel", "SampleBias",
    "SampleGrad", "Gather", "CalculateLevelOfDetail", "IncrementCounter", "Consume"})
NUMBERS = ["0", "1", "2", "3", "4", "-1", "0.0", "0.5f", "1e39", "-1e39", "1e-45", "0x80000000",
           "0xffffffff", "4294967296", "2147483648", "65536", "65537", "1u", "0.0h", "1.0l", "1.#INF",
           '"8"', "true", "x"]
OPERATORS = ["+", "-", "*", "/", "%", "<<", ">>", "&", "|", "^", "&&", "||", "<", ">", "<=",
             ">=", "==", "!=", "=", "+=", "-=", "*=", "/=", "%=", "<<=", ">>=", "&=", "|=", "^=",
             "?", ":", ",", ".", "!", "~", "++", "--"]

_TOKEN_RE = re.compile(r"\s+|//[^\n]*|/\*.*?\*/|[A-Za-z_]\w*|\.?\d[\w.]*|.", re.S)
_WORD_RE = re.compile(r"\b[A-Za-z_]\w*\b")


def tokens(text: str) -> list[str]:
    return _TOKEN_RE.findall(text)


# ---------------------------------------------------------------------------------------
# Running one compile: the outcome, the time limit, the location checks


class _Overtime(BaseException):
    """Raised by the alarm; a BaseException so that no `except Exception` swallows it."""


def _on_alarm(signum: int, frame: object) -> None:
    raise _Overtime


def _timed(fn: Callable[[], hlslpy.Shader]) -> hlslpy.Shader | CompileError:
    alarm = hasattr(signal, "setitimer")
    if alarm:
        old = signal.signal(signal.SIGPROF, _on_alarm)
        signal.setitimer(signal.ITIMER_PROF, TIME_LIMIT)
    t0 = time.process_time()
    try:
        result: hlslpy.Shader | CompileError = fn()
    except CompileError as e:
        result = e
    except _Overtime:
        pytest.fail(f"compile still running after {TIME_LIMIT} CPU s (a hang?)")
    finally:
        if alarm:
            signal.setitimer(signal.ITIMER_PROF, 0)
            signal.signal(signal.SIGPROF, old)
    elapsed = time.process_time() - t0
    assert elapsed < TIME_LIMIT, f"compile took {elapsed:.2f} CPU s (limit {TIME_LIMIT} s)"
    return result


def _check_span(span: Span, d: Diagnostic) -> None:
    where = f"{d.header()!r} at {span!r}"
    assert isinstance(span.file, str) and span.file not in ("", "<unknown>"), f"no file name: {where}"
    assert span.line >= 1 and span.column >= 1, f"no real location: {where}"
    assert (span.end_line, span.end_column) >= (span.line, span.column), f"span ends before it starts: {where}"


def _check_diagnostic(d: Diagnostic) -> None:
    _check_span(d.span, d)
    for _, span in d.notes:
        if span is not None:
            _check_span(span, d)
    exp = d.span.expansion
    while exp is not None:
        site = exp.site
        assert site.file and site.line >= 1 and site.column >= 1, f"bad macro site: {d.header()!r}"
        exp = site.expansion


def _check(result: hlslpy.Shader | CompileError) -> None:
    if isinstance(result, CompileError):
        assert any(d.is_error for d in result.diagnostics), "CompileError without an error"
        for d in result.diagnostics:
            _check_diagnostic(d)
        result.render()  # carets and macro chains for every diagnostic
        return
    assert isinstance(result, hlslpy.Shader), f"compile returned {result!r}"
    for d in result.warnings:
        _check_diagnostic(d)
        d.render(result.sources)
    json.dumps(result.reflection.to_json())


def _compile_text(lst: Listing, text: str, profile: str | None) -> hlslpy.Shader | CompileError:
    # A newline keeps a one-line mutant from being taken for a file path ("... x.hlsl").
    if "\n" not in text:
        text += "\n"
    if lst.harness is not None:
        harness = lst.harness

        def run() -> hlslpy.Shader:
            r = compile_fragment(text, harness, entry=lst.entry, profile=profile)
            return hlslpy.Shader(r.program, r.sources, r.warnings, lst.name)
    else:
        def run() -> hlslpy.Shader:
            return hlslpy.compile(text, entry=lst.entry, profile=profile, filename=lst.name)
    return _timed(run)


# ---------------------------------------------------------------------------------------
# Strategies

listings = st.sampled_from(LISTINGS)
pool_tokens = st.sampled_from(POOL)
odd_text = st.text(st.characters(blacklist_categories=("Cs",)), min_size=1, max_size=12)


@st.composite
def token_mutants(draw: st.DrawFn, in_harness: bool) -> tuple[Listing, str, str | None, list[str]]:
    """A listing with 1 to 4 token-level mutations; returns it with a log of what was done."""
    lst = draw(st.sampled_from([x for x in LISTINGS if (x.harness is not None) == in_harness]))
    toks = tokens(lst.text)
    log: list[str] = []
    for _ in range(draw(st.integers(1, 4))):
        op = draw(st.sampled_from(["delete", "insert", "replace", "replace", "replace",
                                   "duplicate", "swap", "truncate", "chars"]))
        n = len(toks)
        i = draw(st.integers(0, max(n - 1, 0)))
        if op == "delete" and n:
            log.append(f"delete {toks[i]!r} at {i}")
            del toks[i]
        elif op == "insert":
            sep = draw(st.sampled_from(["", " "]))
            tok = draw(pool_tokens)
            log.append(f"insert {tok!r} at {i}")
            toks.insert(i, sep + tok + sep)
        elif op == "replace" and n:
            i = draw(st.sampled_from([k for k, t in enumerate(toks) if not t.isspace()] or [i]))
            old = toks[i]
            if re.fullmatch(r"[A-Za-z_]\w*", old):
                new = draw(st.sampled_from(WORDS + sorted(set(_WORD_RE.findall(lst.text)))))
            elif re.fullmatch(r"\.?\d[\w.]*", old):
                new = draw(st.sampled_from(NUMBERS))
            else:
                new = draw(st.sampled_from(OPERATORS))
            log.append(f"replace {old!r} at {i} by {new!r}")
            toks[i] = new
        elif op == "duplicate" and n:
            k = draw(st.integers(1, 12))
            log.append(f"duplicate {toks[i:i + k]!r} at {i}")
            toks[i:i] = toks[i:i + k]
        elif op == "swap" and n > 1:
            j = min(i + draw(st.integers(1, 2)), n - 1)
            log.append(f"swap {toks[i]!r} and {toks[j]!r}")
            toks[i], toks[j] = toks[j], toks[i]
        elif op == "truncate":
            text = "".join(toks)
            cut = draw(st.integers(0, len(text)))
            log.append(f"truncate at {cut}")
            toks = tokens(text[:cut])
        elif op == "chars":
            s = draw(odd_text)
            log.append(f"insert {s!r} at {i}")
            toks.insert(i, s)
    profile = draw(st.sampled_from([lst.profile, None]))
    return lst, "".join(toks), profile, log


# Nests wrapped around an expression of the listing (`e`), put where a statement may go,
# or (unbalanced) anywhere.
EXPR_NESTS: dict[str, Callable[[int, str], str]] = {
    "parens": lambda n, e: "(" * n + e + ")" * n,
    "negations": lambda n, e: "-" * n + "(" + e + ")",
    "nots": lambda n, e: "!" * n + "(" + e + ")",
    "casts": lambda n, e: "(float4)" * n + "(" + e + ")",
    "sum": lambda n, e: "(" + e + ")" + "+1" * n,
    "products": lambda n, e: "2*" * n + "(" + e + ")",
    "assignments": lambda n, e: "x=" * n + "(" + e + ")",
    "ternaries": lambda n, e: "1?" * n + "(" + e + ")" + ":0" * n,
    "else ternaries": lambda n, e: "0?0:" * n + "(" + e + ")",
    "members": lambda n, e: "(" + e + ")" + ".x" * n,
    "indices": lambda n, e: "(" + e + ")" + "[0]" * n,
    "nested indices": lambda n, e: "(" + e + ")" + "[0" * n + "]" * n,
    "calls": lambda n, e: "abs(" * n + e + ")" * n,
    "constructors": lambda n, e: "float4(" * n + e + ")" * n,
    "comma": lambda n, e: "(" + "0," * n + e + ")",
}
STMT_NESTS: dict[str, Callable[[int], str]] = {
    "braces": lambda n: "{" * n + "}" * n,
    "ifs": lambda n: "if (1) " * n + ";",
    "else ifs": lambda n: "if (0) ;" + " else if (0) ;" * n,
    "blocks with ifs": lambda n: "if (1) {" * n + "}" * n,
    "loops": lambda n: "for (;;) while (1) " * n + "break;",
    "do loops": lambda n: "do " * n + ";" + " while (0);" * n,
    "switches": lambda n: "switch (0) { case 0: " * n + "}" * n,
    "init list": lambda n: "float q[1] = " + "{" * n + "1" + "}" * n + ";",
    "template": lambda n: "vector<" * n + "float" + ">" * n + " q;",
}
RAW_NESTS: dict[str, Callable[[int], str]] = {
    "open parens": lambda n: "(" * n,
    "close parens": lambda n: ")" * n,
    "open braces": lambda n: "{" * n,
    "close braces": lambda n: "}" * n,
    "open brackets": lambda n: "[" * n,
    "angle brackets": lambda n: "<" * n,
    "parens": lambda n: "(" * n + ")" * n,
}
# Bracketed nests stop the parser at the first bracket too many, so they may be huge; an
# unbracketed chain is parsed to its end first (at roughly 30k tokens a second), so it stays
# at a size where the time limit measures the compiler and not the length of the input.
BRACKETED = {"parens", "nested indices", "calls", "constructors", "braces", "blocks with ifs",
             "switches", "init list", "template"}
SIZES = [16, 60, 64, 100, 120, 127, 128, 129, 200, 500, 1000, 5000]
CHAIN_SIZES = SIZES[:-1]
MACRO_SIZES = [60, 100, 127, 128, 129, 255, 256, 257, 500, 1000]
MACROS = "#define F(x) (x)\n#define G(x) x\n#define H(x) F(x)+G(x)\n"


def _expression_at(toks: list[str], start: int) -> int:
    """End (exclusive) of the expression that starts at token ``start``."""
    depth = 0
    for k in range(start, len(toks)):
        t = toks[k]
        if t in "([{":
            depth += 1
        elif t in ")]}":
            if depth == 0:
                return k
            depth -= 1
        elif t in ";," and depth == 0:
            return k
    return len(toks)


@st.composite
def nest_mutants(draw: st.DrawFn) -> tuple[Listing, str, str | None, list[str]]:
    """A listing with one deep nest: around an expression, as a statement, or raw."""
    lst = draw(listings)
    toks = tokens(lst.text)
    where = draw(st.sampled_from(["expression", "expression", "statement", "raw"]))
    head = ""
    if where == "expression":
        places = [k + 1 for k, t in enumerate(toks) if t in ("=", "return", "(")]
        a = draw(st.sampled_from(places))
        b = _expression_at(toks, a)
        e = "".join(toks[a:b]).strip() or "1"
        if draw(st.integers(0, 3)) == 0:  # nested macro calls: F(F(F(...e...)))
            n = draw(st.sampled_from(MACRO_SIZES))
            m = draw(st.sampled_from("FGH"))
            head = MACROS
            nest = f"{m}(" * n + e + ")" * n
            what = f"{n} nested calls of {m} around {e!r}"
        else:
            kind = draw(st.sampled_from(sorted(EXPR_NESTS)))
            n = draw(st.sampled_from(SIZES if kind in BRACKETED else CHAIN_SIZES))
            nest = EXPR_NESTS[kind](n, e)
            what = f"{n} {kind} around {e!r}"
        toks[a:b] = [" " + nest + " "]
    elif where == "statement":
        places = [k + 1 for k, t in enumerate(toks) if t in ("{", ";")]
        a = draw(st.sampled_from(places))
        kind = draw(st.sampled_from(sorted(STMT_NESTS)))
        n = draw(st.sampled_from(SIZES if kind in BRACKETED else CHAIN_SIZES))
        toks.insert(a, " " + STMT_NESTS[kind](n) + " ")
        what = f"{n} {kind} at token {a}"
    else:
        a = draw(st.integers(0, len(toks)))
        kind = draw(st.sampled_from(sorted(RAW_NESTS)))
        n = draw(st.sampled_from(SIZES))
        toks.insert(a, RAW_NESTS[kind](n))
        what = f"{n} {kind} at token {a}"
    return lst, head + "".join(toks), lst.profile, [what]


@st.composite
def byte_mutants(draw: st.DrawFn) -> tuple[Listing, bytes, list[str]]:
    """Raw bytes of a listing with 1 to 3 byte-level edits (invalid UTF-8, BOMs, NUL...)."""
    lst = draw(listings)
    data = bytearray(lst.text.encode("utf-8"))
    log: list[str] = []
    for _ in range(draw(st.integers(1, 3))):
        op = draw(st.sampled_from(["insert", "overwrite", "delete", "bom"]))
        i = draw(st.integers(0, len(data)))
        if op == "insert":
            b = draw(st.binary(min_size=1, max_size=16))
            data[i:i] = b
            log.append(f"insert {b!r} at {i}")
        elif op == "overwrite":
            b = draw(st.binary(min_size=1, max_size=4))
            data[i:i + len(b)] = b
            log.append(f"overwrite {b!r} at {i}")
        elif op == "delete":
            k = draw(st.integers(1, 8))
            del data[i:i + k]
            log.append(f"delete {k} bytes at {i}")
        else:
            b = draw(st.sampled_from([b"\xef\xbb\xbf", b"\xff\xfe", b"\xfe\xff", b"\x00\x00"]))
            data[0:0] = b
            log.append(f"prefix {b!r}")
    return lst, bytes(data), log


FUZZ = settings(deadline=None, derandomize=True, database=None,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large,
                                       HealthCheck.filter_too_much])


# ---------------------------------------------------------------------------------------
# Tests


def test_the_unmutated_listings_compile_or_fail_cleanly():
    for lst in LISTINGS:
        _check(_compile_text(lst, lst.text, lst.profile))


# Inputs that once crashed or hung the compiler, each with a word of the error it now gives.
PS = "float4 main() : SV_Target { return %s; }\n"
REGRESSIONS = {
    "5000 parens": (PS % ("(" * 5000 + "1" + ")" * 5000), "too deeply nested"),
    "5000 open parens": (PS % ("(" * 5000), "too deeply nested"),
    "5000 braces": ("float4 main() : SV_Target {" + "{" * 5000 + "}" * 5000 + " return 1; }\n",
                    "too deeply nested"),
    "3000 negations": (PS % ("-" * 3000 + "1"), "too deeply nested"),
    "3000 sums": (PS % ("1" + "+1" * 3000), "too deeply nested"),
    "3000 ifs": ("float4 main() : SV_Target { " + "if (1) " * 3000 + "return 1; return 0; }\n",
                 "too deeply nested"),
    "2000 members": ("struct S { float x; };\nfloat4 main() : SV_Target { S s; return s"
                     + ".x" * 2000 + "; }\n", "too deeply nested"),
    "2000 templates": ("Texture2D<" + "vector<" * 2000 + "float" + ">" * 2000 + "> t;\n" + PS % 1,
                       "too deeply nested"),
    "5000 nested macro calls": ("#define F(x) (x)\n" + PS % ("F(" * 5000 + "1" + ")" * 5000),
                                "nested too deeply"),
    "#line 0": ("#line 0\n}\n", "#line requires a line number"),
    "#line with an empty file name": ('#line 1 ""\n}\n', "non-empty string"),
    "numthreads with a string": ('[numthreads("8", 1, 1)]\nvoid main() {}\n', "literal integers"),
    "maxvertexcount with a string": (
        '[maxvertexcount("3")]\nvoid main(point float4 p[1] : SV_Position,'
        " inout PointStream<float4> s) {}\n", "literal integers"),
    "a texture in a global struct": ("struct S { Texture2D t; };\nS g;\n" + PS % 1,
                                     "cannot be stored in a constant buffer"),
    "a 4097-register cbuffer": ("cbuffer A { float4 c[4097]; };\n" + PS % "c[0]", "X4601"),
    "a 4-billion-register cbuffer": ("cbuffer A { float c[65536][65536]; };\n" + PS % "c[0][0]",
                                     "X4601"),
    "a 4-billion-register $Globals": ("float4 c[65536][65536];\n" + PS % "c[0][0]", "X4601"),
    "a huge array of structs": ("struct L { float4 a[16]; float b[16]; };\n"
                                "cbuffer A { L l[65536]; };\n" + PS % "l[0].b[0]", "X4601"),
    "a huge packoffset member": ("cbuffer A { float4 c[65536][65536] : packoffset(c0); };\n"
                                 + PS % "c[0][0]", "X4601"),
    "a cast to a 4-billion-element array": (
        "typedef float A[65536][65536];\nfloat4 main() : SV_Target { A a = (A)0; return a[0][0]; }\n",
        None),
    "NUL": ("float4 main() : SV_Target { return 1;\x00 }\n", "\\x00"),
}


@pytest.mark.parametrize("name", sorted(REGRESSIONS))
def test_former_crashes_are_located_errors(name):
    text, word = REGRESSIONS[name]
    lst = Listing(f"{name.replace(' ', '_')}.hlsl", text, "main", None, None)
    result = _compile_text(lst, text, None)
    _check(result)
    if word is not None:
        assert isinstance(result, CompileError)
        assert any(word in d.header() for d in result.diagnostics), result.render()


@settings(FUZZ, max_examples=700)
@given(token_mutants(in_harness=False))
def test_token_mutations_of_shaders_give_a_shader_or_located_diagnostics(m):
    lst, text, profile, log = m
    _check(_compile_text(lst, text, profile))


@settings(FUZZ, max_examples=600)
@given(token_mutants(in_harness=True))
def test_token_mutations_of_fragments_give_a_shader_or_located_diagnostics(m):
    # Book fragments, each compiled inside its harness (tests/harness).
    lst, text, profile, log = m
    _check(_compile_text(lst, text, profile))


@settings(FUZZ, max_examples=400)
@given(nest_mutants())
def test_deep_nesting_is_an_error_not_a_crash(m):
    lst, text, profile, log = m
    _check(_compile_text(lst, text, profile))


@pytest.fixture(scope="module")
def fuzz_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tmp_path_factory.mktemp("fuzz")


@settings(FUZZ, max_examples=400)
@given(byte_mutants())
def test_byte_mutations_of_files_give_a_shader_or_located_diagnostics(fuzz_dir, m):
    lst, data, log = m
    path = fuzz_dir / lst.name
    path.write_bytes(data)
    _check(_timed(lambda: hlslpy.compile(path, entry=lst.entry, profile=lst.profile)))
