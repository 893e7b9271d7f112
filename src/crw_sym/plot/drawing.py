"""The house format of every figure: a matplotlib Figure made without pyplot (no global
state, no backend chosen here), 300 dpi PNG and vector PDF, legends outside the data,
each file written atomically (files.atomic_output). matplotlib is imported when the first
figure is made: a sweep with every figure up to date never loads it."""
from pathlib import Path

from ..util.files import atomic_output

DPI = 300


def new_figure(width, height):
    """A Figure of ``width`` x ``height`` inches, laid out by matplotlib's constrained
    layout (titles and outside legends are never clipped)."""
    from matplotlib.figure import Figure
    return Figure(figsize=(width, height), layout="constrained")


def legend_below(fig, axes, ncol=4):
    """One legend for the whole figure, below its panels (where no point is), of the
    labelled artists of ``axes`` (each label once)."""
    seen = {}
    for ax in axes:
        for handle, label in zip(*ax.get_legend_handles_labels()):
            seen.setdefault(label, handle)
    if seen:
        fig.legend(seen.values(), seen.keys(), loc="outside lower center", ncol=ncol,
                   fontsize=8, frameon=False)


def drawn(fig, path=None, pdf=False):
    """``fig``, saved first (``save``) when a ``path`` is given: what a figure function
    returns."""
    if path is not None:
        save(fig, path, pdf)
    return fig


def save(fig, path, pdf=False):
    """``fig`` as PNG at DPI to ``path`` and, with ``pdf``, as PDF beside it; returns the
    paths written."""
    path = Path(path)
    written = []
    for target in (path, path.with_suffix(".pdf")) if pdf else (path,):
        with atomic_output(target, name="figure") as tmp:
            fig.savefig(tmp, dpi=DPI)
        written.append(target)
    return written
