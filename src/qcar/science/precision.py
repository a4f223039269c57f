"""What a printed number stands for: rounding sets, ranges over them, and verdicts.

The thesis prints its matrices, parameters and norms to a few digits.  A printed
number stands for every value that prints the same, so a quantity computed
from printed numbers is not one value but a *range*: the set of values it takes
as each printed entry moves inside its rounding interval.  A verdict about such
a quantity must hold over that whole set; where it flips inside the set the
printed precision cannot decide, and the verdict is ``inconclusive``.

Rounding intervals
------------------
How an entry was printed decides its interval.  The transcription
(``data/thesis.yaml``) records a ``printed_format`` on each block, with the
evidence for it; :func:`interval` implements the three formats met:

``"%.4g"``
    Four significant digits with trailing zeros stripped (MATLAB's
    state-space display; C's ``%.4g``).  ``"1"`` stands for [0.99995, 1.0005):
    the digits that were stripped are zeros, not unknowns.  Every entry of such
    a block must print back to itself under ``%.4g`` (a test checks this).
``"%.4f"``
    Four decimals (MATLAB ``format short``): half a unit of the fourth decimal.
``"literal"``
    Half a unit in the last printed digit, for text typed by hand or printed in
    no single display format (``"333.3"`` -> ±0.05, ``"20"`` -> ±0.5).

In every format a bare ``0`` (or ``-0``) is exact: MATLAB prints an exact zero
as ``0`` in all its display formats (a tiny value prints with its own digits),
and in a typed equation a zero is a missing term.  Entries a block lists under
``exact_entries`` (the state definition's kinematic rows, for instance) are
exact too, with the reason given there.

Ranges
------
:func:`value_range` bounds a scalar function over a :class:`RoundingSet` from
inside: every value it reports is attained by a member of the set (it was
computed at that member), so the true range contains the reported one.  The
search combines the nominal point, the vertices a first-order model points to,
seeded uniform samples and random vertices, and bounded local refinement from
the best of them.  For the small rounding boxes met here the function is close
to affine and the first-order vertices are already near the extremes; the
refinement makes that an estimate that can only widen.

Examples
--------
>>> interval("996.8", "%.4g")
(996.75, 996.85)
>>> interval("1", "%.4g")
(0.99995, 1.0005)
>>> interval("-5.0000", "%.4f")
(-5.00005, -4.99995)
>>> interval("0", "literal")
(0.0, 0.0)
>>> verdict_from_sets((2923.5, 2924.5), (2920.0, 2930.0))
'reproduced'
>>> verdict_from_sets((2923.5, 2924.5), (2924.0, 2930.0))
'inconclusive'
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from decimal import Decimal
from typing import Any, Callable, Iterable, Mapping, Sequence

import numpy as np
import scipy.optimize

__all__ = [
    "FORMATS", "PrecisionError", "interval", "prints_as", "Entry", "RoundingSet",
    "Range", "value_range", "fraction", "verdict_from_sets", "combine_verdicts",
]

FORMATS = ("%.4g", "%.4f", "literal")

_NUMBER = re.compile(r"^[+-]?(\d+(\.\d*)?|\.\d+)([eE][+-]?\d+)?$")


class PrecisionError(ValueError):
    """A printed entry or a format that this module cannot interpret."""


def _check(text: str, fmt: str) -> str:
    s = str(text).strip()
    if fmt not in FORMATS:
        raise PrecisionError(f"printed_format {fmt!r} is not one of {FORMATS}")
    if not _NUMBER.match(s):
        raise PrecisionError(f"printed entry {text!r} is not a decimal number")
    return s


def _is_zero(s: str) -> bool:
    return Decimal(s) == 0 and "." not in s.lower().split("e")[0]


def _last_digit_unit(s: str) -> Decimal:
    """10^k of the last printed digit of a decimal string (exponent included)."""
    mant, _, exp = s.lower().partition("e")
    decimals = len(mant.split(".")[1]) if "." in mant else 0
    return Decimal(1).scaleb(-decimals + (int(exp) if exp else 0))


def interval(text: str, fmt: str) -> tuple[float, float]:
    """The closed interval of values that print as ``text`` in format ``fmt``.

    Parameters
    ----------
    text : str
        The entry exactly as printed (``"-4.769e+05"``, ``"1.0000"``, ``"-0"``).
    fmt : str
        One of :data:`FORMATS` (see the module docstring).

    Returns
    -------
    (float, float)
        Lower and upper end.  The ends themselves are rounding ties; they are
        included, which errs towards a larger set.

    Raises
    ------
    PrecisionError
        If ``text`` is not a decimal number, ``fmt`` is unknown, or a ``%.4g``
        entry does not print back to itself (it was not printed that way).
    """
    s = _check(text, fmt)
    if _is_zero(s):
        return 0.0, 0.0
    x = Decimal(s)
    if x == 0 and fmt != "literal":
        # A display format prints a value too small for its digits as "0.0000" or "-0.0000",
        # keeping the sign; typed text may drop it.
        half = float(_last_digit_unit(s) / 2)
        return (-half, 0.0) if s.lstrip().startswith("-") else (0.0, half)
    if fmt == "literal":
        half = _last_digit_unit(s) / 2
        lo, hi = x - half, x + half
    elif fmt == "%.4f":
        if not prints_as(float(x), s, fmt):
            raise PrecisionError(f"printed entry {text!r} is not in format %.4f (expected 4 decimals)")
        lo, hi = x - Decimal("0.00005"), x + Decimal("0.00005")
    else:
        if not prints_as(float(x), s, fmt):
            raise PrecisionError(f"printed entry {text!r} does not print back to itself under %.4g")
        mag = abs(x)
        e = mag.adjusted()                       # 10^e <= |x| < 10^(e+1)
        half_up = Decimal(5).scaleb(e - 4)       # half a unit of the 4th significant digit
        # Just below a power of ten the 4th significant digit is ten times finer.
        half_down = half_up / 10 if mag == Decimal(1).scaleb(e) else half_up
        if x > 0:
            lo, hi = x - half_down, x + half_up
        else:
            lo, hi = x - half_up, x + half_down
    return float(lo), float(hi)


def prints_as(value: float, text: str, fmt: str) -> bool:
    """Whether ``value`` prints as ``text`` in ``fmt`` (``literal``: to the same last digit).

    Parameters
    ----------
    value : float
        The number to test.
    text : str
        The printed entry (surrounding blanks ignored).
    fmt : str
        One of :data:`FORMATS`.  ``"%.4g"`` and ``"%.4f"`` compare the
        formatted string (a printed zero such as ``"0"`` or ``"-0"`` also
        matches an exact 0); ``"literal"`` (and any other string) tests
        membership of ``interval(text, "literal")``.

    Returns
    -------
    bool
        Whether ``value`` is one of the numbers ``text`` stands for.

    Raises
    ------
    PrecisionError
        From :func:`interval`, on the ``"literal"`` path, if ``text`` is not
        a decimal number.

    Examples
    --------
    >>> prints_as(1.23449, "1.234", "%.4g"), prints_as(1.2346, "1.234", "%.4g")
    (True, False)
    """
    s = str(text).strip()
    if fmt == "%.4g":
        return f"{value:.4g}" == s or (_is_zero(s) and value == 0)
    if fmt == "%.4f":
        return f"{value:.4f}" == s or (_is_zero(s) and value == 0)
    lo, hi = interval(s, "literal")
    return lo <= value <= hi


@dataclass(frozen=True)
class Entry:
    """One free printed entry of a rounding set.

    Parameters
    ----------
    block : str
        Name of the block (a transcription key path).
    index : tuple of int
        Position of the entry in the block's array.
    text : str
        The entry as printed.
    nominal : float
        The printed value.
    lo, hi : float
        Ends of the entry's rounding interval (:func:`interval`), lo < hi.
    """

    block: str
    index: tuple[int, ...]
    text: str
    nominal: float
    lo: float
    hi: float

    @property
    def name(self) -> str:
        """``block[i,j]`` in the transcription's key-path notation."""
        return f"{self.block}[{','.join(str(i) for i in self.index)}]"


