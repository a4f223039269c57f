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
# # 2 · Identifying the rig (Chapter 3, §4.3–4.4)
#
# The physical parameters of §4.2 turned out wrong on the real rig (§4.3), so the thesis identified it
# in two ways: *non-parametrically* — a step response and a sine test read as a transmissibility
# curve (Table 4.1), from which a "tuned" parameter set was chosen by hand — and *parametrically*, a
# 4th-order state-space model by N4SID from sums of sines on both motors (the "N4S4" model of
# Appendix C), compared in Table 4.2.
#
# The thesis's recordings are not available.  Its Table 4.1 is, and this replication fits the
# physical parameters to it; the MuJoCo rig with the fitted parameters then stands in for the real
# rig.  The heavy runs (240 sine-test runs on MuJoCo, the 120 s identification records, the
# multi-start fit) are the pipeline's; this notebook re-runs each method in small on the linear
# model, computes every number it shows, and at the end sets its numbers next to the
# pipeline's and the thesis's.

# %%
import textwrap

import control as ct
import matplotlib.pyplot as plt
import numpy as np
from IPython.display import Image, Markdown, display

from qcar.sim import backends, catalog, fit, runner, signals

from qcar.science import frf, ident, models, thesis, transient

from qcar.repro import notebooks, paths, results, standin

FAST = notebooks.setup()

# %% [markdown]
# **Parameters.**  Change one and rerun.  `FITTED` is the pipeline's fit to Table 4.1 (its
# multi-start search takes minutes, so it is read, not redone); everything done *with* it below
# is computed here.  `SENSORS` is the stand-in's sensor model (noise, quantisation).

# %%
TUNED = models.QuarterCarParams.tuned()
FITTED = standin.fitted_params()
# FITTED = FITTED.replace(c=0.5 * FITTED.c)      # e.g. half the fitted damping
SENSORS = standin.sensors()
SEED_VALIDATION = results.params("identification")["seed_validation"]
for label, p in (("TUNED (§4.3.2)", TUNED), ("FITTED to Table 4.1", FITTED)):
    print(f"{label:20s}", ", ".join(f"{k} = {v:.5g}" for k, v in vars(p).items()))

# %% [markdown]
# ## 4.3.1 Transient response
#
# A road step into the passive rig; for one dominant mode the extrema of $e(t) = x_s(t) - x_r(\infty)$
# decay like $e^{-\sigma t}$ and are half a damped period $\pi/\omega_d$ apart, so
#
# $$\zeta = \frac{\sigma}{\sqrt{\sigma^2 + \omega_d^2}}, \qquad \omega_n = \sqrt{\sigma^2 + \omega_d^2}$$
#
# (`qcar.science.transient.step_metrics`, which also gives the overshoot reading
# $\zeta = -\ln OS/\sqrt{\pi^2 + \ln^2 OS}$).  The thesis reads "between 0 and 1, much closer to 1".
# Here the step of the pipeline's settings on the linear model, noise-free:

# %%
sp = results.params("step_test")
step = catalog.step_test_from(
    dict(sp, duration_s=min(sp["duration_s"], 6.0) if FAST else sp["duration_s"]))
fig, ax = plt.subplots()
ax.plot(step.time_s, step.road_m * 100, "--", color="0.5", label="road step")
zeta_step = {}
for key, p, color in (("tuned", TUNED, "tab:red"), ("fitted", FITTED, "tab:orange")):
    rec = runner.run(step, backends.LinearBackend.from_params(p, force_limit_N=np.inf))
    xs = rec.signals[models.BODY_DISPLACEMENT]
    m = transient.step_metrics(rec.time_s, xs, start_s=sp["start_s"],
                               final=sp["amplitude_m"])
    zeta_step[key] = m["zeta_log_decrement"]
    ax.plot(rec.time_s, xs * 100, color=color, label=f"{key}: ζ ≈ {zeta_step[key]:.3f}")
