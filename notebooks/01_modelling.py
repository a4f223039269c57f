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
# Newton's second law.  Every model used below comes from `qcar.science.models`; the notebook only *checks*
# the formulas against it.  The numbers the thesis prints come from the transcription
# `src/qcar/data/thesis.yaml` (via `qcar.science.thesis`), the reproduced values from `results/*.json`
# written by the DVC pipeline, and the verdicts from the claims ledger `results/claims.json`.

# %%
import inspect

import matplotlib.pyplot as plt
import numpy as np
from IPython.display import Markdown, display

from qcar.science import derivation, frf, models, thesis

from qcar.repro import notebooks, paths, results

FAST = notebooks.setup()
formulas = results.read_json(paths.result("eq_2_13_to_4_40_formulas"))["values"]
consist = results.read_json(paths.result("app_ab_model_consistency"))["values"]
tuned = models.QuarterCarParams.tuned()
print("tuned parameters of §4.3.2:", tuned)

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
osc = models.single_dof(tuned.m_s, tuned.k_s, tuned.c)
lam = np.linalg.eigvals(osc.A)
print(f"eigenvalues of m s² + c s + k: {np.round(lam, 6)}")
print(f"ζ from the eigenvalues      : {-lam[0].real / abs(lam[0]):.6f}")
print(f"ζ = c / (2 sqrt(k m)), eq. 2.9-2.11: {derivation.zeta_eq_2_9(tuned.m_s, tuned.k_s, tuned.c):.6f}")
print(f"ζ_s = c / sqrt(m k), eq. 2.13  : {derivation.zeta_eq_2_13(tuned.m_s, tuned.k_s, tuned.c):.6f}")
print("pipeline:", formulas["damping_ratio"]["oscillator_eigen_zeta"]["note"])

# %% [markdown]
# Eq. 2.14, $\zeta_u = \frac{m_s c_t}{m_u c_s}\zeta_s$, vanishes with the tyre damping $c_t = 0$ that the
# thesis neglects, as it says.  The two-mass model's modes have their own damping ratios (printed
# above from the pipeline); they are what a step response shows (§4.3.1, notebook 2).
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
r = np.linspace(0.05, 4.0, 400)
r_dots = np.linspace(0.1, 4.0, 14)
wn = np.sqrt(tuned.k_s / tuned.m_s)
fig, axes = plt.subplots(1, 2, figsize=(10, 3.8))
for zeta in (0.05, 0.2, 0.5, 1.0):
    G = models.single_dof(tuned.m_s, tuned.k_s, 2 * zeta * np.sqrt(tuned.k_s * tuned.m_s))
    H = np.array([G(1j * wn * x)[0, :] for x in r_dots])
    line, = axes[0].plot(r, derivation.amplitude_eq_2_22(r, zeta), label=f"ζ = {zeta:g}")
    axes[0].plot(r_dots, np.abs(H[:, 1]) * tuned.k_s, "o", ms=3, color=line.get_color())
    axes[1].plot(r, derivation.transmissibility_eq_2_30(r, zeta), color=line.get_color())
    axes[1].plot(r_dots, np.abs(H[:, 0]), "o", ms=3, color=line.get_color())
axes[0].set(xlabel="r = ω/ω_n", ylabel="x k / f₀", yscale="log", title="eq. 2.22 (lines) vs single_dof (dots)")
axes[1].axvline(np.sqrt(2), color="k", lw=0.8, ls="--")
axes[1].axhline(1.0, color="k", lw=0.8, ls=":")
axes[1].set(xlabel="r = ω/ω_n", ylabel="TR_d", yscale="log", title="eq. 2.30 (lines) vs single_dof (dots)")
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
nf_t = consist["natural_frequencies"]
nf_a = formulas["natural_frequencies_appendix_a"]
for label, nf, eig1, eig2, corr in (
        ("tuned (§4.3.2)", nf_t, nf_t["eigen_wn1_rad_s"]["value"], nf_t["eigen_wn2_rad_s"]["value"],
         (nf_t["eq_2_27_corrected_rad_s"], nf_t["eq_2_28_corrected_rad_s"])),
        ("mathematical (App. A)", nf_a, nf_a["eigen_wn1_rad_s"]["value"], nf_a["eigen_wn2_rad_s"]["value"],
         tuple(nf_a["corrected_rad_s"]))):
    print(f"{label:22s} eigenvalues ω = {eig1:9.5g}, {eig2:9.5g} rad/s  (ω² = {eig1**2:9.5g}, {eig2**2:9.5g})")
    print(f"{'':22s} eq. 2.27-2.28 printed: {nf['eq_2_27_as_printed']:9.5g}, {nf['eq_2_28_as_printed']:9.5g}"
          f"   corrected: {corr[0]:9.5g}, {corr[1]:9.5g} rad/s")
