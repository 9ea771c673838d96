"""What the Python API returns for roots, the critical point and a verification.

One result type per concept, certified or not: a :class:`RootsResult` of :class:`Mode`
objects, a :class:`CriticalResult`, a :class:`Verification`.  Each has a ``certified``
flag (where a certificate exists), its errors are proven radii when certified, its repr
is a small table printing the digits the command line prints, and ``to_pandas()`` /
``to_xarray()`` give the numbers to the ecosystem (columns and variables named by
:mod:`slump.series.quantities.names`).
"""

from dataclasses import dataclass, field

from slump.eigen.accuracy import Accuracy
from slump.eigen.enclose import parts
from slump.eigen.estimate import Estimate
from slump.eigen.inputs import ExactReal
from slump.series.model.text_table import table_text
from slump.series.quantities import frames, names, records

#: the line a certified result's table ends with.
PROVEN_NOTE = "certified: every ± is a proven radius (Arb ball arithmetic)"


class ItemsResult:
    """A result read as the sequence of its items, the tuple field named by ``ITEMS`` (the
    roots of a :class:`RootsResult`, the rows of a table...): ``len``, indexing, iteration."""

    ITEMS = ""

    def __len__(self):
        return len(getattr(self, self.ITEMS))

    def __getitem__(self, k):
        return getattr(self, self.ITEMS)[k]

    def __iter__(self):
        return iter(getattr(self, self.ITEMS))


@dataclass(frozen=True)
class Mode:
    """One root λ_n of K(λ) = 0 (3.25) with its coefficients C_n and C'_n (3.28).

    Certified, ``radius`` (an mpf) is the proven radius of a disc about ``lam.value`` (the
    Arb box's exact midpoint) holding exactly this root, equal to ``lam.error``; ``ball``
    is the box (``print(ball)`` shows it at flint's current precision); ``C.error`` and
    ``Cprime.error`` are proven bounds too.  Uncertified, the errors are estimates and
    ``radius`` and ``ball`` are None."""

    n: int
    lam: Estimate
    C: Estimate
    Cprime: Estimate
    radius: object = None
    ball: object = field(default=None, compare=False, repr=False)

    @property
    def certified(self):
        return self.radius is not None


def _mode_columns(modes, decimal):
    """{name: column} of λ, C, C' (real and imaginary parts and errors) of ``modes``:
    floats, or the printed decimal strings (all the digits) with ``decimal``."""
    out = {names.N: [m.n for m in modes]}
    for name in names.MODE:
        re_name, im_name = names.parts_of(name)
        out[re_name], out[im_name], out[names.error_of(name)] = [], [], []
        for m in modes:
            est = getattr(m, {names.LAMBDA: "lam"}.get(name, name))
            if decimal:
                rec = records.estimate(est, complex_=True)
                cells = (rec["re"], rec["im"], rec["error"])
            else:
                re, im = parts(est.value)
                cells = (float(re), 0.0 if im is None else float(im), float(est.error))
            for column, cell in zip((re_name, im_name, names.error_of(name)), cells):
                out[column].append(cell)
    return out


@dataclass(frozen=True, repr=False)
class RootsResult(ItemsResult):
    """The first N roots of (3.25) for one S_f*, with the evidence of the count.

    ``count`` roots lie inside the circle |λ - centre| < ``contour_radius`` (argument
    principle, equal to the Rouché count); ``certified`` says whether the roots and that
    count are proven (ball arithmetic, :mod:`slump.eigen.count`): then the count includes
    every root up to the circle (often more than the ``n`` asked for) and every error is
    a proven radius.
    """

    sf: ExactReal
    accuracy: Accuracy
    he: Estimate
    modes: tuple
    count: int
    centre: object
    contour_radius: object
    certified: bool = False
    evaluations: int = field(default=0, compare=False)
    ITEMS = "modes"

    @property
    def count_proven(self):
        """Whether the count is a proof (it is exactly when the result is certified)."""
        return self.certified

    def __repr__(self):
        head = (f"RootsResult(sf={self.sf}, {self.accuracy}"
                f"{', certified' if self.certified else ''}): h_e* = {self.he}; "
                f"{self.count} roots in |λ - {float(self.centre):g}| < "
                f"{float(self.contour_radius):.4g} "
                f"({'proven' if self.certified else 'numerical evidence'})")
        rows = [[m.n, str(m.lam), str(m.C), str(m.Cprime)] for m in self.modes]
        note = "\n" + PROVEN_NOTE if self.certified else ""
        return head + "\n" + table_text(rows, [names.N, names.LAMBDA, names.C, "C'"]) + note

    def columns(self, decimal=False):
        """{name: column}: sf, n, the parts and errors of λ, C, C', and proven."""
        out = {names.SF: [self.sf.text] * len(self.modes) if decimal
               else [float(self.sf)] * len(self.modes)}
        out.update(_mode_columns(self.modes, decimal))
        out[names.PROVEN] = [self.certified] * len(self.modes)
        return out

    def to_pandas(self, decimal=False):
        """One row per root, the columns of a root table (``slump table``): floats, or
        with ``decimal`` the printed decimal strings with all their digits (needs
        pandas)."""
        return frames.data_frame(self.columns(decimal))

    def to_xarray(self):
        """A CF-style Dataset along the root index ``n`` (needs xarray)."""
        import numpy as np

        columns = self.columns()
        del columns[names.SF]
        columns[names.PROVEN] = np.array(columns[names.PROVEN], dtype="i1")
        return frames.along(names.N, columns, sf=self.sf.text, certified=int(self.certified),
                            count=self.count)