ax.set(xlabel="time [s]", ylabel="x_s [cm]", title="Road step (Fig. 4.5), linear model")
ax.legend()
plt.show()
statement = thesis.source("statements.step_response_damping_ratio")
print(textwrap.fill("statement: " + statement,
                    width=notebooks.OUTPUT_WIDTH, subsequent_indent="    "))
for key, p in (("tuned", TUNED), ("fitted", FITTED)):
    slow = models.modes(models.physical_model(p))[0]
    print(f"{key:6s}: ζ read off the step {zeta_step[key]:.4f}; the model's slow mode:"
          f" ω_n = {slow['wn_rad_s']:.4g} rad/s, ζ = {slow['zeta']:.4f}")

# %% [markdown]
# With the tuned parameters the response rings for many periods ($\zeta$ far from 1); the parameters
# fitted to Table 4.1 give a much better damped response, still not "much closer to 1".  The
# reading off the response agrees with the slow mode's $\zeta$ because one mode dominates $x_s$.
# (The pipeline runs the same step on the MuJoCo rig, with sensor noise: see the check at the end.)

# %% [markdown]
# ## 4.3.2 The sine test and Table 4.1
#
# At each of 48 frequencies the lower motor applies $x_r = a\sin\omega t$ for 9 s, five times; the
# thesis tabulates the ratio of 2-norms over the whole record
#
# $$\rho(\omega) = \frac{\lVert x_s\rVert_2}{\lVert x_r\rVert_2},$$
#
# which, for a run that starts at rest, includes the transient.  In steady state it tends to the
# transmissibility $|x_s/x_r|(j\omega)$ of the passive model,
#
# $$\frac{x_s}{x_r}(s) = \frac{k_t (c s + k_s)}{(m_s s^2 + c s + k_s)(m_u s^2 + c s + k_s + k_t) - (c s + k_s)^2}.$$
#
# The figure compares Table 4.1 with that curve for the tuned and fitted parameters, and with the
# 2-norm ratio of simulated 9 s runs (linear model, noise-free).

# %%
tab = thesis.value("sine_test.table_4_1")
w_tab = np.array(tab["frequency_rad_s"], dtype=float)
rho_tab = np.array(tab["ratio"], dtype=float)
w_sim = w_tab[::4] if FAST else w_tab
dense = np.linspace(1.0, 90.0, 500)
rs = results.params("sine_test")
fig, ax = plt.subplots()
ax.plot(w_tab, rho_tab, "ko", ms=4, label="Table 4.1 (real rig)")
ratios = {}
for key, p, color in (("tuned", TUNED, "tab:red"), ("fitted", FITTED, "tab:orange")):
    ax.plot(dense, fit.transmissibility(p, dense), color=color, lw=1,
            label=f"{key}: steady-state |x_s/x_r|")
    ratios[key] = fit.sine_test_ratios(p, w_sim,
                                       duration_s=thesis.value("sine_test.duration_s"),
                                       sample_rate_Hz=rs["sample_rate_Hz"])
    ax.plot(w_sim, ratios[key], "s", mfc="none", color=color, ms=5,
            label=f"{key}: 9 s 2-norm ratio")
ax.set(xlabel="ω [rad/s]", ylabel="ratio [-]", yscale="log", title="Fig. 4.6: sine test")
ax.legend(fontsize=7)
plt.show()

