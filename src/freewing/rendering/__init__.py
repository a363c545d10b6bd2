"""The report's rendering: the one self-contained HTML page (:mod:`.html`, its sections
:mod:`.sections` and :mod:`.concept_sections`, building blocks :mod:`.markup`) and the figures
(:mod:`.figures`, :mod:`.concept_figures`, :mod:`.reading_figure`). Everything here reads the
results tree or the stages' data; nothing is computed or judged.
"""
