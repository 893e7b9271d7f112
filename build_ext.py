"""cffi (out-of-line API mode): the generated model, DOP853 and the hybrid driver
compiled into the extension module crw_sym._kernel.  Run by `pip install .`
through setup.py's cffi_modules."""
from pathlib import Path

from cffi import FFI

ROOT = Path(__file__).resolve().parent
C_DIR = ROOT / "src" / "crw_sym" / "_c"
GENERATED = ROOT / "generated"

CDEF = """
typedef struct {
    double t_start, t_impact;
    double theta1_d_minus, theta1_d_plus, L_c_d_minus, L_c_d_plus;
    double t_w;
    double t_c[8];
    int n_tc;
    double lambda2_min;
} crw_step_t;
typedef struct {
    int status;
    double t_final;
    double x_final[4];
    long n_steps, nfev, naccept, nreject;
} crw_run_t;
void crw_run(const double *p, const double *x0, double t0, double t_end,
             double rtol, double atol, long max_steps, crw_step_t *steps, crw_run_t *run);
void crw_closed_loop(const double *x, const double *Ld, const double *p, double *out);
void crw_desired(double t, const double *p, double *out);
void crw_control(const double *x, const double *Ld, const double *p, double *out);
void crw_lambda2(const double *x, double u, const double *p, double *out);
void crw_impact(const double *x, const double *p, double *out);
void crw_energy(const double *x, const double *p, double *out);
"""

ffibuilder = FFI()
ffibuilder.cdef(CDEF)
ffibuilder.set_source(
    "crw_sym._kernel",
    '#include "crw_model.h"\n#include "hybrid.h"\n',
    sources=[str(p.relative_to(ROOT)) for p in
             (GENERATED / "crw_model.c", C_DIR / "dop853.c", C_DIR / "hybrid.c")],
    include_dirs=[str(GENERATED.relative_to(ROOT)), str(C_DIR.relative_to(ROOT))],
    extra_compile_args=["-O2", "-std=c99"],
    libraries=["m"],
)

if __name__ == "__main__":
    ffibuilder.compile(verbose=True)
