"""The eigen layer is safe in threads and leaves the global mpmath context alone (README,
"Precision, threads and how a solution is built").

find_roots, find_critical and track at mixed precision (15, 60, 100 digits) in a
ThreadPoolExecutor(4) give results identical, digit for digit (==), to serial runs, and
mpmath.mp.dps / mpmath.mp.prec are what they were before (set to an odd 17 digits here,
so a library that resets the precision to the default 15 is caught too).  Expected values:
the serial runs of the same calls.  A source check states the rule: no code in eigen/
uses the global context (mpmath.workdps, mpmath.mp.dps, mpmath.mpf(...), mpmath.hyp0f1(...),
...); only ``mpmath.MPContext`` and the hand-over constant ``GLOBAL`` of eigen/accuracy.py.
"""

import concurrent.futures
import re
from pathlib import Path

import mpmath
import pytest
from slump.eigen import continuation, critical, roots

EIGEN = Path(__file__).resolve().parent.parent / "eigen"


@pytest.fixture
def odd_global_precision():
    saved = mpmath.mp.dps
    mpmath.mp.dps = 17
    yield
    mpmath.mp.dps = saved


def _tasks():
    """(function, args) of 12 calls at 15, 60 and 100 digits."""
    out = []
    for dps in (15, 60, 100):
        out += [(roots.find_roots, ("2.2", 4, dps)),
                (roots.find_roots, ("1.4", 3, dps)),
                (critical.find_critical, (dps,)),
                (continuation.track, (["1.3", "1.35"], 2, dps))]
    return out


def _digits(result):
    """Every number of a result as its exact (mantissa, exponent) pairs, and its counts."""
    if isinstance(result, roots.RootSet):
        return [(r.value._mpf_ if r.is_real else r.value._mpc_, r.error._mpf_, r.newton_steps)
                for r in result.roots] + [result.evaluations]
    if isinstance(result, critical.CriticalPoint):
        return [x._mpf_ for x in (result.sf_crit, result.lambda_crit, result.sf_error,
                                  *result.puiseux)] + [result.evaluations]
    return [[(r.value._mpf_ if r.is_real else r.value._mpc_, r.error._mpf_) for r in p.roots]
            for p in result.points] + [result.evaluations]


def test_mixed_precision_threads_equal_serial(odd_global_precision):
    """12 calls in ThreadPoolExecutor(4) equal the serial ones; global precision untouched."""
    critical.find_critical.cache_clear()
    serial = [_digits(f(*args)) for f, args in _tasks()]
    assert (mpmath.mp.dps, mpmath.mp.prec) == (17, 60)
    critical.find_critical.cache_clear()
    with concurrent.futures.ThreadPoolExecutor(4) as pool:
        futures = [pool.submit(f, *args) for f, args in _tasks()]
        threaded = [_digits(f.result()) for f in futures]
    assert (mpmath.mp.dps, mpmath.mp.prec) == (17, 60)
    for k, (a, b) in enumerate(zip(serial, threaded, strict=True)):
        assert a == b, _tasks()[k]


FLOAT64_SLOPES = ("1.7", "2.2", "3.0", "4.5", "7.7", "12.0")


def _float64_roots(sf):
    rs = roots.find_roots(sf, 12, path="float64")
    return [(r.value, r.error, r.residual) for r in rs.roots]


def test_float64_checks_in_threads_equal_serial():
    """The float64 path's mpmath checks (eigen.kfunc.float_root_check: a context per
    thread, results cached) give in ThreadPoolExecutor(4) exactly the serial values; the
    cache is emptied before each run, so every check is evaluated in its thread."""
    roots.float_root_check.cache_clear()
    serial = [_float64_roots(sf) for sf in FLOAT64_SLOPES * 2]
    roots.float_root_check.cache_clear()
    with concurrent.futures.ThreadPoolExecutor(4) as pool:
        threaded = list(pool.map(_float64_roots, FLOAT64_SLOPES * 2))
    assert serial == threaded


def test_private_context_results():
    """With ctx given, the numbers belong to it and its precision is restored."""
    ctx = mpmath.MPContext()
    ctx.dps = 23
    rs = roots.find_roots("2.2", 3, 40, ctx=ctx)
    assert ctx.dps == 23 and rs.ctx is ctx
    assert all(type(r.value) in ctx.types for r in rs.roots)
    assert [r.value for r in rs.roots] == roots.find_roots("2.2", 3, 40).values()


#: a call of an mpmath function (at the global precision), the global context itself,
#: a ``from mpmath import``, or a global precision setting.
_GLOBAL_USE = re.compile(r"\bmpmath\.(?!MPContext\b)\w+\s*\(|\bmpmath\.mp\b"
                         r"|\bfrom mpmath import\b|\bmp\.(dps|prec)\b")


#: the generated closed forms (symbolic/generated.py) take their context as an argument;
#: codegen's printer writes ``mpmath.hyp0f1(`` only as text that becomes ``ctx.hyp0f1(``.
_LAYERS = ("symbolic", "eigen", "series", "papers")
_SKIP = {"generated.py"}
_ALLOWED = {("accuracy.py", "GLOBAL = mpmath.mp"),
            ("codegen.py", 'return f"mpmath.hyp0f1({self._print(bq[0])}, {self._print(arg)})"'),
            ("codegen.py",
             'return f"mpmath.hyp2f1({a1}, {a2}, {self._print(bq[0])}, {self._print(arg)})"')}


def test_library_source_uses_no_global_context():
    """Rule: library code (symbolic/, eigen/, series/, papers/) computes only in private
    contexts passed down.  No ``mpmath.f(...)`` call except ``mpmath.MPContext()`` (so no
    mpmath.workdps, mpmath.mpf, mpmath.hyp0f1, ...), no ``mpmath.mp`` except the one
    hand-over constant ``GLOBAL = mpmath.mp`` of eigen/accuracy.py (never computed in),
    no ``from mpmath import`` (but ``from mpmath.libmp import`` of raw helpers), no
    ``mp.dps``/``mp.prec``.  Type names in isinstance checks and annotations
    (``mpmath.mpf``) are allowed.  Docstrings and comments are not code and are skipped."""
    offending = []
    root = EIGEN.parent
    for path in sorted(p for layer in _LAYERS for p in (root / layer).rglob("*.py")):
        if path.name in _SKIP:
            continue
        text = path.read_text(encoding="utf-8")
        code = re.sub(r'"""[\s\S]*?"""', "", text)  # docstrings
        for line in code.splitlines():
            line = line.split("#", 1)[0]
            if (path.name, line.strip()) in _ALLOWED:
                continue
            if line.lstrip().startswith("from mpmath.libmp import"):
                continue
            if _GLOBAL_USE.search(line):
                offending.append(f"{path.relative_to(root)}: {line.strip()}")
    assert not offending, "\n".join(offending)