class RoundingSet:
    """The box of values consistent with a group of printed arrays.

    A point of the set is a vector ``u`` in [-1, 1]^dim, one coordinate per
    free entry: ``u = -1`` is the entry's lower end, ``0`` the printed value,
    ``+1`` the upper end (linear in between on each side, since the ends may
    sit at different distances).

    Parameters
    ----------
    blocks : mapping of str to (texts, format, exact)
        For each block name, the printed texts (nested lists of str, as
        :func:`qcar.science.thesis.printed` returns them), its format, and a
        collection of indices that are exact by construction.
    ties : sequence of (str, tuple, str, tuple, float)
        ``(target block, target index, source block, source index, sign)``:
        the target entry is the same quantity as the source, times ``sign``
        (a model's structure printing one number in two places).  The
        target is not free; its printed text must equal ``sign`` times the
        source's, so that tied members stay inside the box.

    Examples
    --------
    >>> rs = RoundingSet({"k": ([["2.5", "0"]], "literal", ())})
    >>> rs.dim, rs.entries[0].name
    (1, 'k[0,0]')
    >>> rs.at(np.array([1.0]))["k"].tolist()
    [[2.55, 0.0]]
    """

    def __init__(self, blocks: Mapping[str, tuple[Any, str, Iterable[Sequence[int]]]],
                 ties: Sequence[tuple[str, tuple[int, ...], str, tuple[int, ...], float]] = ()):
        self.ties = [(tb, tuple(ti), sb, tuple(si), float(sign)) for tb, ti, sb, si, sign in ties]
        targets: dict[str, set[tuple[int, ...]]] = {}
        for tb, ti, sb, si, sign in self.ties:
            if tb not in blocks or sb not in blocks:
                raise PrecisionError(f"tie {tb}{list(ti)} <- {sb}{list(si)}: unknown block")
            t = str(np.array(blocks[tb][0], dtype=object)[ti]).strip()
            src = str(np.array(blocks[sb][0], dtype=object)[si]).strip()
            if sign not in (1.0, -1.0) or Decimal(t) != Decimal(int(sign)) * Decimal(src):
                raise PrecisionError(f"tie {tb}{list(ti)} = {sign:+g} × {sb}{list(si)}: printed {t!r} and {src!r} "
                                     "differ beyond the sign, so tied members would leave the box")
            targets.setdefault(tb, set()).add(ti)
        self.nominal: dict[str, np.ndarray] = {}
        self._lo: dict[str, np.ndarray] = {}
        self._hi: dict[str, np.ndarray] = {}
        self.entries: list[Entry] = []
        for name, (texts, fmt, exact) in blocks.items():
            arr = np.array(texts, dtype=object)
            if arr.size == 0:
                raise PrecisionError(f"block {name!r} has no entries")
            nominal = np.vectorize(lambda t: float(Decimal(str(t).strip())), otypes=[float])(arr)
            lo, hi = np.empty_like(nominal), np.empty_like(nominal)
            exact_set = {tuple(int(i) for i in ix) for ix in exact} | targets.get(name, set())
            for ix in np.ndindex(arr.shape):
                try:
                    a, b = interval(arr[ix], fmt)
                except PrecisionError as err:
                    raise PrecisionError(f"{name}{list(ix)}: {err}") from None
                if ix in exact_set:
                    a = b = nominal[ix]
                lo[ix], hi[ix] = a, b
                if b > a:
                    self.entries.append(Entry(name, ix, str(arr[ix]), float(nominal[ix]), a, b))
            unknown = exact_set - set(np.ndindex(arr.shape))
            if unknown:
                raise PrecisionError(f"{name}: exact_entries {sorted(unknown)} outside shape {arr.shape}")
            self.nominal[name], self._lo[name], self._hi[name] = nominal, lo, hi

    @property
    def dim(self) -> int:
        """Number of free (non-exact) entries."""
        return len(self.entries)

    def bounds(self, name: str) -> tuple[np.ndarray, np.ndarray]:
        """Element-wise lower and upper ends of one block.

        Parameters
        ----------
        name : str
            Block name, as given to the constructor.

        Returns
        -------
        lo, hi : numpy.ndarray
            Copies of the ends (equal to the printed value at exact entries).

        Raises
        ------
        KeyError
            If ``name`` is not a block of the set.
        """
        return self._lo[name].copy(), self._hi[name].copy()

    def at(self, u: np.ndarray) -> dict[str, np.ndarray]:
        """The member at ``u`` (values of every block).

        Parameters
        ----------
        u : numpy.ndarray
            Point of the box, shape ``(dim,)``, every coordinate in [-1, 1]: -1 is
            an entry's lower end, 0 its printed value, +1 its upper end.

        Returns
        -------
        dict of str to numpy.ndarray
            Every block's values at ``u`` (fresh arrays), tied entries set from
            their sources.

        Raises
        ------
        PrecisionError
            If ``u`` has the wrong shape or leaves [-1, 1].
        """
        u = np.asarray(u, dtype=float)
        if u.shape != (self.dim,):
            raise PrecisionError(f"u must have shape ({self.dim},), got {u.shape}")
        if np.any(np.abs(u) > 1 + 1e-12):
            raise PrecisionError("u must lie in [-1, 1]")
        out = {k: v.copy() for k, v in self.nominal.items()}
        for e, ui in zip(self.entries, u):
            out[e.block][e.index] = e.nominal + (ui * (e.hi - e.nominal) if ui >= 0 else ui * (e.nominal - e.lo))
        for tb, ti, sb, si, sign in self.ties:
            out[tb][ti] = sign * out[sb][si]
        return out

    def sample(self, rng: np.random.Generator, n: int) -> np.ndarray:
        """``n`` points drawn uniformly from the box, shape (n, dim).

        Parameters
        ----------
        rng : numpy.random.Generator
            Source of the draws (seed it for reproducible results).
        n : int
            Number of points.

        Returns
        -------
        numpy.ndarray
            Points ``u`` in [-1, 1]^dim, one per row.
        """
        return rng.uniform(-1.0, 1.0, size=(n, self.dim))


