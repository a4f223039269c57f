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
# # 1 · Modelling the quarter-car rig (Chapter 2 and §4.2)
#
# This notebook retraces the modelling part of Belgütay (YTU 2015): the element laws and the
# single-degree-of-freedom formulas of Chapter 2 (damping ratio, natural frequency, transmissibility),
# then the two-mass model of the laboratory rig derived in §4.2 twice, by Lagrange's equations and by
# Newton's second law.  Every model used below comes from `qcar.science.models`, and every
# number is computed here from the parameters in the cell below; the notebook *checks* the
# formulas against the models.  The numbers the thesis prints come from the transcription
# `src/qcar/data/thesis.yaml` (via `qcar.science.thesis`).  At the end, the values computed
# here are set next to the pipeline's (`results/claims.json`) and the ledger's verdicts.

# %%
import dataclasses
import inspect

import matplotlib.pyplot as plt
import numpy as np
from IPython.display import Markdown, display

from qcar.science import consistency, derivation, frf, models, thesis

from qcar.repro import notebooks, results

FAST = notebooks.setup()

# %% [markdown]
# **Parameters.**  Everything below is computed from these; change one and rerun the
# notebook (the check at the end then shows which results moved away from the
# pipeline's).  `QuarterCarParams.tuned()` is the §4.3.2 set as transcribed in
# `thesis.yaml`; the generic set (from `params.yaml`) has $k_s \ne k_t$ and
# $m_s \ne m_u$, so that an index slip in a formula shows.

# %%
PARAMS = models.QuarterCarParams.tuned()
# PARAMS = dataclasses.replace(PARAMS, c=2 * PARAMS.c)    # e.g. twice the rod friction
GENERIC = models.QuarterCarParams(**results.params("eq_2_13_to_4_40_formulas")["generic"])
ZETAS = (0.05, 0.2, 0.5, 1.0)      # damping ratios of the 1-DOF curves
print("PARAMS :", PARAMS)
print("GENERIC:", GENERIC)

# %% [markdown]
# ## 2.1 Elements: spring, damper, mass
#
# The rig has no damper; the friction of the motor rods is modelled as viscous damping.  The element
# laws (eq. 2.1, 2.7) are
#
# $$F_k = k\,(x_2 - x_1), \qquad F_c = c\,(\dot x_2 - \dot x_1),$$
#
# and three parallel springs add their stiffnesses, $k_e = k_1 + k_2 + k_3$ (eq. 2.3–2.4).  A mass on a
# spring and a damper over a moving base $y$ obeys
#
# $$m\ddot x + c(\dot x - \dot y) + k(x - y) = f .$$
#
# `qcar.science.models.single_dof` is this oscillator with inputs $[y, f]$ and output $x$.
#
# ### Damping ratio (§2.1.3)
#
# With $\zeta = c/c_c$ and the critical damping $c_c = 2m\sqrt{k/m} = 2\sqrt{km}$ (eq. 2.9–2.12), the
# poles of $m s^2 + c s + k$ are $s = -\zeta\omega_n \pm j\omega_n\sqrt{1-\zeta^2}$, so
# $\zeta = -\operatorname{Re}\lambda/|\lambda|$ can be read off the eigenvalues.  For the two-mass
# system the thesis then states (eq. 2.13)
#
# $$\zeta_s = \frac{c_s}{\sqrt{m_s k_s}},$$
#
# which lacks the factor 2 of its own definition.  We evaluate all three for the body on its
# suspension with the §4.3.2 values $(m_s, k_s, c)$.

