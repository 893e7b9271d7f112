"""`crw sweep` as a pipeline of small steps, each in its own layer: every job run into
its store (sweep.engine), exported to CSV (io.export), summarised (sweep.summary), then the
figures drawn (plot.paper)."""
import time
from collections.abc import Iterator, Sequence
from pathlib import Path

from ..core.descriptors import PSI_READING
from ..core.params import Params
from ..io.export import current_rows, sidecar_path, write_csv
from ..io.store import Store, set_aside_if_stale
from ..plot.paper import STORE_FIGURES, draw_everything
from ..sweep import engine
from ..sweep.procedures import Procedure
from ..sweep.summary import format_summary, mass_summary
from ..util.files import check_output


def _check_outputs(jobs, out: Path, figures: bool, pdf: bool) -> None:
    """Refuse, before the first run, a CSV, sidecar or store figure of ``jobs`` in ``out``
    that writing would destroy (files.check_output: a folder or a store of its name)."""
    if not out.is_dir():
        return                  # a folder yet to be made holds nothing to destroy
    for proc, _, _ in jobs:
        store, csv = out / f"{proc.name}.sqlite", out / f"{proc.name}.csv"
        for path, name in ((csv, "csv"), (sidecar_path(csv), "csv sidecar")):
            check_output(path, [store], name=name)
        for name, _, stem, _ in STORE_FIGURES if figures else ():
            for suffix in (".png", ".pdf") if pdf else (".png",):
                if name == proc.name:
                    check_output(out / f"{stem}{suffix}", name="figure")


def sweep_and_report(jobs: Sequence[tuple[Procedure, Params, Sequence[float]]], out: Path, *,
                     rtol: float = engine.RTOL, workers: int | None = None, executor=None,
                     progress: bool = True, set_aside_stale: bool = False,
                     figures: bool = True, pdf: bool = False,
                     psi: str = PSI_READING) -> Iterator[str]:
    """`crw sweep`: each job run into ``out/NAME.sqlite`` and exported to ``out/NAME.csv``
    (unless that CSV holds the store as it is: export.current_rows), its summary per m_c,
    then every figure; yields the report, line by line.

    Parameters
    ----------
    jobs : sequence of (Procedure, Params, masses)
        As procedures.configure returns them.
    out : Path
        The output folder.
    rtol, workers, executor, progress
        As for sweep.engine.run_sweep.
    set_aside_stale : bool
        Rename a store of another code version aside (store.set_aside_if_stale) instead
        of refusing it.
    figures : bool
        Draw the figures of plot.paper.STORE_FIGURES and the model figures.
    pdf : bool
        Also write every figure as PDF.
    psi : str
        The reading of mid-stance Figs 7 and 11 draw psi with (descriptors.MID_STANCE).

    Raises
    ------
    ProcedureError, StoreError
        As sweep.engine.run_sweep.
    OutputError
        Before the first run: a CSV, sidecar or figure that writing would destroy.
    """
    _check_outputs(jobs, out, figures, pdf)
    t0 = time.perf_counter()
    for proc, base, masses in jobs:
        path = out / f"{proc.name}.sqlite"
        aside = set_aside_stale and set_aside_if_stale(path)
        if aside:
            yield f"{path} was made by another code version: set aside as {aside}"
        computed = engine.run_sweep(proc, path, masses=masses, base=base, rtol=rtol,
                                    workers=workers, executor=executor, progress=progress)
        with Store(path) as store:
            csv = out / f"{proc.name}.csv"
            rows = current_rows(store, csv)
            if rows is None:
                rows = write_csv(store, csv)
            runs, steps = store.runs(), store.steps()
        yield (f"procedure {proc.name}: {computed} runs computed, {len(runs)} in {path}, "
               f"{rows} rows in {out / f'{proc.name}.csv'}")
        for m_c in dict.fromkeys(masses):
            yield format_summary(proc.name, proc.varied, mass_summary(runs, steps, m_c))
    t_sweep = time.perf_counter() - t0
    if figures:
        files = draw_everything(out, pdf, [proc.name for proc, _, _ in jobs], psi)
        yield f"figures: {', '.join(files) or 'none changed'} in {out}"
    yield f"sweep {t_sweep:.1f} s, with figures {time.perf_counter() - t0:.1f} s"