@dataclass(frozen=True)
class Range:
    """The values a quantity takes over a rounding set (an inner estimate).

    Attributes
    ----------
    nominal : float
        The value at the printed digits.
    lo, hi : float
        Smallest and largest value found; each is attained at ``lo_at``/``hi_at``.
    quantiles : dict
        5 %, 50 % and 95 % quantiles of the value over uniform samples.
    n_evaluations : int
        Function evaluations spent.
    dominant : list of (str, float)
        Entries with the largest first-order share of the spread
        (|∂f/∂u_i| over the sum), largest first.
    first_order : (float, float)
        ``nominal ∓ Σ|∂f/∂u_i|``, the range of the linearised function: an
        estimate of the true range from outside where ``f`` is nearly affine
        (``(nan, nan)`` where the nominal value or a derivative is not finite).
    infinite_share : float
        Share of the uniform samples where the value is infinite.
    finite_only : bool
        Whether ``lo``/``hi`` bound the finite values only; infinite members,
        if any (``infinite_share > 0`` or an infinite nominal), exist beside them.
    lo_at, hi_at : numpy.ndarray
        The points ``u`` of the set (:meth:`RoundingSet.at`) where ``lo`` and
        ``hi`` are attained.
    """

    nominal: float
    lo: float
    hi: float
    lo_at: np.ndarray = field(repr=False)
    hi_at: np.ndarray = field(repr=False)
    quantiles: dict[str, float]
    n_evaluations: int
    dominant: list[tuple[str, float]]
    first_order: tuple[float, float] = (math.nan, math.nan)
    infinite_share: float = 0.0
    finite_only: bool = False

    def as_result(self) -> dict[str, Any]:
        """The JSON-able form a stage stores (``value`` is the nominal).

        Returns
        -------
        dict of str to Any
            ``value``, ``range`` ([lo, hi]), ``quantiles``, ``n_evaluations``,
            ``dominant_entries`` (``{"entry", "share"}`` each); ``range_first_order``
            where both of its ends are finite; with ``finite_only`` also
            ``infinite_members`` and ``infinite_share``.
        """
        out = {"value": self.nominal, "range": [self.lo, self.hi], "quantiles": self.quantiles,
               "n_evaluations": self.n_evaluations,
               "dominant_entries": [{"entry": n, "share": s} for n, s in self.dominant]}
        if all(math.isfinite(x) for x in self.first_order):
            out["range_first_order"] = list(self.first_order)
        if self.finite_only:
            out["infinite_members"] = bool(self.infinite_share > 0 or not math.isfinite(self.nominal))
            out["infinite_share"] = self.infinite_share
        return out


