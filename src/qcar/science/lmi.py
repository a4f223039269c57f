"""H∞ output-feedback synthesis by LMIs (cvxpy + Clarabel), with an optional pole region.

The change of variables of Gahinet & Apkarian (1994) in the form of Scherer,
Gahinet & Chilali (IEEE TAC 42(7), 1997): with closed-loop Lyapunov matrix
built from X, Y and the new variables Â, B̂, Ĉ, D̂, the bounded-real lemma of
the closed loop becomes the LMI (D22 = 0)

    [ He(𝒜)   ℬ     𝒞ᵀ ]
    [ ℬᵀ     -γI    𝒟ᵀ ]  < 0,     𝒳 = [X  I; I  Y] > 0,
    [ 𝒞      𝒟    -γI ]

    𝒜 = [A X + B2 Ĉ,  A + B2 D̂ C2;  Â,  Y A + B̂ C2],   ℬ = [B1 + B2 D̂ D21;  Y B1 + B̂ D21],
    𝒞 = [C1 X + D12 Ĉ,  C1 + D12 D̂ C2],                 𝒟 = D11 + D12 D̂ D21,

and ||F_l(P, K)||∞ < γ.  The Chilali-Gahinet (1996) LMI region
{Re s < -α} ∩ {|s| < r} adds He(𝒜) + 2α𝒳 < 0 and [-r𝒳, 𝒜; 𝒜ᵀ, -r𝒳] < 0
(with one common Lyapunov matrix, so γ is an upper bound of the regional
optimum).  No rank condition on D12 or D21 is needed, which is why this method
applies to the thesis's D = 0 plants; there the optimum is approached only
with growing controller gains.

Numerics: the plant is first scaled (states balanced together with B and C
(:func:`qcar.science.synthesis.system_balance`; balancing A alone rescaled a
weight's slow state by 2.6e5 and Clarabel stopped 12-128 times above the
optimum), u and y normalised,
z scaled to unit open-loop gain order, :func:`qcar.science.synthesis.scale_plant`;
time scaled so that its fastest mode is at 1 rad/s, which leaves the H∞
norm unchanged), the
strict inequalities are imposed with a margin δ = 1e-7 (in scaled units), and
the problem is solved by Clarabel (interior point; cvxpy default tolerances,
1e-8).  A first solve minimises γ; a second, at γ = (1 + ``backoff``) γ_min,
keeps 𝒳 away from singularity (maximises its smallest eigenvalue, bounded
above) so that I - XY is well conditioned for the controller reconstruction.
Every controller is then verified independently (:func:`qcar.science.synthesis.verify_controller`).

Examples
--------
>>> import control as ct
>>> from qcar.science import lmi
>>> P = ct.ss([[1.0]], [[0.5, 2.0]], [[1.0], [1.0]], [[0.0, 1.0], [1.0, 0.0]])
>>> res = lmi.hinf_lmi(P, nmeas=1, ncon=1)
>>> round(float(res.info["gamma_lmi"]), 3), res.verified
(1.0, True)
"""

from __future__ import annotations

import math
from typing import Any

import control as ct
import cvxpy as cp
import numpy as np

from qcar.science import synthesis
from qcar.science.synthesis import SynthesisError, SynthesisResult
from qcar.science.verify import PoleRegion

__all__ = [
    "DELTA", "SOLVER", "COND_MAX", "GAP_RTOL", "hinf_lmi",
]

DELTA = 1e-7
SOLVER = "CLARABEL"


def _sym(M):
    return 0.5 * (M + M.T)