# %% [markdown]
# The tuned model's resonance (printed below) sits below the whole tested band, where Table 4.1 can
# neither show nor rule out a peak (the table is largest at its lowest frequency, "on lower frequencies"
# as §4.3.2 says); across the band itself the tuned curve misses the measured one, so the tuned set does
# not describe it (the sine-test stages quantify this).
# Its 9 s ratios also lie far above its own steady-state curve: a run from rest excites the lightly
# damped resonance, and that free oscillation dominates the 2-norm.  With light damping the
# thesis's ratio is not the transmissibility; for the better-damped fitted parameters the two
# nearly agree.
#
# How well does each parameter set describe Table 4.1?  The misfit is measured in decibels,
# $20\log_{10}(\rho_\text{model}/\rho_\text{table})$, root mean square over the simulated
# frequencies.  The pipeline's grey-box fit (`qcar.sim.fit.fit_sine_test`) minimises this (as a
# natural log) over $k_s, k_t, c$ with the masses held, because a transmissibility does not change
# when all masses, stiffnesses and dampings scale together: the Jacobian of
# $\log|x_s/x_r|$ with respect to $\log(m_s, m_u, k_s, k_t, c)$ has a zero singular value.

# %%
print("tuned model's lowest mode:",
      round(models.modes(models.physical_model(TUNED))[0]["wn_rad_s"], 4), "rad/s;",
      "Table 4.1 band:", w_tab.min(), "-", w_tab.max(), "rad/s")
sel = np.isin(w_tab, w_sim)
rms_dB = {key: float(np.sqrt(np.mean((20 * np.log10(ratios[key] / rho_tab[sel])) ** 2)))
          for key in ratios}
for key in ratios:
    print(f"{key:6s}: rms misfit to Table 4.1 over {sel.sum()} frequencies"
          f" {rms_dB[key]:.3f} dB")
idf = fit.identifiability(FITTED, w_tab)
print("relative singular values over", idf["parameters"], ":")
print("   ", np.round(idf["relative_singular_values"], 6))
print("direction of the smallest:", np.round(idf["directions"][-1], 4))

# %% [markdown]
# A transmissibility is unchanged when every mass, stiffness and damping is scaled alike, so one
# singular value is zero; a small one next to it marks a second, poorly determined combination.
# That is why the masses are held at their §4.3.2 values.
#
# ## 3.1 Non-parametric frequency-response estimates
#
# With a sum of sines on both motors (§4.4, Fig. 4.11) the frequency response can be read without a
# model: the empirical transfer-function estimate $\hat G(\omega_k) = Y(\omega_k)/U(\omega_k)$ at the DFT
# bins (MATLAB `etfe`), a Welch estimate $\hat G = S_{uy}/S_{uu}$ (`spa`), or least-squares phasors at the
# known tone frequencies (`qcar.science.ident.tone_frf`).  A short record on the linear fitted model, sensors
# on, road → deflection:

# %%
ss = results.params("sine_sum")
dur = 20.0 if FAST else 40.0
exp = catalog.sine_sum_from(dict(ss, duration_s=dur))
lin = backends.LinearBackend.from_params(FITTED, force_limit_N=np.inf, sensors=SENSORS)
rec = runner.run(exp, lin)
fs = ss["sample_rate_Hz"]
skip = int(5.0 * fs)
u, y = rec.signals[models.ROAD][skip:], rec.signals[models.DEFLECTION][skip:]
tones_r = np.array(exp.meta["road"]["frequency_rad_s"])
tones_f = np.array(exp.meta["force"]["frequency_rad_s"])
H_tone = ident.tone_frf(u, y, fs, np.concatenate([tones_r, tones_f]))[: tones_r.size]
w_e, H_e = ident.etfe(u, y, fs)
w_w, H_w, coh = ident.spectral_frf(u, y, fs, nperseg=int(4 * fs))
G = models.physical_model(FITTED)
fig, ax = plt.subplots()
band = (w_e >= tones_r.min()) & (w_e <= tones_r.max())
ax.loglog(w_e[band], np.abs(H_e[band]), ".", color="0.75", ms=2,
          label="ETFE at every DFT bin")
keep = (coh > 0.9) & (w_w >= tones_r.min()) & (w_w <= tones_r.max())
ax.loglog(w_w[keep], np.abs(H_w[keep]), "^", ms=4, color="tab:blue",
          label="Welch H1 (coherence > 0.9)")