def _safe(fn: Callable[[np.ndarray], float]) -> Callable[[np.ndarray], float]:
    def wrapped(u: np.ndarray) -> float:
        v = float(fn(u))
        if math.isnan(v):
            raise PrecisionError("the function returned NaN inside the rounding set")
        return v
    return wrapped


def value_range(fn: Callable[[dict[str, np.ndarray]], float], rset: RoundingSet, *,
                n_samples: int = 256, n_vertices: int = 64, n_refine: int = 3,
                refine_evaluations: int = 300, seed: int = 0,
                fd_step: float = 1e-3, finite_only: bool = False) -> Range:
    """Lower and upper bound of ``fn`` over a rounding set, by multi-start search.

    Parameters
    ----------
    fn : callable
        Maps a member (dict of block name -> array, as :meth:`RoundingSet.at`
        returns) to a float; ``math.inf`` is allowed (an unstable loop's norm),
        NaN is an error.
    rset : RoundingSet
        The set.
    n_samples, n_vertices : int
        Seeded uniform samples inside the box and random vertices of it.
    n_refine : int
        Local refinements (bounded Powell) from the best points, per direction.
    refine_evaluations : int
        Evaluation budget of each refinement.
    seed : int
        Seed of the sampling.
    fd_step : float
        Central-difference step in ``u`` for the first-order model.
    finite_only : bool
        Bound the finite values only (e.g. the norms of the stable members);
        members where ``fn`` is infinite are left out of ``lo``/``hi`` and
        counted in ``Range.infinite_share``.

    Returns
    -------
    Range

    Raises
    ------
    PrecisionError
        If ``fn`` returns NaN, or the nominal value is not finite while the
        caller needs a first-order model (it is skipped, not raised, for ∞).

    Examples
    --------
    >>> rs = RoundingSet({"a": ([["2.0", "3.0"]], "literal", ())})
    >>> r = value_range(lambda m: float(m["a"][0, 0] * m["a"][0, 1]), rs, n_samples=16, n_vertices=4)
    >>> round(r.lo, 6), round(r.hi, 6)          # analytic: 1.95*2.95, 2.05*3.05
    (5.7525, 6.2525)
    """
    f = _safe(lambda u: fn(rset.at(u)))
    d = rset.dim
    rng = np.random.default_rng(seed)
    pts: list[np.ndarray] = []
    vals: list[float] = []

    def ev(u: np.ndarray) -> float:
        u = np.clip(u, -1.0, 1.0)
        v = f(u)
        pts.append(u.copy())
        vals.append(v)
        return v

    f0 = ev(np.zeros(d))
    grad = np.zeros(d)
    linear = math.isfinite(f0)
    if d and math.isfinite(f0):
        for i in range(d):
            e = np.zeros(d)
            e[i] = fd_step
            fp, fm = ev(e), ev(-e)
            if math.isfinite(fp) and math.isfinite(fm):
                grad[i] = (fp - fm) / (2 * fd_step)
            else:
                linear = False
        if np.any(grad):
            ev(np.sign(grad))
            ev(-np.sign(grad))
    samples = rset.sample(rng, n_samples) if d else np.zeros((0, 0))
    sample_vals = [ev(u) for u in samples]
    for _ in range(n_vertices if d else 0):
        ev(rng.choice([-1.0, 1.0], size=d))

    if d and n_refine:
        for sign in (1.0, -1.0):      # +1: minimise f, -1: maximise f
            order = np.argsort([sign * v if math.isfinite(v) else math.inf for v in vals])
            starts = [pts[i] for i in order[:n_refine] if math.isfinite(vals[i])]
            for u0 in starts:
                def obj(u: np.ndarray, s: float = sign) -> float:
                    v = ev(u)
                    return s * v if math.isfinite(v) else 1e300
                scipy.optimize.minimize(obj, u0, method="Powell", bounds=[(-1.0, 1.0)] * d,
                                        options={"maxfev": refine_evaluations, "xtol": 1e-6, "ftol": 1e-12})
    arr = np.array(vals)
    if finite_only:
        if not np.any(np.isfinite(arr)):
            raise PrecisionError("no member of the rounding set gave a finite value")
        arr = np.where(np.isfinite(arr), arr, np.nan)
        i_lo, i_hi = int(np.nanargmin(arr)), int(np.nanargmax(arr))
    else:
        i_lo, i_hi = int(np.argmin(arr)), int(np.argmax(arr))
    sv = np.array(sample_vals) if sample_vals else np.array([f0])
    finite = sv[np.isfinite(sv)]
    q = {k: (float(np.quantile(sv, p)) if finite.size == sv.size else
             float(np.quantile(np.where(np.isfinite(sv), sv, np.inf), p, method="inverted_cdf")))
         for k, p in (("q05", 0.05), ("q50", 0.5), ("q95", 0.95))}
    total = float(np.sum(np.abs(grad)))
    share = np.abs(grad) / total if total > 0 else np.zeros(d)
    top = [(rset.entries[i].name, float(share[i])) for i in np.argsort(-share)[:3] if share[i] > 0]
    spread = float(np.sum(np.abs(grad)))
    first = (f0 - spread, f0 + spread) if linear else (math.nan, math.nan)
    # Any infinite member found (samples, vertices or refinement) means the set holds such members;
    # the share is over the uniform samples.
    infinite = float(np.mean(~np.isfinite(sv))) if sample_vals else 0.0
    if infinite == 0.0 and not np.all(np.isfinite(np.array(vals))):
        infinite = 1.0 / max(len(sample_vals), 1)
    return Range(nominal=f0, lo=float(arr[i_lo]), hi=float(arr[i_hi]), lo_at=pts[i_lo], hi_at=pts[i_hi],
                 quantiles=q, n_evaluations=len(vals), dominant=top, first_order=first,
                 infinite_share=infinite, finite_only=finite_only)