# %%
m, k, c = PARAMS.m_s, PARAMS.k_s, PARAMS.c
osc = models.single_dof(m, k, c)
lam = np.linalg.eigvals(osc.A)
zeta_eig = -lam[0].real / abs(lam[0])
zeta_213 = derivation.zeta_eq_2_13(m, k, c)
print(f"eigenvalues of m s² + c s + k        : {np.round(lam, 6)}")
print(f"ζ = -Re λ / |λ|                      : {zeta_eig:.6f}")
print(f"ζ = c / (2 sqrt(k m)), eq. 2.9-2.11  : {derivation.zeta_eq_2_9(m, k, c):.6f}")
print(f"ζ_s = c / sqrt(m k), eq. 2.13        : {zeta_213:.6f}"
      f"  ({zeta_213 / zeta_eig:.6g} × the eigenvalue reading)")

# %% [markdown]
# Eq. 2.14, $\zeta_u = \frac{m_s c_t}{m_u c_s}\zeta_s$, vanishes with the tyre damping $c_t = 0$ that the
# thesis neglects, as it says.  The two-mass model's modes have their own damping ratios
# (computed at the end of this notebook); they are what a step response shows (§4.3.1,
# notebook 2).
#
# ### Amplitude, phase and transmissibility (§2.1.4–2.1.5)
#
# Forcing the mass with $f_0\sin\omega t$ gives, with $r = \omega/\omega_n$ (eq. 2.21–2.23),
#
# $$\frac{x k}{f_0} = \frac{1}{\sqrt{(1-r^2)^2 + (2\zeta r)^2}}, \qquad
#   \tan\varphi = \frac{2\zeta r}{1-r^2},$$
#
# and moving the base with amplitude $Y$ gives the displacement transmissibility (eq. 2.30) and the
# force transmissibility (eq. 2.32)
#
# $$TR_d = \frac{\sqrt{1 + (2\zeta r)^2}}{\sqrt{(1-r^2)^2 + (2\zeta r)^2}}, \qquad TR_f = TR_d\,r^2 .$$
#
# The curves below are the formulas (lines) and the frequency response of `models.single_dof`
# (dots).  Every curve passes through $TR_d = 1$ at $r = \sqrt 2$, whatever $\zeta$ (the thesis says so
# for $\zeta = 0$), and above $\sqrt 2$ more damping transmits *more* — the isolation argument of
# §2.1.5.

# %%
def single_dof_frf(zeta, r):
    """|x/y| and |x/f| of models.single_dof with damping ratio zeta, at r = ω/ω_n."""
    G = models.single_dof(m, k, 2 * zeta * np.sqrt(k * m))
    wn = np.sqrt(k / m)
    H = np.array([np.asarray(G(1j * wn * x))[0, :] for x in r])
    return np.abs(H[:, 0]), np.abs(H[:, 1])


r = np.linspace(0.05, 4.0, 400)
r_dots = np.linspace(0.1, 4.0, 14)
fig, axes = plt.subplots(1, 2, figsize=(10, 3.8))
for zeta in ZETAS:
    tr_dots, amp_dots = single_dof_frf(zeta, r_dots)
    line, = axes[0].plot(r, derivation.amplitude_eq_2_22(r, zeta), label=f"ζ = {zeta:g}")
    axes[0].plot(r_dots, amp_dots * k, "o", ms=3, color=line.get_color())
    axes[1].plot(r, derivation.transmissibility_eq_2_30(r, zeta), color=line.get_color())
    axes[1].plot(r_dots, tr_dots, "o", ms=3, color=line.get_color())
axes[0].set(xlabel="r = ω/ω_n", ylabel="x k / f₀", yscale="log",
            title="eq. 2.22 (lines) vs single_dof (dots)")
axes[1].axvline(np.sqrt(2), color="k", lw=0.8, ls="--")
axes[1].axhline(1.0, color="k", lw=0.8, ls=":")
axes[1].set(xlabel="r = ω/ω_n", ylabel="TR_d", yscale="log",
            title="eq. 2.30 (lines) vs single_dof (dots)")
axes[0].legend()
plt.show()