def _solve_lmis(m: dict[str, np.ndarray], *, gamma: float | None, region: PoleRegion | None,
                backoff_objective: bool, bound: float | None) -> dict[str, Any]:
    A, B1, B2, C1, C2, D11, D12, D21 = (m[k] for k in ("A", "B1", "B2", "C1", "C2", "D11", "D12", "D21"))
    n, nw, nu = A.shape[0], B1.shape[1], B2.shape[1]
    nz, ny = C1.shape[0], C2.shape[0]
    X = cp.Variable((n, n), symmetric=True)
    Y = cp.Variable((n, n), symmetric=True)
    Ah = cp.Variable((n, n))
    Bh = cp.Variable((n, ny))
    Ch = cp.Variable((nu, n))
    Dh = cp.Variable((nu, ny))
    g = cp.Variable() if gamma is None else gamma
    In = np.eye(n)
    AA = cp.bmat([[A @ X + B2 @ Ch, A + B2 @ Dh @ C2], [Ah, Y @ A + Bh @ C2]])
    BB = cp.bmat([[B1 + B2 @ Dh @ D21], [Y @ B1 + Bh @ D21]])
    CC = cp.bmat([[C1 @ X + D12 @ Ch, C1 + D12 @ Dh @ C2]])
    DD = D11 + D12 @ Dh @ D21
    XX = cp.bmat([[X, In], [In, Y]])
    M = cp.bmat([[AA + AA.T, BB, CC.T], [BB.T, -g * np.eye(nw), DD.T], [CC, DD, -g * np.eye(nz)]])
    N = M.shape[0]
    t = cp.Variable()
    # margin relative to γ: an absolute one biases γ upwards when γ̃ is small
    cons = [_sym(M) << -DELTA * g * np.eye(N)]
    if bound is not None:
        # bounded new variables: keeps singular (D = 0) problems from running off to infinite gain
        cons += [cp.abs(V) <= bound for V in (Ah, Bh, Ch, Dh)]
    if backoff_objective:
        # keep 𝒳 well inside the cone: smallest eigenvalue t, bounded so the problem stays bounded
        cons += [_sym(XX) >> t * np.eye(2 * n), t <= 1.0, X << 1e6 * In, Y << 1e6 * In]
    else:
        cons += [_sym(XX) >> DELTA * np.eye(2 * n)]
    if region is not None and math.isfinite(region.max_real):
        # Re λ < -α with α = -max_real
        cons.append(_sym(AA + AA.T - 2 * region.max_real * XX) << -DELTA * np.eye(2 * n))
    if region is not None and math.isfinite(region.radius):
        r = region.radius
        cons.append(_sym(cp.bmat([[-r * XX, AA], [AA.T, -r * XX]])) << -DELTA * np.eye(4 * n))
    objective = cp.Maximize(t) if backoff_objective else cp.Minimize(g)
    prob = cp.Problem(objective, cons)
    try:
        prob.solve(solver=SOLVER)
    except cp.error.SolverError as exc:
        raise SynthesisError(f"LMI solver {SOLVER} failed: {exc}") from None
    if prob.status not in ("optimal", "optimal_inaccurate"):
        raise SynthesisError(f"LMI problem {prob.status} (solver {SOLVER})")
    return {"X": X.value, "Y": Y.value, "Ah": Ah.value, "Bh": Bh.value, "Ch": Ch.value, "Dh": Dh.value,
            "gamma": float(g.value) if gamma is None else float(gamma), "status": prob.status,
            "t": float(t.value) if backoff_objective and t.value is not None else None}


def _controller(m: dict[str, np.ndarray], s: dict[str, Any]) -> tuple[ct.StateSpace, float]:
    """(Ak, Bk, Ck, Dk) from the LMI variables, with M = I - XY, N = I; and cond(M)."""
    A, B2, C2 = m["A"], m["B2"], m["C2"]
    X, Y, Ah, Bh, Ch, Dh = (s[k] for k in ("X", "Y", "Ah", "Bh", "Ch", "Dh"))
    n = A.shape[0]
    Mm = np.eye(n) - X @ Y
    cond = float(np.linalg.cond(Mm))
    MiT = np.linalg.inv(Mm.T)
    Dk = Dh
    Ck = (Ch - Dk @ C2 @ X) @ MiT
    Bk = Bh - Y @ B2 @ Dk
    Ak = (Ah - Bk @ C2 @ X - Y @ B2 @ Ck @ Mm.T - Y @ (A + B2 @ Dk @ C2) @ X) @ MiT
    return ct.ss(Ak, Bk, Ck, Dk), cond


