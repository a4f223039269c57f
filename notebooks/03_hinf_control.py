# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # 3 · H∞ output-feedback control (Chapter 5)
#
# The thesis designs, for each of its three models, an output-feedback controller $u = K y$ that
# measures the suspension deflection $y = x_s - x_u$ and minimises the H∞ norm from the road $w = x_r$ to
# the body acceleration $z = \ddot x_s$ (MATLAB `hinfsyn(P, 1, 1)`), and prints the controllers in
# Appendices A–C with the norms "reduced from … to …".  This notebook sets up the generalised plant,
# checks the standard assumptions, recomputes the printed norms, closes the loop with the printed
# controllers, and runs the γ-iteration by Riccati equations and by LMIs on the regularised problem,
# every number computed here.  The road tests of §5.2–5.3 are long simulations; their figure is the
# pipeline's.  At the end the values computed here are set next to the pipeline's and the thesis's.

# %%
import math
import warnings

import matplotlib.pyplot as plt
import numpy as np
from IPython.display import Image, Markdown, display

from qcar.science import lmi, models, norms, plant, synthesis, thesis

from qcar.repro import notebooks, paths, results

FAST = notebooks.setup()

# %% [markdown]
# **Parameters.**  `DESIGN` is the model whose controller is designed in the γ-iteration below
# (`"mathematical"` or `"tuned"`); `EPS` the regularising weight of that design;
# `N_MEMBERS` how many matrices the rounding-set count draws.  Change one and rerun.

# %%
DESIGN = "tuned"
EPS = results.params("tab_5_synthesis")["slicot_eps"]
N_MEMBERS = 400
print("designs:", list(models.DESIGNS), " DESIGN =", DESIGN, " EPS =", EPS)

# %% [markdown]
# ## 5.1 The H∞ norm
#
# For a stable system $G$, $\lVert G\rVert_\infty = \sup_\omega \bar\sigma\big(G(j\omega)\big)$, the worst-case
# gain over all frequencies (and the induced $L_2$ gain).  `qcar.science.norms.hinf_norm` computes it by the
# Hamiltonian bisection of Boyd–Balakrishnan–Bruinsma–Steinbuch ($\gamma > \lVert G\rVert_\infty$ iff the
# Hamiltonian $H_\gamma$ has no imaginary eigenvalue) and checks it against a dense frequency grid.  It
# refuses an unstable system: the peak of $|G(j\omega)|$ (the $L_\infty$ norm, what `norm(sys, inf)`
# returns regardless) is then not a gain at all.
#
# Open loop, road → body acceleration, for the three printed models:

# %%
rows, open_loop = [], {}
for key, d in models.DESIGNS.items():
    G = d.evaluation_plant()
    Gzw = G[list(G.output_labels).index(models.ACCELERATION),
            list(G.input_labels).index(models.ROAD)]
    n = norms.hinf_norm(Gzw)
    open_loop[key] = n.value
    # an independent reading: the peak |G(jω)| on a dense grid bounds the norm from below
    w_grid = np.geomspace(0.1, 1e4, 20000)
    grid_peak = np.abs(np.asarray(Gzw(1j * w_grid))).max()
    rows.append([d.label, thesis.value(f"hinf_norms.{key}.open_loop"), n.value, grid_peak,
                 n.peak_frequency_rad_s])
display(Markdown(results.markdown_table(
    ["model", "thesis", "recomputed", "grid max", "peak at [rad/s]"], rows)))

# %% [markdown]
# ## 5.1.2 The generalised plant and the standard assumptions
#
# $$P:\ \begin{bmatrix} w\\ u\end{bmatrix} \mapsto \begin{bmatrix} z\\ y\end{bmatrix}, \qquad
#   P = \left[\begin{array}{c|cc} A & B_1 & B_2\\ \hline C_1 & D_{11} & D_{12}\\ C_2 & D_{21} & D_{22}\end{array}\right],
#   \qquad T_{zw} = \mathcal F_l(P, K) = P_{11} + P_{12}K(I - P_{22}K)^{-1}P_{21}.$$
#
# The Riccati (Glover–Doyle) solution needs $(A, B_2)$ stabilisable, $(C_2, A)$ detectable, $D_{12}$ of
# full column rank, $D_{21}$ of full row rank, and no imaginary-axis zeros of $P_{12}$, $P_{21}$.  The
# printed plants have $D_{12} = 0$ (Appendices set $D = 0$) and $D_{21} = 0$ (a noise-free
# measurement): the problem is *singular*.

