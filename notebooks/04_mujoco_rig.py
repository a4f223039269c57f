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
# # 4 · The rig in MuJoCo (§4.1, Fig. 4.2)
#
# The laboratory rig of §4.1 — a body mass and a suspension mass on vertical rods, three parallel
# springs in each stage, a lower linear motor that makes the road and an upper one between the
# masses, an accelerometer on the body — is rebuilt as a MuJoCo model.  It stands in for the real
# rig wherever the thesis ran an experiment.  The MJCF text is *generated* from the same parameters
# as the state-space model (`qcar.sim.rig.mjcf`), so the two cannot drift apart; this notebook shows the
# model, its named accessors, checks its linearisation against `qcar.science.models.physical_model`, and runs
# it for a few seconds next to the exact discretisation of the linear model, computing each check
# here; at the end its numbers are set next to the pipeline's.

# %%
import textwrap

import matplotlib.pyplot as plt
import mujoco
import numpy as np
from IPython.display import Image, Markdown, display

from qcar.sim import backends, catalog, rig, runner

from qcar.science import models

from qcar.repro import notebooks, paths, results

FAST = notebooks.setup()

# %% [markdown]
# **Parameters.**  The rig is built from the `rig` section of `params.yaml` and a physical
# parameter set (the §4.3.2 one it names, unless `PARAMS` is changed); `H_LIN` is the
# central-difference step of the linearisation.  Change one and rerun.

# %%
RIG = results.params("rig")
PARAMS = rig.RigConfig.from_params(RIG).params
# PARAMS = PARAMS.replace(k_t=2 * PARAMS.k_t)       # e.g. stiffer lower springs
H_LIN = results.params("mjcf_quarter_car")["linearization_step"]
cfg = rig.RigConfig.from_params(RIG, params=PARAMS)
print(textwrap.fill("rig configuration: " + str(cfg.describe()),
                    width=notebooks.OUTPUT_WIDTH, subsequent_indent="    "))

# %% [markdown]
# ## The MJCF
#
# Modelling choices (from `qcar.sim.rig`): each mass is a child of the world on a vertical slide joint
# whose coordinate is the deviation from static equilibrium; each stage's three springs are spatial
# tendons of stiffness $k/3$ whose rest lengths carry the static preload, so gravity is on and
# `qpos = 0` is the equilibrium; the road plate is a mocap body (its position *is* $x_r$); rod friction
# is the viscous damping $c$ on a fixed tendon measuring $x_s - x_u$; the upper motor is a force
# actuator on that tendon, clamped to the XTB38 force limit, with the tendon range as the stroke.
# The generated text (first lines):

# %%
text = rig.mjcf(cfg)
for line in text.splitlines()[:40]:
    # long elements wrapped for the page (XML allows a line break between attributes)
    indent = " " * (len(line) - len(line.lstrip()) + 4)
    print(textwrap.fill(line, width=notebooks.OUTPUT_WIDTH, subsequent_indent=indent,
                        break_long_words=False, break_on_hyphens=False,
                        drop_whitespace=True, replace_whitespace=False))
print(f"... ({len(text.splitlines())} lines)")
print("the committed mjcf/quarter_car.xml is this text:",
      (paths.ROOT / "mjcf" / "quarter_car.xml").read_text() == text)

# %%
fig_rig = paths.figure("fig_rig")
if fig_rig.exists():
    display(Image(filename=str(fig_rig), width=360))

# %% [markdown]
# ## Named accessors
#
# `qcar.sim.rig.Rig` wraps `MjModel`/`MjData` with names instead of indices.  Setting the road to 1 cm
# and evaluating the accelerations once shows the spring law at work: at rest the body does not
# accelerate yet, the unsprung mass accelerates at $k_t x_r / m_u$.

# %%
r = rig.Rig(cfg)
m = r.model
print(f"nq = {m.nq}, nv = {m.nv}, nu = {m.nu}, ntendon = {m.ntendon},"
      f" nsensor = {m.nsensor}, timestep = {m.opt.timestep} s")
for kind, names in (("joints", [m.joint(i).name for i in range(m.njnt)]),
                    ("tendons", [m.tendon(i).name for i in range(m.ntendon)]),
                    ("actuators", [m.actuator(i).name for i in range(m.nu)]),
                    ("sensors", [m.sensor(i).name for i in range(m.nsensor)])):
    print(textwrap.fill(f"{kind:10s}: " + ", ".join(names), width=notebooks.OUTPUT_WIDTH,
                        subsequent_indent=" " * 12))
x_r = 0.01
r.set_road(x_r)
r.forward()
p = cfg.params
print(f"body acceleration {r.body_acceleration():.6g} m/s² (expected 0)")
print(f"unsprung acceleration {r.unsprung_acceleration():.6g} m/s²"
      f" (k_t x_r / m_u = {p.k_t * x_r / p.m_u:.6g})")

