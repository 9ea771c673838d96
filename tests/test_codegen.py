"""symbolic/generated.py is exactly what symbolic.codegen renders, carries no float
literals, and evaluates to the SymPy source expressions.

Sources of expected values: ``codegen.render()`` (regeneration), the SymPy expressions in
``codegen.FUNCTIONS`` evaluated by SymPy's own ``evalf`` (an independent evaluator with
adaptive precision).  Tolerances are stated per test.
"""

import io
import random
import re
import tokenize
import zlib

import mpmath
import pytest
import sympy as sp
from slump.symbolic import codegen
from slump.symbolic import generated as gen

TEXT = codegen.TARGET.read_text(encoding="utf-8")

#: a decimal float literal: digits '.' digits, not part of an identifier or a longer number.
FLOAT_RE = re.compile(r"(?<![\w.])\d+\.\d+(?:[eE][-+]?\d+)?(?![\w.])|(?<![\w.])\d+[eE][-+]?\d+")


def _code_only(text):
    """``text`` with strings (docstrings) and comments blanked out, via tokenize."""
    out = []
    for tok in tokenize.generate_tokens(io.StringIO(text).readline):
        if tok.type in (tokenize.STRING, tokenize.COMMENT):
            continue
        out.append(tok.string)
    return " ".join(out)


def test_render_matches_file():
    """Regenerating gives the committed file byte for byte (source: codegen.render();
    tolerance: exact string equality).  Fix: run ``python -m slump.symbolic.codegen``."""
    rendered = codegen.render()
    if rendered != TEXT:
        a, b = rendered.splitlines(), TEXT.splitlines()
        first = next((i for i, (x, y) in enumerate(zip(a, b, strict=False)) if x != y),
                     min(len(a), len(b)))
        pytest.fail(f"generated.py is stale: first difference at line {first + 1}")


def test_banner_says_generated():
    """The file states it is generated and must not be edited (STYLE.md); exact substrings."""
    head = TEXT[:600]
    assert "python -m slump.symbolic.codegen" in head and "do not edit" in head


def test_every_function_generated():
    """Each entry of codegen.FUNCTIONS is a callable in generated.py (exact)."""
    names = [name for name, *_ in codegen.FUNCTIONS]
    assert len(names) == len(set(names))
    for name in names:
        assert callable(getattr(gen, name, None)), name


def test_float_regex_detects_floats():
    """The float detector itself: it flags '0.5', '1.5', '2.0e-3', '1e-8' and not
    identifiers such as 'x1', 'E_sf_10' or an attribute chain (manufactured data; exact)."""
    assert FLOAT_RE.findall("a = 0.5*x + 1.5") == ["0.5", "1.5"]
    assert FLOAT_RE.findall("y = 2.0e-3 + 1e-8") == ["2.0e-3", "1e-8"]
    assert FLOAT_RE.findall("x1 + E_sf_10(ctx, lam) + ctx.mpf(3)/ctx.mpf(4)") == []


def test_no_float_literals_in_generated_code():
    """No float literal in the generated code (a float caps precision at 16 digits,
    STYLE.md), checked both by regex on the code with docstrings removed and by the
    tokenizer's NUMBER tokens; tolerance: none may occur."""
    code = _code_only(TEXT)
    assert FLOAT_RE.findall(code) == []
    numbers = [tok.string for tok in tokenize.generate_tokens(io.StringIO(TEXT).readline)
               if tok.type == tokenize.NUMBER]
    assert numbers, "expected integer literals in the generated code"
    floats = [s for s in numbers if not re.fullmatch(r"\d+", s)]
    assert floats == []


def _dyadic(rng, lo, hi, bits=20):
    """A random dyadic rational in [lo, hi]: exact both in SymPy and in mpmath."""
    return sp.Rational(int(rng.uniform(lo, hi) * 2**bits), 2**bits)


