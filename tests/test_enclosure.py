"""The enclosure rule for everything the commands print: the truth lies within the printed
error (a proven radius, where certified) of the printed value.

Checked at S_f* the paper does not print — 1.3, 1.52, 1.9, 2.7, 5.3, 7.7, 25 — and at the
critical point (S_c as ``slump critical --dps 30`` prints it), for every quantity of
``roots``, ``solve`` (both backends: ``--dps`` on mpmath and ``--rtol 1e-9`` on float64),
``critical``, ``table`` and ``verify``; each test states how many printed numbers it checks
(more than 500 in all).  The commands run in-process; every printed value is parsed at 60
digits and compared with an independent value:

* λ_n: ``mpmath.findroot`` on the Bessel form (3.25) of K(λ) at 45 digits, started from the
  printed root (a different function and solver than the library's entire form and Newton);
* C_n: the projection of the initial state (3.21) on the mode (3.24) with the bilinear form
  B((S,u),(T,v)) = −ST/(8h) + ∫uv dη, by ``mpmath.quad`` at 45 digits (the library uses a
  closed form); C'_n by (3.28) from those λ_n, C_n;
* h_e*, q_e*: the closed forms (3.7), (3.9) at 45 digits;
* everything else (t_e*, t_d*, S_d*, q_d*, φ, ψ, t_a*, S_a*, the states, the critical point
  and its Puiseux coefficients): the library at twice the digits (or more);
* the critical point (S_c, λ_c) also by ``findroot`` on K = ∂K/∂λ = 0 in (λ, S_f*);
* the direct solver's milestones (``verify``) against the semi-analytic values at 20 digits
  (t_e*, q_e*, h_e*, t_d*, S_d*, q_d*; t_a*, S_a* differ by the closure error of (3.31) and
  have no independent truth here).

The double root at S_c makes the pair's λ_{1,2} ill-conditioned there (a perturbation ε of
S_f* moves them by ε^{1/2}); the check uses the library at 40 digits for that case.
"""

import io
import json
from contextlib import redirect_stdout

import mpmath
import pytest
import slump
from slump.series.app.cli import main

SLOPES = ("1.3", "1.52", "1.9", "2.7", "5.3", "7.7", "25")
MODES = 6
CTX = mpmath.MPContext()
CTX.dps = 60
REF_DPS = 45


def cli(*argv):
    """The JSON a command prints (exit status 0 required)."""
    buf = io.StringIO()
    with redirect_stdout(buf):
        code = main([*argv, "--json", "--quiet"])
    assert code == 0, argv
    return json.loads(buf.getvalue())


class Checks:
    """Collects (label, truth, record) and reports every violation at once."""

    def __init__(self):
        self.count, self.failures = 0, []

    def real(self, label, truth, record):
        assert record is not None, label
        if record["value"] in ("inf", "-inf"):
            ok = truth == CTX.inf if record["value"] == "inf" else truth == -CTX.inf
            self._tally(label, ok, truth, record)
            return
        v, e = CTX.mpf(record["value"]), CTX.mpf(record["error"])
        self._tally(label, abs(CTX.mpf(truth) - v) <= e, truth, record)

    def complex(self, label, truth, record):
        v = CTX.mpc(CTX.mpf(record["re"]), CTX.mpf(record["im"]))
        self._tally(label, abs(CTX.mpc(truth) - v) <= CTX.mpf(record["error"]), truth, record)

    def _tally(self, label, ok, truth, record):
        self.count += 1
        if not ok:
            self.failures.append(f"{label}: truth {CTX.nstr(truth, 25)} outside {record}")

    def verify(self, minimum):
        assert not self.failures, f"{len(self.failures)} of {self.count} printed numbers " \
                                  "miss the truth:\n" + "\n".join(self.failures[:20])
        assert self.count >= minimum, self.count


# --- independent references --------------------------------------------------------------
def _h(ctx, sf):
    return (ctx.mpf(5) / 8) ** ctx.mpf("0.25") * ctx.sqrt(ctx.mpf(sf) - 1)