ax.loglog(tones_r, np.abs(H_tone), "o", ms=4, color="tab:orange", label="tone phasors")
wd = np.geomspace(1.0, 200.0, 400)
ax.loglog(wd, np.abs(frf.response(G, wd, models.DEFLECTION, models.ROAD)), "k", lw=1,
          label="model")
ax.set(xlabel="ω [rad/s]", ylabel="|x_s - x_u| / |x_r|  [m/m]",
       title="Road → deflection from a sine-sum record")
ax.legend(fontsize=7)
plt.show()
# the record holds each input sample (zero-order hold): compare with the model's ZOH
# equivalent
Gd = ct.c2d(G, 1.0 / fs, method="zoh")
iy = list(G.output_labels).index(models.DEFLECTION)
exact = np.array([np.asarray(Gd(np.exp(1j * w / fs)))[iy, 0] for w in tones_r])
tone_err = np.abs(H_tone / exact - 1)
print(f"tone phasors against the model's ZOH response: median relative error"
      f" {np.median(tone_err):.2g}, max {tone_err.max():.2g}")

# %% [markdown]
# Between the tones the ETFE is noise over noise — a sum of sines puts power only at its tones — which is
# why the phasor reading at the known tones is the estimate to use.  (The pipeline's version,
# `fig_3_1_nonparametric_frf`, runs it on the MuJoCo rig for both outputs.)

# %% [markdown]
# ## 4.4 N4SID: a 4th-order black-box model
#
# Subspace identification stacks past and future inputs and outputs in block Hankel matrices, removes
# the future inputs by an LQ factorisation, and reads the extended observability matrix
# $\Gamma_i = [C;\ CA;\ \dots;\ CA^{i-1}]$ off the SVD of what the past explains of the future; $A$ follows
# from its shift invariance, $\Gamma_{i-1}A = \underline{\Gamma_i}$, and $B$, $D$, $x_0$ from linear least
# squares in the output error (`qcar.science.ident.n4sid`).  On the record above (both inputs, both outputs,
# decimated):

# %%
q = 10
INPUTS, OUTPUTS = [models.ROAD, models.FORCE], [models.ACCELERATION, models.DEFLECTION]


def io(record, start=0):
    """Inputs and outputs of a record from sample ``start`` on, at the record's rate."""
    return (np.column_stack([record.signals[s] for s in INPUTS])[start:],
            np.column_stack([record.signals[s] for s in OUTPUTS])[start:])


U_raw, Y_raw = io(rec, skip)
U, Y = ident.decimate(U_raw, q), ident.decimate(Y_raw, q)
mdl = ident.n4sid(U, Y, order=4, horizon=10, dt=q / fs, n_tones=ss["n_sines"])
Gc = mdl.continuous(inputs=INPUTS, outputs=OUTPUTS)
print("singular values (order 4 chosen):")
print("   ", np.array2string(np.round(mdl.singular_values[:8], 4), precision=4,
                          max_line_width=80))
print("identified poles:", np.round(np.sort_complex(np.linalg.eigvals(Gc.A)), 3))
print("model poles     :", np.round(np.sort_complex(np.linalg.eigvals(G.A)), 3))

# %% [markdown]
# ### Output-error refinement
#
# The subspace estimate is consistent but not efficient: with noise on the outputs its poles carry an
# error that more data shrinks only slowly.  MATLAB's toolbox therefore refines the N4SID model by
# prediction error (`pem`).  With white measurement noise and no noise model that is the *output-error*
# fit, the maximum-likelihood estimate:
#
# $$\hat\theta = \arg\min_\theta \sum_k \lVert y_k - \hat y_k(\theta) \rVert^2,
#   \qquad \hat y(\theta) \text{ simulated from } (A, B, C, D, x_0) = \theta,$$
#
# started from the subspace model (`qcar.science.ident.oe_refine`, Levenberg–Marquardt over all matrix entries;
# the result is re-checked by an independent simulation before it is returned).