print("\nAppendix A parameters used (only ratios matter):", nf_a["params_from_ratios"])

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
for f in (derivation.kinetic_energy, derivation.potential_energy, derivation.dissipation_energy,
          derivation.active_force_term):
    src = inspect.getsource(f)
    print(src[src.index("return"):].strip().replace("return ", f"{f.__name__:20s} = "))

# %% [markdown]
# To make an index slip between $k_s$ and $k_t$ or $m_s$ and $m_u$ visible we use a generic parameter
# set from `params.yaml` (the tuned set has $k_s = k_t$).  The state space with
# $x = [x_s, x_u, \dot x_s, \dot x_u]$ is $A = \begin{bmatrix}0 & I\\ -M^{-1}K & -M^{-1}C\end{bmatrix}$,
# $B = \begin{bmatrix}0\\ M^{-1}[E_r\ E_F]\end{bmatrix}$ — eq. 4.24.

# %%
generic = models.QuarterCarParams(**results.params("eq_2_13_to_4_40_formulas")["generic"])
lag = derivation.lagrange(generic)
for k_, v in lag.matrices().items():
    print(f"{k_:8s}", np.array2string(np.asarray(v), precision=6))
A_lag, B_lag = derivation.state_space(lag)
G = models.physical_model(generic)
print("\nmax |A_Lagrange - A_model| =", np.abs(A_lag - G.A).max(), "  max |B_Lagrange - B_model| =", np.abs(B_lag - G.B).max())

# %% [markdown]
# The same computation for the equations the thesis prints: eq. 4.22–4.23 (Lagrange), eq. 4.31/4.33
# and eq. 4.34–4.35 (Newton, §4.2 "to ensure").  Newton's force balance itself — spring and damper
# restoring, the actuator pushing the body up and the unsprung mass down, as eq. 4.30/4.32 and the
# B matrix of eq. 4.36 have it — is `derivation.net_forces`, differentiated the same way.

# %%
A_new, B_new = derivation.state_space(derivation.newton(generic))
print("Newton vs Lagrange: max difference", max(np.abs(A_new - A_lag).max(), np.abs(B_new - B_lag).max()))
for key in ("eq_4_22", "eq_4_31", "eq_4_34"):
    print(f"{key}: {formulas['derivations'][key]['note']}")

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
print("D of eq. 4.24:", consist["appendix_b_vs_params"]["D"]["note"])
print("eq. 4.40:", formulas["eq_4_40"]["model_row"]["note"])

# %% [markdown]
# ## The tuned model: modes and the Bode diagram of Fig. 4.7
#
# With the §4.3.2 parameters the model has two lightly damped modes; the road-to-body transmissibility
# $|x_s/x_r|$ (Fig. 4.7, linear frequency axis) peaks near the lower one.

# %%
Gt = models.physical_model(tuned, outputs=[models.BODY_DISPLACEMENT])
for m_ in models.modes(Gt):
    print(f"mode: ω_n = {m_['wn_rad_s']:.5g} rad/s, ζ = {m_['zeta']:.4g}")
bode = results.params("fig_4_7_bode_tuned")
w = np.linspace(max(bode["w_min_rad_s"], 1e-3), bode["w_max_rad_s"], 600 if FAST else bode["n_points"])
fig, ax = plt.subplots()
ax.plot(w, np.abs(frf.response(Gt, w, models.BODY_DISPLACEMENT, models.ROAD)), color="tab:red",
        label=f"tuned model, §4.3.2 (c = {tuned.c:g})")
ax.plot(w, np.abs(frf.response(models.body_displacement(models.appendix_b()), w, models.BODY_DISPLACEMENT, models.ROAD)),
        "--", color="k", label="Appendix B as printed")
ax.set(xlabel="ω [rad/s]", ylabel="|x_s / x_r|", title="Fig. 4.7 recomputed")
ax.legend()
plt.show()

# %% [markdown]
# ## What agrees with the thesis, and what does not
#
# The verdicts below are computed by `analysis/claims.py` from the ledger `paper/claims.yaml`; this
# notebook does not judge them itself.

# %%
display(Markdown(notebooks.claims_table(["eq_2_", "eq_4_2", "eq_4_3", "eq_4_40", "damping", "appendix_b.", "appendix_a."])))