def _K(ctx, lam, h):
    """(3.25): K(λ) = (λ² + 8h) J_{-1/3}(κ) − 8 h^{1/4} J_{2/3}(κ)/λ^{1/2},
    κ = (4/3) λ^{1/2} h^{3/4}."""
    kap = ctx.mpf(4) / 3 * ctx.sqrt(lam) * h ** ctx.mpf("0.75")
    return ((lam**2 + 8 * h) * ctx.besselj(ctx.mpf(-1) / 3, kap)
            - 8 * h ** ctx.mpf("0.25") * ctx.besselj(ctx.mpf(2) / 3, kap) / ctx.sqrt(lam))


def mode_truth(sf, lam_start):
    """(λ_n, C_n, C'_n) at REF_DPS digits, independently of the library (module docstring)."""
    ctx = mpmath.MPContext()
    ctx.dps = REF_DPS
    h = _h(ctx, sf)
    lam = ctx.findroot(lambda z: _K(ctx, z, h), ctx.mpc(lam_start))
    third = ctx.mpf(1) / 3
    kap = 4 * third * ctx.sqrt(lam) * h ** ctx.mpf("0.75")
    J0 = ctx.besselj(-third, kap)

    def f(e):  # (3.24)
        return (e ** ctx.mpf("0.25") * ctx.besselj(-third, kap * e ** ctx.mpf("0.75")) - J0) \
            / (lam * J0)

    def u0(e):  # (3.21b)
        return 2 * third * h ** ctx.mpf("1.5") * (1 - e ** ctx.mpf("1.5"))

    C = (-1 / (8 * h) + ctx.quad(lambda e: u0(e) * f(e), [0, 1])) \
        / (-1 / (8 * h) + ctx.quad(lambda e: f(e) ** 2, [0, 1]))
    Cp = ((ctx.besselj(2 * third, kap) - ctx.besselj(-4 * third, kap))
          / (2 * ctx.sqrt(lam) * h ** ctx.mpf("0.25") * J0) - 1 / (4 * lam * h)) * C  # (3.28)
    if ctx.im(lam) == 0 or abs(ctx.im(lam)) < ctx.mpf(10) ** (-REF_DPS + 5):
        lam, C, Cp = ctx.re(lam), ctx.re(C), ctx.re(Cp)
    return lam, C, Cp


def he_truth(sf):
    """(3.7): h_e* = (5/8)^{1/4} (S_f* − 1)^{1/2}."""
    return _h(CTX, sf)


def qe_truth(sf):
    """(3.9): q_e* = (2/5)(5/8)^{5/8} (S_f* − 1)^{5/4}."""
    return CTX.mpf(2) / 5 * (CTX.mpf(5) / 8) ** (CTX.mpf(5) / 8) * (CTX.mpf(sf) - 1) ** (
        CTX.mpf(5) / 4)


@pytest.fixture(scope="module")
def s_c():
    """S_c as ``slump critical --dps 30`` prints it (a value the paper does not print)."""
    return cli("critical", "--dps", "30")["result"]["sf_crit"]["value"]


@pytest.fixture(scope="module")
def slopes(s_c):
    return SLOPES + (s_c,)


# --- roots -------------------------------------------------------------------------------
def _check_roots(checks, sf, out, truths):
    res = out["result"]
    checks.real(f"roots {sf} h_e", he_truth(sf), res["he"])
    for m, (lam, C, Cp) in zip(res["modes"], truths, strict=True):
        for key, truth in (("lambda", lam), ("C", C), ("Cprime", Cp)):
            checks.complex(f"roots {sf} {out['inputs']} {key}_{m['n']}", truth, m[key])


def _truths(sf, out, s_c):
    if sf == s_c:  # the double root: the library at 40 digits (see the module docstring)
        ref = slump.roots(sf, MODES, dps=40)
        return [(m.lam.value, m.C.value, m.Cprime.value) for m in ref.modes]
    starts = [CTX.mpc(CTX.mpf(m["lambda"]["re"]), CTX.mpf(m["lambda"]["im"]))
              for m in out["result"]["modes"]]
    return [mode_truth(sf, z) for z in starts]


