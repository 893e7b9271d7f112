"""
A custom sweep as a table
=========================

A custom sweep (procedure A over a few f_c for m_c = 1 kg), its store read back as a
table (a pandas DataFrame).

::

    python examples/sweep_to_dataframe.py [OUT_FOLDER]
"""
import sys
from pathlib import Path

from crw_sym import read_sweep
from crw_sym.sweep.engine import run_sweep
from crw_sym.sweep.procedures import procedure

out = Path(sys.argv[1] if len(sys.argv) > 1 else "examples_out")
out.mkdir(exist_ok=True)
grid = procedure("A", start=2.2, stop=3.0, step=0.2, t_transient=100.0, n_steps=10)
computed = run_sweep(grid, out / "A_custom.sqlite", masses=(1.0,), progress=False)
print(f"{computed} runs computed into {out / 'A_custom.sqlite'}")
table = read_sweep(out / "A_custom.sqlite")
print(table.groupby("f_c")["f_w"].mean())
