"""γ of the published H∞ problems by the Riccati iteration, the LMI and SLICOT (SB10AD), with times.

Run: ``PYTHONPATH=src python benchmarks/hinf_published.py``.  SLICOT runs in a child process killed
after 30 s (:func:`qcar.science.synthesis.slicot_hinfsyn`); it is continuous-time only, so discrete problems
are given to it through their bilinear image (same γ).
"""

from __future__ import annotations

import time
import warnings

from qcar.science import hinf_problems, lmi, plant, synthesis


def _timed(fn):
    t0 = time.perf_counter()
    try:
        out = fn()
    except Exception as exc:          # a benchmark reports, it does not stop
        out = exc
    return out, time.perf_counter() - t0


def main() -> None:
    warnings.simplefilter("ignore")
    print(f"{'problem':42s} {'published':>10s} {'Riccati':>10s} {'s':>5s} {'LMI':>10s} {'s':>5s} "
          f"{'SLICOT':>10s} {'s':>5s}")
    for p in hinf_problems.all_problems():
        pub = p.published_gamma if p.published_gamma is not None else p.fixed_gamma
        ric, t_r = _timed(lambda: synthesis.hinf_riccati(p.P, p.nmeas, p.ncon))
        lm, t_l = _timed(lambda: lmi.hinf_lmi(p.P, p.nmeas, p.ncon))
        Pc = plant.bilinear_to_continuous(p.P) if p.P.dt else p.P
        sl, t_s = _timed(lambda: synthesis.slicot_hinfsyn(Pc, p.nmeas, p.ncon, cpu_limit_s=30.0))
        f_r = f"{ric.gamma:10.5f}" if not isinstance(ric, Exception) else f"{'error':>10s}"
        f_l = f"{lm.info['gamma_lmi']:10.5f}" if not isinstance(lm, Exception) else f"{'error':>10s}"
        f_s = (f"{sl['reported_gamma']:10.5f}" if isinstance(sl, dict) and sl.get("status") == "ok"
               else f"{(sl.get('status') if isinstance(sl, dict) else 'error'):>10s}")
        tag = "" if p.published_gamma is not None else " (fixed γ)"
        print(f"{p.name:42s} {pub:10.4g} {f_r} {t_r:5.1f} {f_l} {t_l:5.1f} {f_s} {t_s:5.1f}{tag}")


if __name__ == "__main__":
    main()
