"""The paper's whole study as one report (``freewing reproduce``): stages run through a cache,
a results tree with units, verdicts against the paper, figures and one self-contained HTML page::

    from freewing.report import reproduce
    summary = reproduce(out="freewing-results")   # summary.report: the report.html path

:mod:`.stages` (what is computed), :mod:`.results` (the results tree), :mod:`.verdicts` (the
comparison with the paper), :mod:`.figures`, :mod:`.html` (the page).
"""

from .reproduce import DEFAULT_OUT, Listener, Summary, prepare, reproduce

__all__ = ["DEFAULT_OUT", "Listener", "Summary", "prepare", "reproduce"]
