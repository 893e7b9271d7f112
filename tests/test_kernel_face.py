"""crw_sym.core.kernel, the one face of the compiled kernel: the only importer of _kernel, with
the layouts read from the kernel itself."""
import ast
import dataclasses
import math
import pathlib

import numpy as np
import pytest

import crw_sym
from crw_sym import Params
from crw_sym.core import kernel
from crw_sym.core.params import DRIVES
from crw_sym.core.simulate import MESSAGES

PACKAGE = pathlib.Path(crw_sym.__file__).parent


def imports_of_the_compiled_kernel(path):
    """True if the module at ``path`` imports crw_sym._kernel (or names from it), by any
    absolute or relative import."""
    package = ["crw_sym", *path.relative_to(PACKAGE).parent.parts]
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom):
            base = package[:len(package) - node.level + 1] if node.level else []
            target = ".".join([*base, *([node.module] if node.module else [])])
            if target == "crw_sym._kernel" or (
                    target == "crw_sym" and any(a.name == "_kernel" for a in node.names)):
                return True
        if isinstance(node, ast.Import) and any(a.name == "crw_sym._kernel" for a in node.names):
            return True
    return False


def test_exactly_one_module_imports_the_compiled_kernel():
    """The whole package, every subpackage searched."""
    importers = [p.relative_to(PACKAGE).as_posix() for p in sorted(PACKAGE.rglob("*.py"))
                 if imports_of_the_compiled_kernel(p)]
    assert importers == ["core/kernel.py"]


def test_the_step_records_are_read_at_the_c_structs_own_offsets():
    """Each field of crw_step_t, written through cffi, reads back through STEP_DTYPE."""
    ffi = kernel.ffi
    step = ffi.new("crw_step_t *")
    names = kernel.STEP_DTYPE.names
    for k, name in enumerate(names):
        if name == "t_c":
            for i in range(len(step.t_c)):
                step.t_c[i] = 100.0 + i
        else:
            setattr(step, name, k + 1)
    record = np.frombuffer(ffi.buffer(step), dtype=kernel.STEP_DTYPE)[0]
    assert kernel.STEP_DTYPE.itemsize == ffi.sizeof("crw_step_t")
    for k, name in enumerate(names):
        want = 100.0 + np.arange(len(step.t_c)) if name == "t_c" else k + 1
        np.testing.assert_array_equal(record[name], want, err_msg=name)


def test_every_status_of_the_kernel_has_a_distinct_name_and_a_message():
    """Each code of enum crw_status (status.h) has its row of crw_status_texts, which
    STATUS and simulate.MESSAGES read."""
    codes = {code for code, name in kernel.ffi.typeof("enum crw_status").elements.items()
             if name != "CRW_N_STATUS"}
    assert codes == set(kernel.STATUS) == set(range(kernel.lib.CRW_N_STATUS))
    names = list(kernel.STATUS.values())
    assert len(set(names)) == len(names) == len(MESSAGES)
    assert set(names) == set(MESSAGES) and all(MESSAGES.values())
    assert kernel.STATUS[kernel.lib.CRW_T_END] == "walking"
    assert kernel.STATUS[kernel.lib.CRW_FELL_BACKWARD] == "fell_backward"


def test_the_drives_are_one_enum_from_derive_to_params():
    """derive/sensitivity.py's drives index the generated table by their crw_mode (mode.h):
    each name is a mode of the same name, with its resets flag; Params.drive takes exactly
    those names."""
    from derive import sensitivity
    assert kernel.SENSITIVITY_DRIVE == {d.name: kernel.MODE[d.name] for d in sensitivity.DRIVES}
    assert kernel.SENSITIVITY_RESETS == {d.name for d in sensitivity.DRIVES if d.resets}
    assert tuple(kernel.SENSITIVITY_DRIVE) == DRIVES
    assert set(kernel.MODE.values()) == set(range(kernel.lib.CRW_N_MODES))
    for name, code in kernel.MODE.items():
        has = kernel.lib.crw_sens_drives[code].flow != kernel.ffi.NULL
        assert has == (name in kernel.SENSITIVITY_DRIVE), name


def test_the_sensitivity_layout_tiles_each_row_and_names_the_result_s_fields():
    """crw_sens_fields (sensitivity.h): each array's fields, in offset order, cover its row
    exactly once; KernelSensitivity's arrays are those fields, by name."""
    names = []
    for array, fields in kernel.SENSITIVITY_LAYOUT.items():
        end = 0
        for name, (offset, shape) in sorted(fields.items(), key=lambda f: f[1][0]):
            assert offset == end, (array, name)
            end += int(np.prod(shape))
            names.append(name)
        assert end == kernel.SENSITIVITY_ROW[array], array
    arrays = {f.name for f in dataclasses.fields(kernel.KernelSensitivity)} - {
        "status", "n_done", "t_final", "nfev"}
    assert sorted(names) == sorted(arrays)


def test_the_parameter_array_holds_each_parameter_at_its_index():
    p = Params(m1=0.7, m3=1.1, m_c=0.3, L=0.2, L3=0.25, phi=0.05, A_m=0.02, K_D=90.0,
               K_P=2000.0, g=9.8, legs=6, f_c=2.5, L_rail=0.4, k=30.0, c=0.5, L_0=0.01,
               phase_0=0.3, a1=0.001, a2=0.002, a3=0.003, b1=-0.001, b2=-0.002, b3=-0.003)
    a = p.kernel_array()
    assert sorted(kernel.PARAMETER_INDEX.values()) == list(range(len(a)))
    want = {"m_w": 2 * 0.7 + 1.1, "m_c": 0.3, "L": 0.2, "L3": 0.25, "g": 9.8, "phi": 0.05,
            "alpha": math.pi / 6, "A_m": 0.02, "f_c": 2.5, "K_P": 2000.0, "K_D": 90.0,
            "L_rail": 0.4, "u_max": math.inf, "k": 30.0, "c": 0.5, "L_0": 0.01, "phase_0": 0.3,
            "a1": 0.001, "a2": 0.002, "a3": 0.003, "b1": -0.001, "b2": -0.002, "b3": -0.003}
    assert {name: a[i] for name, i in kernel.PARAMETER_INDEX.items()} == want


@pytest.mark.parametrize("alpha, beta", [(0.0, 1.0), (0.3, 0.01), (0.7, 100.0)])
def test_the_impact_with_any_alpha_gives_R_of_eq_22(alpha, beta):
    """Eq (22) in closed form, R = (cos 2 alpha + beta cos^2 alpha) / (1 + beta cos^2 alpha),
    through an alpha that no number of legs gives (kernel_array's override)."""
    p = Params(m1=0.25, m3=0.5, m_c=beta).kernel_array(alpha=alpha)       # m_w = 1
    x_plus = kernel.impact(p, np.array([0.07 + alpha, 0.0, 1.0, 0.0]))
    c2 = math.cos(alpha) ** 2
    assert x_plus[2] == pytest.approx((math.cos(2 * alpha) + beta * c2) / (1 + beta * c2),
                                      rel=1e-14)
    assert x_plus[0] == pytest.approx(0.07 - alpha, abs=1e-15)          # Eq (21)


def test_the_figure_modules_leave_the_matplotlib_backend_alone(tmp_path):
    """Importing the figures does not force Agg (it would break inline plots)."""
    import subprocess
    import sys
    code = ("import matplotlib; matplotlib.use('svg'); import crw_sym.plot.paper, "
            "crw_sym.plot.gaits; print(matplotlib.get_backend())")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, cwd=tmp_path)
    assert out.stdout.strip() == "svg"