def _time_scale(m: dict[str, np.ndarray], w0: float) -> dict[str, np.ndarray]:
    """s = w0 s̃: Ã = A/w0, B̃ = B/√w0, C̃ = C/√w0 (the H∞ norm is unchanged)."""
    r = math.sqrt(w0)
    return dict(m, A=m["A"] / w0, B1=m["B1"] / r, B2=m["B2"] / r, C1=m["C1"] / r, C2=m["C2"] / r)


COND_MAX = 1e10          # cond(I - XY) above which the controller reconstruction is refused (backed off first)
GAP_RTOL = 0.01          # LMI level more than 1 % above the Riccati level: not optimal


def _gramian_balanced(P: ct.StateSpace) -> ct.StateSpace:
    """P in balanced coordinates (equal diagonal Gramians) when A is stable and (A, B, C) minimal.

    Balanced coordinates depend only on the transfer function (up to signs),
    which makes the LMI realization-independent; a badly scaled, non-diagonal
    realization of the same plant otherwise made Clarabel fail.  Returns P
    unchanged when A is unstable, the realization is far from minimal, or the
    balanced realization does not reproduce the frequency response to 1e-8.
    """
    from scipy import linalg as sl
    A, B, C, D = (np.asarray(m, dtype=float) for m in (P.A, P.B, P.C, P.D))
    n = A.shape[0]
    if n == 0 or np.max(np.linalg.eigvals(A).real) >= 0:
        return P
    try:
        Wc = sl.solve_continuous_lyapunov(A, -B @ B.T)
        Wo = sl.solve_continuous_lyapunov(A.T, -C.T @ C)
        def _sqrt(W):
            e, V = np.linalg.eigh(0.5 * (W + W.T))
            return V * np.sqrt(np.clip(e, 0.0, None))
        Lc, Lo = _sqrt(Wc), _sqrt(Wo)
    except (np.linalg.LinAlgError, ValueError):
        return P
    U, hsv, Vt = np.linalg.svd(Lo.T @ Lc)
    if hsv[-1] < 1e-10 * hsv[0]:
        return P
    S = np.diag(hsv ** -0.5)
    T = Lc @ Vt.T @ S
    Ti = S @ U.T @ Lo.T
    Pb = ct.ss(Ti @ A @ T, Ti @ B, C @ T, D, inputs=list(P.input_labels), outputs=list(P.output_labels))
    from qcar.science import norms
    w = np.geomspace(1e-3, 1e3, 7) * max(float(np.max(np.abs(np.linalg.eigvals(A)))), 1e-6) ** 0.5
    g0, g1 = norms.frequency_response(P, w), norms.frequency_response(Pb, w)
    if np.max(np.abs(g0 - g1)) > 1e-8 * max(np.max(np.abs(g0)), 1e-300):
        return P
    return Pb


