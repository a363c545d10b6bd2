"""Monte Carlo campaigns: many simulations at once, in parallel, resumable, on Dask if wanted.

- :class:`CampaignSpec` -- scenario (zero-g, partial-g, level), runs and root seed, control
  cases, fixed-wing comparison, Dryden turbulence, step, dispersions (:mod:`.spec`);
- :class:`CampaignSetup` -- the variants' models and entries; ``CampaignSetup(spec).fly(item)``
  re-flies one run with its full time series (:mod:`.flights`);
- :func:`run_campaign` -- fly the runs not yet stored in a folder on an engine
  (:class:`SerialEngine`, :class:`ProcessEngine`, :class:`DaskEngine`), streaming rows to
  Parquet chunks, and summarise (:mod:`.campaign`, :mod:`.engines`, :mod:`.storage`);
- :func:`summarize`, :func:`load_rows` -- distributions with confidence intervals and paired
  comparisons (:mod:`.summary`, :mod:`.stats`); figures (:mod:`.figures`).

- :class:`WeatherSpec`, :func:`run_weather` -- weather availability of the whole mission
  (:mod:`.weather`).

Command line: ``freewing montecarlo``, ``freewing mission weather``.
"""

from .campaign import CampaignResult, run_campaign
from .engines import DaskEngine, ProcessEngine, SerialEngine, make_engine
from .flights import CampaignSetup, fly_items
from .spec import CampaignSpec, Item, code_version
from .storage import computed_keys, load_rows
from .summary import summarize
from .weather import WeatherSpec, run_weather

__all__ = [
    "CampaignResult",
    "CampaignSetup",
    "CampaignSpec",
    "DaskEngine",
    "Item",
    "ProcessEngine",
    "SerialEngine",
    "WeatherSpec",
    "code_version",
    "computed_keys",
    "fly_items",
    "load_rows",
    "make_engine",
    "run_campaign",
    "run_weather",
    "summarize",
]