def fraction(predicate: Callable[[dict[str, np.ndarray]], bool], rset: RoundingSet, *,
             n: int = 2000, seed: int = 0) -> float:
    """Fraction of ``n`` seeded uniform members for which ``predicate`` holds.

    The fraction depends on the uniform measure put on the box; it says how
    much of the rounding set holds, not how likely the thesis's own values are.

    Parameters
    ----------
    predicate : callable
        Maps a member (dict of block name -> array) to a bool.
    rset : RoundingSet
        The set.
    n : int
        Number of uniform members drawn.
    seed : int
        Seed of the draws.

    Returns
    -------
    float
        Share of the members for which ``predicate`` is true, in [0, 1]; 0 or
        1 for a set without free entries (its single member).

    Examples
    --------
    >>> rs = RoundingSet({"a": ([["2.0"]], "literal", ())})
    >>> 0.4 < fraction(lambda m: m["a"][0, 0] > 2.0, rs, n=1000) < 0.6
    True
    """
    rng = np.random.default_rng(seed)
    if rset.dim == 0:
        return float(bool(predicate(rset.at(np.zeros(0)))))
    hits = sum(bool(predicate(rset.at(u))) for u in rset.sample(rng, n))
    return hits / n


def verdict_from_sets(thesis: tuple[float, float], reproduced: tuple[float, float]) -> str:
    """Verdict for one value: the thesis's set against the reproduced range.

    ``thesis`` is the set the printed thesis value stands for (its rounding
    interval, widened by any tolerance the claim states); ``reproduced`` is the
    range the quantity takes over the inputs' rounding set.

    * ``reproduced`` when one set contains the other: every member reproduces
      the printed value, or the printed value is one the inputs allow;
    * ``not_reproduced`` when they are disjoint: no member gives the thesis value;
    * ``inconclusive`` otherwise (the sets overlap at an edge, so the verdict
      flips inside the printed precision), and whenever the reproduced range
      is unbounded but not disjoint (the inputs do not even decide whether the
      quantity is finite, e.g. whether a loop is stable).

    Parameters
    ----------
    thesis : (float, float)
        Ends of the thesis's set (either order).
    reproduced : (float, float)
        Ends of the reproduced range (either order; ±inf allowed).

    Returns
    -------
    str
        ``"reproduced"``, ``"not_reproduced"`` or ``"inconclusive"``.

    Examples
    --------
    >>> verdict_from_sets((1.365, 1.375), (1.3659, 1.3660))
    'reproduced'
    >>> verdict_from_sets((1.365, 1.375), (1.40, 1.41)), verdict_from_sets((1.365, 1.375), (1.37, 1.38))
    ('not_reproduced', 'inconclusive')
    """
    t_lo, t_hi = sorted(float(x) for x in thesis)
    r_lo, r_hi = sorted(float(x) for x in reproduced)
    if r_hi < t_lo or t_hi < r_lo:
        return "not_reproduced"
    if math.isinf(r_lo) or math.isinf(r_hi):
        return "inconclusive"
    if (r_lo <= t_lo and t_hi <= r_hi) or (t_lo <= r_lo and r_hi <= t_hi):
        return "reproduced"
    return "inconclusive"


