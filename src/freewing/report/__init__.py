"""The paper's whole study as one report (``freewing reproduce``): stages run through a cache,
a results tree with units, verdicts against the paper, figures and one self-contained HTML page::

    from freewing.report import reproduce
    summary = reproduce(out="freewing-results")   # summary.report: the report.html path

This room only runs the study and writes the folder (:mod:`.reproduce`, :mod:`.publish`). The
claims and how each is judged are :mod:`freewing.claims`; what is computed, with its cache,
:mod:`freewing.study`; the page and its figures :mod:`freewing.rendering`.
"""

from .reproduce import DEFAULT_OUT, Listener, Summary, prepare, reproduce

__all__ = ["DEFAULT_OUT", "Listener", "Summary", "prepare", "reproduce"]
