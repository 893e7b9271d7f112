"""docs/results.md: what the model gives beside what the paper claims, from the stores.

Every number of the document is computed here from the stores of `crw sweep`
(procedures A, B and P); nothing is typed by hand. The paper's claims are quoted
with their section, and each is set against the model's number with a verdict:
"reproduced" where the model gives the claim's number or range, "close" where it
gives it within one grid step, "differs" otherwise. `crw report` writes the
document; tests/test_docs.py fails when the committed one no longer matches.
"""
from dataclasses import dataclass
from pathlib import Path

from ..io.store import Store
from ..sweep.summary import mass_summary
from ..util.files import atomic_output, check_output

#: The procedures the document reads, with their varied parameter and its unit.
PROCEDURES = {"A": ("f_c", "Hz"), "B": ("phi", "rad"), "P": ("f_c", "Hz")}


def summaries(out):
    """{procedure: {m_c: mass_summary}} from the stores A, B and P in the folder ``out``,
    and under "psi", "outcomes" what Figs 7 and 11 and the confirmation need."""
    result = {"psi": {}, "outcomes": {}}
    for name in PROCEDURES:
        with Store(Path(out) / f"{name}.sqlite") as store:
            runs, steps = store.runs(), store.steps()
        masses = sorted({r["m_c"] for r in runs})
        result[name] = {m: mass_summary(runs, steps, m) for m in masses}
        result["psi"][name] = {m: _psi_crossings(runs, steps, m) for m in masses}
        result["outcomes"][name] = _outcomes(runs)
    return result


def _psi_crossings(runs, steps, m_c):
    """Where psi of the first minimum of L_c, averaged over each 1:1 run, first changes
    sign along the grid, under each reading of mid-stance: {"floor": value or None,
    "vertical": ...} (linear interpolation between the two runs either side)."""
    locked = {r["value"] for r in runs if r["m_c"] == m_c and r["entrainment"] == "1:1"}
    out = {}
    for reading, column in (("floor", "psi_1"), ("vertical", "psi_vertical_1")):
        mean = {}
        for s in steps:
            if s["m_c"] == m_c and s["value"] in locked and s[column] is not None:
                mean.setdefault(s["value"], []).append(s[column])
        xs = sorted(mean)
        ys = [sum(mean[x]) / len(mean[x]) for x in xs]
        out[reading] = next((x0 + (x1 - x0) * y0 / (y0 - y1) for x0, x1, y0, y1 in
                             zip(xs, xs[1:], ys, ys[1:]) if (y0 < 0) != (y1 < 0)), None)
        out[f"{reading}_range"] = (min(ys), max(ys)) if ys else None
    return out


def _outcomes(runs):
    """How many runs' outcomes the integration error decides (sensitive), and the
    verdicts of the Lyapunov exponent over the unlocked runs."""
    verdicts = {}
    for r in runs:
        if r["gait"]:
            verdicts[r["gait"]] = verdicts.get(r["gait"], 0) + 1
    sensitive = [(r["m_c"], r["value"], r["confirmed_outcome"]) for r in runs if r["sensitive"]]
    return {"runs": len(runs), "sensitive": sensitive, "gaits": verdicts}


def _spans(spans, unit):
    if not spans:
        return "none"
    text = ", ".join(f"{a:g}" if a == b else f"{a:g}-{b:g}" for a, b in spans)
    return f"{text} {unit}"


def _failures(failures):
    if not failures:
        return "none"
    return ", ".join(f"{n} {cause.replace('_', ' ')}" for cause, n in
                     sorted(failures.items(), key=lambda kv: -kv[1]))


def _table(name, by_mass):
    varied, unit = PROCEDURES[name]
    kinds = sorted({k for s in by_mass.values() for k in s["entrainment"]},
                   key=lambda k: tuple(int(x) for x in k.split(":")))
    head = ["m_c [kg]", "runs", "natural f_w [Hz]", *(f"{k} at {varied}" for k in kinds),
            "failures"]
    rows = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for m_c, s in by_mass.items():
        natural = "-" if s["natural_f_w"] is None else f"{s['natural_f_w']:.3f}"
        cells = [f"{m_c:g}", str(s["n_runs"]), natural,
                 *(_spans(s["entrainment"].get(k, []), unit) for k in kinds),
                 _failures(s["failures"])]
        rows.append("| " + " | ".join(cells) + " |")
    return "\n".join(rows)


@dataclass(frozen=True)
class Claim:
    """One claim of the paper: where, its words, and what the model gives for it."""

    section: str
    printed: str
    model: str
    verdict: str


def _verdict(value, want, step):
    if value is None:
        return "differs"
    if abs(value - want) < 1e-9:
        return "reproduced"
    return "close" if abs(value - want) <= step + 1e-9 else "differs"