def test_roots_print_enclosures(slopes, s_c):
    """``roots --n 6`` at --dps 15 (mpmath) and --rtol 1e-9 (float64 seeds checked in
    mpmath), and --certify at 2.7 and 25 (the errors proven radii): 8 slopes × 19 at --dps
    15, 7 × 19 at --rtol (not at S_c) and 2 × 19 certified = 323 printed numbers."""
    checks = Checks()
    for sf in slopes:
        runs = [cli("roots", "--sf", sf, "--n", str(MODES), "--dps", "15")]
        if sf != s_c:  # see test_roots_rtol_at_the_critical_point
            runs.append(cli("roots", "--sf", sf, "--n", str(MODES), "--rtol", "1e-9"))
        if sf in ("2.7", "25"):
            runs.append(cli("roots", "--sf", sf, "--n", str(MODES), "--dps", "20", "--certify"))
        truths = _truths(sf, runs[0], s_c)
        for out in runs:
            _check_roots(checks, sf, out, truths)
    checks.verify(minimum=8 * 19 + 7 * 19 + 2 * 19)


def test_roots_rtol_at_the_critical_point(s_c):
    """``roots --rtol 1e-9`` at S_c (printed to 30 digits) should print enclosures like
    ``--dps 15`` does there."""
    out = cli("roots", "--sf", s_c, "--n", str(MODES), "--rtol", "1e-9")
    checks = Checks()
    _check_roots(checks, s_c, out, _truths(s_c, out, s_c))
    checks.verify(minimum=19)


# --- solve -------------------------------------------------------------------------------
QUANTITIES = ("he", "te", "qe", "td", "Sd", "qd", "phi", "psi", "ta", "Sa")
TIMES = ("0.2", "0.9", "1.4")
FIELDS = ("S", "q", "h", "gamma_b", "u_s")


def _quantity_truths(sf, ref):
    out = {k: getattr(ref, k) for k in QUANTITIES}
    truths = {k: (None if v is None else v.value) for k, v in out.items()}
    truths["he"], truths["qe"] = he_truth(sf), qe_truth(sf)
    return truths


def _check_solve(checks, sf, runs):
    ref = slump.avalanche(sf, dps=20)
    truths = _quantity_truths(sf, ref)
    states = {t: ref.state_at(t) for t in TIMES}
    for flags in runs:
        out = cli("solve", "--sf", sf, *flags, "--at", ",".join(TIMES))["result"]
        assert out["regime"] == ref.regime, (sf, flags)
        for k in QUANTITIES:
            if truths[k] is None:
                assert out["quantities"][k] is None, (sf, k)
                continue
            checks.real(f"solve {sf} {flags} {k}", truths[k], out["quantities"][k])
        for s in out["states"]:
            want = states[s["t"]]
            assert s["stage"] == want.stage, (sf, flags, s["t"])
            for f in FIELDS:
                checks.real(f"solve {sf} {flags} {f}({s['t']})", getattr(want, f).value, s[f])


BOTH_BACKENDS = (("--dps", "10"), ("--rtol", "1e-9"))


def test_solve_prints_enclosures(s_c):
    """``solve --at 0.2,0.9,1.4`` on both backends (--dps 10 on mpmath, --rtol 1e-9 on
    float64) against the library at 20 digits (h_e*, q_e* against (3.7), (3.9)): per
    slope up to 10 quantities and 3 × 5 state values, twice (at S_c: --rtol only, see
    the next test): more than 300 numbers."""
    checks = Checks()
    for sf in SLOPES:
        _check_solve(checks, sf, BOTH_BACKENDS)
    _check_solve(checks, s_c, BOTH_BACKENDS[1:])
    checks.verify(minimum=300)


def test_solve_at_the_critical_point_dps10(s_c):
    """At S_f* = S_c (30 digits, 1e-31 above critical damping; t_d* ≈ 1.5e15) ``--dps 10``
    prints enclosures (against the library at 20 digits), and every quantity's own
    relative error estimate is below the 10 digits asked for.  (φ, ψ used to lie 4-7
    times their printed error off, with errors of 3e-6: δ² had kept 13 digits, and the
    sums at t_d* rounded βτ_d, cτ_d at the working digits.)"""
    checks = Checks()
    _check_solve(checks, s_c, BOTH_BACKENDS[:1])
    checks.verify(minimum=20)
    av = slump.avalanche(s_c, dps=10)
    for k in QUANTITIES:
        est = getattr(av, k)
        assert CTX.mpf(est.error) <= CTX.mpf("1e-10") * abs(CTX.mpf(est.value)), k


