/* Forward sensitivities of n steps of the general path in the initial state z0 = (L_c,
 * theta1_d, L_c_d, t) just after an impact and in the parameters (derive/sensitivity.py,
 * generated/crw_sensitivity.h): the run is crw_run's (hybrid.h), its plant augmented
 * with the variational equations (augment.h), so that every event of the table
 * (events.h) ends or resets it as it does the plain run, and its works are the tally's
 * (tally.h). The layout of its arrays is the enum below and, field by field, the table
 * crw_sens_fields, which core/kernel.py reads. */
#ifndef CRW_SENS_H
#define CRW_SENS_H

#include "crw_sensitivity.h"
#include "hybrid.h"

enum {
    CRW_SENS_NC = 4 + CRW_NS,   /* columns of every derivative: z0's four, then p's */
    /* one row of samples[]: x (4), then dx/d(z0, p) (4 x NC, row-major) */
    CRW_SENS_SAMPLE_X = 0,
    CRW_SENS_SAMPLE_DX = 4,
    CRW_SENS_NSAMPLE = 4 + 4 * CRW_SENS_NC,
    /* one row of impacts[]: t_i, x- (4), x+ (4), dt_i/d(z0, p) (NC), dx-/d(z0, p) and
     * dx+/d(z0, p) (4 x NC each, row-major) */
    CRW_SENS_IMPACT_T = 0,
    CRW_SENS_IMPACT_X_MINUS = 1,
    CRW_SENS_IMPACT_X_PLUS = 5,
    CRW_SENS_IMPACT_DT = 9,
    CRW_SENS_IMPACT_DX_MINUS = 9 + CRW_SENS_NC,
    CRW_SENS_IMPACT_DX_PLUS = 9 + 5 * CRW_SENS_NC,
    CRW_SENS_NIMPACT = 9 + 9 * CRW_SENS_NC,
    /* out[]: z_n (4), dz_n/d(z0, p) (4 x NC), the works W, W+, W_abs [J] (3), their
     * d/d(z0, p) (3 x NC) */
    CRW_SENS_OUT_Z = 0,
    CRW_SENS_OUT_DZ = 4,
    CRW_SENS_OUT_WORKS = 4 + 4 * CRW_SENS_NC,
    CRW_SENS_OUT_DWORKS = 7 + 4 * CRW_SENS_NC,
    CRW_SENS_NOUT = 7 + 7 * CRW_SENS_NC,
    CRW_SENS_N_FIELDS = 12
};

/* One field of a row: the array ("sample", "impact" or "out"), its name, its offset in
 * the row and its shape (0 for an absent dimension: shape {0, 0} is a number, {4, 0} a
 * vector of 4, {4, CRW_SENS_NC} a row-major matrix). */
typedef struct { const char *array, *name; int offset, shape[2]; } crw_sens_field_t;
extern const crw_sens_field_t crw_sens_fields[CRW_SENS_N_FIELDS];

/* n steps of the general path from z0 under the drive mode (a crw_mode of mode.h with
 * sensitivities: crw_sens_drives[mode].flow not NULL) with parameters p (layout of
 * crw_model.h), DOP853 at rtol, atol; a step lasts at most t_max_step [s]. Writes
 * out[CRW_SENS_NOUT] once all n steps are made; impacts[n * CRW_SENS_NIMPACT], one row
 * per impact reached; and for the n_samples increasing times t_samples[] within the run,
 * samples[n_samples * CRW_SENS_NSAMPLE] (at an impact instant the state just before it;
 * rows past the run untouched). run as crw_run fills it (its status CRW_T_END once all
 * n steps were made; n_steps the impacts reached; t_final the time of a failure). */
void crw_sensitivity(const double *p, int mode, const double *z0, int n, double rtol,
                     double atol, double t_max_step, const double *t_samples, long n_samples,
                     double *samples, double *impacts, double *out, crw_run_t *run);

#endif /* CRW_SENS_H */