def _solve_scaled(P: ct.StateSpace, nmeas: int, ncon: int, *, region: PoleRegion | None, backoff: float,
                  bound: float | None, scale: bool) -> tuple[ct.StateSpace, dict[str, Any]]:
    """One LMI design on a continuous plant with D22 = 0; returns (K, info)."""
    if scale == "gramian":
        P = _gramian_balanced(P)
    if scale:
        Ps, T, Su, Sy = synthesis.scale_plant(P, nmeas, ncon)
    else:
        Ps, Su, Sy = P, np.eye(ncon), np.eye(nmeas)
    ms = synthesis.partition(Ps, nmeas, ncon)
    # w and z scaled by scalars (a uniform scaling leaves the problem unchanged, γ̃ = sw sz γ)
    # so that [B1; D21] and [C1, D12] have unit norm: the road gain of App. A is 2000.
    sw = 1.0 / max(np.linalg.norm(np.vstack([ms["B1"], ms["D21"]]), 2), 1e-300)
    sz = 1.0 / max(np.linalg.norm(np.hstack([ms["C1"], ms["D12"]]), 2), 1e-300)
    ms = dict(ms, B1=sw * ms["B1"], D21=sw * ms["D21"], C1=sz * ms["C1"], D12=sz * ms["D12"],
              D11=sz * sw * ms["D11"])
    sz = sz * sw   # the factor from γ to γ̃
    # time scaling: the plant's fastest mode at 1 rad/s (entries of App. A reach 1e3-1e6)
    w0 = max(float(np.max(np.abs(np.linalg.eigvals(ms["A"])))), 1e-6)
    ms = _time_scale(ms, w0)
    reg = None if region is None else PoleRegion(max_real=region.max_real / w0, radius=region.radius / w0)
    first = _solve_lmis(ms, gamma=None, region=reg, backoff_objective=False, bound=bound)
    g_min = first["gamma"] / sz
    tried = []
    b = backoff
    for _ in range(4):
        second = _solve_lmis(ms, gamma=first["gamma"] * (1 + b), region=reg, backoff_objective=True, bound=bound)
        Kt, cond = _controller(ms, second)
        tried.append((b, cond))
        if cond <= COND_MAX:
            break
        b *= 10.0       # back off: a level further from the optimum keeps 𝒳 away from singularity
    else:
        raise SynthesisError(f"controller reconstruction ill-conditioned: cond(I - XY) = {cond:.3g} > {COND_MAX:g} "
                             f"even with back-off {b / 10:g} (tried {tried})")
    r = math.sqrt(w0)
    Ks = ct.ss(w0 * np.asarray(Kt.A), r * np.asarray(Kt.B), r * np.asarray(Kt.C), np.asarray(Kt.D))
    K = synthesis.unscale_controller(Ks, Su, Sy)
    info = {"gamma_lmi": g_min, "gamma_backoff": g_min * (1 + b), "backoff": b, "backoff_tried": tried,
            "solver": SOLVER, "delta": DELTA, "status": [first["status"], second["status"]],
            "cond_I_minus_XY": cond, "z_scale": sz, "time_scale_rad_s": w0, "variable_bound": bound,
            "scaled": scale}
    return K, info


