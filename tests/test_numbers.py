"""Numbers that travel: every digit asked for, NumPy numbers in, numbers that act as numbers,
results that become DataFrames and Datasets, and errors in the caller's language.

Expected values: S_c to 1000 digits from an independent solve written here (mpmath findroot
on E = ∂E/∂λ = 0 from the 0F1 form of K (3.25) at 1020 digits, not the library's code);
the digits of every quantity compared between the Python repr and the command line's JSON
(the same enclosure rule must give the same strings); NumPy inputs against the same inputs
as decimal strings (identical results); the rest is the shape of results (types, columns,
units) and the refusals of bad input.
"""

import json
import math
from fractions import Fraction

import mpmath
import numpy as np
import pytest
import slump
from slump.eigen.errors import CheckFailed, InputError, UnitError
from slump.eigen.estimate import Estimate
from slump.series.app.cli import main
from slump.series.quantities import names, records


def _cli_json(capsys, *argv):
    assert main([*argv, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def _significant(text):
    return len(text.replace("-", "").replace(".", "").split("e")[0].lstrip("0"))


# --- digits as asked -----------------------------------------------------------------------
def _independent_critical(dps):
    """(λ_c, S_c) from E = ∂E/∂λ = 0, E(λ) = λ F_{2/3}(−aλ) − (16/5) h^{5/2} F_{8/3}(−aλ),
    a = 4h^{3/2}/9, h = (5/8)^{1/4}(S − 1)^{1/2} (3.7), F_b = 0F1(; b; ·), by mpmath's
    findroot at ``dps`` digits (d/dz 0F1(;b;z) = 0F1(;b+1;z)/b)."""
    ctx = mpmath.MPContext()
    ctx.dps = dps
    third = ctx.mpf(1) / 3

    def parts(lam, S):
        h = (ctx.mpf(5) / 8) ** (ctx.mpf(1) / 4) * ctx.sqrt(S - 1)
        return h, 4 * h ** (ctx.mpf(3) / 2) / 9

    def E(lam, S):
        h, a = parts(lam, S)
        return lam * ctx.hyp0f1(2 * third, -a * lam) - ctx.mpf(16) / 5 * h ** 2.5 * \
            ctx.hyp0f1(8 * third, -a * lam)

    def dE(lam, S):
        h, a = parts(lam, S)
        z = -a * lam
        return (ctx.hyp0f1(2 * third, z) - a * lam * ctx.hyp0f1(5 * third, z) / (2 * third)
                + ctx.mpf(16) / 5 * h ** 2.5 * a * ctx.hyp0f1(11 * third, z) / (8 * third))

    return ctx, ctx.findroot([E, dE], (ctx.mpf("1.98376683682903"), ctx.mpf("1.497600574614")))


def test_critical_prints_1000_digits_that_hold(capsys):
    """``slump critical --dps 1000 --json``: S_c with 1000 significant digits, within
    1e-995 (and within its printed error) of the independent solve at 1020 digits."""
    rec = _cli_json(capsys, "critical", "--dps", "1000")["result"]["sf_crit"]
    assert _significant(rec["value"]) == 1000
    ctx, (lam, sc) = _independent_critical(1020)
    difference = abs(ctx.mpf(rec["value"]) - sc)
    assert difference <= ctx.mpf("1e-995") and difference <= ctx.mpf(rec["error"])


def test_solve_prints_every_quantity_to_100_digits(capsys):
    """``slump solve --sf 3.0 --dps 100``: every milestone with 100 significant digits and
    an error ≤ 1e-99·|v|; the Python repr prints the same strings."""
    out = _cli_json(capsys, "solve", "--sf", "3.0", "--dps", "100")["result"]["quantities"]
    av = slump.avalanche("3.0", dps=100)
    for name in names.MILESTONES:
        rec = out[name]
        assert _significant(rec["value"]) == 100, name
        assert Fraction(rec["error"]) <= Fraction(1, 10**99) * abs(Fraction(rec["value"])), name
        assert str(getattr(av, name)) == records.shown(rec), name


@pytest.mark.parametrize("argv, python", [
    (("roots", "--sf", "2.2", "--n", "3", "--dps", "30"),
     lambda: slump.roots("2.2", 3, dps=30)),
    (("roots", "--sf", "2.2", "--n", "3", "--rtol", "1e-9"),
     lambda: slump.roots("2.2", 3, rtol=1e-9)),
    (("critical", "--dps", "30"), lambda: slump.critical(dps=30)),
    (("solve", "--sf", "2.6", "--dps", "30"), lambda: slump.avalanche("2.6", dps=30)),
    (("solve", "--sf", "2.6", "--rtol", "1e-9"), lambda: slump.avalanche("2.6", rtol=1e-9)),
])
def test_python_prints_the_digits_of_the_command_line(argv, python, capsys):
    """The text output is the Python repr, and every Estimate prints the string of its
    JSON record (the same digits: the asked ones, never past the first uncertain one)."""
    assert main([*argv, "--quiet"]) == 0
    text = capsys.readouterr().out
    result = python()
    if argv[0] == "solve":
        for name in names.MILESTONES:
            getattr(result, name)  # compute everything, as the command does
    assert text.strip() == repr(result).strip()
    rec = _cli_json(capsys, *argv)["result"]
    if argv[0] == "roots":
        pairs = [(m.lam, r[names.LAMBDA]) for m, r in zip(result, rec[names.MODES])]
    elif argv[0] == "critical":
        pairs = [(result.sf_crit, rec[names.SF_CRIT]), (result.he_crit, rec[names.HE_CRIT])]
    else:
        pairs = [(getattr(result, k), rec["quantities"][k]) for k in names.MILESTONES]
    for est, r in pairs:
        assert str(est) == records.shown(r)


def test_a_repr_prints_the_digits_asked_not_more():
    """At dps 30 an error of the order 1e-31 prints (not 1e-40 as the 60-digit rule gave)."""
    te = slump.avalanche("3.0", dps=30).te
    assert _significant(te.printed()["value"]) == 30
    assert 1e-32 < float(Fraction(te.printed()["error"])) < 1e-29


def test_certified_output_prints_the_radius_as_its_error():
    r = slump.roots("2.45", 2, dps=20, certify=True)
    header = repr(r).splitlines()[1].split()
    assert header == ["n", "lambda", "C", "C'"] and r[0].lam.error == r[0].radius
    rec = records.estimate(r[0].lam, proven=True, complex_=True)
    assert rec["proven"] is True and "radius" not in rec


# --- numbers in ---------------------------------------------------------------------------
@pytest.mark.parametrize("given, text", [
    (np.float64(2.5), "2.5"), (np.float32(2.2), "2.2"), (np.float16(2.5), "2.5"),
    (np.int64(3), "3"), (np.uint8(2), "2"), (np.array(2.5), "2.5"), (np.array(3), "3")])
def test_numpy_numbers_are_read_as_their_shortest_repr(given, text):
    """A NumPy scalar or 0-d array gives the same avalanche as its decimal string."""
    assert str(slump.avalanche(given, dps=15).te) == str(slump.avalanche(text, dps=15).te)


def test_numpy_counts_precisions_and_loops():
    r = slump.roots(np.float64(3.0), np.int64(3), dps=np.int64(20))
    assert len(r) == 3 and r.accuracy.dps == 20
    te = [float(slump.avalanche(sf, dps=15).te) for sf in np.linspace(2, 3, 3)]
    assert te == sorted(te, reverse=True)  # t_e* (3.16) falls as S_f* grows
    av = slump.avalanche("3.0", dps=15)
    s = av.sample(np.linspace(0, 1, 4, dtype=np.float32))
    assert s.S.shape == (4,) and s.t.dtype == float
    p = av.profile(np.array([0.0, 0.5]), np.array([0.2, 0.8, 1.3]))
    assert p.u.shape == (3, 2) and list(p.stage) == [av.stage_at(t) for t in (0.2, 0.8, 1.3)]
    single = av.profile([0.0, 0.5], np.float64(0.8))
    assert single.u.shape == (2,) and single.u[0] == p.u[1, 0]


# --- numbers out --------------------------------------------------------------------------
def test_estimates_act_as_numbers():
    av = slump.avalanche("3.0", dps=20)
    te, ta = av.te, av.ta
    assert float(te) == float(te.value) and complex(te) == complex(float(te.value))
    assert f"{te:.6f}" == "0.679599" and f"{te:.3e}" == "6.796e-01"
    assert f"{te:.4uf}".startswith("0.6796 ± ")
    v, e = f"{te:.4uf}".split(" ± ")
    assert abs(Fraction(v) - Fraction(str(te.value))) <= Fraction(e)  # the enclosure rule
    assert te < ta and te < 1 and ta > te and not te > 1 and round(te, 3) == 0.68
    assert float(-te) == -float(te) and abs(-te) == te
    arr = np.asarray([te, ta])
    assert arr.dtype == float and arr.tolist() == [float(te), float(ta)]
    lam = slump.roots("2.2", 1, dps=20)[0].lam
    assert complex(lam) == complex(lam.value) and np.asarray(lam).dtype == complex
    with pytest.raises(TypeError):
        float(lam)


def test_an_overdamped_avalanche_displays():
    """t_a* = ∞ and S_a* = 0 print (a notebook cell showing them must not fail)."""
    av = slump.avalanche(1.2)
    assert str(av.ta) == "inf" and f"{av.ta:.3f}" == "inf" and math.isinf(float(av.ta))
    assert str(av.Sa) == "0 ± 0" and float(av.Sa) == 0
    text = repr(av)
    assert "inf" in text and "Avalanche(" in text
    assert av.to_pandas().loc[names.TA, "value"] == math.inf


def test_units_are_checked():
    with pytest.raises(UnitError):
        Estimate(1, 0.1, "mm") + Estimate(2, 0.1, "s")
    with pytest.raises(UnitError):
        Estimate(1, 0.1, "mm") - Estimate(2, 0.1, "m")  # no silent conversion
    with pytest.raises(UnitError):
        assert Estimate(1, 0.1, "mm") < Estimate(2, 0.1, "s")
    speed = Estimate(2, 0.1, "mm") / Estimate(4, 0.1, "s")
    assert speed.unit == "mm/s" and (speed * Estimate(2, 0, "s")).unit == "mm"
    assert (Estimate(3, 0, "mm") ** 2).unit == "mm^2"
    assert str(Estimate(1, 0.1, "mm") + Estimate(2, 0.1, "mm")).endswith(" mm")


# --- to the ecosystem ---------------------------------------------------------------------
@pytest.fixture(scope="module")
def results(tmp_path_factory):
    """One result of every kind (small and fast ones)."""
    from slump.series.direct.reference import compute_reference
    from slump.series.direct.solver import Resolution
    from slump.series.direct.summary import ladder

    av = slump.avalanche("3.0", dps=15)
    out = tmp_path_factory.mktemp("table") / "t.csv"
    ref = compute_reference(2.2, ladder(Resolution(16, 0.04), 2), times=np.linspace(0, 1, 5))
    return {"roots": slump.roots("2.2", 3, dps=15), "critical": slump.critical(dps=15),
            "avalanche": av, "certified": slump.avalanche("2.6", dps=10, certify=True),
            "sample": av.sample([0.1, 0.9, 1.2]), "profile": av.profile([0, 0.5, 1], 0.3),
            "profiles": av.profile([0, 1], [0.3, 0.9]),
            "table": slump.table("2.0", "2.2", 2, 2, dps=12, out=out),
            "read_table": slump.read_table(out), "scene": slump.scene("case3c"),
            "reference_series": ref.series, "reference_profiles": ref.profiles}


KINDS = ["roots", "critical", "avalanche", "certified", "sample", "profile", "profiles",
         "table", "read_table", "scene", "reference_series", "reference_profiles"]


@pytest.mark.parametrize("kind", KINDS)
def test_every_result_becomes_a_dataframe_and_a_dataset(results, kind):
    pd = pytest.importorskip("pandas")
    xr = pytest.importorskip("xarray")
    result = results[kind]
    frame = result.to_pandas()
    assert isinstance(frame, pd.DataFrame) and len(frame) > 0
    ds = result.to_xarray()
    assert isinstance(ds, xr.Dataset) and ds.attrs["Conventions"].startswith("CF-")
    for name, var in ds.data_vars.items():
        if name in names.QUANTITIES and name != names.STAGE:
            assert var.attrs["units"] and var.attrs["long_name"], (kind, name)
        if name + names.ERROR_SUFFIX in ds:
            assert var.attrs["ancillary_variables"] == name + names.ERROR_SUFFIX


def test_table_frames_keep_numbers_or_all_digits(results):
    table = results["table"]
    numeric, decimal = table.to_pandas(), table.to_pandas(decimal=True)
    assert numeric[names.LAMBDA + names.RE_SUFFIX].dtype == float
    assert numeric[names.N].tolist() == [1, 2, 1, 2] and table.path.exists()
    assert decimal[names.SF].tolist() == [r[names.SF] for r in table.rows]
    assert _significant(decimal["lambda_re"][0]) >= 12
    assert [r[names.SF] for r in results["read_table"]] == [r[names.SF] for r in table]
    ds = table.to_xarray()
    assert ds["lambda_re"].dims == (names.SF, names.N) and ds.sizes[names.SF] == 2


def test_a_certified_avalanche_answers_as_an_uncertified_one(results):
    """Same type, same attributes and methods; its samples are estimates, and say so."""
    certified, plain = results["certified"], slump.avalanche("2.6", dps=10)
    assert type(certified) is type(plain) and certified.certified and not plain.certified
    assert dir(certified) == dir(plain)
    assert set(certified.basis) == set(names.MILESTONES) and plain.basis == {}
    s = certified.sample([0.1, 0.5])
    assert "not certified" in s.note and "not certified" in repr(s)
    assert certified.profile([0, 1], 0.2).u.shape == (2,)
    assert certified.to_pandas()[names.PROVEN].all()
    assert "proven" in repr(certified)


def test_to_pandas_without_pandas_says_what_to_install(monkeypatch):
    import builtins

    real = builtins.__import__

    def no_pandas(name, *args, **kwargs):
        if name == "pandas":
            raise ImportError("No module named 'pandas'")
        return real(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", no_pandas)
    with pytest.raises(ImportError, match=r"slump\[pandas\]"):
        slump.avalanche("3.0", dps=15).sample([0.1]).to_pandas()


def test_shipped_scenes_and_schema_are_package_resources(capsys):
    assert {"case1", "case3c"} <= set(slump.scenes())
    assert slump.scene("case3c").scene
    assert main(["scene", "--list"]) == 0
    assert "case1" in capsys.readouterr().out.split()
    assert main(["schema"]) == 0
    schema = json.loads(capsys.readouterr().out)
    assert schema["properties"]["format_version"] == {"const": records.FORMAT_VERSION}


# --- errors in the caller's language ------------------------------------------------------
AV = slump.avalanche("3.0", dps=15)


@pytest.mark.parametrize("call, match", [
    (lambda: slump.roots("1", 2), "sf must exceed 1"),
    (lambda: slump.roots("2.2", 2.5), "n must be an integer"),
    (lambda: slump.roots("2.2", True), "n must be an integer"),
    (lambda: slump.roots(np.bool_(True), 2), "bool"),
    (lambda: slump.roots(complex(2, 1), 2), "real"),
    (lambda: slump.roots(float("nan"), 2), "finite"),
    (lambda: slump.roots(np.float64("inf"), 2), "finite"),
    (lambda: slump.avalanche("3", dps=10, rtol=1e-6), "either dps or rtol"),
    (lambda: slump.avalanche("3", certify="yes"), "certify must be True or False"),
    (lambda: slump.avalanche(1e5), "above 1e"),
    (lambda: slump.avalanche("3", variant="fast"), "variant"),
    (lambda: slump.verify("1.0000001"), "sf - 1 >= 1e-06"),
    (lambda: AV.sample(None), "times must be"),
    (lambda: AV.sample("abc"), "plain decimal"),
    (lambda: AV.sample([]), "at least one time"),
    (lambda: AV.sample([[0.1, 0.2]]), "1-D"),
    (lambda: AV.sample([0.1 + 1j]), "real"),
    (lambda: AV.sample([float("nan")]), "finite"),
    (lambda: AV.sample([10**400]), "must lie in"),
    (lambda: AV.sample([-1]), "must lie in"),
    (lambda: AV.state_at(None), "t must be a real number"),
    (lambda: AV.profile([0.2, 1.5], 0.3), "eta"),
    (lambda: AV.profile(None, 0.3), "eta"),
    (lambda: AV.profile([0.2], None), "t must be"),
    (lambda: slump.table("2", "3", 2, 2, out=123), "out must be a path"),
    (lambda: slump.table("2", "3", 2, 2, out="/tmp"), "directory"),
    (lambda: slump.table("2", "3", 2.0, 2), "points must be an integer"),
    (lambda: slump.scene("no_such_scene"), "no shipped scene"),
])
def test_bad_input_is_an_input_error_naming_the_argument(call, match):
    """Every bad argument: InputError (never TypeError, CheckFailed or a silent answer),
    before any work, in Python's argument names (no command-line flag)."""
    with pytest.raises(InputError, match=match) as caught:
        call()
    assert "--" not in str(caught.value)
    assert not isinstance(caught.value, CheckFailed)


def test_sample_of_a_python_int_time_works():
    """``sample([1])`` (an int time) is the state at t* = 1."""
    s = AV.sample([1])
    assert s.t.tolist() == [1.0] and s.stage[0] == AV.stage_at("1")


def test_a_verification_becomes_a_dataframe_and_a_dataset():
    """``verify``'s result (here on a small ladder, as ``slump verify --grid 16 --levels 2``
    computes it): one row per milestone, the fields of names.AGREEMENT."""
    pytest.importorskip("xarray")
    from slump.eigen.inputs import read_real
    from slump.series.app.results import Verification
    from slump.series.direct.compare import against_semianalytic
    from slump.series.direct.solver import Resolution
    from slump.series.direct.summary import ladder, milestones, solve_levels

    trajs = solve_levels(2.2, ladder(Resolution(16, 0.04), 2))
    result = Verification(read_real("2.2"), against_semianalytic(milestones(trajs),
                                                                slump.avalanche("2.2")))
    frame = result.to_pandas()
    assert list(frame.columns) == list(names.AGREEMENT[1:]) and "te" in frame.index
    assert bool(frame.loc["te", names.WITHIN_ERROR]) and "te" in repr(result)
    assert result.to_xarray()[names.DIFFERENCE].dims == (names.NAME,)
