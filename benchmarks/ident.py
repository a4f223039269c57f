"""Identification cost: the project's N4SID, nfoursid and the output-error refinement.

Run from the repository root with the project's environment active:

    python benchmarks/ident.py

On the §4.4 two-input sine sum (the rig's own model, exact simulation,
decimated to 500 Hz), for growing record lengths: wall time (best of three)
and peak memory traced by ``tracemalloc`` (numpy reports its buffers to it)
of ``qcar.science.ident.n4sid``, of ``nfoursid`` (whose full SVD grows with the
square of the record length; skipped above 8000 samples) and of
``qcar.science.ident.oe_refine``.  Also the modal simulator against
``scipy.signal.dlsim``.  Prints ratios; asserts nothing.
"""

from __future__ import annotations

import time
import tracemalloc

import numpy as np
from scipy import signal

from qcar.sim import backends, catalog, runner

from qcar.science import ident, models

TRUTH = models.QuarterCarParams(m_s=20, m_u=10, k_s=2342, k_t=1.21e5, c=203)


def data(duration_s: float):
    exp = catalog.sine_sum(duration_s=duration_s, sample_rate_Hz=1000.0, seed=41, n_sines=40, band_rad_s=(1.0, 150.0),
                           road_peak_m=0.005, force_peak_N=30.0)
    rec = runner.run_many([exp], backends.LinearBackend.from_params(TRUTH, force_limit_N=np.inf))[0]
    u = np.column_stack([rec.signals[models.ROAD], rec.signals[models.FORCE]])
    y = np.column_stack([rec.signals[models.ACCELERATION], rec.signals[models.DEFLECTION]])
    return ident.decimate(u, 2), ident.decimate(y, 2)


def measure(fn, repeats: int = 3) -> tuple[float, float]:
    """(best wall time [s], peak traced memory [MiB])."""
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    tracemalloc.start()
    fn()
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    return min(times), peak / 2**20


def main() -> None:
    print(f"{'samples':>8} {'qcar n4sid':>16} {'nfoursid':>18} {'oe_refine':>16}")
    for duration in (8.0, 16.0, 32.0, 120.0):
        u, y = data(duration)
        t_own, m_own = measure(lambda: ident.n4sid(u, y, order=4, horizon=15, dt=0.002, n_tones=40))
        m = ident.n4sid(u, y, order=4, horizon=15, dt=0.002, n_tones=40)
        t_oe, m_oe = measure(lambda: ident.oe_refine(m, u, y), repeats=1)
        if u.shape[0] <= 8000:
            t_nf, m_nf = measure(lambda: ident.nfoursid_model(u, y, horizon=15, order=4, dt=0.002), repeats=1)
            nf = f"{t_nf:6.2f} s {m_nf:6.0f} MiB"
        else:
            nf = f"~{8 * (u.shape[0] - 14) ** 2 / 2**30:5.1f} GiB (skipped)"
        print(f"{u.shape[0]:8d} {t_own:6.2f} s {m_own:5.0f} MiB {nf:>18} {t_oe:6.2f} s {m_oe:4.0f} MiB")
    u, y = data(60.0)
    sysd = m.ss()
    t_modal = min(measure(lambda: ident.simulate(sysd, u))[0] for _ in range(1))
    t_dlsim = measure(lambda: signal.dlsim((sysd.A, sysd.B, sysd.C, sysd.D, sysd.dt), u), repeats=1)[0]
    print(f"simulation of {u.shape[0]} samples: modal {t_modal * 1e3:.1f} ms, dlsim {t_dlsim * 1e3:.1f} ms "
          f"({t_dlsim / t_modal:.0f}x)")


if __name__ == "__main__":
    main()
