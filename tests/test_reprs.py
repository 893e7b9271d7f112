"""Every result object prints in under a kilobyte at the prompt, with its full content
in its attributes; a gradient is keyed by parameter."""
import dataclasses

import numpy as np
import pytest

from crw_sym import (
    Params,
    continue_gait,
    design,
    find_gait,
    gait_efficiency,
    gait_sensitivity,
    simulate,
)
from crw_sym.util.reprs import MAX_REPR


@pytest.fixture(scope="module")
def gait():
    return find_gait(Params(f_c=2.5))


@pytest.fixture(scope="module")
def results(gait):
    vary = {"f_c": (2.0, 3.2)}
    return {"Run": simulate(Params(f_c=3.0), 30.0, t_record=20.0), "Gait": gait,
            "Sensitivity": gait_sensitivity(gait), "Efficiency": gait_efficiency(gait),
            "Branch": continue_gait(gait, "f_c", stop=2.7),
            "Optimum": design.optimize("speed", vary, constraints={"u_max": 56.0}, grid=4),
            "Front": design.pareto(vary, speeds=3, grid=4)}


@pytest.mark.parametrize("kind", ["Run", "Gait", "Sensitivity", "Efficiency", "Branch",
                                  "Optimum", "Front"])
def test_a_results_repr_is_under_a_kilobyte_and_names_its_kind(results, kind):
    text = repr(results[kind])
    assert text.startswith(f"{kind}(") and len(text) <= MAX_REPR


def test_the_full_content_is_in_the_attributes(results):
    best = results["Optimum"]
    assert set(dataclasses.asdict(best)) >= {"x", "gait", "efficiency", "multipliers"}
    assert best.gait.z.shape == (4,) and len(results["Branch"].points) > 1


def test_a_gradient_is_keyed_by_parameter_name(results):
    s = results["Sensitivity"]
    g = s.gradient("u_peak")
    assert list(g) == list(s.parameters) and "f_c" in g
    np.testing.assert_array_equal(list(g.values()), s.gradients["u_peak"])