def hinf_lmi(P: ct.StateSpace, nmeas: int, ncon: int, *, region: PoleRegion | None = None,
             backoff: float = 1e-3, bound: float | None = None, check_riccati: bool = True) -> SynthesisResult:
    """Minimum-γ H∞ controller by LMIs (optionally with a pole region), verified.

    General plants: D22 ≠ 0 by loop shifting, discrete plants on their
    bilinear image (same γ; the controller is mapped back and verified on the
    discrete loop).  The controller reconstruction is refused when
    cond(I - XY) > :data:`COND_MAX` after backing off γ by up to 10³·``backoff``.

    Optimality is checked, not assumed: where the Riccati assumptions hold
    and no region or bound constrains the design, the LMI level is compared
    with :func:`qcar.science.synthesis.hinf_riccati`'s; a gap above
    :data:`GAP_RTOL` triggers a second solve without scaling, and if the gap
    persists ``info['optimality']`` says "far from optimal" (with a
    warning).  Without the comparison it says "unchecked".

    Parameters
    ----------
    P : control.StateSpace
        Generalized plant ``[w; u] -> [z; y]``, continuous or discrete; the
        last ``nmeas`` outputs are y, the last ``ncon`` inputs u.
    nmeas : int
        Number of measurements y.
    ncon : int
        Number of controls u.
    region : PoleRegion, optional
        Closed-loop pole region {Re λ < max_real, |λ| < radius} [rad/s]
        (continuous plants only); with one, γ is an upper bound of the regional
        optimum (one common Lyapunov matrix).
    backoff : float
        Relative back-off of the second solve from the minimum, γ = (1 +
        backoff) γ_min; raised tenfold (up to four solves, and again after a
        failed verification up to 0.1) while the reconstruction is
        ill-conditioned.
    bound : float, optional
        Bound on the absolute value of every entry of the new variables Â, B̂,
        Ĉ, D̂ (in scaled units): keeps a singular (D = 0) problem from running
        off to infinite controller gain.  None: unbounded.
    check_riccati : bool
        Compare the LMI level with the Riccati level where the comparison
        applies (see above).

    Returns
    -------
    SynthesisResult
        ``gamma`` is the verified bound, the larger of the back-off level and
        the achieved norm (the verification accepts a norm up to γ (1 + 1e-3));
        ``info['gamma_lmi']`` the solver's minimum, ``info['gamma_riccati']``
        the Riccati level where compared, ``info['optimality']``.

    Raises
    ------
    ValueError
        If a pole region is asked for a discrete plant.
    SynthesisError
        If the solver fails or reports the problem infeasible in both scalings,
        the reconstruction stays ill-conditioned, or no controller passes the
        independent verification (for a discrete plant: for any of the bilinear
        scalings α = 1, 1/4, 4, at back-offs raised tenfold up to 0.1).
    """
    import warnings

    dt = synthesis.plant._dt(P)
    if dt:
        if region is not None:
            raise ValueError("region: pole regions are continuous-time (Re s, |s|); not supported for a discrete plant")
        return _hinf_lmi_discrete(P, nmeas, ncon, backoff=backoff, bound=bound, check_riccati=check_riccati)
    P0, D22 = synthesis.plant.without_d22(P, nmeas, ncon)

    def finish(Kc: ct.StateSpace) -> ct.StateSpace:
        return synthesis.plant.restore_d22(Kc, D22)

    try:
        K, info = _solve_scaled(P0, nmeas, ncon, region=region, backoff=backoff, bound=bound, scale=True)
    except SynthesisError as first_failure:
        # the solver failed in diagonal-balanced coordinates: try realization-independent ones
        K, info = _solve_scaled(P0, nmeas, ncon, region=region, backoff=backoff, bound=bound, scale="gramian")
        info["first_try_failure"] = str(first_failure)
    info["optimality"] = "unchecked"
    if check_riccati and region is None and bound is None:
        a = synthesis.check_assumptions(P0, nmeas, ncon)
        keys = ("A_B2_stabilizable", "C2_A_detectable", "D12_full_column_rank", "D21_full_row_rank",
                "no_imag_axis_zeros_P12", "no_imag_axis_zeros_P21")
        if all(a[k] for k in keys):
            try:
                g_ric = synthesis.hinf_riccati(P0, nmeas, ncon).gamma
            except synthesis.SynthesisError:
                g_ric = None
            if g_ric is not None:
                info["gamma_riccati"] = g_ric
                for alt in ("gramian", True, False):
                    if info["gamma_lmi"] <= g_ric * (1 + GAP_RTOL) or alt == info["scaled"]:
                        continue
                    try:
                        K2, info2 = _solve_scaled(P0, nmeas, ncon, region=None, backoff=backoff, bound=None,
                                                  scale=alt)
                    except SynthesisError:
                        continue
                    if info2["gamma_lmi"] < info["gamma_lmi"]:
                        K, info = K2, dict(info2, gamma_riccati=g_ric, first_try_gamma_lmi=info["gamma_lmi"],
                                           optimality="unchecked")
                gap = info["gamma_lmi"] / g_ric - 1.0
                info["gap_to_riccati"] = gap
                if gap > GAP_RTOL:
                    info["optimality"] = f"far from optimal: {gap:.1%} above the Riccati level {g_ric:.6g}"
                    warnings.warn(f"hinf_lmi: {info['optimality']}", RuntimeWarning, stacklevel=2)
                else:
                    info["optimality"] = f"within {GAP_RTOL:.0%} of the Riccati level"
    target = info["gamma_backoff"]
    try:
        Kf = finish(K)
        ok, value, poles, why = synthesis.verify_controller(P, Kf, target, what=f"{P.name or 'plant'} LMI",
                                                            region=region)
    except ValueError as exc:      # controller pole at s = 1 (z = ∞) or an ill-posed loop shift
        Kf, ok, value, poles, why = None, False, math.inf, np.zeros(0), f"controller not realisable: {exc}"
    b = info["backoff"]
    while not ok and b < 0.1:
        # near-singular 𝒳 reconstructs an inaccurate controller: back off further and redo
        b *= 10.0
        try:
            K2, info2 = _solve_scaled(P0, nmeas, ncon, region=region, backoff=b, bound=bound, scale=info["scaled"])
        except SynthesisError:
            continue
        try:
            Kf2 = finish(K2)
        except ValueError as exc:
            why = f"controller not realisable: {exc}"
            continue
        ok, value, poles, why = synthesis.verify_controller(P, Kf2, info2["gamma_backoff"],
                                                            what=f"{P.name or 'plant'} LMI", region=region)
        info.update(backoff=info2["backoff"], gamma_backoff=info2["gamma_backoff"],
                    cond_I_minus_XY=info2["cond_I_minus_XY"], backoff_after_verification=b)
        Kf, target = Kf2, info2["gamma_backoff"]
    K = Kf
    info["verification"] = why
    if not ok:
        raise SynthesisError(f"LMI controller failed verification: {why} (γ_lmi {info['gamma_lmi']:.6g}, "
                             f"cond(I-XY) {info['cond_I_minus_XY']:.3g})")
    return SynthesisResult(K=K, gamma=max(target, value), achieved_norm=value,
                           method="LMI (Scherer-Gahinet-Chilali), Clarabel", verified=True,
                           closed_loop_poles=poles, info=info)


