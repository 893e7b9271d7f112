/* What drives the wobbling mass, and so what each integration path integrates: the one
 * drive enum of the kernel (the sensitivities' drive table, generated/crw_sensitivity.c,
 * is indexed by it too). */
#ifndef CRW_MODE_H
#define CRW_MODE_H

enum crw_mode {
    CRW_MODE_PASSIVE = 0,       /* u = 0: the passive walker with a free wobbling mass */
    CRW_MODE_TRACKING = 1,      /* u of Eqs (24)-(26); the general path: Eq (10) integrated whole */
    CRW_MODE_TRACKING_EXACT = 2,/* the same u, but with the tracking error e = L_d - L_c in
                                   closed form (e'' + K_D e' + K_P e = 0 between impacts): only
                                   theta1 is integrated, by the Taylor series of the zero
                                   dynamics (taylor.c); nfev counts series */
    CRW_MODE_SPRING = 3,        /* u = -k (L_c - L_0) - c L_c_d, a spring and damper in the rail
                                   (the passive wobbling mass); the general path */
    CRW_MODE_PHASE_RESET = 4,   /* u of Eqs (24)-(25) tracking L_d = A_m sin(2 pi f_c (t - t_r)
                                   + phase_0), restarted (t_r) at every impact and at the start;
                                   the general path */
    CRW_MODE_FOURIER = 5,       /* u of Eqs (24)-(25) tracking L_d = L_0 + sum_k a_k cos(2 pi k
                                   f_c tau) + b_k sin(2 pi k f_c tau), k = 1..3, tau = t - t_r,
                                   restarted as the phase reset is; the general path */
    CRW_N_MODES = 6
};

#endif /* CRW_MODE_H */
