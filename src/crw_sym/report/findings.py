"""docs/results.md: what the model gives beside what the paper claims, from the stores.

Every number of the document is computed here from the stores of `crw sweep`
(procedures A, B and P); nothing is typed by hand. The paper's claims are quoted
with their section, and each is set against the model's number with a verdict:
"reproduced" where the model gives the claim's number or range, "close" where it
gives it within one grid step, "differs" otherwise. `crw report` writes the
document; tests/test_docs.py fails when the committed one no longer matches.
"""
import json
import math
import textwrap
from dataclasses import dataclass
from pathlib import Path

from ..core.descriptors import MID_STANCE, psi_field
from ..core.params import PROTOTYPE
from ..io.store import STORE_VERSION, Store
from ..sweep.summary import mass_summary
from ..util.files import check_output, published_together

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
    "vertical": ...} (linear interpolation between the two runs either side; a jump of
    more than pi is psi wrapping at the edge of [-pi, pi), not a crossing)."""
    locked = {r["value"] for r in runs if r["m_c"] == m_c and r["entrainment"] == "1:1"}
    out = {}
    for reading in MID_STANCE:
        column = psi_field(1, reading)
        mean = {}
        for s in steps:
            if s["m_c"] == m_c and s["value"] in locked and s[column] is not None:
                mean.setdefault(s["value"], []).append(s[column])
        xs = sorted(mean)
        ys = [sum(mean[x]) / len(mean[x]) for x in xs]
        out[reading] = next((x0 + (x1 - x0) * y0 / (y0 - y1) for x0, x1, y0, y1 in
                             zip(xs, xs[1:], ys, ys[1:])
                             if (y0 < 0) != (y1 < 0) and abs(y1 - y0) < math.pi), None)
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


def ratio(kind):
    """An n:m label in words where n and m share a factor: "4:8 (a 1:2 lock of period 4
    steps)"; else the label itself."""
    n, m = (int(x) for x in kind.split(":"))
    g = math.gcd(n, m)
    return kind if g == 1 else f"{kind} (a {n // g}:{m // g} lock of period {n} steps)"


#: The locks a procedure's table gives a column each; the others share one.
MAIN_LOCKS = ("1:1", "1:2")


def _table(name, by_mass):
    """A procedure's table: m_c, runs, the natural f_w (where the grid starts unforced),
    the windows of 1:1 and 1:2, every other lock in one column, the failures: at most
    7 columns (the windows of every lock are in the JSON beside the document)."""
    varied, unit = PROCEDURES[name]
    natural = any(s["natural_f_w"] is not None for s in by_mass.values())
    head = ["m_c [kg]", "runs", *(["natural f_w [Hz]"] if natural else []),
            *(f"{k} at {varied}" for k in MAIN_LOCKS), "other locks", "failures"]
    rows = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for m_c, s in by_mass.items():
        others = "; ".join(f"{ratio(k)} at {_spans(v, unit)}"
                           for k, v in s["entrainment"].items() if k not in MAIN_LOCKS)
        cells = [f"{m_c:g}", str(s["n_runs"]),
                 *(["-" if s["natural_f_w"] is None else f"{s['natural_f_w']:.3f}"]
                   if natural else []),
                 *(_spans(s["entrainment"].get(k, []), unit) for k in MAIN_LOCKS),
                 others or "none", _failures(s["failures"])]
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


def _natural_text(natural, m_c):
    """The natural f_w at ``m_c`` as a claim's model column: the unforced run's (f_c = 0),
    or that the sweep has none (a grid that does not start at f_c = 0)."""
    return (f"no run at f_c = 0 at m_c = {m_c:g} kg" if natural is None
            else f"{natural:.3f} Hz at m_c = {m_c:g} kg")


