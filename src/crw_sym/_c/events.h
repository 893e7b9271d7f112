/* The events of the hybrid walker as data: one row of the table in events.c per
 * event, with its function of the state, its rate (or none: Brent's method), its
 * direction, whether and how it ends the flow, its tolerance, what it marks in the
 * step record and which events it splits. Located on the dense output of each
 * integrator step by one generic crossing / location / splitting; the impact's reset
 * is crw_impact_reset. Adding an event is one row. */
#ifndef EVENTS_H
#define EVENTS_H

#include "hybrid.h"
#include "plant.h"
#include "stepper.h"

/* The rows. The terminal ones first: at equal times the lower row wins. */
enum {
    EV_IMPACT,      /* theta1 up through phi + alpha: the landing leg touches (the reset) */
    EV_FALL,        /* theta1 down through phi - alpha: falling backward */
    EV_LIFT,        /* lambda2 down through zero: lift-off of the rear tip */
    EV_RAIL,        /* |L_c| up through L_rail/2: the wobbling mass at an end of its rail */
    EV_FORCE,       /* |u| up through u_max: the actuator's limit */
    EV_TW,          /* theta1 up through theta1_w = phi: mid-stance, t_w (Section 4.1) */
    EV_TW_VERTICAL, /* theta1 up through theta1_w_vertical = 0: mid-stance, t_w_vertical */
    EV_TC,          /* L_c-dot up through zero: a minimum of L_c, t_c (Section 4.1) */
    EV_L2MIN,       /* the rate of lambda2 up through zero: a minimum of lambda2 */
    EV_LCD_EXT,     /* L_c-ddot through zero: an extremum of L_c-dot */
    EV_LC_EXT,      /* L_c-dot through zero: an extremum of L_c */
    EV_TH_EXT,      /* theta1-dot through zero: an extremum of theta1 */
    N_EV
};

enum { EV_RESETS = -1 };        /* event_t.ends of the impact */

/* What an event's function and rate read: theta1 and theta1-dot only, the
 * integrator's own; L_c and L_c-dot only, in closed form on the fast path; or all. */
enum { READS_THETA1, READS_L_C, READS_ALL };

/* Where an event is evaluated: the state x and L_d, with what several events share,
 * computed once (the guards on theta1; lambda2 and its rate in compact form). */
typedef struct {
    const double *x, *Ld;
    const plant_t *c;
    int have_guards, have_lambda2;
    double guards[4], lambda2[2];
} event_point_t;

typedef double (*event_fn)(event_point_t *pt);

typedef struct {
    event_fn value;         /* g(x, L_d): the event is a zero of g */
    event_fn rate[2];       /* dg/dt on the general [0] and the fast [1] path: Newton; or
                               NULL: Brent */
    int reads;              /* READS_*: what value and rate need of the state */
    int direction;          /* +1: g up through zero; -1: down; 0: either */
    int ends;               /* 0: the flow goes on; EV_RESETS; or the crw_status it ends with */
    int at_start;           /* terminal also when g is already past zero as a flow starts */
    double tol;             /* [s], the location's tolerance */
    double tol_bare;        /* [s], or 0: tol; the tolerance in a flow whose step nobody
                               records, where an extremum is wanted only for the sign that
                               the events it splits have there (see crw_events_scan) */
    void (*mark)(crw_step_t *step, double t, double g_split);   /* the step record at t;
                               g_split: the value there of the event this one splits */
    unsigned splits;        /* the events (bits) whose pair of zeros inside one integrator
                               step a zero of this one separates: an extremum of theirs */
    int pairs_only;         /* located only where a pair of zeros of a split event can hide */
} event_t;

extern const event_t crw_events[N_EV];

/* The events over one run. live: the events of the current flow, those that can fire (a
 * limit at infinity cannot, nor an event that splits only such), the markers among them
 * only on a flow whose step is recorded; bare and marked: that set without and with the
 * markers; g the values at the last step's end; after crw_events_scan, t[k] is event k's
 * zero in the step or INFINITY, g_split[k] the value there of the event k splits. */
typedef struct {
    unsigned live, bare, marked;
    int marks;                  /* nonzero: live holds the markers (the step is recorded) */
    int n_live, rows[N_EV];     /* the live events, in row order */
    double g[N_EV], t[N_EV], g_split[N_EV];
} events_t;

/* At the start of a run, (x, L_d) at it: the events that can fire, with the markers
 * when marks is nonzero (the run keeps step records) and without. */
void crw_events_init(events_t *ev, const double *x, const double *Ld, const plant_t *c,
                     int marks);

/* At the start of a flow (the run's, or after an impact): its live events, the markers
 * among them when marks is nonzero (its step is recorded: a step nobody keeps locates
 * none), and their values at (x, L_d); the first terminal event already past zero there
 * (at_start), or -1. */
int crw_events_restart(events_t *ev, const double *x, const double *Ld, const plant_t *c,
                       int marks);

/* After an integrator step ending at (x, L_d): every event that crossed in it,
 * located (t[]); returns the first terminal one, or -1. ev->g holds the new values. */
int crw_events_scan(events_t *ev, plant_t *c, stepper_t *s, const double *x, const double *Ld);

/* lambda2 (Section 2.1) at (x, L_d). */
double crw_lambda2_at(const double *x, const double *Ld, const plant_t *c);

/* The impact at t_i (Section 2.2): x put on the guard exactly and reset by Eqs (16),
 * (20), (21) into xp; when the variations run, the step's Jacobian in z (saltation.h)
 * multiplied into jac. */
void crw_impact_reset(stepper_t *s, plant_t *c, double t_i, double *x, const double *Ld,
                  double *jac, double *xp);

#endif /* EVENTS_H */
