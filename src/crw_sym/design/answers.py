"""The answers of the design questions (crw_sym.design.questions): computed, saved as JSON with a
fingerprint of the code that computed them, read back, and rendered as the markdown of
docs/results.md's design section. Only the questions' code decides the numbers
(SOURCES); this module only carries and shows them.
"""
import json
import multiprocessing
import multiprocessing.connection
import os
import re
import threading
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path

from ..core import kernel
from ..core import quantities as table
from ..core.params import RANGES
from ..io.jsonable import plain
from ..util import checks
from ..util.files import atomic_output
from ..util.fingerprint import code_digest
from . import questions
from .boundaries import boundaries
from .optimizer import EDGE
from .questions import PARTS, Q1_VARY, QUESTIONS, level_ground


def _escape(text: str) -> str:
    return text.replace("|", "\\|")


def _cell(value) -> str:
    if value is None:
        return "-"
    if isinstance(value, float):
        return f"{value:.4g}"
    return str(value)


#: The columns the markdown tables leave to the JSON (docs/questions.json keeps them all),
#: so that a table stays readable: about ten columns.
JSON_ONLY = ("total cost of transport", "lambda2_min [N]", "|multiplier|", "from Eq (27)",
             "basin >= 0.5")


def readable(rows: list[dict]) -> list[dict]:
    """``rows`` as the markdown shows them: the varied parameters' values in one column
    "at", and the JSON_ONLY columns left out."""
    out = []
    for r in rows:
        at = ", ".join(f"{k} {v:.4g}" for k, v in r.items()
                       if k in RANGES and isinstance(v, float))
        row = {}
        for k, v in r.items():
            if k in JSON_ONLY or (k in RANGES and isinstance(v, float)):
                if k in RANGES and "at" not in row and at:
                    row["at"] = at
                continue
            row[k] = v
        out.append(row)
    return out


def markdown_table(rows: list[dict]) -> str:
    """``rows`` as a markdown table, the columns in order of first appearance (a "|" in a
    name or a cell escaped, so that it does not split the cell)."""
    columns = list(dict.fromkeys(k for r in rows for k in r))
    lines = ["| " + " | ".join(_escape(c) for c in columns) + " |", "|" + "---|" * len(columns)]
    lines += ["| " + " | ".join(_escape(_cell(r.get(c))) for c in columns) + " |"
              for r in rows]
    return "\n".join(lines)


#: The modules whose code decides the answers, besides the kernel (kernel.CODE_VERSION),
#: by their import names: a change to any of them makes stored answers stale
#: (answers_fingerprint), wherever the module's file lives; a change of its docstrings
#: or comments alone does not.
SOURCES = ("crw_sym.design.questions", "crw_sym.design.optimizer", "crw_sym.design.edge",
           "crw_sym.design.fold",
           "crw_sym.design.grid", "crw_sym.design.kkt", "crw_sym.design.problem",
           "crw_sym.design.reach", "crw_sym.design.front", "crw_sym.core.efficiency",
           "crw_sym.gait.efficiency", "crw_sym.gait.sensitivity", "crw_sym.gait.orbits",
           "crw_sym.core.simulate", "crw_sym.core.params", "crw_sym.core.descriptors",
           "crw_sym.gait.continuation", "crw_sym.design.level_gait", "crw_sym.design.level",
           "crw_sym.design.boundaries", "crw_sym.gait.tongues", "crw_sym.core.kernel",
           "crw_sym.core.quantities", "crw_sym.core.schema", "crw_sym.gait.recorded",
           "crw_sym.gait.lyapunov", "crw_sym.util.differences")


def answers_fingerprint() -> str:
    """A hash of the kernel (CODE_VERSION) and of the code of SOURCES (util.fingerprint:
    docstrings and comments left out)."""
    return code_digest(SOURCES, kernel.CODE_VERSION)[:16]