def _point(rng, name, args):
    """Random arguments in the domain where each generated function is used."""
    names = [str(a) for a in args]
    vals = {}
    sf = _dyadic(rng, 1.3, 4.8)
    for a in args:
        s = str(a)
        if s == "Sf":
            vals[a] = sf
        elif s == "S":
            if "Sf" in names:  # entrainment orbit: |S - 1| < S_f - 1
                vals[a] = 1 + (sf - 1) * _dyadic(rng, -0.9, 0.9)
            else:  # detrainment: S < 0
                vals[a] = _dyadic(rng, -3, -0.2)
        elif s == "lam":
            re_lo = 0.2 if "bessel" in name else -6
            vals[a] = _dyadic(rng, re_lo, 40) + sp.I * _dyadic(rng, -9, 9)
        elif s in ("x", "eta"):
            vals[a] = _dyadic(rng, 0.05, 0.95)
        elif s == "h":
            vals[a] = _dyadic(rng, 0.3, 1.6)
        elif s == "phi":
            vals[a] = _dyadic(rng, 1.3, 1.9)
        elif s == "psi":
            vals[a] = _dyadic(rng, 2, 4)
        elif s == "ub":
            vals[a] = _dyadic(rng, 0.02, 0.6)
        elif s == "w":
            vals[a] = _dyadic(rng, 0.3, 6)
        else:  # S_sum, ub_sum, D1, D2
            vals[a] = _dyadic(rng, 0.1, 2)
    return vals


def _to_mp(v):
    re_, im_ = sp.re(v), sp.im(v)
    to = lambda r: mpmath.mpf(int(r.p)) / int(r.q)  # noqa: E731  (exact for dyadics)
    return to(re_) if im_ == 0 else mpmath.mpc(to(re_), to(im_))


@pytest.mark.parametrize("entry", codegen.FUNCTIONS, ids=[e[0] for e in codegen.FUNCTIONS])
def test_generated_equals_sympy_evalf(entry):
    """Each generated function equals SymPy's ``evalf(60)`` of its source expression at
    three random dyadic points (exact in both systems), evaluated at 60 digits;
    tolerance 1e-40 relative to max(|value|, 1e-10)."""
    name, args, expr, _ = entry
    rng = random.Random(zlib.crc32(name.encode()))
    fn = getattr(gen, name)
    expr = sp.sympify(expr)
    for _ in range(3):
        pt = _point(rng, name, args)
        want = expr.subs(pt).evalf(60)
        with mpmath.workdps(60):
            got = fn(mpmath.mp, *[_to_mp(pt[a]) for a in args])
            want_mp = mpmath.mpmathify(str(sp.re(want))) + 1j * mpmath.mpmathify(str(sp.im(want)))
            diff = abs(got - want_mp)
            scale = max(abs(want_mp), mpmath.mpf(10) ** -10)
            assert diff <= mpmath.mpf(10) ** -40 * scale, (name, pt, got, want)


def test_generated_precision_is_not_capped():
    """A float literal would cap results near 1e-16: t̂_e = G_{5/4}(1) from the generated
    code agrees with √π Γ(3/8)/(2Γ(7/8)) computed directly (closed form (3.15)) at 80
    digits to 1e-75 relative, and he(S_f = 2) matches (5/8)^{1/4}."""
    with mpmath.workdps(80):
        ref = mpmath.sqrt(mpmath.pi) * mpmath.gamma(mpmath.mpf(3) / 8) / (
            2 * mpmath.gamma(mpmath.mpf(7) / 8))
        assert abs(gen.that_e(mpmath.mp) - ref) < mpmath.mpf(10) ** -75 * ref
        assert abs(gen.G54(mpmath.mp, mpmath.mpf(1)) - ref) < mpmath.mpf(10) ** -75 * ref
        he = gen.he(mpmath.mp, mpmath.mpf(2))
        assert abs(he - (mpmath.mpf(5) / 8) ** (mpmath.mpf(1) / 4)) < mpmath.mpf(10) ** -75