@dataclass(frozen=True, repr=False)
class CriticalResult:
    """Critical damping (§3.2): S_f,crit*, λ_c, h_e*(S_c) and the Puiseux coefficients
    (a, b, c) of λ_{1,2} ≈ λ_c ∓ a ε^{1/2} + b ε ∓ c ε^{3/2}, ε = S_c − S_f*.

    Certified: a box |λ − λ_c| ≤ ``radius_lambda``, |S_f* − S_c| ≤ ``radius_sf`` is proven
    (Krawczyk, Arb) to hold exactly one double root; the errors of ``sf_crit`` and
    ``lambda_crit`` are those radii and ``he_crit`` is the ball of h_e* (3.7) over the S_c
    interval; the Puiseux coefficients stay estimates."""

    accuracy: Accuracy
    sf_crit: Estimate
    lambda_crit: Estimate
    he_crit: Estimate
    puiseux: tuple
    certified: bool = False

    @property
    def radius_sf(self):
        """The proven radius of S_c (None when not certified)."""
        return self.sf_crit.error if self.certified else None

    @property
    def radius_lambda(self):
        """The proven radius of λ_c (None when not certified)."""
        return self.lambda_crit.error if self.certified else None

    def _quantities(self):
        return list(zip(names.CRITICAL, (self.sf_crit, self.lambda_crit, self.he_crit)))

    def __repr__(self):
        rows = [[name, str(est), "proven" if self.certified else "estimate"]
                for name, est in self._quantities()]
        rows += [[f"puiseux {k}", str(c), "estimate"]
                 for k, c in zip(names.PUISEUX_COEFFICIENTS, self.puiseux)]
        head = f"CriticalResult({self.accuracy}{', certified' if self.certified else ''})"
        note = ("\n" + PROVEN_NOTE + "; the Puiseux coefficients are estimates"
                if self.certified else "")
        return head + "\n" + table_text(rows, ["quantity", "value ± error", "error"]) + note

    def to_pandas(self):
        """S_c, λ_c, h_e*(S_c) and the Puiseux coefficients as a DataFrame indexed by name:
        value, error (floats) and whether the error is proven (needs pandas)."""
        rows = self._quantities() + [(f"{names.PUISEUX}_{k}", c) for k, c in
                                     zip(names.PUISEUX_COEFFICIENTS, self.puiseux)]
        frame = frames.data_frame({
            names.NAME: [k for k, _ in rows], "value": [float(e.value) for _, e in rows],
            "error": [float(e.error) for _, e in rows],
            names.PROVEN: [self.certified and k in names.CRITICAL for k, _ in rows]})
        return frame.set_index(names.NAME)

    def to_xarray(self):
        """The same as a CF-style Dataset of scalars (needs xarray)."""
        variables = {}
        for name, est in self._quantities():
            variables[name] = ((), float(est.value))
            variables[names.error_of(name)] = ((), float(est.error))
        return frames.dataset({}, variables, certified=int(self.certified))


@dataclass(frozen=True, repr=False)
class Verification(ItemsResult):
    """The direct moving-boundary solver against the semi-analytic solution at ``sf``:
    one :class:`~slump.series.direct.compare.Agreement` per milestone (the direct value
    with its Richardson error, the semi-analytic value with its own, their difference, and
    whether they agree within the combined error: expected for entrainment and bypass; for
    t_a*, S_a* the difference is the error of the closure (3.31))."""

    sf: ExactReal
    milestones: tuple
    ITEMS = "milestones"

    def columns(self):
        """{name: column} of every field of the milestones (names.AGREEMENT)."""
        return {k: [getattr(a, k) for a in self.milestones] for k in names.AGREEMENT}

    def __repr__(self):
        rows = [[a.name, f"{a.direct:.12g} ± {a.direct_error:.2g}",
                 f"{a.semi_analytic:.12g} ± {a.semi_analytic_error:.2g}",
                 f"{a.difference:+.2e}", "yes" if a.within_error else "no"]
                for a in self.milestones]
        return (f"Verification(sf={self.sf})\n"
                + table_text(rows, ["name", "direct", "semi-analytic", "difference",
                                    "within error"]))

    def to_pandas(self):
        """One row per milestone (needs pandas)."""
        return frames.data_frame(self.columns()).set_index(names.NAME)

    def to_xarray(self):
        """A Dataset along the milestone ``name`` (needs xarray)."""
        return frames.along(names.NAME, self.columns(), sf=self.sf.text)
