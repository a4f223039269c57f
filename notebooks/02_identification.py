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
# rig.  Heavy runs (240 sine-test runs on MuJoCo, the 120 s identification records) are done by the
# pipeline; this notebook reads their results and re-runs small versions on the linear model to
# show each method.

# %%
import control as ct
import matplotlib.pyplot as plt
import numpy as np
from IPython.display import Image, Markdown, display

from qcar.sim import backends, catalog, fit, runner, signals

from qcar.science import frf, ident, models, thesis, transient

from qcar.repro import notebooks, paths, results, standin

FAST = notebooks.setup()
tuned = models.QuarterCarParams.tuned()
fitted = standin.fitted_params()
rig_fit = results.read_json(paths.result("fig_4_6_sine_test_rig"))["values"]
print("tuned (§4.3.2):", tuned)
print("fitted to Table 4.1 (pipeline):", fitted)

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
step = catalog.step_test_from(dict(sp, duration_s=min(sp["duration_s"], 6.0) if FAST else sp["duration_s"]))
fig, ax = plt.subplots()
ax.plot(step.time_s, step.road_m * 100, "--", color="0.5", label="road step")
for label, p, color in (("tuned §4.3.2", tuned, "tab:red"), ("fitted to Table 4.1", fitted, "tab:orange")):
    rec = runner.run(step, backends.LinearBackend.from_params(p, force_limit_N=np.inf))
    xs = rec.signals[models.BODY_DISPLACEMENT]
    m = transient.step_metrics(rec.time_s, xs, start_s=sp["start_s"], final=sp["amplitude_m"])
    ax.plot(rec.time_s, xs * 100, color=color, label=f"{label}: ζ ≈ {m['zeta_log_decrement']:.3f}")
ax.set(xlabel="time [s]", ylabel="x_s [cm]", title="Road step (Fig. 4.5), linear model")
ax.legend()
plt.show()
print("statement:", thesis.source("statements.step_response_damping_ratio"))

# %% [markdown]
# With the tuned parameters the response rings for many periods ($\zeta$ far from 1); the parameters
# fitted to Table 4.1 give a much better damped response, still not "much closer to 1".  The
# pipeline's MuJoCo run (with sensor noise) reads:

# %%
tr = results.read_json(paths.result("fig_4_5_transient_response"))["values"]
for key in ("tuned", "fitted"):
    print(f"{key:7s}", tr[key]["zeta_from_response"]["note"])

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
for label, p, color in (("tuned §4.3.2", tuned, "tab:red"), ("fitted", fitted, "tab:orange")):
    ax.plot(dense, fit.transmissibility(p, dense), color=color, lw=1, label=f"{label}: steady-state |x_s/x_r|")
    ratio = fit.sine_test_ratios(p, w_sim, duration_s=thesis.value("sine_test.duration_s"),
                                 sample_rate_Hz=rs["sample_rate_Hz"])
    ax.plot(w_sim, ratio, "s", mfc="none", color=color, ms=5, label=f"{label}: 9 s 2-norm ratio")
ax.set(xlabel="ω [rad/s]", ylabel="ratio [-]", yscale="log", title="Fig. 4.6: sine test")
ax.legend(fontsize=7)
plt.show()

# %% [markdown]
# The tuned model's resonance (printed below) sits below the whole tested band, where Table 4.1 can
# neither show nor rule out a peak (the table is largest at its lowest frequency, "on lower frequencies"
# as §4.3.2 says); across the band itself the tuned curve misses the measured one, so the tuned set does
# not describe it (the sine-test stages quantify this).
# Its 9 s ratios also lie far above its own steady-state curve: a run from rest excites the lightly
# damped resonance, and that free oscillation dominates the 2-norm.  With light damping the thesis's
# ratio is not the transmissibility; for the better-damped fitted parameters the two nearly agree.  The grey-box fit of the pipeline (`qcar.sim.fit.fit_sine_test`: least squares
# on log ratios, masses fixed because a transmissibility is unchanged when all masses, stiffnesses and
# dampings scale together) gives:

# %%
print("tuned model's lowest mode:", round(models.modes(models.physical_model(tuned))[0]["wn_rad_s"], 4), "rad/s;",
      "Table 4.1 band:", w_tab.min(), "-", w_tab.max(), "rad/s")