# %%
P = plant.generalized_plant(models.appendix_b())
print("P inputs :", P.input_labels, "\nP outputs:", P.output_labels)
chk = synthesis.check_assumptions(P, nmeas=1, ncon=1)
for k, v in chk.items():
    print(f"  {k:28s} {v}")

# %% [markdown]
# ## The printed controllers
#
# Closing the loop with the controllers of Appendices A–C (positive feedback $u = Ky$, as MATLAB's
# `lft`) tells whether the printed norms belong to stable closed loops.  The N4S4 controller was
# designed on the plant with the 4–8 Hz filter on $z$ (Appendix C); the filter does not enter the
# loop, so closing it on the unfiltered model gives the road → acceleration norm the thesis quotes.

# %%
rows, closed = [], {}
for key, d in models.DESIGNS.items():
    CL = plant.close_loop(plant.generalized_plant(d.evaluation_plant()), d.controller())
    stable = norms.is_stable(CL)
    peak = norms.peak_gain(CL[0, 0]).value
    closed[key] = peak, stable
    rows.append([d.label, thesis.value(f"hinf_norms.{key}.closed_loop"), peak,
                 "yes" if stable else "no", float(np.max(norms.poles(CL).real))])
display(Markdown(results.markdown_table(
    ["design", "thesis: closed loop", r"recomputed peak \|T_zw\|", "stable", "max Re λ"],
    rows)))

# %% [markdown]
# ## What the printed digits stand for
#
# The appendices print each entry to about four significant digits, so a printed matrix stands for
# every matrix that prints the same: `-996.8` for anything in $[-996.85, -996.75]$, a `%.4g` entry
# `1` for $[0.99995, 1.0005)$.  A verdict about the printed loop must hold for all of them.  Draw
# plant–controller pairs uniformly from the set the digits allow (`qcar.science.printed.rounding_set`) and
# count the stable loops:

# %%
from qcar.science import precision, printed

rows = []
for key, d in models.DESIGNS.items():
    parts = (("plant", "filter", "controller") if key == "n4s4"
             else ("plant", "controller"))
    rs = printed.rounding_set(key, parts)

    def abscissa(member, key=key):
        M = printed.members(key, member)
        cl = printed.closed_loop(M.evaluation_plant, M.controller)
        return printed.spectral_abscissa(cl)

    share = precision.fraction(lambda m: abscissa(m) < 0, rs, n=N_MEMBERS, seed=1)
    at_digits = abscissa(rs.at(np.zeros(rs.dim)))
    rows.append([d.label, rs.dim, f"{at_digits:.4g}", f"{share:.0%}"])
display(Markdown(results.markdown_table(
    ["design", "free printed entries", "max Re λ, printed digits",
     f"stable share of {N_MEMBERS}"], rows)))

# %% [markdown]
# The loops built from the printed digits of Appendices A and B are unstable, but a share of their
# neighbours is stable: the thesis's own loops may have been stable, and the digits cannot tell.
# Such claims are *inconclusive* in the ledger, whose stage (`analysis/tab_5_hinf_norms.py`) also
# bounds every norm over the whole set.  Where a loop is unstable, its frequency-response peak is an
# $L_\infty$ number that bounds no signal, whatever its closeness to the printed value.
# The frequency responses of the `DESIGN` model are drawn below, together with a controller
# designed here.

