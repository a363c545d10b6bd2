"""The model a criterion was computed with, in words (read from ``results["model"]``,
:func:`freewing.study.stage.model_of`): the hinge damping and what the alpha controller
measures. Every criterion's text names it."""

from __future__ import annotations


def _model(r) -> dict:
    return r.get("model", {})


def hinge_words(r, added: bool = True) -> str:
    """The wing's hinge damping in words: its aerodynamic model and, if ``added``, the factor."""
    m = _model(r)
    aero = ("quasi-steady thin-airfoil wing damping" if m.get("wing_pitch_damping") ==
            "thin-airfoil" else "the wing's own aerodynamic (ac plunge) damping")  # fmt: skip
    k = m.get("damping_factor")
    if not added or not k:
        return f"hinge damping: {aero} only, none added"
    return f"hinge damping: {aero} + {k:g} × it added mechanically"


def alpha_words(r) -> str:
    """What the alpha controller measures, in words."""
    m = _model(r).get("alpha_measurement", "inertial")
    return ("α measured inertially, atan(w/u) of the inertial velocity" if m == "inertial"
            else "α measured by air data (vane), gusts included")  # fmt: skip


def model_words(r, alpha: bool = True, added: bool = True) -> str:
    """"[model: ...]" naming the hinge damping and (if ``alpha``) the alpha measurement."""
    parts = [hinge_words(r, added)] + ([alpha_words(r)] if alpha else [])
    return " [model: " + "; ".join(parts) + "]"