f = rig_fit["fit"]
print("free parameters:", f["free"], " note:", f["note"])
print("fitted:", {k: round(v, 4) for k, v in f["params"].items()})
print("relative standard errors:", {k: round(v, 4) for k, v in f["rel_std"].items()})
print("rms log residual:", round(f["rms_log_residual"], 4), " distinct optima among", f["n_starts"], "starts:", f["distinct_optima"])
idf = rig_fit["identifiability"]
print("Jacobian singular values over", idf["parameters"], ":", np.round(idf["relative_singular_values"], 6))
print("MuJoCo rig re-run of the sine test: fitted", round(rig_fit["fitted"]["rms_log_error_dB"], 3),
      "dB rms, tuned", round(rig_fit["tuned"]["rms_log_error_dB"], 3), "dB rms against Table 4.1")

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
lin = backends.LinearBackend.from_params(fitted, force_limit_N=np.inf, sensors=standin.sensors())
rec = runner.run(exp, lin)
fs = ss["sample_rate_Hz"]
skip = int(5.0 * fs)
u, y = rec.signals[models.ROAD][skip:], rec.signals[models.DEFLECTION][skip:]
tones_r = np.array(exp.meta["road"]["frequency_rad_s"])
tones_f = np.array(exp.meta["force"]["frequency_rad_s"])
H_tone = ident.tone_frf(u, y, fs, np.concatenate([tones_r, tones_f]))[: tones_r.size]
w_e, H_e = ident.etfe(u, y, fs)
w_w, H_w, coh = ident.spectral_frf(u, y, fs, nperseg=int(4 * fs))
G = models.physical_model(fitted)
fig, ax = plt.subplots()
band = (w_e >= tones_r.min()) & (w_e <= tones_r.max())
ax.loglog(w_e[band], np.abs(H_e[band]), ".", color="0.75", ms=2, label="ETFE at every DFT bin")
keep = (coh > 0.9) & (w_w >= tones_r.min()) & (w_w <= tones_r.max())
ax.loglog(w_w[keep], np.abs(H_w[keep]), "^", ms=4, color="tab:blue", label="Welch H1 (coherence > 0.9)")
ax.loglog(tones_r, np.abs(H_tone), "o", ms=4, color="tab:orange", label="tone phasors")
wd = np.geomspace(1.0, 200.0, 400)
ax.loglog(wd, np.abs(frf.response(G, wd, models.DEFLECTION, models.ROAD)), "k", lw=1, label="model")
ax.set(xlabel="ω [rad/s]", ylabel="|x_s - x_u| / |x_r|", title="Road → deflection from a sine-sum record")
ax.legend(fontsize=7)
plt.show()
# the record holds each input sample (zero-order hold): compare with the ZOH equivalent of the model
Gd = ct.c2d(G, 1.0 / fs, method="zoh")
iy = list(G.output_labels).index(models.DEFLECTION)
exact = np.array([np.asarray(Gd(np.exp(1j * w / fs)))[iy, 0] for w in tones_r])
print(f"tone phasors against the model's ZOH response: median relative error {np.median(np.abs(H_tone / exact - 1)):.2g}")

# %% [markdown]
# Between the tones the ETFE is noise over noise — a sum of sines puts power only at its tones — which is
# why the phasor reading at the known tones is the estimate to use.  The pipeline's version on the
# MuJoCo rig (`fig_3_1_nonparametric_frf`):

# %%
nf = results.read_json(paths.result("fig_3_1_nonparametric_frf"))["values"]
for out in (models.ACCELERATION, models.DEFLECTION):
    print(f"{out:26s} tone-phasor median / max relative error: {nf[out]['median_rel_error']:.3g} / {nf[out]['max_rel_error']:.3g}")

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
U = ident.decimate(np.column_stack([rec.signals[models.ROAD], rec.signals[models.FORCE]])[skip:], q)
Y = ident.decimate(np.column_stack([rec.signals[models.ACCELERATION], rec.signals[models.DEFLECTION]])[skip:], q)
mdl = ident.n4sid(U, Y, order=4, horizon=10, dt=q / fs, n_tones=ss["n_sines"])
Gc = mdl.continuous(inputs=[models.ROAD, models.FORCE], outputs=[models.ACCELERATION, models.DEFLECTION])
print("singular values (order 4 chosen):", np.round(mdl.singular_values[:8], 4))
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
print(f"output-error cost {mdl_oe.info['cost_start']:.4g} -> {mdl_oe.info['cost_refined']:.4g}")

# %% [markdown]
# The pipeline runs the same on a 120 s MuJoCo record and validates on a second one, and also
# refines the estimate by output error (`fig_4_3_to_4_15_model_comparison`).  Table 4.2's "average
# errors" are read as mean absolute errors; they depend on the signal levels of the unseen
# recordings, so only the *ranking* of the three models can be compared with the thesis:

# %%
mc = results.read_json(paths.result("fig_4_3_to_4_15_model_comparison"))["values"]
print("N4SID on MuJoCo:", "max relative pole error", round(notebooks.val(mc["n4sid"]["max_relative_pole_error"]), 5))
print("after output error:", "max relative pole error", round(notebooks.val(mc["output_error"]["max_relative_pole_error"]), 6))
rows = []
for key, tkey in (("mathematical", "mathematical"), ("tuned", "tuned"), ("n4s4_reidentified", "n4s4")):
    t = thesis.value(f"table_4_2.{tkey}")
    rows.append([mc[key]["label"], t["body_acceleration"], notebooks.val(mc[key]["acceleration"]),
                 t["suspension_deflection"], notebooks.val(mc[key]["deflection"])])
display(Markdown(results.markdown_table(
    ["model", "thesis: acc. error", "here: acc. error [m/s²]", "thesis: defl. error", "here: defl. error [m]"], rows)))
print("ranking as in Table 4.2 (acceleration, deflection):", notebooks.val(mc["ranking_as_table_4_2"]))

# %% [markdown]
# The time-domain comparison of Figs. 4.12–4.15 as drawn by the pipeline:

# %%
for fig_key in ("4.14", "4.15"):
    path = paths.ROOT / mc["figures"][fig_key]
    if path.exists():
        display(Image(filename=str(path), width=700))

# %% [markdown]
# ## What agrees with the thesis, and what does not

# %%
display(Markdown(notebooks.claims_table(["table_4_1", "table_4_2", "damping_ratio.", "replication.n4sid", "replication.output_error"])))