def answers(questions=tuple(QUESTIONS), workers=None, progress=None) -> dict:
    """The tables of ``questions`` (numbers of QUESTIONS), computed now:
    {"fingerprint": answers_fingerprint(), "tables": {number: rows}}, with question 1 the
    boundaries of its plane under "boundaries" (design.boundaries: the fold curve, the
    grid of peak |u| and lambda2_min), and with question 5 its level-ground answer under
    "level_ground" (questions.level_ground: the gait's Params.record(), x0, t0, period,
    speed, multipliers, basin, the bound). ``progress(number, seconds)`` is called after
    each question (its seconds summed over its parts). The parts of the questions
    (questions.PARTS) run side by side, each in a process of its own (as many at once as
    ``workers``, default every core), the longest first (LONGEST_FIRST): each depends only
    on its own settings, so the answers are the same however many run at once. The
    processes are spawned: a script that asks for several questions must do so under
    ``if __name__ == "__main__":`` (multiprocessing's rule)."""
    numbers = [int(n) for n in questions]
    tasks = sorted(((n, k) for n in numbers for k in range(_tasks(n))),
                   key=lambda task: LONGEST_FIRST.index(task) if task in LONGEST_FIRST
                   else len(LONGEST_FIRST))
    done: dict = {}
    found: dict = {"fingerprint": answers_fingerprint(), "tables": {}}

    def take(task, result):
        done[task] = result
        number = task[0]
        if all((number, k) in done for k in range(_tasks(number))):
            parts = [done[(number, k)] for k in range(_tasks(number))]
            found["tables"][number] = [row for rows, _, _ in parts for row in rows]
            for _, records, _ in parts:
                found.update(records)
            if progress is not None:
                progress(number, sum(seconds for _, _, seconds in parts))
    at_once = min(len(tasks), workers or os.cpu_count() or 1)
    if at_once <= 1:
        for task in tasks:
            take(task, answer(*task, workers))
    else:
        context = multiprocessing.get_context("spawn")      # no fork of a threaded process
        with ProcessPoolExecutor(max_workers=at_once, mp_context=context,
                                 initializer=_exit_with_parent) as pool:
            futures = {pool.submit(answer, *task, workers): task for task in tasks}
            for future in as_completed(futures):
                take(futures[future], future.result())
    found["tables"] = {n: found["tables"][n] for n in numbers}
    # The records in the order of their names, not of the tasks' ends: the same bytes
    # saved however many run at once.
    return {**{k: found[k] for k in ("fingerprint", "tables")},
            **{k: found[k] for k in sorted(set(found) - {"fingerprint", "tables"})}}


def _exit_with_parent() -> None:
    """A worker's initializer (answers' pool): the worker ends the moment the process that
    spawned it does. A pool cannot tell its workers when that process is killed (SIGTERM, a
    scheduler's time limit): they would compute their part, minutes of it, for nobody. A
    thread waits on the parent's sentinel (multiprocessing.parent_process), which any end of
    the parent makes ready, on POSIX and Windows alike."""
    sentinel = multiprocessing.parent_process().sentinel

    def wait() -> None:
        multiprocessing.connection.wait([sentinel])
        os._exit(1)
    threading.Thread(target=wait, daemon=True, name="exit-with-parent").start()


#: The tasks (question, part) in order of their time on 2 cores, longest first, so that
#: the last to start are short: question 1's two-parameter robust rows (about 110 s of
#: CPU), its five-parameter nominal rows, question 4's robust rows, question 3, question
#: 1's five-parameter robust rows and two-parameter nominal ones, question 2, question 4's
#: nominal rows, question 1's boundaries, question 5.
LONGEST_FIRST = ((1, 1), (1, 2), (4, 1), (3, 0), (1, 3), (1, 0), (2, 0), (4, 0), (1, 4),
                 (5, 0))


def _parts(number: int) -> tuple:
    return PARTS.get(number, (QUESTIONS[number][1],))