# %% [markdown]
# ## γ-iteration: Riccati and LMI
#
# For a fixed $\gamma$ a controller with $\lVert T_{zw}\rVert_\infty < \gamma$ exists iff the two Riccati
# equations
#
# $$X_\infty:\ \begin{bmatrix} A & \gamma^{-2}B_1B_1^\top - B_2B_2^\top\\ -C_1^\top C_1 & -A^\top\end{bmatrix},\qquad
#   Y_\infty:\ \begin{bmatrix} A^\top & \gamma^{-2}C_1^\top C_1 - C_2^\top C_2\\ -B_1B_1^\top & -A\end{bmatrix}$$
#
# have stabilising solutions $X_\infty, Y_\infty \succeq 0$ with $\rho(X_\infty Y_\infty) < \gamma^2$ (written here
# for the normalised case); bisection on $\gamma$ gives the optimum (`qcar.science.synthesis.hinf_riccati`, which
# verifies every accepted controller independently).  The LMI formulation (Gahinet–Apkarian,
# Scherer–Gahinet–Chilali; `qcar.science.lmi.hinf_lmi`) needs no rank conditions and also admits pole-region
# constraints, which the N4S4 design of §5.2.3 asks for.
#
# To make the problem regular we add small weights: $z_\varepsilon = [z;\ \varepsilon u]$ and
# $y = y + \varepsilon v$ with a fictitious sensor noise $v$.

# %%
d = models.DESIGNS[DESIGN]
P_t = plant.generalized_plant(d.plant())
Pe = synthesis.regularize(P_t, 1, 1, EPS, EPS)
ric = synthesis.hinf_riccati(Pe, 1, 1)
with warnings.catch_warnings():
    # the solver's accuracy warning: hinf_lmi verifies the controller itself
    warnings.simplefilter("ignore")
    lm = lmi.hinf_lmi(Pe, 1, 1)
print(f"ε = {EPS:g}: Riccati γ = {ric.gamma:.6g} (achieved {ric.achieved_norm:.6g})")
print(f"{'':{len(f'ε = {EPS:g}: ')}}LMI     γ = {lm.info['gamma_lmi']:.6g}"
      f" (achieved {lm.achieved_norm:.6g})")
ric_lmi = abs(ric.gamma - lm.info["gamma_lmi"]) / ric.gamma
print(f"relative difference of the two γ: {ric_lmi:.2g}")
K = ric.K
cl_ric = plant.close_loop(P_t, K)
cl_printed = plant.close_loop(P_t, d.controller())
printed_stable = norms.is_stable(cl_printed)
print("closed loop with the Riccati controller stable:", norms.is_stable(cl_ric),
      "  ||T_zw||∞ =", round(norms.hinf_norm(cl_ric[0, 0]).value, 6))
w = np.geomspace(0.1, 1000.0, 400 if FAST else 2000)
fig, ax = plt.subplots()
ax.loglog(w, np.abs(np.asarray(P_t[0, 0](1j * w))), "k", label=f"open loop ({d.label})")
ax.loglog(w, np.abs(np.asarray(cl_printed[0, 0](1j * w))), "tab:red",
          label="printed controller"
          + ("" if printed_stable else " (unstable loop: an L∞ curve)"))
ax.loglog(w, np.abs(np.asarray(cl_ric[0, 0](1j * w))), "tab:blue",
          label=f"Riccati design, ε = {EPS:g} (stable)")
ax.set(xlabel="ω [rad/s]", ylabel="|T_zw(jω)|  [(m/s²)/m]",
       title=f"{d.label}: road → body acceleration")
ax.legend(fontsize=8)
plt.show()

# %% [markdown]
# The same γ-iteration for the mathematical and the tuned model (regularised with the same ε;
# the N4S4 design of §5.2.3 also asks for a pole region, which needs the LMI form).  The
# pipeline does that one, solves the singular problem itself by LMI with bounded variables,
# and runs SLICOT's `SB10AD`, what `hinfsyn` calls:

# %%
gamma_opt = {}
for key in ("mathematical", "tuned"):     # the N4S4 design adds a pole region: LMI only
    dd = models.DESIGNS[key]
    Pk = synthesis.regularize(plant.generalized_plant(dd.plant()), 1, 1, EPS, EPS)
    gamma_opt[key] = synthesis.hinf_riccati(Pk, 1, 1).gamma
    print(f"{dd.label:34s} Riccati γ at ε = {EPS:g}: {gamma_opt[key]:.6g}"
          f"   (thesis: {thesis.value(f'hinf_norms.{key}.closed_loop'):g})")

# %% [markdown]
# ## Road tests (§5.2–5.3)
#
# Two random road profiles (sums of twenty sines, 4–5 cm) drive each closed loop; the thesis
# reports the actuator force staying within (or exceeding) the XTB38 limits.  The pipeline simulates
# the printed controllers on the linear models and on the MuJoCo rig; for the "real system" the
# stand-in rig fitted to Table 4.1 replaces the lab rig.

# %%
path = paths.figure("fig_5_10_to_5_15_tuned")
if path.exists():
    display(Image(filename=str(path), width=720))
print("drawn by the pipeline; the real-system stand-in (Figs. 5.22-5.27) is")
print("   ", paths.figure("fig_5_22_to_5_27_real_system").relative_to(paths.ROOT))

# %% [markdown]
# ## Robustness: what to expect on your rig
#
# Each controller above is designed on one nominal model; a rig is never that model.  What the
# thesis's data allow the rig to be is collected in one place, `qcar.repro.uncertainty`: here the
# rig fitted to Table 4.1, its stiffnesses and damping log-normal with the fit's parameter
# covariance, its masses as their printed digits allow.  Each parameter is written
# $p = p_0 (1 + r\,\delta)$ with a radius $r$ and a normalised $\delta \in [-1, 1]$, and the model is
# pulled apart at its parameters so that the closed loop is $M(s)$ from the perturbations' outputs
# $z$ to their inputs $w = \Delta z$, $\Delta = \mathrm{diag}(\delta)$.  The loop is stable for every
# $\|\delta\|_\infty < 1/\sup_\omega \mu(M(j\omega))$: μ below 1 at every frequency means stable for
# every rig the box holds.  The controller: the H∞ design re-synthesised for the Appendix B plant.

# %%
from qcar.repro import roadtests, uncertainty
from qcar.science import robust, uncertain

rig_box = uncertainty.description("fitted")
display(Markdown(uncertainty.table(rig_box)))
K_b = roadtests.synthesised_controller("tuned")
M = uncertain.uncertain_loop(rig_box.box, K_b)
print("closed loop [w; road] -> [z; acceleration]:")
print(f"  {M.ninputs} inputs, {M.noutputs} outputs, {M.nstates} states")

# %% [markdown]
# The upper bound on μ comes from D/G scalings at each frequency (SLICOT AB13MD, re-checked from its
# certificate, and an LMI as a second method); the lower bound from the smallest box that holds a
# destabilising $\delta$, found by search and rebuilt on the physical model.

# %%
res = robust.stability(rig_box.box, K_b, n_frequencies=20 if FAST else 60,
                       lmi_points=3, search_starts=2)
print(f"sup μ in [{res.mu_lower:.6g}, {res.mu_upper:.6g}]"
      f" (LMI at the peak: {res.mu_upper_lmi:.6g}),")
print(f"  at ω = {res.peak_frequency_rad_s:.4g} rad/s")
if res.robustly_stable:
    verdict = "stable for every rig in the box"
else:
    verdict = "not proven for the whole box"
print(f"robust stability margin k_m in [{res.margin_lower:.4g}, {res.margin_upper:.4g}]:")
print(f"  {verdict}")
fig, ax = plt.subplots(figsize=(7, 3.2))
ax.loglog(res.frequencies_rad_s[1:], res.mu_upper_grid[1:], label="μ upper bound")
ax.axhline(1.0, color="0.3", ls="--", lw=1, label="edge of the box")
ax.plot([res.peak_frequency_rad_s], [res.mu_lower], "v", label="lower bound on sup μ")
ax.set_xlabel("ω [rad/s]")
ax.set_ylabel("μ (dimensionless)")
ax.legend(fontsize=8)
ax.grid(True, which="both", alpha=0.3)
plt.show()

