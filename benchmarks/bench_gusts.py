"""Gust-sensitivity benchmark: the four configurations' PSDs on 2000 frequencies plus their
Lyapunov variances, warm (issue target: < 0.1 s), beside python-control's own frequency
response as the baseline, measured in the same run.

    python benchmarks/bench_gusts.py
"""

from __future__ import annotations

import time

import control
import numpy as np

import freewing as fw
from freewing.analysis.spectra import CONFIGURATIONS, GUSTS, RESPONSES, gust_models


def best_of(fn, reps=7):
    times = []
    for _ in range(reps):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def main():
    ac = fw.Aircraft.reference()
    models = gust_models(ac)  # warm-up: Numba compile, caches
    omega = np.logspace(-3, 2.5, 2000)

    def psds():
        return [models.psd(c, g, r, omega) for c in CONFIGURATIONS for g in GUSTS
                for r in RESPONSES]

    def lyapunov():
        models._lyapunov.clear()  # time the solves, not the per-model cache
        return [models.variance_lyapunov(c, g, r) for c in CONFIGURATIONS for g in GUSTS
                for r in RESPONSES]

    def baseline_psds():  # python-control evaluates C (jwI - A)^-1 B + D per frequency
        out = []
        for c in CONFIGURATIONS:
            sys = models.systems[c]
            resp = control.frequency_response(sys, omega)
            H = resp.complex  # (outputs, inputs, n)
            for g in GUSTS:
                b = sys.input_labels.index(f"{g}_gust")
                t = sys.input_labels.index(f"{g}_gust_tail")
                for r in RESPONSES:
                    o = sys.output_labels.index(r)
                    h = H[o, b] + H[o, t] * (np.exp(-1j * omega * models.delay) - 1)
                    out.append(np.abs(h) ** 2 * models.turbulence.psd(g, omega))
        return out

    np.testing.assert_allclose(np.array(psds()), np.array(baseline_psds()), rtol=1e-6)
    t_build = best_of(lambda: gust_models(ac), reps=3)
    t_psd = best_of(psds)
    t_lyap = best_of(lyapunov)
    t_base = best_of(baseline_psds, reps=3)
    print(f"{'step':55s} {'wall time':>12s}")
    print(f"{'models: 2 trims, 2 linearizations, 4 closed loops':55s} {t_build * 1e3:9.1f} ms")
    print(f"{'PSDs: 4 configs x 2 gusts x 2 outputs x 2000 freq':55s} {t_psd * 1e3:9.1f} ms")
    print(f"{'Lyapunov variances: 16':55s} {t_lyap * 1e3:9.1f} ms")
    print(f"{'PSDs + Lyapunov (issue target < 100 ms)':55s} {(t_psd + t_lyap) * 1e3:9.1f} ms")
    print(f"{'baseline: same PSDs via control.frequency_response':55s} {t_base * 1e3:9.1f} ms")


if __name__ == "__main__":
    main()
