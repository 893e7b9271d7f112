"""The answers of the design questions (crw_sym.design.questions): computed, saved as JSON with a
fingerprint of the code that computed them, read back, and rendered as the markdown of
docs/results.md's design section. Only the questions' code decides the numbers
(SOURCES); this module only carries and shows them.
"""
import json
import time
from pathlib import Path

from ..core import kernel
from ..io.jsonable import plain
from ..util.files import atomic_output
from ..util.fingerprint import code_digest
from .questions import QUESTIONS


def _escape(text: str) -> str:
    return text.replace("|", "\\|")


def _cell(value) -> str:
    if value is None:
        return "-"
    if isinstance(value, float):
        return f"{value:.4g}"
    return str(value)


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
           "crw_sym.design.grid", "crw_sym.design.kkt", "crw_sym.design.problem",
           "crw_sym.design.reach", "crw_sym.design.front", "crw_sym.core.efficiency",
           "crw_sym.gait.efficiency", "crw_sym.gait.sensitivity", "crw_sym.gait.orbits",
           "crw_sym.core.simulate", "crw_sym.core.params", "crw_sym.core.descriptors",
           "crw_sym.gait.continuation")


def answers_fingerprint() -> str:
    """A hash of the kernel (CODE_VERSION) and of the code of SOURCES (util.fingerprint:
    docstrings and comments left out)."""
    return code_digest(SOURCES, kernel.CODE_VERSION)[:16]


def answers(questions=tuple(QUESTIONS), workers=None, progress=None) -> dict:
    """The tables of ``questions`` (numbers of QUESTIONS), computed now:
    {"fingerprint": answers_fingerprint(), "tables": {number: rows}}. ``progress(number,
    seconds)`` is called after each question."""
    tables = {}
    for number in questions:
        start = time.perf_counter()
        tables[int(number)] = QUESTIONS[int(number)][1](workers=workers)
        if progress is not None:
            progress(int(number), time.perf_counter() - start)
    return {"fingerprint": answers_fingerprint(), "tables": tables}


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
    """Answers saved by save_answers (as_saved)."""
    found = json.loads(Path(path).read_text())
    found["tables"] = {int(k): v for k, v in found["tables"].items()}
    return found


def design_report(found: dict) -> str:
    """The answers ``found`` (answers() or load_answers()) as markdown: a section per
    question, its settings (the function's docstring) and its table."""
    parts = ["## The design questions (issue 14)",
             "Computed by `crw questions` (`make design`: crw_sym.design.questions, with the "
             f"settings each names; answers fingerprint {found['fingerprint']}). `binds` "
             "lists the active constraints with their Lagrange multipliers (what one more "
             "unit of the limit buys); \"the gait's edge\" marks an optimum that the active "
             "constraints do not explain, where the gait ceases to exist, with the status "
             "that ends a walker started on it just beyond (lift_off: lambda2 reaches zero; "
             "fell_backward: theta1 returns through phi - alpha); `from Eq (27)` whether "
             "the run from Eq (27) settles on the gait, `basin` the share of a fixed "
             "sample of perturbed starts that does."]
    for number, rows in sorted(found["tables"].items()):
        title, ask = QUESTIONS[number]
        parts += [f"### {number}. {title}", " ".join((ask.__doc__ or "").split()),
                  markdown_table(rows)]
    return "\n\n".join(parts) + "\n"
