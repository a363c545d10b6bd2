"""The report section on the free-wing concept's three claims: automatic settling, constant
torque -> constant n_z, the wing's effect on the payload (figures and tables from the results
tree only, :func:`freewing.study.concept_results.results_tree`)."""

from __future__ import annotations

from html import escape

from .markup import num, table, words

_SETTLING = ("settling_time_s", "residual_late_g", "predicted_residual_late_g",
             "rms_n_z_minus_predicted_late_g", "rms_deviation_late_g", "peak_deviation_late_g",
             "quasi_steady_time_s", "window_end_reason")  # fmt: skip
_PAYLOAD = ("var_all", "var_wing", "best_in_fuselage_all", "var_all_at_best",
            "best_in_fuselage_wing", "var_wing_at_best")  # fmt: skip


def _settling(r: dict, fig) -> str:
    s = r["settling"]
    runs = [(f"{name}, {c}", m) for name, a in s.items() for c, m in a["cases"].items()]
    rows = [[escape(words(k)), *(num(m.get(k)) for _, m in runs)] for k in _SETTLING]
    first = next(iter(s.values()))
    tol = num(first["cases"]["free"]["tolerance_g"])
    presets = ", ".join(num(a["preset_elevator"]) for a in s.values())
    k = first["damping_factor"]["value"]
    return (fig("settling", f"Injected untrimmed as in the trajectories (thrust cancelling drag, "
                            f"×{k:g} hinge damping), no controller: the free wing with M = g M0 "
                            f"and the fixed-wing twin with its elevator preset for the "
                            f"set-point ({presets}); "
                            f"grey: ±{tol}; dashed: the n_z the quasi-static hinge balance "
                            "predicts from the free wing's own airspeed, α and q.")
            + table(f"Settling without controllers (residual: mean n_z − set-point from "
                    f"{num(first['cases']['free']['late_start_s'])} to the end of the usable "
                    "window).", ["quantity", *(name for name, _ in runs)], rows,
                    set(range(1, len(runs) + 1))))


def _torque(r: dict, fig) -> str:
    t = r["torque_lift"]
    rows = [[escape(f"{g} g"), num(t["hinge_moment"][g]), num(t["elevator_fixed"][g]),
             num(t["slope_free"][g], 3), num(t["slope_balance"][g], 3),
             num(t["slope_fixed"][g], 3),
             f"{max(abs(n['value'] - float(g)) for n in t['n_free'][g]):.3g} g"]
            for g in t["n_free"]]  # fmt: skip
    return (fig("torque_lift", "Steady flight on a path of constant curvature (γ = 0 at the "
                               "instant): free wing at constant hinge moment with the fuselage "
                               "α held at 0, fixed wing at constant elevator; dashed: the "
                               "quasi-static hinge balance (docs/against-the-paper.md).")
            + table(f"Constant hinge moment against constant elevator (slopes at "
                    f"{num(t['reference_airspeed'])}); hinge moment per g "
                    f"{num(t['moment_per_g'])} = lift term {num(t['lift_moment_per_g'])} − "
                    f"wing-weight term {num(t['wing_weight_moment_per_g'])}.",
                    ["set-point", "M = g M0", "fixed-wing elevator", "dn_z/dV free",
                     "dn_z/dV hinge balance", "dn_z/dV fixed", "max |n_z − M/M0|, free"],
                    rows, {1, 2, 3, 4, 5, 6}))


def _payload(r: dict, fig) -> str:
    p = r["payload"]
    cols = [(f"{name}, {c}", v) for name, a in p["arcs"].items()
            for c, v in a["configurations"].items()]  # fmt: skip
    rows = [[escape(words(k)), *(num(v[k]) for _, v in cols)] for k in _PAYLOAD]
    a0 = next(iter(p["arcs"].values()))
    return (fig("payload", f"n_z of the payload in Dryden u + w gusts, linearized at each arc's "
                           f"entry, uncontrolled: locked wing, free wing with "
                           f"×{p['damping_factor']['value']:g} hinge damping "
                           f"and with none; b, c along the fuselage (±"
                           f"{num(p['fuselage_half_length'])} about the fuselage cg, "
                           f"assumed mid-body); wing-mode band "
                           f"{num(a0['wing_band']['from'], 3)}–{num(a0['wing_band']['to'], 3)}.")
            + table("Payload n_z variance at the fuselage cg (1–1000 rad/s and the wing-mode "
                    "band) and the positions along the fuselage where it is least.",
                    ["quantity", *(name for name, _ in cols)], rows,
                    set(range(1, len(cols) + 1))))


def section(r: dict, fig) -> str:
    """The section: settling, constant torque, payload."""
    return ('<h2 id="concept">Settling, constant torque and the payload (sec. I, IV.B)</h2>'
            + _settling(r, fig) + _torque(r, fig) + _payload(r, fig))