# %% [markdown]
# ## 2.1.4 Two natural frequencies (eq. 2.27–2.28)
#
# Without damping the two-mass model's characteristic equation is
# $\omega^4 - a\,\omega^2 + \frac{k_s k_t}{m_s m_u} = 0$ with $a = \frac{k_s + k_t}{m_u} + \frac{k_s}{m_s}$, so
#
# $$\omega_{n1,2}^2 = \frac{a}{2}\left(1 \mp \sqrt{1 - \frac{4 k_s k_t/(m_s m_u)}{a^2}}\right).$$
#
# The thesis prints this right-hand side as $\omega_{n1,2}$ itself (no square root), and its denominator
# under the root reads $\left(\frac{k_t + k_s}{m_u} + \frac{k_t}{m_s}\right)^2$ — $k_t/m_s$ where $k_s/m_s$
# belongs.  With the tuned values ($k_s = k_t$) the typo is invisible, only the missing square root
# shows; with the mathematical model of Appendix A ($k_t \ne k_s$) both do.

# %%
def undamped_frequencies(A):
    """ω_n1, ω_n2 [rad/s] of a quarter-car A (states x_s, x_u, v_s, v_u), undamped."""
    A0 = np.array(A, dtype=float)
    A0[2:, 2:] = 0.0
    return np.sort(np.abs(np.linalg.eigvals(A0).imag))[::2]


# Appendix A prints only matrices; eq. 2.27-2.28 need only ratios, and B_u(3) = 1/m_s
# fixes the scale.
A_a = thesis.matrix("appendix_a.plant.A")
ratios = consistency.implied_ratios(A_a, thesis.matrix("appendix_a.plant.Bw"))
m_s_a = 1.0 / thesis.matrix("appendix_a.plant.Bu")[2, 0]
m_u_a = m_s_a * ratios["m_u/m_s (from springs)"]
APPENDIX_A = models.QuarterCarParams(m_s=float(m_s_a), m_u=float(m_u_a),
                                     k_s=float(ratios["k_s/m_s"] * m_s_a),
                                     k_t=float(ratios["k_t/m_u (from B)"] * m_u_a))

wn = {}
for label, p, A in (("tuned", PARAMS, models.physical_model(PARAMS).A),
                    ("Appendix A", APPENDIX_A, A_a)):
    eig = undamped_frequencies(A)
    printed = consistency.natural_frequencies_eq_2_27_as_printed(p)
    fixed = consistency.natural_frequencies_corrected(p)
    wn[label] = eig, printed
    print(f"{label}:", ", ".join(f"{f} = {v:.5g}" for f, v in vars(p).items()))
    print(f"  eigenvalues      ω = {eig[0]:9.5g}, {eig[1]:9.5g} rad/s"
          f"   (ω² = {eig[0] ** 2:9.5g}, {eig[1] ** 2:9.5g})")
    print(f"  eq. 2.27-2.28 as printed: {printed[0]:9.5g}, {printed[1]:9.5g}")
    print(f"  corrected (b = a, √)    : {fixed[0]:9.5g}, {fixed[1]:9.5g} rad/s")

# %% [markdown]
# ## 4.2 The rig, by Lagrange's equations
#
# Coordinates $q = [x_s, x_u]$ (body, unsprung mass; deviations from static equilibrium), road $x_r$,
# actuator force $F$ between the masses.  The energies (eq. 4.2, 4.3, 4.14, 4.19) are
#
# $$KE = \tfrac12 m_s\dot x_s^2 + \tfrac12 m_u \dot x_u^2 + F(x_s - x_u),\quad
#   PE = \tfrac12 k_s (x_s - x_u)^2 + \tfrac12 k_t (x_u - x_r)^2,\quad
#   DE = \tfrac12 c(\dot x_s - \dot x_u)^2,$$
#
# and eq. 4.1, $\frac{d}{dt}\frac{\partial KE}{\partial\dot q_i} - \frac{\partial KE}{\partial q_i} +
# \frac{\partial PE}{\partial q_i} + \frac{\partial DE}{\partial \dot q_i} = 0$, gives
# $M\ddot q + C\dot q + Kq = E_r x_r + E_F F$ with $M = \partial^2 KE/\partial\dot q^2$,
# $C = \partial^2 DE/\partial\dot q^2$, $K = \partial^2 PE/\partial q^2$.  Without sympy we take these
# Hessians by central differences of the scalar energy functions; for a quadratic form a second
# difference is exact, so the result is exact to round-off.  The energies, as coded in `qcar.science.derivation`:

# %%
for f in (derivation.kinetic_energy, derivation.potential_energy,
          derivation.dissipation_energy, derivation.active_force_term):
    src = inspect.getsource(f)
    print(f"{f.__name__} =\n   ", src[src.index("return") + 7:].strip())

# %% [markdown]
# To make an index slip between $k_s$ and $k_t$ or $m_s$ and $m_u$ visible we use a generic parameter
# set from `params.yaml` (the tuned set has $k_s = k_t$).  The state space with
# $x = [x_s, x_u, \dot x_s, \dot x_u]$ is $A = \begin{bmatrix}0 & I\\ -M^{-1}K & -M^{-1}C\end{bmatrix}$,
# $B = \begin{bmatrix}0\\ M^{-1}[E_r\ E_F]\end{bmatrix}$ — eq. 4.24.

# %%
lag = derivation.lagrange(GENERIC)
for name, v in lag.matrices().items():
    print(f"{name:4s}", np.array2string(np.asarray(v), precision=6, prefix=" " * 5))
A_lag, B_lag = derivation.state_space(lag)
G = models.physical_model(GENERIC)
print("\nmax |A_Lagrange - A_model| =", np.abs(A_lag - G.A).max())
print("max |B_Lagrange - B_model| =", np.abs(B_lag - G.B).max())

# %% [markdown]
# The same computation for the equations the thesis prints: eq. 4.22–4.23 (Lagrange), eq. 4.31/4.33
# and eq. 4.34–4.35 (Newton, §4.2 "to ensure").  Newton's force balance itself — spring and damper
# restoring, the actuator pushing the body up and the unsprung mass down, as eq. 4.30/4.32 and the
# B matrix of eq. 4.36 have it — is `derivation.net_forces`, differentiated the same way.

# %%
A_new, B_new = derivation.state_space(derivation.newton(GENERIC))
print("Newton vs Lagrange: max difference",
      max(np.abs(A_new - A_lag).max(), np.abs(B_new - B_lag).max()))
printed_eqs = {"eq. 4.22-4.23": derivation.printed_eq_4_22,
               "eq. 4.31/4.33": derivation.printed_eq_4_31,
               "eq. 4.34-4.35": derivation.printed_eq_4_34}
printed_ab = {}
for label, eq in printed_eqs.items():
    A_p, B_p = derivation.state_space(eq(GENERIC))
    printed_ab[label] = np.concatenate([A_p.ravel(), B_p.ravel()])
    diff = [f"{n}[{i + 1},{j + 1}] {X[i, j]:.4g} (derived {Y[i, j]:.4g})"
            for n, X, Y in (("A", A_p, A_new), ("B", B_p, B_new))
            for i, j in zip(*np.nonzero(~np.isclose(X, Y, rtol=1e-9, atol=1e-9)))]
    print(f"{label:14s}:", "agrees entry by entry" if not diff else "differs in")
    for d_ in diff:
        print("   ", d_)

# %% [markdown]
# So the Lagrange equations as printed are right, and Newton's law does give the same state space
# (eq. 4.36 = eq. 4.24), but two intermediate Newton lines carry sign slips: eq. 4.31/4.33 write the
# spring force with the wrong sign, and eq. 4.34–4.35 flip the sign of the actuator force on both
# masses, opposite to eq. 4.30–4.32 and to the B matrix printed right after them.
#
# ### Outputs and the feed-through (eq. 4.25, 4.38–4.40)
#
# The accelerometer reads $\ddot x_s$, the third row of $A$ times $x$ plus $F/m_s$.  The thesis prints the
# feed-through as $[0\ \ 1]$, right only for $m_s = 1$ kg, and its appendix models use $D = 0$ (the
# consistency stage reports it).  Eq. 4.40's combined output $\ddot x_s + (x_s - x_u)$ drops the
# damping columns:

# %%
G_t = models.physical_model(PARAMS)
print("outputs", G_t.output_labels)
print("inputs ", G_t.input_labels)
print("D of eq. 4.24 (1/m_s =", 1 / PARAMS.m_s, "):\n", np.asarray(G_t.D))
print("D printed in Appendix B:\n", thesis.matrix("appendix_b.plant.D"))
G_440 = models.physical_model(PARAMS, outputs=[models.ACC_PLUS_DEFLECTION])
row_440 = np.asarray(G_440.C)[0]
print("C row of x_s'' + (x_s - x_u):", row_440)
print("eq. 4.40 as printed        :", derivation.printed_z_T_eq_4_40(PARAMS))

# %% [markdown]
# ## The tuned model: modes and the Bode diagram of Fig. 4.7
#
# With the §4.3.2 parameters the model has two lightly damped modes; the road-to-body transmissibility
# $|x_s/x_r|$ (Fig. 4.7, linear frequency axis) peaks near the lower one.

# %%
Gt = models.physical_model(PARAMS, outputs=[models.BODY_DISPLACEMENT])
G_b = models.appendix_b()
for label, sys_ in (("PARAMS", Gt), ("Appendix B", G_b)):
    for m_ in models.modes(sys_):
        print(f"{label:10s} mode: ω_n = {m_['wn_rad_s']:.5g} rad/s, ζ = {m_['zeta']:.4g}")
bode = results.params("fig_4_7_bode_tuned")
w = np.linspace(max(bode["w_min_rad_s"], 1e-3), bode["w_max_rad_s"],
                600 if FAST else bode["n_points"])
fig, ax = plt.subplots()
ax.plot(w, np.abs(frf.response(Gt, w, models.BODY_DISPLACEMENT, models.ROAD)),
        color="tab:red", label=f"PARAMS (c = {PARAMS.c:g} N s/m)")
ax.plot(w, np.abs(frf.response(models.body_displacement(G_b), w, models.BODY_DISPLACEMENT,
                               models.ROAD)),
        "--", color="k", label="Appendix B as printed")
ax.set(xlabel="ω [rad/s]", ylabel="|x_s / x_r|  [m/m]", title="Fig. 4.7 recomputed")
ax.legend()
plt.show()

# %% [markdown]
# ## Exercises
#
# 1. Double the rod friction `c` in the parameter cell and rerun.  How do the three
#    damping ratios of §2.1.3 change, and does the factor between eq. 2.13 and the
#    eigenvalues change?
# 2. What damping $c$ would make the body on its suspension (the 1-DOF oscillator of
#    §2.1.3) critically damped?  How far is the §4.3.2 value from it?
# 3. Show that $TR_d(\sqrt 2) = 1$ for every $\zeta$ (eq. 2.30), and check it numerically.
# 4. For the generic parameter set ($k_s \ne k_t$), how large is the error of the printed
#    eq. 2.27–2.28 against the eigenvalues, and how much of it is the missing square root?
#
# The answers are in the next cell, closed; open it after trying.

# %% tags=["answers"] jupyter={"source_hidden": true}
# 1. ζ is linear in c in all three readings, so all double; eq. 2.13 stays 2× the
#    eigenvalue reading because it drops the 2 of c_c = 2 sqrt(k m), whatever c is.
for scale in (1, 2):
    p2 = dataclasses.replace(PARAMS, c=scale * PARAMS.c)
    lam2 = np.linalg.eigvals(models.single_dof(p2.m_s, p2.k_s, p2.c).A)
    z_e = -lam2[0].real / abs(lam2[0])
    z_13 = derivation.zeta_eq_2_13(p2.m_s, p2.k_s, p2.c)
    print(f"1. c = {p2.c:g}: ζ(eigen) = {z_e:.4f}, ζ(eq. 2.13) = {z_13:.4f},"
          f" ratio {z_13 / z_e:.4f}")
