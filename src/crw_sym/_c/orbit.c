/* The return map and its Jacobian; see orbit.h. The run itself is crw_run's
 * (hybrid.c), on either path, with the variational equations and the saltation of
 * saltation.h at every impact. */
#include <math.h>
#include <string.h>
#include "crw_model.h"
#include "hybrid.h"
#include "mode.h"
#include "orbit.h"
#include "status.h"

void crw_return_map(const double *p, int mode, const double *z0, int n, double rtol,
                    double atol, double t_max_step, int with_jacobian, crw_map_t *out)
{
    double theta1[2];
    crw_impact_posture(p, theta1);
    const double x0[4] = { theta1[1], z0[0], z0[1], z0[2] };   /* just after an impact */
    crw_run_t run;
    memset(out, 0, sizeof *out);
    for (int i = 0; i < 4; i++) out->jac[5 * i] = 1.0;
    memcpy(out->z, z0, sizeof out->z);
    const crw_options_t o = { .mode = mode, .t0 = z0[3], .t_end = INFINITY,
                              .t_record = z0[3], .rtol = rtol, .atol = atol, .max_steps = n,
                              .t_max_step = t_max_step };
    crw_run(p, x0, &o, NULL, NULL, with_jacobian ? out->jac : NULL, &run);
    out->status = run.status == CRW_STEP_LIMIT ? CRW_T_END : run.status;   /* all n made */
    out->n_done = (int)run.n_steps;
    if (out->n_done > 0) {
        out->z[0] = run.last.L_c_impact;       /* continuous across the impact (Eq 21) */
        out->z[1] = run.last.theta1_d_plus;
        out->z[2] = run.last.L_c_d_plus;
        out->z[3] = run.last.t_impact;
    }
    out->nfev = run.nfev;
}
