/* The return map of the gait: from just after one impact to just after the
 * n-th next, in the coordinates z = (L_c, theta1_d, L_c_d, t) of the state
 * just after an impact (theta1+ = phi - alpha always, Eq 21) and its time;
 * with its Jacobian from the variational equations (of Eq 10 closed by Eqs 24-26,
 * or of the zero dynamics under exact tracking), and the saltation at every impact. */
#ifndef CRW_ORBIT_H
#define CRW_ORBIT_H

typedef struct {
    int status;                 /* a crw_status (status.h): CRW_T_END when all n steps were made */
    int n_done;                 /* impacts reached */
    double z[4];                /* after the last impact reached */
    double jac[16];             /* dz/dz0, row-major, over the impacts reached */
    long nfev;
} crw_map_t;

/* P^n(z0) for parameters p (layout of crw_model.h) under u of Eqs (24)-(26), on the
 * path mode selects (a crw_mode of mode.h: CRW_MODE_TRACKING, the general path, Eq 10
 * integrated whole; CRW_MODE_TRACKING_EXACT, the fast path) at tolerances rtol, atol;
 * the Jacobian is integrated alongside when with_jacobian is nonzero. A step may last
 * at most t_max_step seconds (else status CRW_STEP_TIME). */
void crw_return_map(const double *p, int mode, const double *z0, int n, double rtol,
                    double atol, double t_max_step, int with_jacobian, crw_map_t *out);

#endif /* CRW_ORBIT_H */