# %% [markdown]
# The destabilising perturbation, independently: the physical model at those parameters, closed
# with the same controller, has a pole on the imaginary axis (its rightmost real part ≈ 0, ≥ 0),
# and a slightly smaller perturbation (99 % of it, inside the certified margin when the bounds
# meet) leaves it stable.

# %%
worst = dict(res.worst_parameters)
print("destabilising parameters [SI]:")
for k, v in worst.items():
    print(f"  {k} = {v:.6g}")
for scale in (1.0, 0.99):
    delta = [scale * d for d in res.worst_delta]
    loop = robust.perturbed_loop(rig_box.box, K_b, delta)
    rightmost = robust.spectral_abscissa(loop)
    print(f"{scale:.2f} δ*: rightmost closed-loop pole {rightmost:+.3e} 1/s")

# %% [markdown]
# So the Appendix B design keeps the fitted rig stable over the whole box, but only just: its
# margin is a few per cent above 1.  The pipeline's stage does the same for every controller
# (figure below), confirms the worst cases by simulation on the linear model and the MuJoCo rig,
# and finds the full-order designs for the fitted rig itself fragile: their static gain equals the
# suspension stiffness, and a fraction of a per cent of the box destabilises them.

# %%
display(Image(filename=str(paths.figure("fig_6_2_robustness_mu")), width=720))

# %% [markdown]
# ### The road tests over the same data (Monte Carlo)
#
# μ answers "stable for every rig in the box?"; a lab also asks "how well, on the rigs the data make
# likely?".  Draw rigs from the same description (each draw's parameters and sensor noise seeded by
# the study seed and the draw's index alone, so the first $N$ draws are the same whatever $N$),
# close the loop on each with the same controller, and run the §5.2 roads, measuring the peak
# force and the ISO 2631-1 weighted RMS of the body acceleration.  On the linear model
# all draws × roads advance together; the probability of instability is the share of draws whose
# sampled loop has a spectral radius $\ge 1$, with the binomial standard error
# $\sqrt{p(1-p)/N}$.  Change `N` and rerun: the quantiles settle, and the error shrinks as
# $1/\sqrt{N}$.

# %%
from qcar.repro import montecarlo
from qcar.sim import roadtest, study

N = 40 if FAST else 100
seed = int(results.params(montecarlo.SECTION)["study_seed"])
mc_spec = montecarlo.spec("linear", seed)
mc = study.run_chunk(mc_spec, montecarlo.draws("fitted", N, seed), 0)
force_limit = roadtest.xtb38_limits()["continuous_force_N"]
mine = study.summary(mc, [name for name, _ in mc_spec.roads], force_limit)
p, se = mine["p_unstable"], mine["p_unstable_standard_error"]
rows = ["| | over the draws |", "|---|---|",
        f"| draws | {mine['n_draws']} |",
        f"| P(unstable) | {p:.3f} ± {se:.3f} |"]
for road, road_name in (("road_1", "road 1"), ("iso_8608_C", "ISO 8608 road")):
    for key, what, unit in (("force_peak_N", "peak force", "N"),
                            ("iso2631_weighted_rms_m_s2", "weighted RMS", "m/s²")):
        a = mine["roads"][road][key]
        rows.append(f"| {road_name}, {what}: median (5 %–95 %) "
                    f"| {a['q50']:.3g} ({a['q05']:.3g}–{a['q95']:.3g}) {unit} |")
display(Markdown("\n".join(rows)))

# %% [markdown]
# The unsaturated linear loop asks for far more than the XTB38's continuous force on road 1, so on
# a real rig the force saturates; the pipeline's stage runs the first draws on the MuJoCo rig as
# well (saturation and stroke stops) and on a Dask cluster for larger studies
# (`python -m qcar montecarlo`).  Its distributions, linear and MuJoCo:

# %%
display(Image(filename=str(paths.figure("fig_6_2_montecarlo_roadtests")), width=720))

# %% [markdown]
# ## Exercises
#
# 1. Set `EPS` ten times smaller and rerun.  Does the optimal γ of the regularised problem approach
#    the thesis's closed-loop norm, and from which side?
# 2. The H∞ norm is at least the peak of $|G(j\omega)|$ on any frequency grid.  How coarse can the
#    grid be before it misses the open-loop norm of the tuned model by more than 1 %?
# 3. At which frequency does the tuned model's open-loop norm peak, and which mode of the model is
#    that?
# 4. Vary only the controller's printed digits (`parts = ("controller",)` in the rounding-set cell).
#    Which part of the appendix decides whether the printed loop is stable?
#
# The answers are in the next cell, closed.

# %% tags=["answers"] jupyter={"source_hidden": true}
# 1. A smaller weight on u and on the fictitious noise costs less: γ decreases towards the
#    singular problem's infimum, from above.
for e in (EPS, EPS / 10):
    Pk = synthesis.regularize(plant.generalized_plant(d.plant()), 1, 1, e, e)
    print(f"1. ε = {e:g}: γ = {synthesis.hinf_riccati(Pk, 1, 1).gamma:.6g}")
# 2. A lightly damped peak is narrow: a log grid needs many points per decade.
G_t = models.DESIGNS["tuned"].evaluation_plant()
G_zw = G_t[list(G_t.output_labels).index(models.ACCELERATION),
           list(G_t.input_labels).index(models.ROAD)]
for n_grid in (20, 50, 100, 200, 400):
    peak = np.abs(np.asarray(G_zw(1j * np.geomspace(0.1, 1e3, n_grid)))).max()
    print(f"2. {n_grid:4d} points over 4 decades: {peak:.5g}"
          f" ({peak / open_loop['tuned'] - 1:+.1%})")
# 3. The peak sits at the slow (body) mode.
print("3. peak at", round(norms.hinf_norm(G_zw).peak_frequency_rad_s, 4), "rad/s; modes:",
      [round(m_["wn_rad_s"], 4) for m_ in models.modes(G_t)])
# 4. Varying the controller's digits alone already makes a share of the loops stable (and
#    the full set's share is larger): the controller's printed digits alone cannot settle
#    the question, and the plant's add to it.
for key in ("mathematical", "tuned"):
    rs_c = printed.rounding_set(key, ("controller",))

    def stable_c(member, key=key):
        M = printed.members(key, member)
        cl = printed.closed_loop(M.evaluation_plant, M.controller)
        return printed.spectral_abscissa(cl) < 0

    print(f"4. {key}: stable share when only the controller varies:",
          f"{precision.fraction(stable_c, rs_c, n=N_MEMBERS, seed=1):.0%}")

# %% [markdown]
# ## Check: this notebook, the pipeline and the thesis
#
# The thesis's value, the pipeline's (`results/claims.json`), the one computed here, how far
# apart the last two are ("=": equal), and the ledger's verdict (`analysis/claims.py`).  The
# γ-iteration here is the regularised Riccati one, the pipeline's optimal γ the singular LMI one,
# hence their small difference.

# %%
here = {}
for key in ("mathematical", "tuned", "n4s4"):
    here[f"hinf.{key}.open_loop"] = open_loop[key]
    if key != "n4s4":
        here[f"hinf.{key}.closed_loop_peak_gain"] = closed[key][0]
    here[f"hinf.{key}.closed_loop_stable"] = closed[key][1]
here["synthesis.mathematical.optimal_gamma"] = gamma_opt["mathematical"]
here["synthesis.tuned.optimal_gamma"] = gamma_opt["tuned"]
# the pipeline's agreement is the largest over all its regularised problems, not one
here["replication.riccati_lmi_agreement"] = None
display(Markdown(notebooks.check_table(here)))