# %%
mdl_oe = ident.oe_refine(mdl, U, Y)
for label, m_ in (("N4SID", mdl), ("N4SID + output error", mdl_oe)):
    print(f"{label:22s} max relative pole error {ident.pole_error(m_, G)[0]:.2e}")
pole_err = {"n4sid": ident.pole_error(mdl, G)[0], "oe": ident.pole_error(mdl_oe, G)[0]}
print(f"output-error cost {mdl_oe.info['cost_start']:.4g}"
      f" -> {mdl_oe.info['cost_refined']:.4g}")

# %% [markdown]
# Compare the two lines: on this short record a much lower output error need not bring the
# poles closer; on the pipeline's 120 s record the refinement
# does shrink the pole error (see the check at the end).
#
# ## Table 4.2: three models against a second record
#
# Table 4.2 compares the models by their "average errors" on a recording, read here as the mean
# absolute error $\frac1N\sum_k |y_k - \hat y_k|$ per output (`ident.average_abs_error`), each
# model simulated from its least-squares initial state (`ident.initial_state`).  A second record
# with another seed validates: the mathematical model (Appendix A), the tuned one (Appendix B),
# and the N4SID model identified above.  The thesis's numbers depend on the signal levels of its
# unseen recordings, so only the *ranking* can be compared.

# %%
exp_va = catalog.sine_sum_from(dict(ss, duration_s=dur), seed=SEED_VALIDATION)
U_va_raw, Y_va_raw = io(runner.run(exp_va, lin), skip)
U_va, Y_va = ident.decimate(U_va_raw, q), ident.decimate(Y_va_raw, q)
candidates = {"mathematical": models.appendix_a(), "tuned": models.appendix_b(),
              "n4s4": mdl}
preds, errors, rows = {}, {}, []
for key, mod in candidates.items():
    if isinstance(mod, ident.IdentifiedModel):
        sysd = mod.ss()
        yhat = ident.simulate(sysd, U_va, ident.initial_state(sysd, U_va, Y_va))
    else:   # a continuous model sees the record's own input, held between samples
        sysd = ct.c2d(mod, 1.0 / fs, method="zoh")
        x0 = ident.initial_state(sysd, U_va_raw, Y_va_raw)
        yhat = ident.decimate(ident.simulate(sysd, U_va_raw, x0), q)
    preds[key], errors[key] = yhat, ident.average_abs_error(Y_va, yhat)
    t = thesis.value(f"table_4_2.{key}")
    rows.append([key, t["body_acceleration"], f"{errors[key][0]:.4g}",
                 t["suspension_deflection"], f"{errors[key][1]:.4g}"])
display(Markdown(results.markdown_table(
    ["model", "thesis: acc.", "here: acc. [m/s²]", "thesis: defl.", "here: defl. [m]"],
    rows)))
ranking = [bool(errors["mathematical"][j] > errors["tuned"][j] > errors["n4s4"][j])
           for j in (0, 1)]
print("mathematical > tuned > N4S4 as in Table 4.2 [acceleration, deflection]:", ranking)

# %%
t_va = np.arange(Y_va.shape[0]) * q / fs
win = t_va < 5.0
fig, axes = plt.subplots(2, 1, figsize=(8, 5), sharex=True)
for j, (ax, label) in enumerate(zip(axes, ("body acc. [m/s²]", "deflection [m]"))):
    ax.plot(t_va[win], Y_va[win, j], color="0.6", lw=2.5, label="validation record")
    for key, color in (("mathematical", "tab:green"), ("tuned", "tab:red"),
                       ("n4s4", "tab:blue")):
        ax.plot(t_va[win], preds[key][win, j], color=color, lw=1, label=key)
    ax.set_ylabel(label)
axes[0].set_title("Figs. 4.12-4.15 recomputed: the models on the validation record")
axes[0].legend(fontsize=7, ncol=4, loc="lower left")
axes[1].set_xlabel("time [s]")
plt.show()