# %% [markdown]
# ## Linearisation against the state-space model
#
# About the equilibrium the MuJoCo model is linear.  `qcar.sim.rig.linearize` perturbs each state and
# input by $\pm h$ and runs `mj_forward`, giving $\dot x = Ax + Bu$, $y = Cx + Du$ by central differences
# (exact for a linear model up to round-off $\approx 10^{-16}|f|/h$), read off the same sensors as the
# experiments (accelerometer minus $g$, the deflection encoder).  It should equal eq. 4.24 with the
# accelerometer's direct term $F/m_s$:

# %%
lin = rig.linearize(cfg, step=H_LIN)
ref = models.physical_model(cfg.params)
mismatch = {n: rig.relative_mismatch(np.asarray(getattr(lin, n)),
                                     np.asarray(getattr(ref, n))) for n in "ABCD"}
for name, v in mismatch.items():
    print(f"{name}: relative mismatch {v:.2g}")
print("A from MuJoCo:\n", np.round(np.asarray(lin.A), 9))

# %% [markdown]
# ## A short run: MuJoCo against the exact discretisation
#
# One experiment definition (`qcar.sim.experiment.Experiment`: a random sum of sines on the road and on the
# motor, at the pipeline's check settings) runs unchanged on both backends: the linear model
# discretised exactly with a zero-order hold, and the MuJoCo rig (RK4, one step per sample).  With a
# zero-order-hold input RK4 is exact to $O(h^5)$ per step, so the two agree to near round-off.

# %%
cp = results.params("mjcf_quarter_car")
dur = 3.0 if FAST else cp["check_duration_s"]
exp = catalog.sine_sum(duration_s=dur, sample_rate_Hz=cp["check_sample_rate_Hz"],
                       seed=cp["check_seed"], n_sines=cp["check_n_sines"],
                       band_rad_s=tuple(cp["check_band_rad_s"]),
                       road_peak_m=cp["check_road_peak_m"],
                       force_peak_N=cp["check_force_peak_N"])
a = runner.run(exp, backends.LinearBackend.from_params(cfg.params,
                                                     force_limit_N=cfg.force_limit_N))
b = runner.run(exp, backends.MujocoBackend(cfg))
fig, axes = plt.subplots(2, 1, figsize=(8, 5), sharex=True)
run_err = {}
for ax, sig, scale, label in ((axes[0], models.DEFLECTION, 100, "x_s - x_u [cm]"),
                              (axes[1], models.ACCELERATION, 1, "body acc. [m/s²]")):
    ax.plot(a.time_s, a.signals[sig] * scale, "k", lw=2.5, alpha=0.35,
            label="linear model (exact ZOH)")
    ax.plot(b.time_s, b.signals[sig] * scale, "tab:orange", lw=1, label="MuJoCo rig")
    ax.set_ylabel(label)
    err = np.max(np.abs(a.signals[sig] - b.signals[sig])) / np.max(np.abs(a.signals[sig]))
    run_err[sig] = err
    ax.set_title(f"max relative difference {err:.1e}", fontsize=9)
axes[0].legend(fontsize=8)
axes[1].set_xlabel("time [s]")
plt.show()

# %% [markdown]
# The pipeline runs the same check for its full length, and a variant in which the lower motor is
# a position servo on its own joint, as on the real rig (`mjcf_quarter_car`).

# %% [markdown]
# ## Exercises
#
# 1. The rig is linear about its equilibrium: set the road to 2 cm instead of 1 cm.  How does the
#    unsprung mass's first acceleration change?
# 2. Compare the poles of the MuJoCo linearisation with the modes of `models.physical_model`.
# 3. Vary the linearisation step `H_LIN` over several decades.  Why does the mismatch grow for
#    very small steps?
#
# The answers are in the next cell, closed.

# %% tags=["answers"] jupyter={"source_hidden": true}
# 1. It doubles: F = k_t x_r, and nothing else acts at the first instant.
for x in (0.01, 0.02):
    r.set_road(x)
    r.forward()
    print(f"1. x_r = {x * 100:g} cm: unsprung acceleration"
          f" {r.unsprung_acceleration():.6g} m/s²")
# 2. The same, to the linearisation's accuracy.
lin_modes = models.modes(lin)
for m_lin, m_ref in zip(lin_modes, models.modes(ref)):
    print(f"2. MuJoCo ω_n = {m_lin['wn_rad_s']:.8f} rad/s, ζ = {m_lin['zeta']:.8f};"
          f" model: ω_n = {m_ref['wn_rad_s']:.8f}, ζ = {m_ref['zeta']:.8f}")
# 3. Central differences of a linear map have no truncation error; what is left is
#    round-off, about 1e-16 |f| / h, which grows as h shrinks.
for h in (1e-2, 1e-4, 1e-6, 1e-8):
    lh = rig.linearize(cfg, step=h)
    err_h = rig.relative_mismatch(np.asarray(lh.A), np.asarray(ref.A))
    print(f"3. h = {h:g}: A mismatch {err_h:.2g}")

# %% [markdown]
# ## Check: this notebook, the pipeline and the thesis
#
# The pipeline's time-domain check runs longer than the run above, so its error differs; the
# verdicts are the ledger's (`analysis/claims.py`).

# %%
display(Markdown(notebooks.check_table({
    "replication.mjcf_linearization": max(mismatch.values()),
    "replication.mjcf_time_domain": max(run_err.values()),
})))
