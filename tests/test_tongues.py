"""Arnold tongues: fold curves followed in (f_c, phi) bound the brute-force entrainment."""
import numpy as np
import pytest

from crw_sym import Params
from crw_sym.gait.continuation import continue_gait
from crw_sym.gait.orbits import find_gait
from crw_sym.gait.tongues import brute_force, follow_fold


@pytest.fixture(scope="module")
def edges():
    p = Params(f_c=1.6, m_c=0.1)
    branch = continue_gait(find_gait(p), "f_c", stop=2.2)
    folds = [q for q in branch.points if q.kind == "fold"]
    return p, [follow_fold(q, p, "phi", (0.0695, 0.0745)) for q in folds]


def test_the_fold_curves_stay_folds(edges):
    _, curves = edges
    assert len(curves) == 2 and all(len(c.q) > 5 for c in curves)
    from crw_sym.gait.orbits import return_map
    for c in curves:
        for f_c, phi, z in list(zip(c.f_c, c.q, c.z))[::5]:
            zn, J = return_map(Params(m_c=0.1, f_c=f_c, phi=phi), z)
            assert abs(zn[1] - z[1]) < 1e-8
            assert np.min(np.abs(np.linalg.eigvals(J) - 1.0)) < 1e-5


def test_the_1_to_1_cells_of_a_coarse_grid_lie_between_the_fold_curves(edges):
    p, curves = edges
    phis = np.array([0.070, 0.072, 0.074])
    f_cs = np.round(np.arange(1.4, 2.31, 0.05), 3)
    labels = brute_force(p, "phi", f_cs, phis)
    bounds = []
    for phi in phis:
        ends = sorted(float(np.interp(phi, c.q, c.f_c)) for c in curves)
        bounds.append(ends)
    assert bounds[0][0] == pytest.approx(1.4595, abs=2e-3)       # the folds at phi = 0.07
    assert bounds[0][1] == pytest.approx(1.7987, abs=2e-3)
    for j, (lo, hi) in enumerate(bounds):
        inside = (f_cs > lo + 0.03) & (f_cs < hi - 0.01)
        outside = (f_cs < lo - 0.01) | (f_cs > hi + 0.01)
        assert np.all(labels[inside, j] == "1:1"), (phis[j], f_cs[inside], labels[inside, j])
        assert not np.any(labels[outside, j] == "1:1"), (phis[j], f_cs[outside])
        assert inside.sum() >= 3