# 2. ζ = 1 at c = c_c = 2 sqrt(k m).
c_crit = 2 * np.sqrt(PARAMS.k_s * PARAMS.m_s)
print(f"2. c_c = {c_crit:.4g} N s/m, {c_crit / PARAMS.c:.3g} × c = {PARAMS.c:g} N s/m")
# 3. With r² = 2: (1 - r²)² = 1 and (2ζr)² = 8ζ², so numerator and denominator are both
#    sqrt(1 + 8ζ²).
z_grid = np.linspace(0.0, 3.0, 31)
print("3. max |TR_d(√2) - 1| over ζ in [0, 3]:",
      np.abs(derivation.transmissibility_eq_2_30(np.sqrt(2.0), z_grid) - 1).max())
# 4. The printed right-hand side is ω² computed with k_t/m_s in place of k_s/m_s.
eig_g = undamped_frequencies(models.physical_model(GENERIC).A)
pr_g = np.array(consistency.natural_frequencies_eq_2_27_as_printed(GENERIC))
print("4. eigen ω [rad/s]:", np.round(eig_g, 4), "  printed:", np.round(pr_g, 4))
print("   √printed:", np.round(np.sqrt(pr_g), 4), "  corrected:",
      np.round(consistency.natural_frequencies_corrected(GENERIC), 4))
print("   relative error of √printed:", np.round(np.sqrt(pr_g) / eig_g - 1, 4))

# %% [markdown]
# ## Check: this notebook, the pipeline and the thesis
#
# Each row is a claim of the ledger `paper/claims.yaml`: the thesis's value, the value the
# pipeline reproduced (`results/claims.json`), the value computed in this notebook, whether
# the last two differ ("=": they agree), and the ledger's verdict (computed by `analysis/claims.py`, not
# re-judged here).  After a changed parameter, the rows off "=" show what the change moved.

# %%
cfg = results.params("eq_2_13_to_4_40_formulas")
r_grid = np.array(cfg["r_grid"], dtype=float)
tr, trf = [], []
for zeta in cfg["zetas"]:
    rr = r_grid[r_grid != 1.0] if zeta == 0 else r_grid
    tr_z = single_dof_frf(zeta, rr)[0]
    tr += tr_z.tolist()
    trf += (rr**2 * tr_z).tolist()
lagrangian = np.concatenate([A_lag.ravel(), B_lag.ravel()])
newtonian = np.concatenate([A_new.ravel(), B_new.ravel()])
display(Markdown(notebooks.check_table({
    "eq_2_13.damping_ratio": zeta_eig,
    "damping_ratio.tuned_model": models.modes(G_b)[0]["zeta"],
    "eq_2_27.first_natural_frequency": wn["tuned"][0][0],
    "eq_2_28.second_natural_frequency": wn["tuned"][0][1],
    "eq_2_27.appendix_a_first_natural_frequency": wn["Appendix A"][0][0],
    "eq_2_28.appendix_a_second_natural_frequency": wn["Appendix A"][0][1],
    "eq_2_30.displacement_transmissibility": tr,
    "eq_2_32.force_transmissibility": trf,
    "eq_4_24.from_lagrangian": lagrangian,
    "eq_4_22.lagrange_equations": lagrangian,
    "eq_4_31.newton_first_form": newtonian,
    "eq_4_34.newton_collected": newtonian,
    "eq_4_36.newton_equals_lagrange": newtonian,
    "eq_4_40.combined_output_row": row_440,
    "appendix_b.D_from_parameters": np.asarray(G_t.D),
})))
