"""
One run and its figure
======================

One run of Table 1's walker at f_c = 3 Hz (Section 3, Fig 4) and a figure of it:
theta1 and L_c against time, with the impacts marked.

::

    python examples/run_and_figure.py [OUT_FOLDER]
"""
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")                   # a script drawing to a file: no display needed
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from crw_sym import Params, simulate

out = Path(sys.argv[1] if len(sys.argv) > 1 else "examples_out")
out.mkdir(exist_ok=True)
p = Params(f_c=3.0)
t = np.linspace(0.0, 5.0, 2001)
run = simulate(p, 5.0, t_samples=t)
print(run, run.message)
fig, (top, bottom) = plt.subplots(2, 1, sharex=True, figsize=(7, 5), layout="constrained")
top.plot(t, run.sample("theta1"))
top.set_ylabel(r"$\theta_1$ [rad]")
bottom.plot(t, run.sample("L_c"), label="$L_c$")
bottom.plot(t, [p.desired(tk)[0] for tk in t], "--", label="$L_d$ (Eq 26)")
bottom.set_ylabel("[m]")
bottom.set_xlabel("t [s]")
bottom.legend(loc="upper right")
for ax in (top, bottom):
    for ti in run.steps["t_impact"]:
        ax.axvline(ti, color="0.8", lw=0.5, zorder=0)
fig.savefig(out / "run_f_c_3.png", dpi=150)
print(f"step periods {run.T[-3:]} s (1/f_c = {1 / p.f_c:.4f} s); figure in {out}")