def _hinf_lmi_discrete(P: ct.StateSpace, nmeas: int, ncon: int, *, backoff: float, bound: float | None,
                       check_riccati: bool) -> SynthesisResult:
    """Discrete plant: design on the bilinear image ``s = α (z - 1)/(z + 1)``, verify the discrete loop.

    Every α keeps γ; a controller pole near s = α maps to a huge discrete pole
    (seen on SLICOT's SB10DD example, where the discrete loop then failed
    verification), so α = 1, 1/4, 4 are tried in turn.
    """
    dt = synthesis.plant._dt(P)
    Pc = synthesis.plant.bilinear_to_continuous(P)
    reasons = []
    # Close to γ_min the reconstructed controller is ill-conditioned, and the bilinear map back to
    # z amplifies that: a loop verified in s can miss γ in z by a few per cent (seen on SLICOT's
    # SB10DD example with other BLAS kernels).  Backing off further buys a better-conditioned
    # controller, as the continuous path does after a failed verification.
    backoffs = [backoff * 10.0**k for k in range(4) if backoff * 10.0**k <= 0.1] or [backoff]
    for b in backoffs:
        for alpha in (1.0, 0.25, 4.0):
            r = math.sqrt(alpha)
            Pa = ct.ss(alpha * np.asarray(Pc.A), r * np.asarray(Pc.B), r * np.asarray(Pc.C), np.asarray(Pc.D))
            try:
                rc = hinf_lmi(Pa, nmeas, ncon, backoff=b, bound=bound, check_riccati=check_riccati)
                Ka = rc.K
                Kc = ct.ss(np.asarray(Ka.A) / alpha, np.asarray(Ka.B) / r, np.asarray(Ka.C) / r, np.asarray(Ka.D))
                K = synthesis.plant.bilinear_to_discrete(Kc, dt)
            except (SynthesisError, ValueError) as exc:
                reasons.append(f"backoff {b:g}, α={alpha:g}: {exc}")
                continue
            target = rc.info["gamma_backoff"]
            ok, value, poles, why = synthesis.verify_controller(P, K, target,
                                                                what=f"{P.name or 'plant'} LMI (discrete)")
            if ok:
                info = dict(rc.info, bilinear_alpha=alpha, verification=why, discrete_via_bilinear=True,
                            discrete_backoff=b)
                return SynthesisResult(K=K, gamma=max(target, value), achieved_norm=value,
                                       method="LMI (Scherer-Gahinet-Chilali), Clarabel, bilinear", verified=True,
                                       closed_loop_poles=poles, info=info)
            reasons.append(f"backoff {b:g}, α={alpha:g}: discrete loop: {why}")
    raise SynthesisError("LMI design for the discrete plant failed: " + "; ".join(reasons))