# %% [markdown]
# ## Exercises
#
# 1. Halve the fitted damping (`FITTED.replace(c=...)` in the parameter cell) and rerun.  What
#    happens to the step's $\zeta$ and to the misfit to Table 4.1?
# 2. Scale all five parameters of `FITTED` by the same factor.  Does the transmissibility change?
#    Which singular value of the identifiability Jacobian says so?
# 3. Identify with model order 2 instead of 4.  Which of the two modes does N4SID keep, and how do
#    the singular values announce the right order?
# 4. Why does the mathematical model (Appendix A) predict the record so badly, although it has the
#    same structure as the stand-in's model?
#
# The answers are in the next cell, closed.

# %% tags=["answers"] jupyter={"source_hidden": true}
# 1. Less damping: the step rings longer, and the 2-norm ratio of the 9 s runs grows
#    near the resonance, away from Table 4.1.
half = FITTED.replace(c=0.5 * FITTED.c)
r_half = fit.sine_test_ratios(half, w_sim,
                              duration_s=thesis.value("sine_test.duration_s"),
                              sample_rate_Hz=rs["sample_rate_Hz"])
rms_half = float(np.sqrt(np.mean((20 * np.log10(r_half / rho_tab[sel])) ** 2)))
print("1. slow-mode ζ:", round(models.modes(models.physical_model(half))[0]["zeta"], 4),
      f" rms misfit: {rms_half:.3f} dB (fitted: {rms_dB['fitted']:.3f} dB)")
# 2. No: x_s/x_r depends on ratios only; the smallest singular value (~0) has the
#    direction (1, 1, 1, 1, 1) / √5 in the log-parameters.
scaled = models.QuarterCarParams(**{k: 3 * v for k, v in vars(FITTED).items()})
change = fit.transmissibility(scaled, dense) / fit.transmissibility(FITTED, dense) - 1
print(f"2. max relative change of |x_s/x_r| when all five are tripled: "
      f"{np.max(np.abs(change)):.1e}")
# 3. The singular values drop after the 4th (two modes, each a pair of states); with
#    order 2 the identified pair lies near one mode.
mdl2 = ident.n4sid(U, Y, order=2, horizon=10, dt=q / fs, n_tones=ss["n_sines"])
print("3. order-2 poles:", np.round(np.linalg.eigvals(mdl2.continuous().A), 3))
print("   rig poles    :", np.round(np.sort_complex(np.linalg.eigvals(G.A)), 3))
# 4. Its parameters are the §4.2 physical ones, which the thesis found wrong for the rig;
#    compare its modes with the stand-in's.
for key in ("mathematical", "tuned"):
    print(f"4. {key:12s} modes ω_n:",
          [round(m_["wn_rad_s"], 3) for m_ in models.modes(candidates[key])])
print("   stand-in     modes ω_n:", [round(m_["wn_rad_s"], 3) for m_ in models.modes(G)])

# %% [markdown]
# ## Check: this notebook, the pipeline and the thesis
#
# The pipeline's values come from longer runs on the MuJoCo rig with sensor noise; this notebook's
# from short runs on the linear model, so the last column shows by how much they differ rather
# than a match.  Verdicts are the ledger's (`analysis/claims.py`).

# %%
display(Markdown(notebooks.check_table({
    "damping_ratio.tuned_model": None,
    "damping_ratio.fitted_to_table_4_1": zeta_step["fitted"],
    "table_4_1.count": len(w_tab),
    "table_4_1.rig_tuned": None if FAST else ratios["tuned"],
    "table_4_1.rig_fitted": None if FAST else ratios["fitted"],
    "table_4_1.peak_at_low_frequencies": float(w_tab[np.argmax(rho_tab)]),
    "replication.n4sid_poles": pole_err["n4sid"],
    "replication.output_error_poles": pole_err["oe"],
    "table_4_2.ranking_in_thesis_table": None,
    "table_4_2.ranking": ranking,
})))
