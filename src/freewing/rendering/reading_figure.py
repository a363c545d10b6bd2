"""The compact figure of a reading that changes verdicts (:mod:`freewing.study.readings`)."""

from __future__ import annotations


def comparison_figure(reading: dict, base_judged: dict):
    """The compact figure of a reading that changes verdicts: per changed claim, its headline
    number under the baseline and under the reading (bars), the value where the verdict turns
    (dashed), log scale for ratios."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    keys = reading["changed"]
    fig, axes = plt.subplots(len(keys), 1, figsize=(7.5, 0.9 + 1.25 * len(keys)), squeeze=False)
    for ax, key in zip(axes[:, 0], keys, strict=True):
        b, a = base_judged[key], reading["claims"][key]
        values = [b["number"], a["number"]]
        labels = [f"baseline: {b['verdict']}", f"reading: {a['verdict']}"]
        shown = [v if v is not None else float("nan") for v in values]
        colours = ["tab:green" if j["verdict"] == "agrees" else "tab:red" for j in (b, a)]
        ax.barh([1, 0], shown, color=colours, height=0.6)
        ax.set_ylim(-0.6, 1.6)  # both rows inside the frame, a missing bar's note included
        for y, v in zip([1, 0], values, strict=True):
            if v is None:
                ax.text(0.0, y, "  not defined (never)", va="center", fontsize=8)
        finite = [v for v in values if v is not None and v > 0]
        if b["threshold"] is not None:
            ax.axvline(b["threshold"], color="k", ls="--", lw=1)
            finite.append(b["threshold"])
        if b["unit"] == "-" and finite and max(finite) / min(finite) > 20:
            ax.set_xscale("log")
        ax.set_yticks([1, 0], labels, fontsize=8)
        ax.set_title(f"{key}: {b['label']}" + (f" [{b['unit']}]" if b["unit"] != "-" else ""),
                     fontsize=9, loc="left")
    fig.suptitle(f"Reading '{reading['key']}', {reading['question']}: the claims it changes\n"
                 f"baseline {reading['baseline']}; reading {reading['alternative']}",
                 fontsize=9)
    fig.tight_layout()
    return fig