def _tasks(number: int) -> int:
    """The tasks of question ``number``: its parts, and question 1's boundaries (a record
    of its own, as long as a part)."""
    return len(_parts(number)) + (number == 1)


def answer(number: int, part: int = 0, workers=None) -> tuple[list[dict], dict, float]:
    """Task ``part`` of question ``number``: a part of it (questions.PARTS), its rows and
    the records beside them (question 5's "level_ground"), or question 1's last task, its
    "boundaries" alone; and the seconds it took."""
    start = time.perf_counter()
    records = {}
    if part == len(_parts(number)):         # question 1's boundaries (_tasks)
        rows = []
        records["boundaries"] = boundaries(Q1_VARY, workers=workers)
    else:
        rows = _parts(number)[part](workers=workers)
    if number == 5:
        records["level_ground"] = level_ground(workers=workers)
    return rows, records, time.perf_counter() - start


def as_saved(found: dict) -> dict:
    """``found`` (answers()) as save_answers writes it and load_answers reads it back:
    plain JSON numbers and text, missing values None, question numbers int."""
    saved = json.loads(json.dumps(plain(found), allow_nan=False))
    saved["tables"] = {int(k): v for k, v in saved["tables"].items()}
    return saved


def save_answers(found: dict, path) -> Path:
    """``found`` (answers()) as JSON at ``path``, written atomically."""
    with atomic_output(path, name="answers") as tmp:
        Path(tmp).write_text(json.dumps(as_saved(found), indent=1) + "\n")
    return Path(path)


def load_answers(path) -> dict:
    """Answers saved by save_answers (as_saved).

    Raises
    ------
    ValueError
        Naming the file: no such file, not JSON, or not answers (a fingerprint and
        tables of rows, numbered by question).
    """
    name = f"answers = {str(path)!r}"
    if Path(path).exists() and not Path(path).is_file():      # a folder, /dev/zero
        raise ValueError(f"{name}: is not a file")
    if Path(path).is_file():
        checks.within_limit(name, Path(path).stat().st_size, "bytes", "reading it")
    try:
        found = json.loads(Path(path).read_text())
    except OSError as e:
        raise ValueError(f"{name}: cannot be read ({e.strerror})") from None
    except (ValueError, RecursionError) as e:   # bad JSON, bytes not text, nested too deep
        raise ValueError(f"{name}: is not JSON ({str(e)[:60]})") from None
    tables = found.get("tables") if isinstance(found, dict) else None
    try:
        if not isinstance(found.get("fingerprint"), str) or not isinstance(tables, dict):
            raise ValueError("no fingerprint and tables")
        found["tables"] = {int(k): v for k, v in tables.items()}
        if not all(n in QUESTIONS and isinstance(rows, list)
                   and all(isinstance(r, dict) for r in rows)
                   for n, rows in found["tables"].items()):
            raise ValueError("a table is not a list of rows of a question 1 to 5")
    except (AttributeError, ValueError) as e:
        raise ValueError(f"{name}: is not the answers of `crw questions` ({e})") from None
    return found


def is_stale(found: dict) -> bool:
    """True when other code than this computed the answers ``found``."""
    return found["fingerprint"] != answers_fingerprint()


def expanded(text: str) -> str:
    """``text`` with every constant of crw_sym.design.questions it names (Q1_LIMITS,
    ROBUST, ...) replaced by its value."""
    def value(match):
        found = getattr(questions, match.group(0), None)
        return match.group(0) if found is None else _constant(found)
    return re.sub(r"\b(?:Q\d_[A-Z_]+|ROBUST(?:_BASIN)?|T_NATURAL)\b", value, text)


def _constant(value) -> str:
    if isinstance(value, dict):
        return "{" + ", ".join(f"{k}: {_constant(v)}" for k, v in value.items()) + "}"
    if isinstance(value, tuple):
        return "(" + ", ".join(_constant(v) for v in value) + ")"
    return f"{value:g}" if isinstance(value, float) else str(value)


