"""Issue 29: the campaign step's statistics. A 50-run campaign at the default step
(``CampaignSpec.dt``, 1/50 s, the servo integrated exactly) against the same 50 turbulence
records flown at 1/800 s (level flight, 30 s, u and w gusts): every metric's mean inside the
reference's 95 % interval, and — far stronger, the runs being paired by their records — the
mean shift within 2 % (measured 2026-12-18: n_z variance +0.43 % uncontrolled, +0.64 % with
the alpha + n_z loops; n_z RMS +0.22 / +0.33 %; n_x variance +0.15 / -0.04 %; the reference
means' 95 % half-widths are 2-9 %). Peaks are under-resolved at 1/50 s, a documented bias
(docs/performance.md, "Campaigns"; here -6.0 / -6.3 %), bounded to (-10 %, 0]."""

from __future__ import annotations

import numpy as np
import pytest

from freewing.campaigns import CampaignSpec
from freewing.campaigns.flights import campaign_setup
from freewing.campaigns.stats import mean_interval

pytestmark = pytest.mark.slow
RUNS = 50


def _column(dt, case, metric_names):
    spec = CampaignSpec("level", runs=RUNS, seed=7, cases=(case,), dt=dt, t_final=30.0,
                        transient=5.0)  # fmt: skip
    rows = sorted(campaign_setup(spec).rows([tuple(it) for it in spec.items()]),
                  key=lambda r: r["run"])  # fmt: skip
    return {m: np.array([r[m] for r in rows]) for m in metric_names}


@pytest.mark.parametrize("case", ["none", "alpha+nz"])
def test_default_step_statistics_within_the_1_800_reference(case):
    metrics = ("nz_var_g2", "nz_rms_g", "nx_var_g2", "nz_peak_g")
    fast = _column(CampaignSpec.dt, case, metrics)
    ref = _column(1.0 / 800.0, case, metrics)
    assert CampaignSpec.dt == pytest.approx(1.0 / 50.0)
    for m in metrics[:3]:
        lo, hi = mean_interval(ref[m])["ci"]
        assert lo <= fast[m].mean() <= hi, (m, fast[m].mean(), (lo, hi))
        shift = (fast[m] - ref[m]).mean() / ref[m].mean()
        assert abs(shift) < 0.02, (m, shift)
    bias = (fast["nz_peak_g"] - ref["nz_peak_g"]).mean() / ref["nz_peak_g"].mean()
    assert -0.10 < bias <= 0.0, bias
