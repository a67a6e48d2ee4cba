/* GENERATED FILE - DO NOT EDIT. Made by scara-sym 0.1.0 from the robot file scara_tutorial.toml
   (sha256 83f5c3d9050677e25697dec227a688c1da46d4c819998f0e5d3ffee4027c8f44). Regenerate with: scara-sym derive */
/* Self-test of the embedded C of robot 'scara_tutorial': calls every function on the states of
   scara_tutorial_test_vectors.h and compares each output with the Python-side value:
   |C - Python| <= SCARA_TUTORIAL_SELFTEST_TOL * (largest |entry| of that output). Also checks the work-size
   constants against CasADi's _work functions. Prints a summary; exit status 0 when all agree.
       cc -std=c99 -O2 scara_tutorial_selftest.c scara_tutorial_embedded.c -lm -o selftest && ./selftest */
#include <math.h>
#include <stdio.h>

#include "scara_tutorial_embedded.h"
#include "scara_tutorial_test_vectors.h"

#ifndef SCARA_TUTORIAL_SELFTEST_TOL
#define SCARA_TUTORIAL_SELFTEST_TOL 1e-12
#endif

typedef struct {
  long values;     /* entries compared */
  long failures;   /* entries out of tolerance, failed calls, wrong work sizes */
  double worst;    /* largest relative difference */
} tally;

static void load(const double *src, SCARA_TUTORIAL_REAL *dst, int n) {
  int k;
  for (k = 0; k < n; ++k) dst[k] = (SCARA_TUTORIAL_REAL)src[k];
}

static void call_ok(tally *t, const char *fn, int state, int status) {
  if (status != 0) {
    printf("FAIL %s, state %d: returned %d\n", fn, state, status);
    t->failures++;
  }
}

static void check(tally *t, const char *what, int state, const SCARA_TUTORIAL_REAL *got, const double *want, int n) {
  double scale = 0.0;
  int k;
  for (k = 0; k < n; ++k) {
    if (fabs(want[k]) > scale) scale = fabs(want[k]);
  }
  for (k = 0; k < n; ++k) {
    double d = fabs((double)got[k] - want[k]);
    double rel = scale > 0.0 ? d / scale : d;
    t->values++;
    if (!(rel <= SCARA_TUTORIAL_SELFTEST_TOL)) {
      if (t->failures < 20) {
        printf("FAIL %s, state %d, entry %d: C %.17g, Python %.17g (relative difference %.3g)\n",
               what, state, k, (double)got[k], want[k], rel);
      }
      t->failures++;
    }
    if (rel > t->worst || rel != rel) t->worst = rel;
  }
}

static void sizes(tally *t, const char *fn, int (*work)(SCARA_TUTORIAL_INT *, SCARA_TUTORIAL_INT *, SCARA_TUTORIAL_INT *, SCARA_TUTORIAL_INT *),
                  long arg, long res, long iw, long w) {
  SCARA_TUTORIAL_INT a = -1, r = -1, i = -1, v = -1;
  work(&a, &r, &i, &v);
  if ((long)a != arg || (long)r != res || (long)i != iw || (long)v != w) {
    printf("FAIL %s: work sizes %ld %ld %ld %ld, the header says %ld %ld %ld %ld\n", fn,
           (long)a, (long)r, (long)i, (long)v, arg, res, iw, w);
    t->failures++;
  }
}

