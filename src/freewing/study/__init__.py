"""The study of ``freewing reproduce``, computed: its stages (:mod:`.stage`, :mod:`.stages`,
:mod:`.concept_stages`, :mod:`.mission_stage`), each cached under ``<out>/.cache``
(:mod:`.cache`), the results tree of ``results.json`` (:mod:`.leaves`, :mod:`.results`,
:mod:`.concept_results`), the readings the paper leaves open (:mod:`.readings`) and the run of
all of them (:mod:`.run`, with its progress records, :mod:`.progress`). What the claims are
and how they are judged is :mod:`freewing.claims`; the page, :mod:`freewing.rendering`.
"""
