/* The Jacobian of one step of the return map, across its impact.
 *
 * Between impacts the state x = (theta1, L_c, theta1_d, L_c_d) and the
 * fundamental matrix Phi = dx(t)/dx(t0) obey x' = f(t, x), Phi' = A Phi with
 * A = df/dx. A start later by dt0 gives dx(t) = -Phi f(t0, x0) dt0. The impact
 * time t_i solves theta1 = phi + alpha, so dt_i = -e1.dx(t_i) / e1.f(t_i-) (the
 * saltation), and the reset of Eqs (16), (20), (21) maps the variation through its
 * Jacobian D: dx+ = D (dx(t_i) + f(t_i-) dt_i). In the coordinates
 * z = (L_c, theta1_d, L_c_d, t) of the state just after an impact. */
#ifndef SALTATION_H
#define SALTATION_H

/* J (row-major 4x4) = dz(after the impact)/dz(step start), from Phi at t_i,
 * f0 = f(t0, x0), fm = f(t_i-, x-) and D = dx+/dx-. */
void crw_saltation_step(const double *Phi, const double *f0, const double *fm, const double *D,
                    double *J);

/* B = A B for row-major 4x4 matrices (steps composed; also the variations, Phi' = A Phi). */
void crw_mat4_left_multiply(const double *A, double *B);

#endif /* SALTATION_H */
