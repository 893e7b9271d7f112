"""What a sweep shows, per wobbling mass: the natural f_w, the ranges of each
entrainment, and the failures by cause (the quantities of Section 4's text)."""
from collections import Counter

import numpy as np

from ..gait.recorded import outcome

FAILURES = ("fell_backward", "lift_off", "too_slow", "non_finite", "step_underflow")


def ranges(values, labels, label):
    """The maximal intervals of consecutive grid ``values`` whose label is ``label``,
    as (first, last) pairs."""
    out, start, prev = [], None, None
    for v, lab in zip(values, labels):
        if lab == label and start is None:
            start = v
        if lab != label and start is not None:
            out.append((start, prev))
            start = None
        prev = v
    if start is not None:
        out.append((start, prev))
    return out


def mass_summary(runs: list[dict], steps: list[dict], m_c: float) -> dict:
    """What a sweep shows for one wobbling mass.

    Parameters
    ----------
    runs, steps : list of dict
        Store.runs() and Store.steps() of one store.
    m_c : float
        The wobbling mass [kg].

    Returns
    -------
    dict
        ``m_c``; ``natural_f_w`` [Hz], the mean over the recorded steps of the run at the
        smallest grid value when that run is unforced (else None); ``entrainment``, kind ->
        list of (first, last) grid values; ``failures``, cause -> count; ``n_runs``.
    """
    mine = [r for r in runs if r["m_c"] == m_c]
    values = [r["value"] for r in mine]
    labels = [outcome(r) for r in mine]
    natural = None
    if mine and mine[0]["entrainment"] == "natural":
        f_w = [s["f_w"] for s in steps if s["m_c"] == m_c and s["value"] == values[0]]
        natural = float(np.mean(f_w))
    kinds = sorted({lab for lab in labels if ":" in lab},
                   key=lambda k: tuple(int(x) for x in k.split(":")))
    return {"m_c": m_c, "natural_f_w": natural,
            "entrainment": {k: ranges(values, labels, k) for k in kinds},
            "failures": {k: v for k, v in Counter(labels).items() if k in FAILURES},
            "n_runs": len(mine)}


def format_summary(name: str, varied: str, summary: dict) -> str:
    """One paragraph of text for one m_c of procedure ``name`` varying ``varied``, from
    ``mass_summary``."""
    unit = {"f_c": "Hz", "phi": "rad"}.get(varied, "")
    lines = [f"procedure {name}, m_c = {summary['m_c']:g} kg ({summary['n_runs']} runs)"]
    if summary["natural_f_w"] is not None:
        lines.append(f"  natural f_w (f_c = 0): {summary['natural_f_w']:.3f} Hz")
    for kind, spans in summary["entrainment"].items():
        text = ", ".join(f"[{a:g}, {b:g}]" if a != b else f"{a:g}" for a, b in spans)
        lines.append(f"  {kind} entrainment at {varied} in {text} {unit}")
    fails = summary["failures"]
    if fails:
        text = ", ".join(f"{k.replace('_', ' ')}: {v}" for k, v in
                         sorted(fails.items(), key=lambda kv: -kv[1]))
        lines.append(f"  failures: {text} (dominant: {max(fails, key=fails.get)})")
    else:
        lines.append("  failures: none")
    return "\n".join(lines)