# --- critical ----------------------------------------------------------------------------
def _critical_truth():
    """(S_c, λ_c) by findroot on K = ∂K/∂λ = 0 at 45 digits, and the library at 60 digits."""
    ctx = mpmath.MPContext()
    ctx.dps = REF_DPS
    lib = slump.critical(dps=60)

    def system(lam, sf):
        h = _h(ctx, sf)
        return _K(ctx, lam, h), ctx.diff(lambda z: _K(ctx, z, h), lam)

    lam, sf = ctx.findroot(system, (ctx.mpf(lib.lambda_crit.value), ctx.mpf(lib.sf_crit.value)))
    assert abs(sf - lib.sf_crit.value) < ctx.mpf(10) ** -40
    assert abs(lam - lib.lambda_crit.value) < ctx.mpf(10) ** -40
    return {"sf_crit": sf, "lambda_crit": lam, "he_crit": _h(CTX, sf),
            "puiseux": dict(zip("abc", (p.value for p in lib.puiseux)))}


def test_critical_prints_enclosures():
    """``critical`` at --dps 10, 20 (certified: the errors are proven radii), 30 and --rtol
    1e-12: 6 quantities each = 24 numbers."""
    truth = _critical_truth()
    checks = Checks()
    for flags in (("--dps", "10"), ("--dps", "20", "--certify"), ("--dps", "30"),
                  ("--rtol", "1e-12")):
        res = cli("critical", *flags)["result"]
        for k in ("sf_crit", "lambda_crit", "he_crit"):
            checks.real(f"critical {flags} {k}", truth[k], res[k])
        for k in "abc":
            checks.real(f"critical {flags} puiseux {k}", truth["puiseux"][k],
                        res["puiseux"][k])
    checks.verify(minimum=24)


# --- table -------------------------------------------------------------------------------
def test_table_prints_enclosures(tmp_path):
    """``table --sf-from 1.3 --sf-to 2.7 --points 5 --n 3 --dps 15 --certify``: 15 rows of
    λ, C, C' (each error a proven radius) = 45 numbers, against the independent
    references."""
    out = tmp_path / "t.json"
    cli("table", "--sf-from", "1.3", "--sf-to", "2.7", "--points", "5", "--n", "3", "--dps",
        "15", "--certify", "--format", "json", "--out", str(out))
    rows = json.loads(out.read_text(encoding="utf-8"))["result"]["rows"]
    assert len(rows) == 15
    checks = Checks()
    for row in rows:
        start = CTX.mpc(CTX.mpf(row["lambda"]["re"]), CTX.mpf(row["lambda"]["im"]))
        lam, C, Cp = mode_truth(row["sf"], start)
        for key, truth in (("lambda", lam), ("C", C), ("Cprime", Cp)):
            checks.complex(f"table {row['sf']} {key}_{row['n']}", truth, row[key])
    checks.verify(minimum=45)


# --- verify ------------------------------------------------------------------------------
DIRECT_TRUTHS = ("te", "qe", "he", "td", "Sd", "qd")


def test_verify_prints_enclosures():
    """``verify --dps 10`` (default ladder) at 1.9 and 2.7: the semi-analytic values of all 8
    milestones against the library at 20 digits, the direct t_e, q_e, h_e, t_d, S_d, q_d
    against the semi-analytic values (module docstring): 28 numbers."""
    checks = Checks()
    for sf in ("1.9", "2.7"):
        ref = slump.avalanche(sf, dps=20)
        for m in cli("verify", "--sf", sf, "--dps", "10")["result"]["milestones"]:
            truth = getattr(ref, m["name"]).value
            checks.real(f"verify {sf} semi {m['name']}", truth, m["semi_analytic"])
            if m["name"] in DIRECT_TRUTHS:
                checks.real(f"verify {sf} direct {m['name']}", truth, m["direct"])
    checks.verify(minimum=28)
