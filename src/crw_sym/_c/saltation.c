/* The Jacobian of one step across its impact; see saltation.h. */
#include "saltation.h"

#include <string.h>

void crw_saltation_step(const double *Phi, const double *f0, const double *fm, const double *D,
                    double *J)
{
    double S[16], M[16], c[4], G[4][4];
    for (int i = 0; i < 4; i++)         /* saltation: I - fm e1^T / (e1 . fm) */
        for (int j = 0; j < 4; j++)
            S[4 * i + j] = (i == j) - (j == 0 ? fm[i] / fm[0] : 0.0);
    for (int i = 0; i < 4; i++)         /* M = D S Phi */
        for (int j = 0; j < 4; j++) {
            double s = 0.0;
            for (int k = 0; k < 4; k++) {
                double sp = 0.0;
                for (int l = 0; l < 4; l++) sp += S[4 * k + l] * Phi[4 * l + j];
                s += D[4 * i + k] * sp;
            }
            M[4 * i + j] = s;
        }
    for (int i = 0; i < 4; i++) {       /* dx+/dt0 = -M f0 */
        double s = 0.0;
        for (int j = 0; j < 4; j++) s += M[4 * i + j] * f0[j];
        c[i] = -s;
    }
    /* z = (x[1], x[2], x[3], t): rows 1..3 of M and c; the time row from dt_i. */
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) G[i][j] = M[4 * (i + 1) + j + 1];
        G[i][3] = c[i + 1];
    }
    double pf = 0.0;
    for (int j = 0; j < 4; j++) pf += Phi[j] * f0[j];
    for (int j = 0; j < 3; j++) G[3][j] = -Phi[j + 1] / fm[0];
    G[3][3] = pf / fm[0];
    memcpy(J, G, sizeof G);
}

void crw_mat4_left_multiply(const double *A, double *B)
{
    double C[16];
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++) {
            double s = 0.0;
            for (int k = 0; k < 4; k++) s += A[4 * i + k] * B[4 * k + j];
            C[4 * i + j] = s;
        }
    memcpy(B, C, sizeof C);
}