def claims(s):
    """The paper's checkable claims of Section 4 against the summaries ``s``."""
    A, B = s["A"], s["B"]
    out = []
    light, panel_c = min(A), 1.0 if 1.0 in A else sorted(A)[len(A) // 2]
    natural_c = A[panel_c]["natural_f_w"]
    out.append(Claim("4.2, Fig. 6 (c)", "it oscillates with its own natural frequency of "
                     "around 1.87 [Hz]", _natural_text(natural_c, panel_c),
                     _verdict(None if natural_c is None else round(natural_c, 2), 1.87,
                              0.01)))
    onset = _first(A[panel_c]["entrainment"].get("1:1", []))
    out.append(Claim("4.2, Fig. 6 (c)", "As f_c becomes close to 1.75 [Hz], f_w shows a "
                     "periodic motion, whose value coincides with f_c",
                     f"1:1 first at f_c = {onset[0]:g} Hz" if onset else "no 1:1",
                     _verdict(onset[0] if onset else None, 1.75, 0.05)))
    naturals = [A[m]["natural_f_w"] for m in sorted(A)]
    missing = [f"{m:g}" for f, m in zip(naturals, sorted(A)) if f is None]
    rising = not missing and all(b > a for a, b in zip(naturals, naturals[1:]))
    out.append(Claim("4.2, Fig. 6 (a)-(d)", "the natural frequency of the CRW is slightly "
                     "increased as the wobbling mass is increased",
                     f"no run at f_c = 0 at m_c = {', '.join(missing)} kg" if missing else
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


#: What each claim of claims() is about, in its order.
TOPICS = ("the natural frequency (about 1.87 Hz)", "the onset of 1:1 (about 1.75 Hz)",
          "the natural frequency rising with m_c", "the end of the lightest mass's 1:1",
          "1:2 above 3 Hz", "procedure B's 1:2 window", "procedure B's 1:1 window",
          "procedure B's 1:1 window widening with m_c")


def _summary(s, answers):
    """The document's opening prose: what the paper claims, what the model reproduces,
    what differs and why, what lies beyond the paper; every number from ``s``."""
    found = claims(s)
    by = {v: [t for t, c in zip(TOPICS, found) if c.verdict == v]
          for v in ("reproduced", "close", "differs")}
    A, panel_c = s["A"], 1.0 if 1.0 in s["A"] else sorted(s["A"])[len(s["A"]) // 2]
    natural = A[panel_c]["natural_f_w"]
    onset = _first(A[panel_c]["entrainment"].get("1:1", []))
    lines = ["## Summary", "",
             "**What the paper claims.** Driven by a wobbling mass moving up and down at "
             "f_c, the walker entrains to it: its cadence f_w locks to f_c (1:1) from about "
             "1.75 Hz, just below its own natural frequency of about 1.87 Hz, and to f_c / 2 "
             "(1:2) above 3 Hz for the lightest mass; on slopes (procedure B) 1:2 and then 1:1 "
             "appear as phi grows, and the 1:1 window widens with the mass; the phase "
             "difference psi changes sign as f_c passes the natural frequency (Section 4).",
             "",
             f"**What the model reproduces.** Of the paper's {len(found)} checkable claims "
             f"(the table below) the model reproduces {len(by['reproduced'])}: "
             f"{', '.join(by['reproduced']) or 'none'}; {len(by['close'])} within one grid "
             f"step: {', '.join(by['close']) or 'none'}.",
             ""]
    why = (f"The model's natural frequency at m_c = {panel_c:g} kg is {natural:.3f} Hz, "
           f"{100 * (1 - natural / 1.87):.0f}% below the paper's 1.87 Hz, and the onset of "
           f"1:1 moves down with it ({onset[0]:g} Hz against 1.75 Hz): the walker's own "
           "frequency differs, not the entrainment. The model integrates the equations as "
           "derived; generated/DERIVATION.md shows where the printed ones are wrong."
           if natural is not None and onset else "")
    crossings = {r: sum(c[r] is not None for c in s["psi"]["A"].values()) for r in MID_STANCE}
    lines += [f"**What differs, and why.** {len(by['differs'])} claims differ: "
              f"{', '.join(by['differs']) or 'none'}. {why} Along procedure A, psi changes "
              f"sign as the text says for {crossings['floor']} of {len(s['psi']['A'])} masses "
              "under its reading of mid-stance (theta1 = phi) and for "
              f"{crossings['vertical']} under the vertical one (theta1 = 0), the one that "
              "reproduces Figs 7 and 11: the figures use it (the psi section).", ""]
    unlocked = sum(sum(o["gaits"].values()) for o in s["outcomes"].values())
    sensitive = sum(len(o["sensitive"]) for o in s["outcomes"].values())
    extra = sorted({k for m in A.values() for k in m["entrainment"] if k not in MAIN_LOCKS},
                   key=lambda k: tuple(int(x) for x in k.split(":")))
    lines += [f"**Beyond the paper.** {unlocked} unlocked runs told apart by the Lyapunov "
              f"exponent of the return map (quasi-periodic or chaotic); {sensitive} runs "
              "whose outcome depends on the integration tolerance, found by running every "
              "point again 100x tighter; locks the paper does not report in procedure A ("
              f"{', '.join(extra) or 'none'}); the prototype's simulated f_c sweep "
              "(procedure P); psi under both readings of mid-stance"
              + ("; and the design questions, answered in the last section." if answers
                 is not None else "; and, with `make design`, the design questions."), ""]
    return lines


def _terms(s):
    """The words the tables use."""
    kinds = sorted({k for name in PROCEDURES for m in s[name].values()
                    for k in m["entrainment"] if ratio(k) != k},
                   key=lambda k: tuple(int(x) for x in k.split(":")))
    shared = ("; " + ", ".join(ratio(k) for k in kinds)) if kinds else ""
    return ["## Terms", "",
            "- f_w: the cadence, 1 / T of a step [Hz]; the natural f_w is the walker's "
            "own, unforced (f_c = 0).",
            "- n:m entrainment (a lock): every n consecutive steps span exactly m forcing "
            "periods, so f_w = (n/m) f_c on average. Where n and m share a factor the gait "
            f"repeats every n steps but locks at the reduced ratio{shared}.",
            "- unlocked: forced, but no n:m with n, m <= 12 fits the recorded steps; such a "
            "run's largest Lyapunov exponent says what it is: quasi-periodic (zero within "
            "its error), chaotic (positive), converging (negative: still falling onto a "
            "periodic gait of higher order, or not yet locked), fails (the walker failed "
            "while it was measured: a chaotic transient).",
            "- failures: runs that did not record their 20 steps, by cause: fell backward "
            "(did not pass mid-stance) or lift off (the contact force lambda2 reached 0).",
            "- sensitive: a run whose outcome changes at a 100x tighter tolerance; it is "
            "run tighter until two tolerances agree (its confirmed outcome), or undecided.",
            "- psi: 2 pi (t_c - t_w) / T [rad] in [-pi, pi), t_c a minimum of L_c, t_w "
            "mid-stance under one of two readings: vertical (theta1 = 0, `psi_vertical_i`, "
            "the figures' and the default) or floor (theta1 = phi, `psi_floor_i`)."]


def _points(spans, step):
    for a, b in spans:
        yield from range(int(round((b - a) / step)) + 1)


def _psi_section(s):
    lines = ["## psi: the text's reading of mid-stance and the figures'", "",
             "Section 4.1 takes t_w where the body's CoM is farthest from the floor "
             "(theta1 = phi, `psi_floor_1`); Figs 7 and 11 are drawn here with t_w where it is "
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
             "it is positive (converging and fails: Terms).", "",
             "| procedure | runs | sensitive (m_c, value: confirmed outcome) | unlocked runs "
             "by their exponent |", "|---|---|---|---|"]
    for name, o in s["outcomes"].items():
        sens = "; ".join(f"{m:g}, {v:g}: {c}" for m, v, c in o["sensitive"]) or "none"
        gaits = ", ".join(f"{n} {k}" for k, n in sorted(o["gaits"].items())) or "none"
        lines.append(f"| {name} | {o['runs']} | {len(o['sensitive'])} ({sens}) | {gaits} |")
    return lines


#: The width prose is wrapped to [characters]; table rows keep one line each.
WIDTH = 100


def _wrapped(lines):
    """Prose and list items wrapped to WIDTH (a list item's lines indented under it);
    headings, table rows and images as they are."""
    out = []
    for line in lines:
        if len(line) <= WIDTH or line.startswith(("|", "#", "!")):
            out.append(line)
        else:
            indent = "  " if line.startswith("- ") else ""
            out += textwrap.wrap(line, WIDTH, subsequent_indent=indent, break_on_hyphens=False)
    return out


def document(s, answers=None, figures=()):
    """The text of docs/results.md from the summaries ``s``, and the answers of the design
    questions (answers.load_answers) when given, with links to ``figures`` (names
    beside the document, plot.answers.FIGURES)."""
    lines = ["# Results: the paper's claims against the model",
             "",
             "Generated by `crw report` (`make report`) from the stores of `make sweep`; do "
             "not edit. Procedures A (phi = 0.07 rad, f_c from 0 to 5 Hz), B (f_c = 3.5 Hz, "
             "phi from 0.06 to 0.18 rad) and P (the prototype of Table 2 on phi = "
             f"{PROTOTYPE.phi:.4f} rad), 100 s of transient then 20 recorded steps per run, "
             "rtol 1e-9. Every window of every lock is in results.json beside this file.",
             "",
             *_summary(s, answers),
             *_terms(s),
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
    lines += ["", "Windows list the grid values of each lock; unlocked runs are in none."]
    lines = _wrapped(lines)
    if answers is not None:
        from ..design.answers import design_report
        lines += ["", design_report(answers).rstrip("\n")]
        lines += ["", *[f"![{name}]({name})" for name in figures]]
    return "\n".join(lines) + "\n"


def stores(out):
    """The stores of procedures A, B and P in the folder ``out``."""
    return [Path(out) / f"{name}.sqlite" for name in PROCEDURES]


def stale_stores(out):
    """The stores in ``out`` that another code version made (their runs would not be
    reproduced by this code), as "NAME (version)"; each store's integrity and digests
    checked in full first (a document is never written from damaged data)."""
    stale = []
    for path in stores(out):
        with Store(path, verify="full") as store:
            if store.stale:
                stale.append(f"{path.name} ({store.code_version})")
    return stale


def marked_stale(text, stale):
    """``text`` with a line after its title naming the ``stale`` stores (stale_stores)."""
    if not stale:
        return text
    title, _, rest = text.partition("\n")
    return (f"{title}\n\n**Stale:** made by another code version than this one "
            f"({STORE_VERSION}): {', '.join(stale)}; run `make sweep` again.\n{rest}")


#: Where the saved answers of the design questions are looked for beside the document.
ANSWERS = "questions.json"


def find_answers(path, answers=None):
    """The answers to put in the document at ``path``: ``answers`` when given, else
    ANSWERS beside the document (docs/questions.json) where it exists, so that a report
    never drops the design section of the one it rewrites; and, when there are none, a
    sentence saying what is left out and why (else "").

    Returns
    -------
    (Path or None, str)
    """
    if answers is not None:
        return Path(answers), ""
    beside = Path(path).with_name(ANSWERS)
    if beside.exists():
        return beside, ""
    return None, (f"left out: the design section, as there is no {beside} "
                  "(`make design` or `crw questions` writes it)")


def write_report(out, path, answers=None):
    """Write docs/results.md (``path``) from the stores in ``out`` and the saved answers
    of the design questions at ``answers`` (a path; default find_answers: ANSWERS beside
    the document where it exists) with their figures beside it; returns the path.
    Nothing is written unless the stores, the answers and every output can be read and
    written."""
    from ..design.answers import load_answers
    from ..plot.answers import draw, names
    answers, _ = find_answers(path, answers)
    found = None if answers is None else load_answers(answers)
    figures = [] if found is None else names(found)
    inputs = [*([answers] if answers else []), *stores(out)]
    for target in [path, Path(path).with_suffix(".json"),
                   *[Path(path).parent / name for name in figures]]:
        check_output(target, inputs, name="report")
    stale = stale_stores(out)
    s = summaries(out)
    text = marked_stale(document(s, found, figures), stale)
    # The document, its tables and its figures as one unit: never a new document beside
    # the old tables.
    with published_together(Path(path).parent, name="--doc") as stage:
        (stage / Path(path).name).write_text(text)
        (stage / Path(path).with_suffix(".json").name).write_text(
            json.dumps(tables(s), indent=1) + "\n")
        if found is not None:
            draw(found, stage)
    return Path(path)


def tables(s):
    """Everything the document's tables shorten, as JSON: per procedure and m_c (as
    text), the natural f_w [Hz], every lock's windows of the varied value, the failures
    by cause and the run count; the outcomes of the tolerance check."""
    return {"procedures": {name: {"varied": PROCEDURES[name][0], "unit": PROCEDURES[name][1],
                                  "masses": {f"{m:g}": v for m, v in s[name].items()}}
                           for name in PROCEDURES},
            "outcomes": s["outcomes"]}