def _fastest(rows, **match):
    """The fastest row of ``rows`` whose cells equal ``match``, or None."""
    found = [r for r in rows if r.get("speed [m/s]") is not None
             and all(r.get(k) == v for k, v in match.items())]
    return max(found, key=lambda r: r["speed [m/s]"], default=None)


def _binds(row) -> str:
    return str(row.get("binds", "")).split(";")[0].split(":")[0]


def summary(found: dict) -> str:
    """The findings in prose, from the answers ``found``: the fastest and the cheapest
    designs, what binds them, what robustness costs, and level ground."""
    tables = found["tables"]
    lines = []
    rows1 = [r for r in tables.get(1, []) if r.get("varied") == "f_c, A_m"]
    nominal, robust = _fastest(rows1, design="nominal"), _fastest(rows1, design="robust")
    if nominal is not None:
        lines.append(
            f"The fastest 1:1 gait of Table 1's walker walks at {nominal['speed [m/s]']:.3f} "
            f"m/s (force limit {nominal['u_max [N]']:g} N, f_c {nominal['f_c']:.3f} Hz, "
            f"A_m {nominal['A_m'] * 1000:.2f} mm). Like most nominal optima it lies on the "
            "gait's fold: a Floquet multiplier reaches +1 there and beyond it the 1:1 gait "
            "no longer exists (a walker started beyond it falls backward or lifts off, "
            "which is what happens after the gait has gone, not why). Where a force limit "
            "or lambda2 >= 0 meets the fold, that limit's multiplier is what one more unit "
            "buys moving along the fold, and the fold's own is unbounded.")
        binding = sorted({_binds(r) for r in tables.get(1, []) if r.get("speed [m/s]")})
        lines.append("What binds the question-1 optima: " + "; ".join(binding) + ".")
    if nominal is not None and robust is not None:
        lines.append(
            f"Kept {questions.ROBUST['fold_margin']:.0%} of each range from the fold with "
            f"every |multiplier| <= {questions.ROBUST['rho']:g}, the fastest gait walks at "
            f"{robust['speed [m/s]']:.3f} m/s (limit {robust['u_max [N]']:g} N).")
        for u in sorted({r["u_max [N]"] for r in rows1}):
            pair = [_fastest(rows1, design=d, **{"u_max [N]": u}) for d in ("nominal", "robust")]
            if None not in pair and pair[1].get("basin", 0) >= questions.ROBUST_BASIN:
                lines.append(
                    f"Under {u:g} N robustness costs "
                    f"{pair[0]['speed [m/s]'] - pair[1]['speed [m/s]']:.3f} m/s "
                    f"({pair[1]['speed [m/s]']:.3f} against {pair[0]['speed [m/s]']:.3f}), "
                    f"and buys a basin share of {pair[1]['basin']:.2f} against "
                    f"{pair[0].get('basin') or 0:.2f}.")
                break
    cheapest = next((r for r in tables.get(2, []) if r.get("speed [m/s]") is not None
                     and str(r.get("point", "")).startswith("least cost")), None)
    if cheapest is not None:
        lines.append(
            f"The cheapest gait at the natural speed ({cheapest['speed_min']:.3f} m/s) has a "
            f"cost of transport of {cheapest['cost of transport']:.4f}, bound by "
            f"{_binds(cheapest) or 'nothing'}.")
    spring = next((r for r in tables.get(3, []) if r.get("drive") == "spring-damper"
                   and r.get("speed [m/s]") is not None), None)
    tracking = _fastest(tables.get(3, []), drive="tracking")
    if spring is not None and tracking is not None:
        lines.append(
            f"The fastest spring-damper walks at {spring['speed [m/s]']:.3f} m/s for "
            f"gravity's cost alone; the tracking drive reaches {tracking['speed [m/s]']:.3f} "
            "m/s with the same mass.")
    lines.extend(_level_ground(tables.get(5, [])))
    return " ".join(lines)