def combine_verdicts(verdicts: Sequence[str]) -> str:
    """One verdict for a vector claim from its elements' verdicts.

    An inconclusive element counts both ways: if the overall verdict is the
    same with every inconclusive element read as reproduced and as not
    reproduced, that verdict stands; otherwise the vector is inconclusive.

    Parameters
    ----------
    verdicts : sequence of str
        Element verdicts, each ``"reproduced"``, ``"not_reproduced"`` or
        ``"inconclusive"``; at least one.

    Returns
    -------
    str
        ``"reproduced"`` (all elements), ``"not_reproduced"`` (none),
        ``"partially"`` (some) or ``"inconclusive"``.

    Raises
    ------
    PrecisionError
        If ``verdicts`` is empty or holds anything but the three element
        verdicts.

    Examples
    --------
    >>> combine_verdicts(["reproduced", "not_reproduced"])
    'partially'
    >>> combine_verdicts(["not_reproduced", "inconclusive", "reproduced"])
    'partially'
    >>> combine_verdicts(["reproduced", "inconclusive"])
    'inconclusive'
    """
    if not verdicts or not set(verdicts) <= {"reproduced", "not_reproduced", "inconclusive"}:
        raise PrecisionError(f"combine_verdicts needs element verdicts (reproduced, not_reproduced, "
                             f"inconclusive), got {list(verdicts)!r}")

    def overall(vs: Sequence[str]) -> str:
        ok = [v == "reproduced" for v in vs]
        return "reproduced" if all(ok) else ("not_reproduced" if not any(ok) else "partially")
    best = overall(["reproduced" if v == "inconclusive" else v for v in verdicts])
    worst = overall(["not_reproduced" if v == "inconclusive" else v for v in verdicts])
    return best if best == worst else "inconclusive"