int main(void) {
  tally t = {0, 0, 0.0};
  int s;

  /* fk */
  sizes(&t, "scara_tutorial_fk", scara_tutorial_fk_work, SCARA_TUTORIAL_FK_SZ_ARG, SCARA_TUTORIAL_FK_SZ_RES, SCARA_TUTORIAL_FK_SZ_IW, SCARA_TUTORIAL_FK_SZ_W);
  for (s = 0; s < SCARA_TUTORIAL_TV_COUNT; ++s) {
    SCARA_TUTORIAL_REAL in_q[4], out_T[16];
    load(scara_tutorial_tv_in_q[s], in_q, 4);
    call_ok(&t, "scara_tutorial_fk_eval", s, scara_tutorial_fk_eval(in_q, out_T));
    check(&t, "fk T", s, out_T, scara_tutorial_tv_fk_T[s], 16);
  }

  /* link_frames */
  sizes(&t, "scara_tutorial_link_frames", scara_tutorial_link_frames_work, SCARA_TUTORIAL_LINK_FRAMES_SZ_ARG, SCARA_TUTORIAL_LINK_FRAMES_SZ_RES, SCARA_TUTORIAL_LINK_FRAMES_SZ_IW, SCARA_TUTORIAL_LINK_FRAMES_SZ_W);
  for (s = 0; s < SCARA_TUTORIAL_TV_COUNT; ++s) {
    SCARA_TUTORIAL_REAL in_q[4], out_T0[16], out_T1[16], out_T2[16], out_T3[16], out_T4[16];
    load(scara_tutorial_tv_in_q[s], in_q, 4);
    call_ok(&t, "scara_tutorial_link_frames_eval", s, scara_tutorial_link_frames_eval(in_q, out_T0, out_T1, out_T2, out_T3, out_T4));
    check(&t, "link_frames T0", s, out_T0, scara_tutorial_tv_link_frames_T0[s], 16);
    check(&t, "link_frames T1", s, out_T1, scara_tutorial_tv_link_frames_T1[s], 16);
    check(&t, "link_frames T2", s, out_T2, scara_tutorial_tv_link_frames_T2[s], 16);
    check(&t, "link_frames T3", s, out_T3, scara_tutorial_tv_link_frames_T3[s], 16);
    check(&t, "link_frames T4", s, out_T4, scara_tutorial_tv_link_frames_T4[s], 16);
  }

  /* jacobian */
  sizes(&t, "scara_tutorial_jacobian", scara_tutorial_jacobian_work, SCARA_TUTORIAL_JACOBIAN_SZ_ARG, SCARA_TUTORIAL_JACOBIAN_SZ_RES, SCARA_TUTORIAL_JACOBIAN_SZ_IW, SCARA_TUTORIAL_JACOBIAN_SZ_W);
  for (s = 0; s < SCARA_TUTORIAL_TV_COUNT; ++s) {
    SCARA_TUTORIAL_REAL in_q[4], out_J[24];
    load(scara_tutorial_tv_in_q[s], in_q, 4);
    call_ok(&t, "scara_tutorial_jacobian_eval", s, scara_tutorial_jacobian_eval(in_q, out_J));
    check(&t, "jacobian J", s, out_J, scara_tutorial_tv_jacobian_J[s], 24);
  }

  /* mass_matrix */
  sizes(&t, "scara_tutorial_mass_matrix", scara_tutorial_mass_matrix_work, SCARA_TUTORIAL_MASS_MATRIX_SZ_ARG, SCARA_TUTORIAL_MASS_MATRIX_SZ_RES, SCARA_TUTORIAL_MASS_MATRIX_SZ_IW, SCARA_TUTORIAL_MASS_MATRIX_SZ_W);
  for (s = 0; s < SCARA_TUTORIAL_TV_COUNT; ++s) {
    SCARA_TUTORIAL_REAL in_q[4], out_M[16];
    load(scara_tutorial_tv_in_q[s], in_q, 4);
    call_ok(&t, "scara_tutorial_mass_matrix_eval", s, scara_tutorial_mass_matrix_eval(in_q, out_M));
    check(&t, "mass_matrix M", s, out_M, scara_tutorial_tv_mass_matrix_M[s], 16);
  }

  /* coriolis */
  sizes(&t, "scara_tutorial_coriolis", scara_tutorial_coriolis_work, SCARA_TUTORIAL_CORIOLIS_SZ_ARG, SCARA_TUTORIAL_CORIOLIS_SZ_RES, SCARA_TUTORIAL_CORIOLIS_SZ_IW, SCARA_TUTORIAL_CORIOLIS_SZ_W);
  for (s = 0; s < SCARA_TUTORIAL_TV_COUNT; ++s) {
    SCARA_TUTORIAL_REAL in_q[4], in_qd[4], out_C[16];
    load(scara_tutorial_tv_in_q[s], in_q, 4);
    load(scara_tutorial_tv_in_qd[s], in_qd, 4);
    call_ok(&t, "scara_tutorial_coriolis_eval", s, scara_tutorial_coriolis_eval(in_q, in_qd, out_C));
    check(&t, "coriolis C", s, out_C, scara_tutorial_tv_coriolis_C[s], 16);
  }

  /* gravity_torque */
  sizes(&t, "scara_tutorial_gravity_torque", scara_tutorial_gravity_torque_work, SCARA_TUTORIAL_GRAVITY_TORQUE_SZ_ARG, SCARA_TUTORIAL_GRAVITY_TORQUE_SZ_RES, SCARA_TUTORIAL_GRAVITY_TORQUE_SZ_IW, SCARA_TUTORIAL_GRAVITY_TORQUE_SZ_W);
  for (s = 0; s < SCARA_TUTORIAL_TV_COUNT; ++s) {
    SCARA_TUTORIAL_REAL in_q[4], out_G[4];
    load(scara_tutorial_tv_in_q[s], in_q, 4);
    call_ok(&t, "scara_tutorial_gravity_torque_eval", s, scara_tutorial_gravity_torque_eval(in_q, out_G));
    check(&t, "gravity_torque G", s, out_G, scara_tutorial_tv_gravity_torque_G[s], 4);
  }

  /* friction_torque */
  sizes(&t, "scara_tutorial_friction_torque", scara_tutorial_friction_torque_work, SCARA_TUTORIAL_FRICTION_TORQUE_SZ_ARG, SCARA_TUTORIAL_FRICTION_TORQUE_SZ_RES, SCARA_TUTORIAL_FRICTION_TORQUE_SZ_IW, SCARA_TUTORIAL_FRICTION_TORQUE_SZ_W);
  for (s = 0; s < SCARA_TUTORIAL_TV_COUNT; ++s) {
    SCARA_TUTORIAL_REAL in_qd[4], out_F[4];
    load(scara_tutorial_tv_in_qd[s], in_qd, 4);
    call_ok(&t, "scara_tutorial_friction_torque_eval", s, scara_tutorial_friction_torque_eval(in_qd, out_F));
    check(&t, "friction_torque F", s, out_F, scara_tutorial_tv_friction_torque_F[s], 4);
  }

  /* inverse_dynamics */
  sizes(&t, "scara_tutorial_inverse_dynamics", scara_tutorial_inverse_dynamics_work, SCARA_TUTORIAL_INVERSE_DYNAMICS_SZ_ARG, SCARA_TUTORIAL_INVERSE_DYNAMICS_SZ_RES, SCARA_TUTORIAL_INVERSE_DYNAMICS_SZ_IW, SCARA_TUTORIAL_INVERSE_DYNAMICS_SZ_W);
  for (s = 0; s < SCARA_TUTORIAL_TV_COUNT; ++s) {
    SCARA_TUTORIAL_REAL in_q[4], in_qd[4], in_qdd[4], out_tau[4];
    load(scara_tutorial_tv_in_q[s], in_q, 4);
    load(scara_tutorial_tv_in_qd[s], in_qd, 4);
    load(scara_tutorial_tv_in_qdd[s], in_qdd, 4);
    call_ok(&t, "scara_tutorial_inverse_dynamics_eval", s, scara_tutorial_inverse_dynamics_eval(in_q, in_qd, in_qdd, out_tau));
    check(&t, "inverse_dynamics tau", s, out_tau, scara_tutorial_tv_inverse_dynamics_tau[s], 4);
  }

  /* forward_dynamics */
  sizes(&t, "scara_tutorial_forward_dynamics", scara_tutorial_forward_dynamics_work, SCARA_TUTORIAL_FORWARD_DYNAMICS_SZ_ARG, SCARA_TUTORIAL_FORWARD_DYNAMICS_SZ_RES, SCARA_TUTORIAL_FORWARD_DYNAMICS_SZ_IW, SCARA_TUTORIAL_FORWARD_DYNAMICS_SZ_W);
  for (s = 0; s < SCARA_TUTORIAL_TV_COUNT; ++s) {
    SCARA_TUTORIAL_REAL in_q[4], in_qd[4], in_tau[4], out_qdd[4];
    load(scara_tutorial_tv_in_q[s], in_q, 4);
    load(scara_tutorial_tv_in_qd[s], in_qd, 4);
    load(scara_tutorial_tv_in_tau[s], in_tau, 4);
    call_ok(&t, "scara_tutorial_forward_dynamics_eval", s, scara_tutorial_forward_dynamics_eval(in_q, in_qd, in_tau, out_qdd));
    check(&t, "forward_dynamics qdd", s, out_qdd, scara_tutorial_tv_forward_dynamics_qdd[s], 4);
  }

  /* kinetic_energy */
  sizes(&t, "scara_tutorial_kinetic_energy", scara_tutorial_kinetic_energy_work, SCARA_TUTORIAL_KINETIC_ENERGY_SZ_ARG, SCARA_TUTORIAL_KINETIC_ENERGY_SZ_RES, SCARA_TUTORIAL_KINETIC_ENERGY_SZ_IW, SCARA_TUTORIAL_KINETIC_ENERGY_SZ_W);
  for (s = 0; s < SCARA_TUTORIAL_TV_COUNT; ++s) {
    SCARA_TUTORIAL_REAL in_q[4], in_qd[4], out_KE[1];
    load(scara_tutorial_tv_in_q[s], in_q, 4);
    load(scara_tutorial_tv_in_qd[s], in_qd, 4);
    call_ok(&t, "scara_tutorial_kinetic_energy_eval", s, scara_tutorial_kinetic_energy_eval(in_q, in_qd, out_KE));
    check(&t, "kinetic_energy KE", s, out_KE, scara_tutorial_tv_kinetic_energy_KE[s], 1);
  }

  /* potential_energy */
  sizes(&t, "scara_tutorial_potential_energy", scara_tutorial_potential_energy_work, SCARA_TUTORIAL_POTENTIAL_ENERGY_SZ_ARG, SCARA_TUTORIAL_POTENTIAL_ENERGY_SZ_RES, SCARA_TUTORIAL_POTENTIAL_ENERGY_SZ_IW, SCARA_TUTORIAL_POTENTIAL_ENERGY_SZ_W);
  for (s = 0; s < SCARA_TUTORIAL_TV_COUNT; ++s) {
    SCARA_TUTORIAL_REAL in_q[4], out_PE[1];
    load(scara_tutorial_tv_in_q[s], in_q, 4);
    call_ok(&t, "scara_tutorial_potential_energy_eval", s, scara_tutorial_potential_energy_eval(in_q, out_PE));
    check(&t, "potential_energy PE", s, out_PE, scara_tutorial_tv_potential_energy_PE[s], 1);
  }

  /* regressor */
  sizes(&t, "scara_tutorial_regressor", scara_tutorial_regressor_work, SCARA_TUTORIAL_REGRESSOR_SZ_ARG, SCARA_TUTORIAL_REGRESSOR_SZ_RES, SCARA_TUTORIAL_REGRESSOR_SZ_IW, SCARA_TUTORIAL_REGRESSOR_SZ_W);
  for (s = 0; s < SCARA_TUTORIAL_TV_COUNT; ++s) {
    SCARA_TUTORIAL_REAL in_q[4], in_qd[4], in_qdd[4], out_Y[224];
    load(scara_tutorial_tv_in_q[s], in_q, 4);
    load(scara_tutorial_tv_in_qd[s], in_qd, 4);
    load(scara_tutorial_tv_in_qdd[s], in_qdd, 4);
    call_ok(&t, "scara_tutorial_regressor_eval", s, scara_tutorial_regressor_eval(in_q, in_qd, in_qdd, out_Y));
    check(&t, "regressor Y", s, out_Y, scara_tutorial_tv_regressor_Y[s], 224);
  }

  /* base_regressor */
  sizes(&t, "scara_tutorial_base_regressor", scara_tutorial_base_regressor_work, SCARA_TUTORIAL_BASE_REGRESSOR_SZ_ARG, SCARA_TUTORIAL_BASE_REGRESSOR_SZ_RES, SCARA_TUTORIAL_BASE_REGRESSOR_SZ_IW, SCARA_TUTORIAL_BASE_REGRESSOR_SZ_W);
  for (s = 0; s < SCARA_TUTORIAL_TV_COUNT; ++s) {
    SCARA_TUTORIAL_REAL in_q[4], in_qd[4], in_qdd[4], out_Yb[88];
    load(scara_tutorial_tv_in_q[s], in_q, 4);
    load(scara_tutorial_tv_in_qd[s], in_qd, 4);
    load(scara_tutorial_tv_in_qdd[s], in_qdd, 4);
    call_ok(&t, "scara_tutorial_base_regressor_eval", s, scara_tutorial_base_regressor_eval(in_q, in_qd, in_qdd, out_Yb));
    check(&t, "base_regressor Yb", s, out_Yb, scara_tutorial_tv_base_regressor_Yb[s], 88);
  }

  /* ik */
  sizes(&t, "scara_tutorial_ik", scara_tutorial_ik_work, SCARA_TUTORIAL_IK_SZ_ARG, SCARA_TUTORIAL_IK_SZ_RES, SCARA_TUTORIAL_IK_SZ_IW, SCARA_TUTORIAL_IK_SZ_W);
  for (s = 0; s < SCARA_TUTORIAL_TV_COUNT; ++s) {
    SCARA_TUTORIAL_REAL in_pose[4], out_q[8], out_c[1], out_r[1];
    load(scara_tutorial_tv_in_pose[s], in_pose, 4);
    call_ok(&t, "scara_tutorial_ik_eval", s, scara_tutorial_ik_eval(in_pose, out_q, out_c, out_r));
    check(&t, "ik q", s, out_q, scara_tutorial_tv_ik_q[s], 8);
    check(&t, "ik c", s, out_c, scara_tutorial_tv_ik_c[s], 1);
    check(&t, "ik r", s, out_r, scara_tutorial_tv_ik_r[s], 1);
  }

  printf("scara_tutorial selftest: 14 functions x %d states, %ld values, worst relative difference %.3g "
         "(tolerance %.3g): %s\n", SCARA_TUTORIAL_TV_COUNT, t.values, t.worst, (double)SCARA_TUTORIAL_SELFTEST_TOL,
         t.failures ? "FAIL" : "PASS");
  return t.failures ? 1 : 0;
}