def _level_ground(rows) -> list[str]:
    """Question 5's finding in prose: the fastest level-ground gait found, if any, and the
    energy bound of derive/level_ground.py that admits it or rules it out."""
    lines = []
    walking = _fastest(rows)
    if walking is not None:
        lines.append(
            f"On level ground the Fourier drive walks at {walking['speed [m/s]']:.3f} m/s "
            f"({_period(walking)}basin share "
            f"{walking.get('basin share', 0):.2f}).")
    bound = next((r for r in rows if str(r.get("searched", "")).startswith("bound")), None)
    if bound is not None:
        lines.append(f"The energy bound for level walking: {bound['binds']}.")
    if walking is None and bound is None and rows:
        lines.append(f"Level ground: {rows[0].get('binds', 'no gait found')}.")
    return lines


def _period(row: dict) -> str:
    """A question-5 gait row's period T [s] and its steps (core.quantities' ``period``,
    ``n_steps``) as prose: "period 0.5851 s, 2 steps, "; "" for a row without them as
    numbers (answers of older code kept them as one text cell)."""
    period, steps = row.get(table.column("period")), row.get(table.column("n_steps"))
    if not isinstance(period, float) or not isinstance(steps, int):
        return ""
    return f"period {period:.4g} s, {steps} steps, "


def design_report(found: dict) -> str:
    """The answers ``found`` (answers() or load_answers()) as markdown: a summary of the
    findings, then a section per question, its settings (the function's docstring, its
    constants expanded) and its table (readable; every column is in the JSON)."""
    parts = ["## The design questions", summary(found),
             "Computed by `crw questions` (`make design`: crw_sym.design.questions, with the "
             f"settings each names; answers fingerprint {found['fingerprint']}). `binds` "
             "lists the active constraints with their Lagrange multipliers (what one more "
             "unit of the limit buys, in the objective's unit per the limit's). The "
             "gait's fold is the edge of the gait's existence, where a Floquet multiplier "
             "reaches +1 and the stable gait meets the unstable one; its multiplier is per share "
             "of the varied ranges, and \"unbounded\" where a force limit or lambda2 meets "
             "the fold (such a quantity of the gait's state varies as the square root of "
             "the distance to the fold, so the optimal value falls as the square root of "
             "a margin to it; the other limit's multiplier is then what it buys along the "
             "fold). \"the gait's edge\" "
             "marks an optimum whose KKT residual the active constraints leave above "
             f"{EDGE:g}, with the status that ends a walker started just beyond it "
             "(lift_off: lambda2 reaches zero; lift_off on the fold: it does so where the "
             "gait ends in a cusp between the fold and lambda2 = 0; fell_backward: theta1 "
             "returns through phi - alpha) and why it is no smooth constraint. `at` gives "
             "the varied parameters, `basin` the share of a fixed sample of perturbed "
             "starts that settles on the gait; whether the run from Eq (27) does, the "
             "multipliers' moduli and the other columns are in docs/questions.json."]
    if is_stale(found):
        parts.append(f"**Stale:** these answers were computed by other code (fingerprint "
                     f"{found['fingerprint']}; this code's is {answers_fingerprint()}): run "
                     "`make design` to compute them again.")
    missing = sorted(set(QUESTIONS) - set(found["tables"]))
    if missing:
        parts.append(f"Not answered in these answers: question {', '.join(map(str, missing))} "
                     f"(`crw questions {' '.join(map(str, missing))}` computes them).")
    for number, rows in sorted(found["tables"].items()):
        title, ask = QUESTIONS[number]
        parts += [f"### {number}. {title}", expanded(" ".join((ask.__doc__ or "").split())),
                  markdown_table(readable(rows))]
    return "\n\n".join(parts) + "\n"
