/* How a run ends: the statuses, and the one table of their names and messages (hybrid.c),
 * which core/kernel.py reads. */
#ifndef CRW_STATUS_H
#define CRW_STATUS_H

enum crw_status {
    CRW_T_END = 0,              /* reached t_end walking */
    CRW_FELL_BACKWARD = 1,      /* theta1 back to phi - alpha: the barrier was not passed */
    CRW_LIFT_OFF = 2,           /* lambda2 <= 0: the unilateral constraint is violated */
    CRW_STEP_LIMIT = 3,         /* max_steps steps recorded before t_end */
    CRW_NONFINITE = 4,          /* a non-finite state appeared */
    CRW_UNDERFLOW = 5,          /* the step size underflowed */
    CRW_STEP_TIME = 6,          /* a step lasted longer than t_max_step */
    CRW_RAIL_LIMIT = 7,         /* the wobbling mass reached an end of its rail, |L_c| = L_rail/2 */
    CRW_FORCE_LIMIT = 8,        /* the control asked for more than the actuator's |u| = u_max */
    CRW_N_STATUS = 9
};

/* Each status's name ("walking", "fell_backward", ...) and what it means, by its code. */
typedef struct { const char *name, *message; } crw_status_text_t;
extern const crw_status_text_t crw_status_texts[CRW_N_STATUS];

#endif /* CRW_STATUS_H */
