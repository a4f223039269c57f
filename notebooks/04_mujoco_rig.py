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
# it for a few seconds next to the exact discretisation of the linear model.

# %%
import matplotlib.pyplot as plt
import mujoco
import numpy as np
from IPython.display import Image, Markdown, display

from qcar.sim import backends, catalog, rig, runner

from qcar.science import models

from qcar.repro import notebooks, paths, results

FAST = notebooks.setup()
cfg = rig.RigConfig.from_params(results.params("rig"))
print("rig configuration:", cfg.describe())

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
print("\n".join(text.splitlines()[:40]))
print(f"... ({len(text.splitlines())} lines; the committed mjcf/quarter_car.xml is this text:",
      (paths.ROOT / "mjcf" / "quarter_car.xml").read_text() == text, ")")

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
print(f"nq = {m.nq}, nv = {m.nv}, nu = {m.nu}, ntendon = {m.ntendon}, nsensor = {m.nsensor}, timestep = {m.opt.timestep} s")
print("joints   :", [m.joint(i).name for i in range(m.njnt)])
print("tendons  :", [m.tendon(i).name for i in range(m.ntendon)])
print("actuators:", [m.actuator(i).name for i in range(m.nu)])
print("sensors  :", [m.sensor(i).name for i in range(m.nsensor)])
x_r = 0.01
r.set_road(x_r)
r.forward()
p = cfg.params
print(f"body acceleration {r.body_acceleration():.6g} m/s² (expected 0), unsprung {r.unsprung_acceleration():.6g} m/s² "
      f"(k_t x_r / m_u = {p.k_t * x_r / p.m_u:.6g})")

# %% [markdown]
# ## Linearisation against the state-space model
#
# About the equilibrium the MuJoCo model is linear.  `qcar.sim.rig.linearize` perturbs each state and
# input by $\pm h$ and runs `mj_forward`, giving $\dot x = Ax + Bu$, $y = Cx + Du$ by central differences
# (exact for a linear model up to round-off $\approx 10^{-16}|f|/h$), read off the same sensors as the
# experiments (accelerometer minus $g$, the deflection encoder).  It should equal eq. 4.24 with the
# accelerometer's direct term $F/m_s$:

# %%
lin = rig.linearize(cfg, step=results.params("mjcf_quarter_car")["linearization_step"])
ref = models.physical_model(cfg.params)
for name in "ABCD":
    print(f"{name}: relative mismatch {rig.relative_mismatch(np.asarray(getattr(lin, name)), np.asarray(getattr(ref, name))):.2g}")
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
exp = catalog.sine_sum(duration_s=dur, sample_rate_Hz=cp["check_sample_rate_Hz"], seed=cp["check_seed"],
                       n_sines=cp["check_n_sines"], band_rad_s=tuple(cp["check_band_rad_s"]),
                       road_peak_m=cp["check_road_peak_m"], force_peak_N=cp["check_force_peak_N"])
a = runner.run(exp, backends.LinearBackend.from_params(cfg.params, force_limit_N=cfg.force_limit_N))
b = runner.run(exp, backends.MujocoBackend(cfg))
fig, axes = plt.subplots(2, 1, figsize=(8, 5), sharex=True)
for ax, sig, scale, label in ((axes[0], models.DEFLECTION, 100, "deflection x_s - x_u [cm]"),
                              (axes[1], models.ACCELERATION, 1, "body acceleration [m/s²]")):
    ax.plot(a.time_s, a.signals[sig] * scale, "k", lw=2.5, alpha=0.35, label="linear model (exact ZOH)")
    ax.plot(b.time_s, b.signals[sig] * scale, "tab:orange", lw=1, label="MuJoCo rig")
    ax.set_ylabel(label)
    err = np.max(np.abs(a.signals[sig] - b.signals[sig])) / np.max(np.abs(a.signals[sig]))
    ax.set_title(f"max relative difference {err:.1e}", fontsize=9)
axes[0].legend(fontsize=8)
axes[1].set_xlabel("time [s]")
plt.show()

# %% [markdown]
# The pipeline's full-length check (`mjcf_quarter_car`) and its servo-road variant, in which the lower
# motor is a position servo on its own joint as on the real rig:

# %%
mj = results.read_json(paths.result("mjcf_quarter_car"))["values"]
print("linearisation, max relative mismatch:", notebooks.val(mj["linearization"]["max_mismatch"]))
print("time domain, max relative error     :", notebooks.val(mj["time_domain"]["max_relative_error"]),
      " (tolerance from the dynamics:", notebooks.val(mj["time_domain"]["tolerance_from_dynamics"]), ")")
print("   ", mj["time_domain"]["max_relative_error"]["note"])
print("servo road: tracking error peak", mj["servo_road"]["tracking_error_peak_m"], "m for a road peak of",
      mj["servo_road"]["road_peak_m"], "m")

# %%
display(Markdown(notebooks.claims_table(["replication.mjcf"])))