def _first(spans):
    return spans[0] if spans else None


def claims(s):
    """The paper's checkable claims of Section 4 against the summaries ``s``."""
    A, B = s["A"], s["B"]
    out = []
    light, panel_c = min(A), 1.0 if 1.0 in A else sorted(A)[len(A) // 2]
    natural_c = A[panel_c]["natural_f_w"]
    out.append(Claim("4.2, Fig. 6 (c)", "it oscillates with its own natural frequency of "
                     "around 1.87 [Hz]", f"{natural_c:.3f} Hz at m_c = {panel_c:g} kg",
                     _verdict(round(natural_c, 2), 1.87, 0.01)))
    onset = _first(A[panel_c]["entrainment"].get("1:1", []))
    out.append(Claim("4.2, Fig. 6 (c)", "As f_c becomes close to 1.75 [Hz], f_w shows a "
                     "periodic motion, whose value coincides with f_c",
                     f"1:1 first at f_c = {onset[0]:g} Hz" if onset else "no 1:1",
                     _verdict(onset[0] if onset else None, 1.75, 0.05)))
    naturals = [A[m]["natural_f_w"] for m in sorted(A)]
    rising = all(b > a for a, b in zip(naturals, naturals[1:]))
    out.append(Claim("4.2, Fig. 6 (a)-(d)", "the natural frequency of the CRW is slightly "
                     "increased as the wobbling mass is increased",
                     ", ".join(f"{f:.3f}" for f in naturals) + " Hz for m_c = "
                     + ", ".join(f"{m:g}" for m in sorted(A)) + " kg",
                     "reproduced" if rising else "differs"))
    broken = _first(A[light]["entrainment"].get("1:1", []))
    out.append(Claim("4.2, Fig. 7 (a)", f"for a small wobbling mass (m_c = {light:g} [kg]), "
                     "the 1:1 entrainment ... is broken around f_c = 1.8 [Hz]",
                     f"1:1 at f_c = {broken[0]:g}-{broken[1]:g} Hz" if broken else "no 1:1",
                     _verdict(broken[1] if broken else None, 1.8, 0.05)))
    halves = A[light]["entrainment"].get("1:2", [])
    out.append(Claim("4.2, Fig. 6 (a)", "For f_c > 3.0 [Hz], however, the CRW is entrained "
                     "to a half value of the wobbling frequency (f_w = f_c/2)",
                     f"1:2 at f_c = {_spans(halves, 'Hz')}",
                     "reproduced" if halves and halves[0][0] > 3.0 else "differs"))
    b_half = _first(B[light]["entrainment"].get("1:2", []))
    out.append(Claim("4.3, Fig. 10 (a)", "1:2 entrainment appears in the range of a small "
                     "slope (phi <= 0.073 [rad])",
                     f"1:2 at phi = {_spans(B[light]['entrainment'].get('1:2', []), 'rad')}",
                     _verdict(b_half[1] if b_half else None, 0.073, 0.001)))
    b_one = B[light]["entrainment"].get("1:1", [])
    window = (b_one[0][0], b_one[-1][1]) if b_one else None
    verdict = ("reproduced" if window and abs(window[0] - 0.097) < 1e-9
               and abs(window[1] - 0.107) < 1e-9 else
               "close" if window and abs(window[0] - 0.097) <= 0.001 + 1e-9
               and abs(window[1] - 0.107) <= 0.001 + 1e-9 else "differs")
    out.append(Claim("4.3, Fig. 10 (a)", "1:1 entrainment appears for 0.097 <= phi <= 0.107 "
                     "[rad]", f"1:1 at phi = {_spans(b_one, 'rad')}", verdict))
    widths = [sum(1 for _ in _points(B[m]["entrainment"].get("1:1", []), 0.001))
              for m in sorted(B)]
    growing = all(b >= a for a, b in zip(widths, widths[1:]))
    out.append(Claim("4.3, Fig. 10 (a)-(d)", "The range of entrainment is increased as the "
                     "size of the wobbling mass is increased from (a) to (d)",
                     "1:1 grid points " + ", ".join(map(str, widths)) + " for m_c = "
                     + ", ".join(f"{m:g}" for m in sorted(B)) + " kg",
                     "reproduced" if growing else "differs"))
    return out


def _points(spans, step):
    for a, b in spans:
        yield from range(int(round((b - a) / step)) + 1)


def _psi_section(s):
    lines = ["## psi: the text's reading of mid-stance and the figures'", "",
             "Section 4.1 takes t_w where the body's CoM is farthest from the floor "
             "(theta1 = phi, `psi_1`); Figs 7 and 11 are drawn here with t_w where it is "
             "highest in the vertical (theta1 = 0, `psi_vertical_1`), the reading that "
             "gives the sign pattern the text describes for them (psi > 0 below the natural "
             "frequency, negative above). Both are derived in derive/mid_stance.py. Mean psi "
             "of the first minimum of L_c over each 1:1 run, and where it changes sign:", "",
             "| procedure, m_c [kg] | natural f_w at phi = 0.07 [Hz] | floor: psi range [rad] | "
             "floor: "
             "crosses 0 at | vertical: psi range [rad] | vertical: crosses 0 at |",
             "|---|---|---|---|---|---|"]
    for name in ("A", "B"):
        varied, unit = PROCEDURES[name]
        for m_c, c in s["psi"][name].items():
            natural = s["A"].get(m_c, {}).get("natural_f_w")
            cells = [f"{name}, {m_c:g}", "-" if natural is None else f"{natural:.3f}"]
            for reading in ("floor", "vertical"):
                span, x = c[f"{reading}_range"], c[reading]
                cells.append("-" if span is None else f"{span[0]:.2f} to {span[1]:.2f}")
                cells.append("never" if x is None else f"{varied} = {x:.4g} {unit}")
            lines.append("| " + " | ".join(cells) + " |")
    return lines


def _outcomes_section(s):
    lines = ["## Outcomes that do not depend on the tolerance", "",
             "Every point is run at the sweep's tolerance and 100x tighter, and again tighter "
             "until two successive tolerances agree; a point where they disagree is "
             "sensitive. Unlocked runs get the largest Lyapunov exponent of the return map "
             "(lyapunov.py): quasi-periodic where it is zero within its error, chaotic where "
             "it is positive.", "",
             "| procedure | runs | sensitive (m_c, value: confirmed outcome) | unlocked runs "
             "by their exponent |", "|---|---|---|---|"]
    for name, o in s["outcomes"].items():
        sens = "; ".join(f"{m:g}, {v:g}: {c}" for m, v, c in o["sensitive"]) or "none"
        gaits = ", ".join(f"{n} {k}" for k, n in sorted(o["gaits"].items())) or "none"
        lines.append(f"| {name} | {o['runs']} | {len(o['sensitive'])} ({sens}) | {gaits} |")
    return lines


def document(s, answers=None, figures=()):
    """The text of docs/results.md from the summaries ``s``, and the answers of the design
    questions (answers.load_answers) when given, with links to ``figures`` (names
    beside the document, plot.answers.FIGURES)."""
    lines = ["# Results: the paper's claims against the model",
             "",
             "Generated by `crw report` (`make report`) from the stores of `make sweep`; do "
             "not edit. Procedures A (phi = 0.07 rad, f_c from 0 to 5 Hz), B (f_c = 3.5 Hz, "
             "phi from 0.06 to 0.18 rad) and P (the prototype of Table 2 on 3.9 deg), 100 s "
             "of transient then 20 recorded steps per run, rtol 1e-9.",
             "",
             "## The paper's claims",
             "",
             "| section | printed | the model | verdict |",
             "|---|---|---|---|"]
    for c in claims(s):
        lines.append(f"| {c.section} | {c.printed} | {c.model} | {c.verdict} |")
    titles = {"A": "Procedure A: f_w against f_c (Figs 6, 7, 9)",
              "B": "Procedure B: f_w against phi (Figs 10, 11)",
              "P": "The prototype (Table 2, Fig 13's counterpart)"}
    for name in PROCEDURES:
        lines += ["", f"## {titles[name]}", "", _table(name, s[name])]
    lines += ["", *_psi_section(s), "", *_outcomes_section(s)]
    lines += ["", "n:m: every n consecutive recorded steps span m forcing periods; "
              "\"unlocked\" runs are left out of the windows; failures count every run that "
              "did not record its 20 steps."]
    if answers is not None:
        from ..design.answers import design_report
        lines += ["", design_report(answers).rstrip("\n")]
        lines += ["", *[f"![{name}]({name})" for name in figures]]
    return "\n".join(lines) + "\n"


def write_report(out, path, answers=None):
    """Write docs/results.md (``path``) from the stores in ``out`` and, when given, the
    saved answers of the design questions at ``answers`` (a path) with their figures
    beside it; returns the path. Nothing is written unless the stores, the answers and
    every output can be read and written."""
    from ..design.answers import load_answers
    from ..plot.answers import draw, names
    s = summaries(out)
    found = None if answers is None else load_answers(answers)
    figures = [] if found is None else names(found)
    for target in [path, *[Path(path).parent / name for name in figures]]:
        check_output(target, name="report")
    if found is not None:
        draw(found, Path(path).parent)
    text = document(s, found, figures)
    with atomic_output(path, name="report") as tmp:
        Path(tmp).write_text(text)
    return Path(path)
