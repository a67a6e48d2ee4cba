/* GENERATED FILE - DO NOT EDIT. Made by scara-sym 0.1.0 from the robot file scara_tutorial.toml
   (sha256 83f5c3d9050677e25697dec227a688c1da46d4c819998f0e5d3ffee4027c8f44). Regenerate with: scara-sym derive */
/* Robot 'scara_tutorial': CasADi 3.8.2's code of each Function (options in
   derive/c_writer.py, EMBEDDED_OPTIONS), then the wrappers documented in scara_tutorial_embedded.h. */
#include <math.h>

#include "scara_tutorial_embedded.h"

#define casadi_real SCARA_TUTORIAL_REAL
#define casadi_int SCARA_TUTORIAL_INT

const SCARA_TUTORIAL_REAL scara_tutorial_qlim[4][2] = {
  {-3.141592653589793, 3.141592653589793}, {-3.141592653589793, 3.141592653589793}, {0.0, 0.2},
  {-3.141592653589793, 3.141592653589793}
};

/* the functions CasADi's code exports (documented ones in scara_tutorial_embedded.h) */
void scara_tutorial_embedded__casadi_version(int* major, int* minor, int* patch);
int scara_tutorial_embedded__casadi_int_size(void);
int scara_tutorial_embedded__casadi_real_size(void);
int scara_tutorial_fk(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem);
int scara_tutorial_fk_checkout(void);
void scara_tutorial_fk_release(int mem);
void scara_tutorial_fk_incref(void);
void scara_tutorial_fk_decref(void);
casadi_int scara_tutorial_fk_n_in(void);
casadi_int scara_tutorial_fk_n_out(void);
casadi_real scara_tutorial_fk_default_in(casadi_int i);
const char* scara_tutorial_fk_name_in(casadi_int i);
const char* scara_tutorial_fk_name_out(casadi_int i);
const casadi_int* scara_tutorial_fk_sparsity_in(casadi_int i);
const casadi_int* scara_tutorial_fk_sparsity_out(casadi_int i);
int scara_tutorial_fk_work(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w);
int scara_tutorial_fk_work_bytes(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w);
int scara_tutorial_link_frames(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem);
int scara_tutorial_link_frames_checkout(void);
void scara_tutorial_link_frames_release(int mem);
void scara_tutorial_link_frames_incref(void);
void scara_tutorial_link_frames_decref(void);
casadi_int scara_tutorial_link_frames_n_in(void);
casadi_int scara_tutorial_link_frames_n_out(void);
casadi_real scara_tutorial_link_frames_default_in(casadi_int i);
const char* scara_tutorial_link_frames_name_in(casadi_int i);
const char* scara_tutorial_link_frames_name_out(casadi_int i);
const casadi_int* scara_tutorial_link_frames_sparsity_in(casadi_int i);
const casadi_int* scara_tutorial_link_frames_sparsity_out(casadi_int i);
int scara_tutorial_link_frames_work(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w);
int scara_tutorial_link_frames_work_bytes(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w);
int scara_tutorial_jacobian(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem);
int scara_tutorial_jacobian_checkout(void);
void scara_tutorial_jacobian_release(int mem);
void scara_tutorial_jacobian_incref(void);
void scara_tutorial_jacobian_decref(void);
casadi_int scara_tutorial_jacobian_n_in(void);
casadi_int scara_tutorial_jacobian_n_out(void);
casadi_real scara_tutorial_jacobian_default_in(casadi_int i);
const char* scara_tutorial_jacobian_name_in(casadi_int i);
const char* scara_tutorial_jacobian_name_out(casadi_int i);
const casadi_int* scara_tutorial_jacobian_sparsity_in(casadi_int i);
const casadi_int* scara_tutorial_jacobian_sparsity_out(casadi_int i);
int scara_tutorial_jacobian_work(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w);
int scara_tutorial_jacobian_work_bytes(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w);
int scara_tutorial_mass_matrix(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem);
int scara_tutorial_mass_matrix_checkout(void);
void scara_tutorial_mass_matrix_release(int mem);
void scara_tutorial_mass_matrix_incref(void);
void scara_tutorial_mass_matrix_decref(void);
casadi_int scara_tutorial_mass_matrix_n_in(void);
casadi_int scara_tutorial_mass_matrix_n_out(void);
casadi_real scara_tutorial_mass_matrix_default_in(casadi_int i);
const char* scara_tutorial_mass_matrix_name_in(casadi_int i);
const char* scara_tutorial_mass_matrix_name_out(casadi_int i);
const casadi_int* scara_tutorial_mass_matrix_sparsity_in(casadi_int i);
const casadi_int* scara_tutorial_mass_matrix_sparsity_out(casadi_int i);
int scara_tutorial_mass_matrix_work(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w);
int scara_tutorial_mass_matrix_work_bytes(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w);
int scara_tutorial_coriolis(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem);
int scara_tutorial_coriolis_checkout(void);
void scara_tutorial_coriolis_release(int mem);
void scara_tutorial_coriolis_incref(void);
void scara_tutorial_coriolis_decref(void);
casadi_int scara_tutorial_coriolis_n_in(void);
casadi_int scara_tutorial_coriolis_n_out(void);
casadi_real scara_tutorial_coriolis_default_in(casadi_int i);
const char* scara_tutorial_coriolis_name_in(casadi_int i);
const char* scara_tutorial_coriolis_name_out(casadi_int i);
const casadi_int* scara_tutorial_coriolis_sparsity_in(casadi_int i);
const casadi_int* scara_tutorial_coriolis_sparsity_out(casadi_int i);
int scara_tutorial_coriolis_work(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w);
int scara_tutorial_coriolis_work_bytes(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w);
int scara_tutorial_gravity_torque(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem);
int scara_tutorial_gravity_torque_checkout(void);
void scara_tutorial_gravity_torque_release(int mem);
void scara_tutorial_gravity_torque_incref(void);
void scara_tutorial_gravity_torque_decref(void);
casadi_int scara_tutorial_gravity_torque_n_in(void);
casadi_int scara_tutorial_gravity_torque_n_out(void);
casadi_real scara_tutorial_gravity_torque_default_in(casadi_int i);
const char* scara_tutorial_gravity_torque_name_in(casadi_int i);
const char* scara_tutorial_gravity_torque_name_out(casadi_int i);
const casadi_int* scara_tutorial_gravity_torque_sparsity_in(casadi_int i);
const casadi_int* scara_tutorial_gravity_torque_sparsity_out(casadi_int i);
int scara_tutorial_gravity_torque_work(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w);
int scara_tutorial_gravity_torque_work_bytes(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w);
int scara_tutorial_friction_torque(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem);
int scara_tutorial_friction_torque_checkout(void);
void scara_tutorial_friction_torque_release(int mem);
void scara_tutorial_friction_torque_incref(void);
void scara_tutorial_friction_torque_decref(void);
casadi_int scara_tutorial_friction_torque_n_in(void);
casadi_int scara_tutorial_friction_torque_n_out(void);
casadi_real scara_tutorial_friction_torque_default_in(casadi_int i);
const char* scara_tutorial_friction_torque_name_in(casadi_int i);
const char* scara_tutorial_friction_torque_name_out(casadi_int i);
const casadi_int* scara_tutorial_friction_torque_sparsity_in(casadi_int i);
const casadi_int* scara_tutorial_friction_torque_sparsity_out(casadi_int i);
int scara_tutorial_friction_torque_work(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w);
int scara_tutorial_friction_torque_work_bytes(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w);
int scara_tutorial_inverse_dynamics(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem);
int scara_tutorial_inverse_dynamics_checkout(void);
void scara_tutorial_inverse_dynamics_release(int mem);
void scara_tutorial_inverse_dynamics_incref(void);
void scara_tutorial_inverse_dynamics_decref(void);
casadi_int scara_tutorial_inverse_dynamics_n_in(void);
casadi_int scara_tutorial_inverse_dynamics_n_out(void);
casadi_real scara_tutorial_inverse_dynamics_default_in(casadi_int i);
const char* scara_tutorial_inverse_dynamics_name_in(casadi_int i);
const char* scara_tutorial_inverse_dynamics_name_out(casadi_int i);
const casadi_int* scara_tutorial_inverse_dynamics_sparsity_in(casadi_int i);
const casadi_int* scara_tutorial_inverse_dynamics_sparsity_out(casadi_int i);
int scara_tutorial_inverse_dynamics_work(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w);
int scara_tutorial_inverse_dynamics_work_bytes(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w);
int scara_tutorial_forward_dynamics(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem);
int scara_tutorial_forward_dynamics_checkout(void);
void scara_tutorial_forward_dynamics_release(int mem);
void scara_tutorial_forward_dynamics_incref(void);
void scara_tutorial_forward_dynamics_decref(void);
casadi_int scara_tutorial_forward_dynamics_n_in(void);
casadi_int scara_tutorial_forward_dynamics_n_out(void);
casadi_real scara_tutorial_forward_dynamics_default_in(casadi_int i);
const char* scara_tutorial_forward_dynamics_name_in(casadi_int i);
const char* scara_tutorial_forward_dynamics_name_out(casadi_int i);
const casadi_int* scara_tutorial_forward_dynamics_sparsity_in(casadi_int i);
const casadi_int* scara_tutorial_forward_dynamics_sparsity_out(casadi_int i);
int scara_tutorial_forward_dynamics_work(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w);
int scara_tutorial_forward_dynamics_work_bytes(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w);
int scara_tutorial_kinetic_energy(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem);
int scara_tutorial_kinetic_energy_checkout(void);
void scara_tutorial_kinetic_energy_release(int mem);
void scara_tutorial_kinetic_energy_incref(void);
void scara_tutorial_kinetic_energy_decref(void);
casadi_int scara_tutorial_kinetic_energy_n_in(void);
casadi_int scara_tutorial_kinetic_energy_n_out(void);
casadi_real scara_tutorial_kinetic_energy_default_in(casadi_int i);
const char* scara_tutorial_kinetic_energy_name_in(casadi_int i);
const char* scara_tutorial_kinetic_energy_name_out(casadi_int i);
const casadi_int* scara_tutorial_kinetic_energy_sparsity_in(casadi_int i);
const casadi_int* scara_tutorial_kinetic_energy_sparsity_out(casadi_int i);
int scara_tutorial_kinetic_energy_work(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w);
int scara_tutorial_kinetic_energy_work_bytes(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w);
int scara_tutorial_potential_energy(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem);
int scara_tutorial_potential_energy_checkout(void);
void scara_tutorial_potential_energy_release(int mem);
void scara_tutorial_potential_energy_incref(void);
void scara_tutorial_potential_energy_decref(void);
casadi_int scara_tutorial_potential_energy_n_in(void);
casadi_int scara_tutorial_potential_energy_n_out(void);
casadi_real scara_tutorial_potential_energy_default_in(casadi_int i);
const char* scara_tutorial_potential_energy_name_in(casadi_int i);
const char* scara_tutorial_potential_energy_name_out(casadi_int i);
const casadi_int* scara_tutorial_potential_energy_sparsity_in(casadi_int i);
const casadi_int* scara_tutorial_potential_energy_sparsity_out(casadi_int i);
int scara_tutorial_potential_energy_work(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w);
int scara_tutorial_potential_energy_work_bytes(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w);
int scara_tutorial_regressor(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem);
int scara_tutorial_regressor_checkout(void);
void scara_tutorial_regressor_release(int mem);
void scara_tutorial_regressor_incref(void);
void scara_tutorial_regressor_decref(void);
casadi_int scara_tutorial_regressor_n_in(void);
casadi_int scara_tutorial_regressor_n_out(void);
casadi_real scara_tutorial_regressor_default_in(casadi_int i);
const char* scara_tutorial_regressor_name_in(casadi_int i);
const char* scara_tutorial_regressor_name_out(casadi_int i);
const casadi_int* scara_tutorial_regressor_sparsity_in(casadi_int i);
const casadi_int* scara_tutorial_regressor_sparsity_out(casadi_int i);
int scara_tutorial_regressor_work(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w);
int scara_tutorial_regressor_work_bytes(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w);
int scara_tutorial_base_regressor(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem);
int scara_tutorial_base_regressor_checkout(void);
void scara_tutorial_base_regressor_release(int mem);
void scara_tutorial_base_regressor_incref(void);
void scara_tutorial_base_regressor_decref(void);
casadi_int scara_tutorial_base_regressor_n_in(void);
casadi_int scara_tutorial_base_regressor_n_out(void);
casadi_real scara_tutorial_base_regressor_default_in(casadi_int i);
const char* scara_tutorial_base_regressor_name_in(casadi_int i);
const char* scara_tutorial_base_regressor_name_out(casadi_int i);
const casadi_int* scara_tutorial_base_regressor_sparsity_in(casadi_int i);
const casadi_int* scara_tutorial_base_regressor_sparsity_out(casadi_int i);
int scara_tutorial_base_regressor_work(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w);
int scara_tutorial_base_regressor_work_bytes(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w);
int scara_tutorial_ik(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem);
int scara_tutorial_ik_checkout(void);
void scara_tutorial_ik_release(int mem);
void scara_tutorial_ik_incref(void);
void scara_tutorial_ik_decref(void);
casadi_int scara_tutorial_ik_n_in(void);
casadi_int scara_tutorial_ik_n_out(void);
casadi_real scara_tutorial_ik_default_in(casadi_int i);
const char* scara_tutorial_ik_name_in(casadi_int i);
const char* scara_tutorial_ik_name_out(casadi_int i);
const casadi_int* scara_tutorial_ik_sparsity_in(casadi_int i);
const casadi_int* scara_tutorial_ik_sparsity_out(casadi_int i);
int scara_tutorial_ik_work(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w);
int scara_tutorial_ik_work_bytes(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w);

/* ==== CasADi's code ==== */
/* How to prefix internal symbols */
#ifdef CASADI_CODEGEN_PREFIX
  #define CASADI_NAMESPACE_CONCAT(NS, ID) _CASADI_NAMESPACE_CONCAT(NS, ID)
  #define _CASADI_NAMESPACE_CONCAT(NS, ID) NS ## ID
  #define CASADI_PREFIX(ID) CASADI_NAMESPACE_CONCAT(CODEGEN_PREFIX, ID)
#else
  #define CASADI_PREFIX(ID) scara_tutorial_embedded__ ## ID
#endif

#include <math.h>

#ifndef casadi_real
#define casadi_real double
#endif

#ifndef casadi_int
#define casadi_int int
#endif

/* Add prefix to internal symbols */
#define casadi_f0 CASADI_PREFIX(f0)
#define casadi_f1 CASADI_PREFIX(f1)
#define casadi_f10 CASADI_PREFIX(f10)
#define casadi_f11 CASADI_PREFIX(f11)
#define casadi_f12 CASADI_PREFIX(f12)
#define casadi_f13 CASADI_PREFIX(f13)
#define casadi_f2 CASADI_PREFIX(f2)
#define casadi_f3 CASADI_PREFIX(f3)
#define casadi_f4 CASADI_PREFIX(f4)
#define casadi_f5 CASADI_PREFIX(f5)
#define casadi_f6 CASADI_PREFIX(f6)
#define casadi_f7 CASADI_PREFIX(f7)
#define casadi_f8 CASADI_PREFIX(f8)
#define casadi_f9 CASADI_PREFIX(f9)
#define casadi_fmax CASADI_PREFIX(fmax)
#define casadi_fmin CASADI_PREFIX(fmin)
#define casadi_s0 CASADI_PREFIX(s0)
#define casadi_s1 CASADI_PREFIX(s1)
#define casadi_s2 CASADI_PREFIX(s2)
#define casadi_s3 CASADI_PREFIX(s3)
#define casadi_s4 CASADI_PREFIX(s4)
#define casadi_s5 CASADI_PREFIX(s5)
#define casadi_s6 CASADI_PREFIX(s6)
#define casadi_sq CASADI_PREFIX(sq)

static casadi_real casadi_sq(casadi_real x) { return x*x;}

static casadi_real casadi_fmin(casadi_real x, casadi_real y) {
/* Pre-c99 compatibility */
#if __STDC_VERSION__ < 199901L
  return x<y ? x : y;
#else
  return fmin(x, y);
#endif
}

static casadi_real casadi_fmax(casadi_real x, casadi_real y) {
/* Pre-c99 compatibility */
#if __STDC_VERSION__ < 199901L
  return x>y ? x : y;
#else
  return fmax(x, y);
#endif
}

/* Configuration this file was compiled with */
void scara_tutorial_embedded__casadi_version(int* major, int* minor, int* patch) {
  *major = 3;
  *minor = 8;
  *patch = 2;
}
int scara_tutorial_embedded__casadi_int_size(void) { return (int) sizeof(casadi_int); }
int scara_tutorial_embedded__casadi_real_size(void) { return (int) sizeof(casadi_real); }

static const casadi_int casadi_s0[3] = {4, 1, 1};
static const casadi_int casadi_s1[3] = {4, 4, 1};
static const casadi_int casadi_s2[3] = {6, 4, 1};
static const casadi_int casadi_s3[3] = {1, 1, 1};
static const casadi_int casadi_s4[3] = {4, 56, 1};
static const casadi_int casadi_s5[3] = {4, 22, 1};
static const casadi_int casadi_s6[3] = {4, 2, 1};

/* scara_tutorial_fk:(q[4])->(T[4x4]) */
static int casadi_f0(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem) {
  (void)arg; (void)res; (void)iw; (void)w; (void)mem;
  casadi_real a0, a1, a2, a3, a4, a5, a6;
  a0=arg[0]? arg[0][0] : 0;
  a1=arg[0]? arg[0][1] : 0;
  a1=(a0+a1);
  a2=arg[0]? arg[0][3] : 0;
  a2=(a1+a2);
  a3=cos(a2);
  if (res[0]!=0) res[0][0]=a3;
  a2=sin(a2);
  if (res[0]!=0) res[0][1]=a2;
  a4=0.;
  if (res[0]!=0) res[0][2]=a4;
  if (res[0]!=0) res[0][3]=a4;
  a2=(-a2);
  if (res[0]!=0) res[0][4]=a2;
  if (res[0]!=0) res[0][5]=a3;
  if (res[0]!=0) res[0][6]=a4;
  if (res[0]!=0) res[0][7]=a4;
  if (res[0]!=0) res[0][8]=a4;
  if (res[0]!=0) res[0][9]=a4;
  a3=1.;
  if (res[0]!=0) res[0][10]=a3;
  if (res[0]!=0) res[0][11]=a4;
  a4=2.5000000000000000e-01;
  a2=cos(a0);
  a2=(a4*a2);
  a5=2.0000000000000001e-01;
  a6=cos(a1);
  a6=(a5*a6);
  a2=(a2+a6);
  if (res[0]!=0) res[0][12]=a2;
  a0=sin(a0);
  a4=(a4*a0);
  a1=sin(a1);
  a5=(a5*a1);
  a4=(a4+a5);
  if (res[0]!=0) res[0][13]=a4;
  a4=4.0000000000000002e-01;
  a5=arg[0]? arg[0][2] : 0;
  a4=(a4+a5);
  if (res[0]!=0) res[0][14]=a4;
  if (res[0]!=0) res[0][15]=a3;
  return 0;
}

int scara_tutorial_fk(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem){
  return casadi_f0(arg, res, iw, w, mem);
}

int scara_tutorial_fk_checkout(void) {
  return 0;
}

void scara_tutorial_fk_release(int mem) {
  (void)mem;
}

void scara_tutorial_fk_incref(void) {
}

void scara_tutorial_fk_decref(void) {
}

casadi_int scara_tutorial_fk_n_in(void) { return 1;}

casadi_int scara_tutorial_fk_n_out(void) { return 1;}

casadi_real scara_tutorial_fk_default_in(casadi_int i) {
  switch (i) {
    default: return 0;
  }
}

const char* scara_tutorial_fk_name_in(casadi_int i) {
  switch (i) {
    case 0: return "q";
    default: return 0;
  }
}

const char* scara_tutorial_fk_name_out(casadi_int i) {
  switch (i) {
    case 0: return "T";
    default: return 0;
  }
}

const casadi_int* scara_tutorial_fk_sparsity_in(casadi_int i) {
  switch (i) {
    case 0: return casadi_s0;
    default: return 0;
  }
}

const casadi_int* scara_tutorial_fk_sparsity_out(casadi_int i) {
  switch (i) {
    case 0: return casadi_s1;
    default: return 0;
  }
}

int scara_tutorial_fk_work(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w) {
  if (sz_arg) *sz_arg = 1;
  if (sz_res) *sz_res = 1;
  if (sz_iw) *sz_iw = 0;
  if (sz_w) *sz_w = 0;
  return 0;
}

int scara_tutorial_fk_work_bytes(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w) {
  if (sz_arg) *sz_arg = 1*sizeof(const casadi_real*);
  if (sz_res) *sz_res = 1*sizeof(casadi_real*);
  if (sz_iw) *sz_iw = 0*sizeof(casadi_int);
  if (sz_w) *sz_w = 0*sizeof(casadi_real);
  return 0;
}

/* scara_tutorial_link_frames:(q[4])->(T0[4x4],T1[4x4],T2[4x4],T3[4x4],T4[4x4]) */
static int casadi_f1(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem) {
  (void)arg; (void)res; (void)iw; (void)w; (void)mem;
  casadi_real a0, a1, a2, a3, a4, a5, a6, a7, a8, a9;
  a0=1.;
  if (res[0]!=0) res[0][0]=a0;
  a1=0.;
  if (res[0]!=0) res[0][1]=a1;
  if (res[0]!=0) res[0][2]=a1;
  if (res[0]!=0) res[0][3]=a1;
  if (res[0]!=0) res[0][4]=a1;
  if (res[0]!=0) res[0][5]=a0;
  if (res[0]!=0) res[0][6]=a1;
  if (res[0]!=0) res[0][7]=a1;
  if (res[0]!=0) res[0][8]=a1;
  if (res[0]!=0) res[0][9]=a1;
  if (res[0]!=0) res[0][10]=a0;
  if (res[0]!=0) res[0][11]=a1;
  if (res[0]!=0) res[0][12]=a1;
  if (res[0]!=0) res[0][13]=a1;
  if (res[0]!=0) res[0][14]=a1;
  if (res[0]!=0) res[0][15]=a0;
  a2=arg[0]? arg[0][0] : 0;
  a3=cos(a2);
  if (res[1]!=0) res[1][0]=a3;
  a4=sin(a2);
  if (res[1]!=0) res[1][1]=a4;
  if (res[1]!=0) res[1][2]=a1;
  if (res[1]!=0) res[1][3]=a1;
  a5=(-a4);
  if (res[1]!=0) res[1][4]=a5;
  if (res[1]!=0) res[1][5]=a3;
  if (res[1]!=0) res[1][6]=a1;
  if (res[1]!=0) res[1][7]=a1;
  if (res[1]!=0) res[1][8]=a1;
  if (res[1]!=0) res[1][9]=a1;
  if (res[1]!=0) res[1][10]=a0;
  if (res[1]!=0) res[1][11]=a1;
  if (res[1]!=0) res[1][12]=a1;
  if (res[1]!=0) res[1][13]=a1;
  a5=2.9999999999999999e-01;
  if (res[1]!=0) res[1][14]=a5;
  if (res[1]!=0) res[1][15]=a0;
  a6=arg[0]? arg[0][1] : 0;
  a2=(a2+a6);
  a6=cos(a2);
  if (res[2]!=0) res[2][0]=a6;
  a7=sin(a2);
  if (res[2]!=0) res[2][1]=a7;
  if (res[2]!=0) res[2][2]=a1;
  if (res[2]!=0) res[2][3]=a1;
  a8=(-a7);
  if (res[2]!=0) res[2][4]=a8;
  if (res[2]!=0) res[2][5]=a6;
  if (res[2]!=0) res[2][6]=a1;
  if (res[2]!=0) res[2][7]=a1;
  if (res[2]!=0) res[2][8]=a1;
  if (res[2]!=0) res[2][9]=a1;
  if (res[2]!=0) res[2][10]=a0;
  if (res[2]!=0) res[2][11]=a1;
  a9=2.5000000000000000e-01;
  a3=(a9*a3);
  if (res[2]!=0) res[2][12]=a3;
  a9=(a9*a4);
  if (res[2]!=0) res[2][13]=a9;
  if (res[2]!=0) res[2][14]=a5;
  if (res[2]!=0) res[2][15]=a0;
  if (res[3]!=0) res[3][0]=a6;
  if (res[3]!=0) res[3][1]=a7;
  if (res[3]!=0) res[3][2]=a1;
  if (res[3]!=0) res[3][3]=a1;
  if (res[3]!=0) res[3][4]=a8;
  if (res[3]!=0) res[3][5]=a6;
  if (res[3]!=0) res[3][6]=a1;
  if (res[3]!=0) res[3][7]=a1;
  if (res[3]!=0) res[3][8]=a1;
  if (res[3]!=0) res[3][9]=a1;
  if (res[3]!=0) res[3][10]=a0;
  if (res[3]!=0) res[3][11]=a1;
  a8=2.0000000000000001e-01;
  a6=(a8*a6);
  a3=(a3+a6);
  if (res[3]!=0) res[3][12]=a3;
  a8=(a8*a7);
  a9=(a9+a8);
  if (res[3]!=0) res[3][13]=a9;
  a8=arg[0]? arg[0][2] : 0;
  a5=(a5+a8);
  if (res[3]!=0) res[3][14]=a5;
  if (res[3]!=0) res[3][15]=a0;
  a8=arg[0]? arg[0][3] : 0;
  a2=(a2+a8);
  a8=cos(a2);
  if (res[4]!=0) res[4][0]=a8;
  a2=sin(a2);
  if (res[4]!=0) res[4][1]=a2;
  if (res[4]!=0) res[4][2]=a1;
  if (res[4]!=0) res[4][3]=a1;
  a2=(-a2);
  if (res[4]!=0) res[4][4]=a2;
  if (res[4]!=0) res[4][5]=a8;
  if (res[4]!=0) res[4][6]=a1;
  if (res[4]!=0) res[4][7]=a1;
  if (res[4]!=0) res[4][8]=a1;
  if (res[4]!=0) res[4][9]=a1;
  if (res[4]!=0) res[4][10]=a0;
  if (res[4]!=0) res[4][11]=a1;
  if (res[4]!=0) res[4][12]=a3;
  if (res[4]!=0) res[4][13]=a9;
  a9=1.0000000000000001e-01;
  a5=(a5+a9);
  if (res[4]!=0) res[4][14]=a5;
  if (res[4]!=0) res[4][15]=a0;
  return 0;
}

int scara_tutorial_link_frames(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem){
  return casadi_f1(arg, res, iw, w, mem);
}

int scara_tutorial_link_frames_checkout(void) {
  return 0;
}

void scara_tutorial_link_frames_release(int mem) {
  (void)mem;
}

void scara_tutorial_link_frames_incref(void) {
}

void scara_tutorial_link_frames_decref(void) {
}

casadi_int scara_tutorial_link_frames_n_in(void) { return 1;}

casadi_int scara_tutorial_link_frames_n_out(void) { return 5;}

casadi_real scara_tutorial_link_frames_default_in(casadi_int i) {
  switch (i) {
    default: return 0;
  }
}

const char* scara_tutorial_link_frames_name_in(casadi_int i) {
  switch (i) {
    case 0: return "q";
    default: return 0;
  }
}

const char* scara_tutorial_link_frames_name_out(casadi_int i) {
  switch (i) {
    case 0: return "T0";
    case 1: return "T1";
    case 2: return "T2";
    case 3: return "T3";
    case 4: return "T4";
    default: return 0;
  }
}

const casadi_int* scara_tutorial_link_frames_sparsity_in(casadi_int i) {
  switch (i) {
    case 0: return casadi_s0;
    default: return 0;
  }
}

const casadi_int* scara_tutorial_link_frames_sparsity_out(casadi_int i) {
  switch (i) {
    case 0: return casadi_s1;
    case 1: return casadi_s1;
    case 2: return casadi_s1;
    case 3: return casadi_s1;
    case 4: return casadi_s1;
    default: return 0;
  }
}

int scara_tutorial_link_frames_work(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w) {
  if (sz_arg) *sz_arg = 1;
  if (sz_res) *sz_res = 5;
  if (sz_iw) *sz_iw = 0;
  if (sz_w) *sz_w = 0;
  return 0;
}

int scara_tutorial_link_frames_work_bytes(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w) {
  if (sz_arg) *sz_arg = 1*sizeof(const casadi_real*);
  if (sz_res) *sz_res = 5*sizeof(casadi_real*);
  if (sz_iw) *sz_iw = 0*sizeof(casadi_int);
  if (sz_w) *sz_w = 0*sizeof(casadi_real);
  return 0;
}

/* scara_tutorial_jacobian:(q[4])->(J[6x4]) */
static int casadi_f2(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem) {
  (void)arg; (void)res; (void)iw; (void)w; (void)mem;
  casadi_real a0, a1, a2, a3, a4, a5;
  a0=2.0000000000000001e-01;
  a1=arg[0]? arg[0][0] : 0;
  a2=arg[0]? arg[0][1] : 0;
  a2=(a1+a2);
  a3=sin(a2);
  a3=(a0*a3);
  a4=2.5000000000000000e-01;
  a5=sin(a1);
  a5=(a4*a5);
  a5=(a3+a5);
  a5=(-a5);
  if (res[0]!=0) res[0][0]=a5;
  a2=cos(a2);
  a0=(a0*a2);
  a1=cos(a1);
  a4=(a4*a1);
  a4=(a0+a4);
  if (res[0]!=0) res[0][1]=a4;
  a4=0.;
  if (res[0]!=0) res[0][2]=a4;
  if (res[0]!=0) res[0][3]=a4;
  if (res[0]!=0) res[0][4]=a4;
  a1=1.;
  if (res[0]!=0) res[0][5]=a1;
  a3=(-a3);
  if (res[0]!=0) res[0][6]=a3;
  if (res[0]!=0) res[0][7]=a0;
  if (res[0]!=0) res[0][8]=a4;
  if (res[0]!=0) res[0][9]=a4;
  if (res[0]!=0) res[0][10]=a4;
  if (res[0]!=0) res[0][11]=a1;
  if (res[0]!=0) res[0][12]=a4;
  if (res[0]!=0) res[0][13]=a4;
  if (res[0]!=0) res[0][14]=a1;
  if (res[0]!=0) res[0][15]=a4;
  if (res[0]!=0) res[0][16]=a4;
  if (res[0]!=0) res[0][17]=a4;
  if (res[0]!=0) res[0][18]=a4;
  if (res[0]!=0) res[0][19]=a4;
  if (res[0]!=0) res[0][20]=a4;
  if (res[0]!=0) res[0][21]=a4;
  if (res[0]!=0) res[0][22]=a4;
  if (res[0]!=0) res[0][23]=a1;
  return 0;
}

int scara_tutorial_jacobian(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem){
  return casadi_f2(arg, res, iw, w, mem);
}

int scara_tutorial_jacobian_checkout(void) {
  return 0;
}

void scara_tutorial_jacobian_release(int mem) {
  (void)mem;
}

void scara_tutorial_jacobian_incref(void) {
}

void scara_tutorial_jacobian_decref(void) {
}

casadi_int scara_tutorial_jacobian_n_in(void) { return 1;}

casadi_int scara_tutorial_jacobian_n_out(void) { return 1;}

casadi_real scara_tutorial_jacobian_default_in(casadi_int i) {
  switch (i) {
    default: return 0;
  }
}

const char* scara_tutorial_jacobian_name_in(casadi_int i) {
  switch (i) {
    case 0: return "q";
    default: return 0;
  }
}

const char* scara_tutorial_jacobian_name_out(casadi_int i) {
  switch (i) {
    case 0: return "J";
    default: return 0;
  }
}

const casadi_int* scara_tutorial_jacobian_sparsity_in(casadi_int i) {
  switch (i) {
    case 0: return casadi_s0;
    default: return 0;
  }
}

const casadi_int* scara_tutorial_jacobian_sparsity_out(casadi_int i) {
  switch (i) {
    case 0: return casadi_s2;
    default: return 0;
  }
}

int scara_tutorial_jacobian_work(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w) {
  if (sz_arg) *sz_arg = 1;
  if (sz_res) *sz_res = 1;
  if (sz_iw) *sz_iw = 0;
  if (sz_w) *sz_w = 0;
  return 0;
}

int scara_tutorial_jacobian_work_bytes(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w) {
  if (sz_arg) *sz_arg = 1*sizeof(const casadi_real*);
  if (sz_res) *sz_res = 1*sizeof(casadi_real*);
  if (sz_iw) *sz_iw = 0*sizeof(casadi_int);
  if (sz_w) *sz_w = 0*sizeof(casadi_real);
  return 0;
}

/* scara_tutorial_mass_matrix:(q[4])->(M[4x4]) */
static int casadi_f3(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem) {
  (void)arg; (void)res; (void)iw; (void)w; (void)mem;
  casadi_real a0, a1, a2;
  a0=1.0287437500000001e+01;
  a1=2.4375000000000002e-01;
  a2=arg[0]? arg[0][1] : 0;
  a2=cos(a2);
  a1=(a1*a2);
  a0=(a0+a1);
  if (res[0]!=0) res[0][0]=a0;
  a0=1.1493750000000003e-01;
  a1=1.2187500000000001e-01;
  a1=(a1*a2);
  a0=(a0+a1);
  if (res[0]!=0) res[0][1]=a0;
  a1=0.;
  if (res[0]!=0) res[0][2]=a1;
  a2=5.0000000000000001e-04;
  if (res[0]!=0) res[0][3]=a2;
  if (res[0]!=0) res[0][4]=a0;
  a0=1.0114937500000000e+01;
  if (res[0]!=0) res[0][5]=a0;
  if (res[0]!=0) res[0][6]=a1;
  if (res[0]!=0) res[0][7]=a2;
  if (res[0]!=0) res[0][8]=a1;
  if (res[0]!=0) res[0][9]=a1;
  a0=2.3500000000000001e+00;
  if (res[0]!=0) res[0][10]=a0;
  if (res[0]!=0) res[0][11]=a1;
  if (res[0]!=0) res[0][12]=a2;
  if (res[0]!=0) res[0][13]=a2;
  if (res[0]!=0) res[0][14]=a1;
  a1=5.0049999999999994e-01;
  if (res[0]!=0) res[0][15]=a1;
  return 0;
}

int scara_tutorial_mass_matrix(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem){
  return casadi_f3(arg, res, iw, w, mem);
}

int scara_tutorial_mass_matrix_checkout(void) {
  return 0;
}

void scara_tutorial_mass_matrix_release(int mem) {
  (void)mem;
}

void scara_tutorial_mass_matrix_incref(void) {
}

void scara_tutorial_mass_matrix_decref(void) {
}

casadi_int scara_tutorial_mass_matrix_n_in(void) { return 1;}

casadi_int scara_tutorial_mass_matrix_n_out(void) { return 1;}

casadi_real scara_tutorial_mass_matrix_default_in(casadi_int i) {
  switch (i) {
    default: return 0;
  }
}

const char* scara_tutorial_mass_matrix_name_in(casadi_int i) {
  switch (i) {
    case 0: return "q";
    default: return 0;
  }
}

const char* scara_tutorial_mass_matrix_name_out(casadi_int i) {
  switch (i) {
    case 0: return "M";
    default: return 0;
  }
}

const casadi_int* scara_tutorial_mass_matrix_sparsity_in(casadi_int i) {
  switch (i) {
    case 0: return casadi_s0;
    default: return 0;
  }
}

const casadi_int* scara_tutorial_mass_matrix_sparsity_out(casadi_int i) {
  switch (i) {
    case 0: return casadi_s1;
    default: return 0;
  }
}

int scara_tutorial_mass_matrix_work(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w) {
  if (sz_arg) *sz_arg = 1;
  if (sz_res) *sz_res = 1;
  if (sz_iw) *sz_iw = 0;
  if (sz_w) *sz_w = 0;
  return 0;
}

int scara_tutorial_mass_matrix_work_bytes(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w) {
  if (sz_arg) *sz_arg = 1*sizeof(const casadi_real*);
  if (sz_res) *sz_res = 1*sizeof(casadi_real*);
  if (sz_iw) *sz_iw = 0*sizeof(casadi_int);
  if (sz_w) *sz_w = 0*sizeof(casadi_real);
  return 0;
}

/* scara_tutorial_coriolis:(q[4],qd[4])->(C[4x4]) */
static int casadi_f4(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem) {
  (void)arg; (void)res; (void)iw; (void)w; (void)mem;
  casadi_real a0, a1, a2, a3;
  a0=arg[0]? arg[0][1] : 0;
  a0=sin(a0);
  a1=1.2187500000000001e-01;
  a2=arg[1]? arg[1][1] : 0;
  a2=(a1*a2);
  a3=(a0*a2);
  a3=(-a3);
  if (res[0]!=0) res[0][0]=a3;
  a3=arg[1]? arg[1][0] : 0;
  a1=(a1*a3);
  a3=(a0*a1);
  if (res[0]!=0) res[0][1]=a3;
  a3=0.;
  if (res[0]!=0) res[0][2]=a3;
  if (res[0]!=0) res[0][3]=a3;
  a2=(a2+a1);
  a0=(a0*a2);
  a0=(-a0);
  if (res[0]!=0) res[0][4]=a0;
  if (res[0]!=0) res[0][5]=a3;
  if (res[0]!=0) res[0][6]=a3;
  if (res[0]!=0) res[0][7]=a3;
  if (res[0]!=0) res[0][8]=a3;
  if (res[0]!=0) res[0][9]=a3;
  if (res[0]!=0) res[0][10]=a3;
  if (res[0]!=0) res[0][11]=a3;
  if (res[0]!=0) res[0][12]=a3;
  if (res[0]!=0) res[0][13]=a3;
  if (res[0]!=0) res[0][14]=a3;
  if (res[0]!=0) res[0][15]=a3;
  return 0;
}

int scara_tutorial_coriolis(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem){
  return casadi_f4(arg, res, iw, w, mem);
}

int scara_tutorial_coriolis_checkout(void) {
  return 0;
}

void scara_tutorial_coriolis_release(int mem) {
  (void)mem;
}

void scara_tutorial_coriolis_incref(void) {
}

void scara_tutorial_coriolis_decref(void) {
}

casadi_int scara_tutorial_coriolis_n_in(void) { return 2;}

casadi_int scara_tutorial_coriolis_n_out(void) { return 1;}

casadi_real scara_tutorial_coriolis_default_in(casadi_int i) {
  switch (i) {
    default: return 0;
  }
}

const char* scara_tutorial_coriolis_name_in(casadi_int i) {
  switch (i) {
    case 0: return "q";
    case 1: return "qd";
    default: return 0;
  }
}

const char* scara_tutorial_coriolis_name_out(casadi_int i) {
  switch (i) {
    case 0: return "C";
    default: return 0;
  }
}

const casadi_int* scara_tutorial_coriolis_sparsity_in(casadi_int i) {
  switch (i) {
    case 0: return casadi_s0;
    case 1: return casadi_s0;
    default: return 0;
  }
}

const casadi_int* scara_tutorial_coriolis_sparsity_out(casadi_int i) {
  switch (i) {
    case 0: return casadi_s1;
    default: return 0;
  }
}

int scara_tutorial_coriolis_work(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w) {
  if (sz_arg) *sz_arg = 2;
  if (sz_res) *sz_res = 1;
  if (sz_iw) *sz_iw = 0;
  if (sz_w) *sz_w = 0;
  return 0;
}

int scara_tutorial_coriolis_work_bytes(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w) {
  if (sz_arg) *sz_arg = 2*sizeof(const casadi_real*);
  if (sz_res) *sz_res = 1*sizeof(casadi_real*);
  if (sz_iw) *sz_iw = 0*sizeof(casadi_int);
  if (sz_w) *sz_w = 0*sizeof(casadi_real);
  return 0;
}

/* scara_tutorial_gravity_torque:(q[4])->(G[4]) */
static int casadi_f5(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem) {
  (void)arg; (void)res; (void)iw; (void)w; (void)mem;
  casadi_real a0, a1;
  a0=0.;
  if (res[0]!=0) res[0][0]=a0;
  if (res[0]!=0) res[0][1]=a0;
  a1=1.0791000000000000e+01;
  if (res[0]!=0) res[0][2]=a1;
  if (res[0]!=0) res[0][3]=a0;
  return 0;
}

int scara_tutorial_gravity_torque(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem){
  return casadi_f5(arg, res, iw, w, mem);
}

int scara_tutorial_gravity_torque_checkout(void) {
  return 0;
}

void scara_tutorial_gravity_torque_release(int mem) {
  (void)mem;
}

void scara_tutorial_gravity_torque_incref(void) {
}

void scara_tutorial_gravity_torque_decref(void) {
}

casadi_int scara_tutorial_gravity_torque_n_in(void) { return 1;}

casadi_int scara_tutorial_gravity_torque_n_out(void) { return 1;}

casadi_real scara_tutorial_gravity_torque_default_in(casadi_int i) {
  switch (i) {
    default: return 0;
  }
}

const char* scara_tutorial_gravity_torque_name_in(casadi_int i) {
  switch (i) {
    case 0: return "q";
    default: return 0;
  }
}

const char* scara_tutorial_gravity_torque_name_out(casadi_int i) {
  switch (i) {
    case 0: return "G";
    default: return 0;
  }
}

const casadi_int* scara_tutorial_gravity_torque_sparsity_in(casadi_int i) {
  switch (i) {
    case 0: return casadi_s0;
    default: return 0;
  }
}

const casadi_int* scara_tutorial_gravity_torque_sparsity_out(casadi_int i) {
  switch (i) {
    case 0: return casadi_s0;
    default: return 0;
  }
}

int scara_tutorial_gravity_torque_work(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w) {
  if (sz_arg) *sz_arg = 1;
  if (sz_res) *sz_res = 1;
  if (sz_iw) *sz_iw = 0;
  if (sz_w) *sz_w = 0;
  return 0;
}

int scara_tutorial_gravity_torque_work_bytes(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w) {
  if (sz_arg) *sz_arg = 1*sizeof(const casadi_real*);
  if (sz_res) *sz_res = 1*sizeof(casadi_real*);
  if (sz_iw) *sz_iw = 0*sizeof(casadi_int);
  if (sz_w) *sz_w = 0*sizeof(casadi_real);
  return 0;
}

/* scara_tutorial_friction_torque:(qd[4])->(F[4]) */
static int casadi_f6(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem) {
  (void)arg; (void)res; (void)iw; (void)w; (void)mem;
  casadi_real a0, a1;
  a0=10.;
  a1=arg[0]? arg[0][0] : 0;
  a1=(a0*a1);
  if (res[0]!=0) res[0][0]=a1;
  a1=arg[0]? arg[0][1] : 0;
  a0=(a0*a1);
  if (res[0]!=0) res[0][1]=a0;
  a0=1.2500000000000000e+00;
  a1=arg[0]? arg[0][2] : 0;
  a0=(a0*a1);
  if (res[0]!=0) res[0][2]=a0;
  a0=5.0000000000000000e-01;
  a1=arg[0]? arg[0][3] : 0;
  a0=(a0*a1);
  if (res[0]!=0) res[0][3]=a0;
  return 0;
}

int scara_tutorial_friction_torque(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem){
  return casadi_f6(arg, res, iw, w, mem);
}

int scara_tutorial_friction_torque_checkout(void) {
  return 0;
}

void scara_tutorial_friction_torque_release(int mem) {
  (void)mem;
}

void scara_tutorial_friction_torque_incref(void) {
}

void scara_tutorial_friction_torque_decref(void) {
}

casadi_int scara_tutorial_friction_torque_n_in(void) { return 1;}

casadi_int scara_tutorial_friction_torque_n_out(void) { return 1;}

casadi_real scara_tutorial_friction_torque_default_in(casadi_int i) {
  switch (i) {
    default: return 0;
  }
}

const char* scara_tutorial_friction_torque_name_in(casadi_int i) {
  switch (i) {
    case 0: return "qd";
    default: return 0;
  }
}

const char* scara_tutorial_friction_torque_name_out(casadi_int i) {
  switch (i) {
    case 0: return "F";
    default: return 0;
  }
}

const casadi_int* scara_tutorial_friction_torque_sparsity_in(casadi_int i) {
  switch (i) {
    case 0: return casadi_s0;
    default: return 0;
  }
}

const casadi_int* scara_tutorial_friction_torque_sparsity_out(casadi_int i) {
  switch (i) {
    case 0: return casadi_s0;
    default: return 0;
  }
}

int scara_tutorial_friction_torque_work(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w) {
  if (sz_arg) *sz_arg = 1;
  if (sz_res) *sz_res = 1;
  if (sz_iw) *sz_iw = 0;
  if (sz_w) *sz_w = 0;
  return 0;
}

int scara_tutorial_friction_torque_work_bytes(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w) {
  if (sz_arg) *sz_arg = 1*sizeof(const casadi_real*);
  if (sz_res) *sz_res = 1*sizeof(casadi_real*);
  if (sz_iw) *sz_iw = 0*sizeof(casadi_int);
  if (sz_w) *sz_w = 0*sizeof(casadi_real);
  return 0;
}

/* scara_tutorial_inverse_dynamics:(q[4],qd[4],qdd[4])->(tau[4]) */
static int casadi_f7(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem) {
  (void)arg; (void)res; (void)iw; (void)w; (void)mem;
  casadi_real a00, a01, a02, a03, a04, a05, a06, a07, a08, a09, a10, a11;
  casadi_real a12, a13;
  a00=5.0000000000000001e-04;
  a01=arg[2]? arg[2][3] : 0;
  a02=(a00*a01);
  a03=arg[0]? arg[0][1] : 0;
  a04=cos(a03);
  a05=2.4375000000000002e-01;
  a06=arg[2]? arg[2][0] : 0;
  a05=(a05*a06);
  a07=1.2187500000000001e-01;
  a08=arg[2]? arg[2][1] : 0;
  a09=(a07*a08);
  a05=(a05+a09);
  a05=(a04*a05);
  a05=(a02+a05);
  a03=sin(a03);
  a09=arg[1]? arg[1][0] : 0;
  a10=(2.*a09);
  a11=arg[1]? arg[1][1] : 0;
  a10=(a10*a11);
  a10=(a07*a10);
  a12=casadi_sq(a11);
  a12=(a07*a12);
  a10=(a10+a12);
  a10=(a03*a10);
  a05=(a05-a10);
  a10=1.0287437500000001e+01;
  a10=(a10*a06);
  a05=(a05+a10);
  a10=1.1493750000000003e-01;
  a12=(a10*a08);
  a05=(a05+a12);
  a12=10.;
  a13=(a12*a09);
  a05=(a05+a13);
  if (res[0]!=0) res[0][0]=a05;
  a05=(a07*a06);
  a04=(a04*a05);
  a02=(a02+a04);
  a09=casadi_sq(a09);
  a07=(a07*a09);
  a03=(a03*a07);
  a02=(a02+a03);
  a10=(a10*a06);
  a02=(a02+a10);
  a10=1.0114937500000000e+01;
  a10=(a10*a08);
  a02=(a02+a10);
  a12=(a12*a11);
  a02=(a02+a12);
  if (res[0]!=0) res[0][1]=a02;
  a02=1.0791000000000000e+01;
  a12=2.3500000000000001e+00;
  a11=arg[2]? arg[2][2] : 0;
  a12=(a12*a11);
  a02=(a02+a12);
  a12=1.2500000000000000e+00;
  a11=arg[1]? arg[1][2] : 0;
  a12=(a12*a11);
  a02=(a02+a12);
  if (res[0]!=0) res[0][2]=a02;
  a06=(a00*a06);
  a00=(a00*a08);
  a06=(a06+a00);
  a00=5.0049999999999994e-01;
  a00=(a00*a01);
  a06=(a06+a00);
  a00=5.0000000000000000e-01;
  a01=arg[1]? arg[1][3] : 0;
  a00=(a00*a01);
  a06=(a06+a00);
  if (res[0]!=0) res[0][3]=a06;
  return 0;
}

int scara_tutorial_inverse_dynamics(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem){
  return casadi_f7(arg, res, iw, w, mem);
}

int scara_tutorial_inverse_dynamics_checkout(void) {
  return 0;
}

void scara_tutorial_inverse_dynamics_release(int mem) {
  (void)mem;
}

void scara_tutorial_inverse_dynamics_incref(void) {
}

void scara_tutorial_inverse_dynamics_decref(void) {
}

casadi_int scara_tutorial_inverse_dynamics_n_in(void) { return 3;}

casadi_int scara_tutorial_inverse_dynamics_n_out(void) { return 1;}

casadi_real scara_tutorial_inverse_dynamics_default_in(casadi_int i) {
  switch (i) {
    default: return 0;
  }
}

const char* scara_tutorial_inverse_dynamics_name_in(casadi_int i) {
  switch (i) {
    case 0: return "q";
    case 1: return "qd";
    case 2: return "qdd";
    default: return 0;
  }
}

const char* scara_tutorial_inverse_dynamics_name_out(casadi_int i) {
  switch (i) {
    case 0: return "tau";
    default: return 0;
  }
}

const casadi_int* scara_tutorial_inverse_dynamics_sparsity_in(casadi_int i) {
  switch (i) {
    case 0: return casadi_s0;
    case 1: return casadi_s0;
    case 2: return casadi_s0;
    default: return 0;
  }
}

const casadi_int* scara_tutorial_inverse_dynamics_sparsity_out(casadi_int i) {
  switch (i) {
    case 0: return casadi_s0;
    default: return 0;
  }
}

int scara_tutorial_inverse_dynamics_work(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w) {
  if (sz_arg) *sz_arg = 3;
  if (sz_res) *sz_res = 1;
  if (sz_iw) *sz_iw = 0;
  if (sz_w) *sz_w = 0;
  return 0;
}

int scara_tutorial_inverse_dynamics_work_bytes(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w) {
  if (sz_arg) *sz_arg = 3*sizeof(const casadi_real*);
  if (sz_res) *sz_res = 1*sizeof(casadi_real*);
  if (sz_iw) *sz_iw = 0*sizeof(casadi_int);
  if (sz_w) *sz_w = 0*sizeof(casadi_real);
  return 0;
}

/* scara_tutorial_forward_dynamics:(q[4],qd[4],tau[4])->(qdd[4]) */
static int casadi_f8(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem) {
  (void)arg; (void)res; (void)iw; (void)w; (void)mem;
  casadi_real a00, a01, a02, a03, a04, a05, a06, a07, a08, a09, a10, a11;
  a00=arg[2]? arg[2][0] : 0;
  a01=10.;
  a02=arg[1]? arg[1][0] : 0;
  a03=(a01*a02);
  a04=arg[0]? arg[0][1] : 0;
  a05=sin(a04);
  a06=1.2187500000000001e-01;
  a07=(2.*a02);
  a08=arg[1]? arg[1][1] : 0;
  a07=(a07*a08);
  a07=(a06*a07);
  a09=casadi_sq(a08);
  a09=(a06*a09);
  a07=(a07+a09);
  a07=(a05*a07);
  a03=(a03-a07);
  a00=(a00-a03);
  a03=1.0287437500000001e+01;
  a07=2.4375000000000002e-01;
  a04=cos(a04);
  a07=(a07*a04);
  a03=(a03+a07);
  a07=(a00/a03);
  a09=1.1493750000000003e-01;
  a04=(a06*a04);
  a09=(a09+a04);
  a09=(a09/a03);
  a04=arg[2]? arg[2][1] : 0;
  a02=casadi_sq(a02);
  a06=(a06*a02);
  a05=(a05*a06);
  a01=(a01*a08);
  a05=(a05+a01);
  a04=(a04-a05);
  a05=(a09*a00);
  a04=(a04-a05);
  a05=1.0114937500000000e+01;
  a01=casadi_sq(a09);
  a01=(a01*a03);
  a05=(a05-a01);
  a01=(a04/a05);
  a08=5.0000000000000001e-04;
  a06=(a08/a03);
  a02=(a06*a09);
  a02=(a02*a03);
  a08=(a08-a02);
  a08=(a08/a05);
  a02=arg[2]? arg[2][3] : 0;
  a10=5.0000000000000000e-01;
  a11=arg[1]? arg[1][3] : 0;
  a10=(a10*a11);
  a02=(a02-a10);
  a00=(a06*a00);
  a04=(a08*a04);
  a00=(a00+a04);
  a02=(a02-a00);
  a00=5.0049999999999994e-01;
  a04=casadi_sq(a06);
  a04=(a04*a03);
  a03=casadi_sq(a08);
  a03=(a03*a05);
  a04=(a04+a03);
  a00=(a00-a04);
  a02=(a02/a00);
  a08=(a08*a02);
  a01=(a01-a08);
  a09=(a09*a01);
  a06=(a06*a02);
  a09=(a09+a06);
  a07=(a07-a09);
  if (res[0]!=0) res[0][0]=a07;
  if (res[0]!=0) res[0][1]=a01;
  a01=arg[2]? arg[2][2] : 0;
  a07=1.0791000000000000e+01;
  a09=1.2500000000000000e+00;
  a06=arg[1]? arg[1][2] : 0;
  a09=(a09*a06);
  a07=(a07+a09);
  a01=(a01-a07);
  a07=2.3500000000000001e+00;
  a01=(a01/a07);
  if (res[0]!=0) res[0][2]=a01;
  if (res[0]!=0) res[0][3]=a02;
  return 0;
}

int scara_tutorial_forward_dynamics(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem){
  return casadi_f8(arg, res, iw, w, mem);
}

int scara_tutorial_forward_dynamics_checkout(void) {
  return 0;
}

void scara_tutorial_forward_dynamics_release(int mem) {
  (void)mem;
}

void scara_tutorial_forward_dynamics_incref(void) {
}

void scara_tutorial_forward_dynamics_decref(void) {
}

casadi_int scara_tutorial_forward_dynamics_n_in(void) { return 3;}

casadi_int scara_tutorial_forward_dynamics_n_out(void) { return 1;}

casadi_real scara_tutorial_forward_dynamics_default_in(casadi_int i) {
  switch (i) {
    default: return 0;
  }
}

const char* scara_tutorial_forward_dynamics_name_in(casadi_int i) {
  switch (i) {
    case 0: return "q";
    case 1: return "qd";
    case 2: return "tau";
    default: return 0;
  }
}

const char* scara_tutorial_forward_dynamics_name_out(casadi_int i) {
  switch (i) {
    case 0: return "qdd";
    default: return 0;
  }
}

const casadi_int* scara_tutorial_forward_dynamics_sparsity_in(casadi_int i) {
  switch (i) {
    case 0: return casadi_s0;
    case 1: return casadi_s0;
    case 2: return casadi_s0;
    default: return 0;
  }
}

const casadi_int* scara_tutorial_forward_dynamics_sparsity_out(casadi_int i) {
  switch (i) {
    case 0: return casadi_s0;
    default: return 0;
  }
}

int scara_tutorial_forward_dynamics_work(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w) {
  if (sz_arg) *sz_arg = 3;
  if (sz_res) *sz_res = 1;
  if (sz_iw) *sz_iw = 0;
  if (sz_w) *sz_w = 0;
  return 0;
}

int scara_tutorial_forward_dynamics_work_bytes(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w) {
  if (sz_arg) *sz_arg = 3*sizeof(const casadi_real*);
  if (sz_res) *sz_res = 1*sizeof(casadi_real*);
  if (sz_iw) *sz_iw = 0*sizeof(casadi_int);
  if (sz_w) *sz_w = 0*sizeof(casadi_real);
  return 0;
}

/* scara_tutorial_kinetic_energy:(q[4],qd[4])->(KE) */
static int casadi_f9(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem) {
  (void)arg; (void)res; (void)iw; (void)w; (void)mem;
  casadi_real a0, a1, a2, a3, a4, a5, a6;
  a0=1.1493750000000003e-01;
  a1=arg[1]? arg[1][0] : 0;
  a2=arg[1]? arg[1][1] : 0;
  a3=(a1*a2);
  a0=(a0*a3);
  a4=5.0000000000000001e-04;
  a5=arg[1]? arg[1][3] : 0;
  a4=(a4*a5);
  a6=(a4*a1);
  a0=(a0+a6);
  a4=(a4*a2);
  a0=(a0+a4);
  a4=arg[0]? arg[0][1] : 0;
  a4=cos(a4);
  a6=1.2187500000000001e-01;
  a3=(a6*a3);
  a1=casadi_sq(a1);
  a6=(a6*a1);
  a3=(a3+a6);
  a4=(a4*a3);
  a0=(a0+a4);
  a4=1.0287437500000001e+01;
  a4=(a4*a1);
  a1=2.;
  a4=(a4/a1);
  a0=(a0+a4);
  a4=1.0114937500000000e+01;
  a2=casadi_sq(a2);
  a4=(a4*a2);
  a4=(a4/a1);
  a0=(a0+a4);
  a4=2.3500000000000001e+00;
  a2=arg[1]? arg[1][2] : 0;
  a2=casadi_sq(a2);
  a4=(a4*a2);
  a4=(a4/a1);
  a0=(a0+a4);
  a4=5.0049999999999994e-01;
  a5=casadi_sq(a5);
  a4=(a4*a5);
  a4=(a4/a1);
  a0=(a0+a4);
  if (res[0]!=0) res[0][0]=a0;
  return 0;
}

int scara_tutorial_kinetic_energy(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem){
  return casadi_f9(arg, res, iw, w, mem);
}

int scara_tutorial_kinetic_energy_checkout(void) {
  return 0;
}

void scara_tutorial_kinetic_energy_release(int mem) {
  (void)mem;
}

void scara_tutorial_kinetic_energy_incref(void) {
}

void scara_tutorial_kinetic_energy_decref(void) {
}

casadi_int scara_tutorial_kinetic_energy_n_in(void) { return 2;}

casadi_int scara_tutorial_kinetic_energy_n_out(void) { return 1;}

casadi_real scara_tutorial_kinetic_energy_default_in(casadi_int i) {
  switch (i) {
    default: return 0;
  }
}

const char* scara_tutorial_kinetic_energy_name_in(casadi_int i) {
  switch (i) {
    case 0: return "q";
    case 1: return "qd";
    default: return 0;
  }
}

const char* scara_tutorial_kinetic_energy_name_out(casadi_int i) {
  switch (i) {
    case 0: return "KE";
    default: return 0;
  }
}

const casadi_int* scara_tutorial_kinetic_energy_sparsity_in(casadi_int i) {
  switch (i) {
    case 0: return casadi_s0;
    case 1: return casadi_s0;
    default: return 0;
  }
}

const casadi_int* scara_tutorial_kinetic_energy_sparsity_out(casadi_int i) {
  switch (i) {
    case 0: return casadi_s3;
    default: return 0;
  }
}

int scara_tutorial_kinetic_energy_work(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w) {
  if (sz_arg) *sz_arg = 2;
  if (sz_res) *sz_res = 1;
  if (sz_iw) *sz_iw = 0;
  if (sz_w) *sz_w = 0;
  return 0;
}

int scara_tutorial_kinetic_energy_work_bytes(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w) {
  if (sz_arg) *sz_arg = 2*sizeof(const casadi_real*);
  if (sz_res) *sz_res = 1*sizeof(casadi_real*);
  if (sz_iw) *sz_iw = 0*sizeof(casadi_int);
  if (sz_w) *sz_w = 0*sizeof(casadi_real);
  return 0;
}

/* scara_tutorial_potential_energy:(q[4])->(PE) */
static int casadi_f10(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem) {
  (void)arg; (void)res; (void)iw; (void)w; (void)mem;
  casadi_real a0, a1, a2;
  a0=1.1036249999999999e+01;
  a1=-1.0791000000000000e+01;
  a2=arg[0]? arg[0][2] : 0;
  a1=(a1*a2);
  a0=(a0-a1);
  if (res[0]!=0) res[0][0]=a0;
  return 0;
}

int scara_tutorial_potential_energy(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem){
  return casadi_f10(arg, res, iw, w, mem);
}

int scara_tutorial_potential_energy_checkout(void) {
  return 0;
}

void scara_tutorial_potential_energy_release(int mem) {
  (void)mem;
}

void scara_tutorial_potential_energy_incref(void) {
}

void scara_tutorial_potential_energy_decref(void) {
}

casadi_int scara_tutorial_potential_energy_n_in(void) { return 1;}

casadi_int scara_tutorial_potential_energy_n_out(void) { return 1;}

casadi_real scara_tutorial_potential_energy_default_in(casadi_int i) {
  switch (i) {
    default: return 0;
  }
}

const char* scara_tutorial_potential_energy_name_in(casadi_int i) {
  switch (i) {
    case 0: return "q";
    default: return 0;
  }
}

const char* scara_tutorial_potential_energy_name_out(casadi_int i) {
  switch (i) {
    case 0: return "PE";
    default: return 0;
  }
}

const casadi_int* scara_tutorial_potential_energy_sparsity_in(casadi_int i) {
  switch (i) {
    case 0: return casadi_s0;
    default: return 0;
  }
}

const casadi_int* scara_tutorial_potential_energy_sparsity_out(casadi_int i) {
  switch (i) {
    case 0: return casadi_s3;
    default: return 0;
  }
}

int scara_tutorial_potential_energy_work(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w) {
  if (sz_arg) *sz_arg = 1;
  if (sz_res) *sz_res = 1;
  if (sz_iw) *sz_iw = 0;
  if (sz_w) *sz_w = 0;
  return 0;
}

int scara_tutorial_potential_energy_work_bytes(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w) {
  if (sz_arg) *sz_arg = 1*sizeof(const casadi_real*);
  if (sz_res) *sz_res = 1*sizeof(casadi_real*);
  if (sz_iw) *sz_iw = 0*sizeof(casadi_int);
  if (sz_w) *sz_w = 0*sizeof(casadi_real);
  return 0;
}

/* scara_tutorial_regressor:(q[4],qd[4],qdd[4])->(Y[4x56]) */
static int casadi_f11(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem) {
  (void)arg; (void)res; (void)iw; (void)w; (void)mem;
  casadi_real a00, a01, a02, a03, a04, a05, a06, a07, a08, a09, a10, a11;
  casadi_real a12, a13, a14, a15, a16, a17, a18, a19, a20, a21, a22, a23;
  casadi_real a24, a25;
  a00=0.;
  if (res[0]!=0) res[0][0]=a00;
  if (res[0]!=0) res[0][1]=a00;
  if (res[0]!=0) res[0][2]=a00;
  if (res[0]!=0) res[0][3]=a00;
  if (res[0]!=0) res[0][4]=a00;
  if (res[0]!=0) res[0][5]=a00;
  if (res[0]!=0) res[0][6]=a00;
  if (res[0]!=0) res[0][7]=a00;
  if (res[0]!=0) res[0][8]=a00;
  if (res[0]!=0) res[0][9]=a00;
  if (res[0]!=0) res[0][10]=a00;
  if (res[0]!=0) res[0][11]=a00;
  if (res[0]!=0) res[0][12]=a00;
  if (res[0]!=0) res[0][13]=a00;
  if (res[0]!=0) res[0][14]=a00;
  if (res[0]!=0) res[0][15]=a00;
  if (res[0]!=0) res[0][16]=a00;
  if (res[0]!=0) res[0][17]=a00;
  if (res[0]!=0) res[0][18]=a00;
  if (res[0]!=0) res[0][19]=a00;
  if (res[0]!=0) res[0][20]=a00;
  if (res[0]!=0) res[0][21]=a00;
  if (res[0]!=0) res[0][22]=a00;
  if (res[0]!=0) res[0][23]=a00;
  if (res[0]!=0) res[0][24]=a00;
  if (res[0]!=0) res[0][25]=a00;
  if (res[0]!=0) res[0][26]=a00;
  if (res[0]!=0) res[0][27]=a00;
  if (res[0]!=0) res[0][28]=a00;
  if (res[0]!=0) res[0][29]=a00;
  if (res[0]!=0) res[0][30]=a00;
  if (res[0]!=0) res[0][31]=a00;
  if (res[0]!=0) res[0][32]=a00;
  if (res[0]!=0) res[0][33]=a00;
  if (res[0]!=0) res[0][34]=a00;
  if (res[0]!=0) res[0][35]=a00;
  a01=arg[2]? arg[2][0] : 0;
  if (res[0]!=0) res[0][36]=a01;
  if (res[0]!=0) res[0][37]=a00;
  if (res[0]!=0) res[0][38]=a00;
  if (res[0]!=0) res[0][39]=a00;
  if (res[0]!=0) res[0][40]=a01;
  if (res[0]!=0) res[0][41]=a00;
  if (res[0]!=0) res[0][42]=a00;
  if (res[0]!=0) res[0][43]=a00;
  a02=arg[1]? arg[1][0] : 0;
  if (res[0]!=0) res[0][44]=a02;
  if (res[0]!=0) res[0][45]=a00;
  if (res[0]!=0) res[0][46]=a00;
  if (res[0]!=0) res[0][47]=a00;
  a03=(a00<a02);
  a04=(a02<a00);
  a05=(a03-a04);
  if (res[0]!=0) res[0][48]=a05;
  if (res[0]!=0) res[0][49]=a00;
  if (res[0]!=0) res[0][50]=a00;
  if (res[0]!=0) res[0][51]=a00;
  a04=(a04+a03);
  if (res[0]!=0) res[0][52]=a04;
  if (res[0]!=0) res[0][53]=a00;
  if (res[0]!=0) res[0][54]=a00;
  if (res[0]!=0) res[0][55]=a00;
  a04=2.5000000000000000e-01;
  a03=arg[0]? arg[0][1] : 0;
  a05=cos(a03);
  a05=(a04*a05);
  a06=(a05*a01);
  a07=casadi_sq(a02);
  a03=sin(a03);
  a04=(a04*a03);
  a03=(a07*a04);
  a08=(a06+a03);
  a09=(a08*a05);
  a10=(a07*a05);
  a11=(a04*a01);
  a12=(a10-a11);
  a13=(a04*a12);
  a09=(a09-a13);
  if (res[0]!=0) res[0][56]=a09;
  if (res[0]!=0) res[0][57]=a00;
  if (res[0]!=0) res[0][58]=a00;
  if (res[0]!=0) res[0][59]=a00;
  a09=arg[1]? arg[1][1] : 0;
  a13=casadi_sq(a09);
  a14=(a07+a13);
  a02=(2.*a02);
  a15=(a02*a09);
  a14=(a14+a15);
  a16=(a04*a14);
  a16=(a08-a16);
  a17=arg[2]? arg[2][1] : 0;
  a18=(a01+a17);
  a19=(a18*a05);
  a19=(a16+a19);
  if (res[0]!=0) res[0][60]=a19;
  if (res[0]!=0) res[0][61]=a08;
  if (res[0]!=0) res[0][62]=a00;
  if (res[0]!=0) res[0][63]=a00;
  a19=(a04*a18);
  a19=(a12-a19);
  a20=(a14*a05);
  a20=(a19-a20);
  if (res[0]!=0) res[0][64]=a20;
  if (res[0]!=0) res[0][65]=a12;
  if (res[0]!=0) res[0][66]=a00;
  if (res[0]!=0) res[0][67]=a00;
  if (res[0]!=0) res[0][68]=a00;
  if (res[0]!=0) res[0][69]=a00;
  if (res[0]!=0) res[0][70]=a00;
  if (res[0]!=0) res[0][71]=a00;
  if (res[0]!=0) res[0][72]=a00;
  if (res[0]!=0) res[0][73]=a00;
  if (res[0]!=0) res[0][74]=a00;
  if (res[0]!=0) res[0][75]=a00;
  if (res[0]!=0) res[0][76]=a00;
  if (res[0]!=0) res[0][77]=a00;
  if (res[0]!=0) res[0][78]=a00;
  if (res[0]!=0) res[0][79]=a00;
  if (res[0]!=0) res[0][80]=a00;
  if (res[0]!=0) res[0][81]=a00;
  if (res[0]!=0) res[0][82]=a00;
  if (res[0]!=0) res[0][83]=a00;
  if (res[0]!=0) res[0][84]=a00;
  if (res[0]!=0) res[0][85]=a00;
  if (res[0]!=0) res[0][86]=a00;
  if (res[0]!=0) res[0][87]=a00;
  if (res[0]!=0) res[0][88]=a00;
  if (res[0]!=0) res[0][89]=a00;
  if (res[0]!=0) res[0][90]=a00;
  if (res[0]!=0) res[0][91]=a00;
  if (res[0]!=0) res[0][92]=a18;
  if (res[0]!=0) res[0][93]=a18;
  if (res[0]!=0) res[0][94]=a00;
  if (res[0]!=0) res[0][95]=a00;
  if (res[0]!=0) res[0][96]=a00;
  if (res[0]!=0) res[0][97]=a17;
  if (res[0]!=0) res[0][98]=a00;
  if (res[0]!=0) res[0][99]=a00;
  if (res[0]!=0) res[0][100]=a00;
  if (res[0]!=0) res[0][101]=a09;
  if (res[0]!=0) res[0][102]=a00;
  if (res[0]!=0) res[0][103]=a00;
  if (res[0]!=0) res[0][104]=a00;
  a20=(a00<a09);
  a21=(a09<a00);
  a22=(a20-a21);
  if (res[0]!=0) res[0][105]=a22;
  if (res[0]!=0) res[0][106]=a00;
  if (res[0]!=0) res[0][107]=a00;
  if (res[0]!=0) res[0][108]=a00;
  a21=(a21+a20);
  if (res[0]!=0) res[0][109]=a21;
  if (res[0]!=0) res[0][110]=a00;
  if (res[0]!=0) res[0][111]=a00;
  a21=2.0000000000000001e-01;
  a20=(a05+a21);
  a01=(a21*a01);
  a17=(a21*a17);
  a22=(a01+a17);
  a08=(a08+a22);
  a23=(a20*a08);
  a07=(a21*a07);
  a13=(a21*a13);
  a24=(a07+a13);
  a25=(a21*a15);
  a24=(a24+a25);
  a12=(a12+a24);
  a25=(a04*a12);
  a23=(a23-a25);
  if (res[0]!=0) res[0][112]=a23;
  a23=(a21*a08);
  if (res[0]!=0) res[0][113]=a23;
  a23=arg[2]? arg[2][2] : 0;
  a25=-9.8100000000000005e+00;
  a25=(a23-a25);
  if (res[0]!=0) res[0][114]=a25;
  if (res[0]!=0) res[0][115]=a00;
  a16=(a16+a22);
  a22=(a18*a20);
  a16=(a16+a22);
  if (res[0]!=0) res[0][116]=a16;
  a16=(a21*a18);
  a08=(a08+a16);
  if (res[0]!=0) res[0][117]=a08;
  if (res[0]!=0) res[0][118]=a00;
  if (res[0]!=0) res[0][119]=a00;
  a19=(a19+a24);
  a20=(a14*a20);
  a19=(a19-a20);
  if (res[0]!=0) res[0][120]=a19;
  a19=(a21*a14);
  a12=(a12-a19);
  if (res[0]!=0) res[0][121]=a12;
  if (res[0]!=0) res[0][122]=a00;
  if (res[0]!=0) res[0][123]=a00;
  if (res[0]!=0) res[0][124]=a00;
  if (res[0]!=0) res[0][125]=a00;
  if (res[0]!=0) res[0][126]=a00;
  if (res[0]!=0) res[0][127]=a00;
  if (res[0]!=0) res[0][128]=a00;
  if (res[0]!=0) res[0][129]=a00;
  if (res[0]!=0) res[0][130]=a00;
  if (res[0]!=0) res[0][131]=a00;
  if (res[0]!=0) res[0][132]=a00;
  if (res[0]!=0) res[0][133]=a00;
  if (res[0]!=0) res[0][134]=a00;
  if (res[0]!=0) res[0][135]=a00;
  if (res[0]!=0) res[0][136]=a00;
  if (res[0]!=0) res[0][137]=a00;
  if (res[0]!=0) res[0][138]=a00;
  if (res[0]!=0) res[0][139]=a00;
  if (res[0]!=0) res[0][140]=a00;
  if (res[0]!=0) res[0][141]=a00;
  if (res[0]!=0) res[0][142]=a00;
  if (res[0]!=0) res[0][143]=a00;
  if (res[0]!=0) res[0][144]=a00;
  if (res[0]!=0) res[0][145]=a00;
  if (res[0]!=0) res[0][146]=a00;
  if (res[0]!=0) res[0][147]=a00;
  if (res[0]!=0) res[0][148]=a18;
  if (res[0]!=0) res[0][149]=a18;
  if (res[0]!=0) res[0][150]=a00;
  if (res[0]!=0) res[0][151]=a00;
  if (res[0]!=0) res[0][152]=a00;
  if (res[0]!=0) res[0][153]=a00;
  if (res[0]!=0) res[0][154]=a23;
  if (res[0]!=0) res[0][155]=a00;
  if (res[0]!=0) res[0][156]=a00;
  if (res[0]!=0) res[0][157]=a00;
  a23=arg[1]? arg[1][2] : 0;
  if (res[0]!=0) res[0][158]=a23;
  if (res[0]!=0) res[0][159]=a00;
  if (res[0]!=0) res[0][160]=a00;
  if (res[0]!=0) res[0][161]=a00;
  a12=(a00<a23);
  a23=(a23<a00);
  a19=(a12-a23);
  if (res[0]!=0) res[0][162]=a19;
  if (res[0]!=0) res[0][163]=a00;
  if (res[0]!=0) res[0][164]=a00;
  if (res[0]!=0) res[0][165]=a00;
  a23=(a23+a12);
  if (res[0]!=0) res[0][166]=a23;
  if (res[0]!=0) res[0][167]=a00;
  a23=arg[0]? arg[0][3] : 0;
  a12=cos(a23);
  a19=(a21*a12);
  a20=(a12*a05);
  a20=(a19+a20);
  a23=sin(a23);
  a24=(a04*a23);
  a20=(a20-a24);
  a24=(a06*a12);
  a08=(a03*a12);
  a24=(a24+a08);
  a08=(a10*a23);
  a24=(a24+a08);
  a21=(a21*a23);
  a08=(a15*a21);
  a24=(a24+a08);
  a08=(a01*a12);
  a24=(a24+a08);
  a08=(a17*a12);
  a24=(a24+a08);
  a08=(a07*a23);
  a24=(a24+a08);
  a08=(a13*a23);
  a24=(a24+a08);
  a08=(a11*a23);
  a24=(a24-a08);
  a08=(a20*a24);
  a04=(a04*a12);
  a04=(a21+a04);
  a05=(a23*a05);
  a04=(a04+a05);
  a06=(a06*a23);
  a03=(a03*a23);
  a06=(a06+a03);
  a11=(a11*a12);
  a06=(a06+a11);
  a01=(a01*a23);
  a06=(a06+a01);
  a17=(a17*a23);
  a06=(a06+a17);
  a10=(a10*a12);
  a06=(a06-a10);
  a15=(a15*a19);
  a06=(a06-a15);
  a07=(a07*a12);
  a06=(a06-a07);
  a13=(a13*a12);
  a06=(a06-a13);
  a13=(a04*a06);
  a08=(a08+a13);
  if (res[0]!=0) res[0][168]=a08;
  a08=(a19*a24);
  a13=(a21*a06);
  a08=(a08+a13);
  if (res[0]!=0) res[0][169]=a08;
  if (res[0]!=0) res[0][170]=a25;
  if (res[0]!=0) res[0][171]=a00;
  a25=arg[2]? arg[2][3] : 0;
  a18=(a18+a25);
  a08=(a20*a18);
  a08=(a24+a08);
  a13=arg[1]? arg[1][3] : 0;
  a12=casadi_sq(a13);
  a14=(a14+a12);
  a02=(a02*a13);
  a14=(a14+a02);
  a09=(2.*a09);
  a09=(a09*a13);
  a14=(a14+a09);
  a09=(a04*a14);
  a08=(a08-a09);
  if (res[0]!=0) res[0][172]=a08;
  a08=(a19*a18);
  a08=(a24+a08);
  a09=(a21*a14);
  a08=(a08-a09);
  if (res[0]!=0) res[0][173]=a08;
  if (res[0]!=0) res[0][174]=a00;
  if (res[0]!=0) res[0][175]=a24;
  a20=(a20*a14);
  a20=(a06+a20);
  a04=(a04*a18);
  a20=(a20+a04);
  a20=(-a20);
  if (res[0]!=0) res[0][176]=a20;
  a19=(a19*a14);
  a19=(a06+a19);
  a21=(a21*a18);
  a19=(a19+a21);
  a19=(-a19);
  if (res[0]!=0) res[0][177]=a19;
  if (res[0]!=0) res[0][178]=a00;
  a06=(-a06);
  if (res[0]!=0) res[0][179]=a06;
  if (res[0]!=0) res[0][180]=a00;
  if (res[0]!=0) res[0][181]=a00;
  if (res[0]!=0) res[0][182]=a00;
  if (res[0]!=0) res[0][183]=a00;
  if (res[0]!=0) res[0][184]=a00;
  if (res[0]!=0) res[0][185]=a00;
  if (res[0]!=0) res[0][186]=a00;
  if (res[0]!=0) res[0][187]=a00;
  if (res[0]!=0) res[0][188]=a00;
  if (res[0]!=0) res[0][189]=a00;
  if (res[0]!=0) res[0][190]=a00;
  if (res[0]!=0) res[0][191]=a00;
  if (res[0]!=0) res[0][192]=a00;
  if (res[0]!=0) res[0][193]=a00;
  if (res[0]!=0) res[0][194]=a00;
  if (res[0]!=0) res[0][195]=a00;
  if (res[0]!=0) res[0][196]=a00;
  if (res[0]!=0) res[0][197]=a00;
  if (res[0]!=0) res[0][198]=a00;
  if (res[0]!=0) res[0][199]=a00;
  if (res[0]!=0) res[0][200]=a00;
  if (res[0]!=0) res[0][201]=a00;
  if (res[0]!=0) res[0][202]=a00;
  if (res[0]!=0) res[0][203]=a00;
  if (res[0]!=0) res[0][204]=a18;
  if (res[0]!=0) res[0][205]=a18;
  if (res[0]!=0) res[0][206]=a00;
  if (res[0]!=0) res[0][207]=a18;
  if (res[0]!=0) res[0][208]=a00;
  if (res[0]!=0) res[0][209]=a00;
  if (res[0]!=0) res[0][210]=a00;
  if (res[0]!=0) res[0][211]=a25;
  if (res[0]!=0) res[0][212]=a00;
  if (res[0]!=0) res[0][213]=a00;
  if (res[0]!=0) res[0][214]=a00;
  if (res[0]!=0) res[0][215]=a13;
  if (res[0]!=0) res[0][216]=a00;
  if (res[0]!=0) res[0][217]=a00;
  if (res[0]!=0) res[0][218]=a00;
  a25=(a00<a13);
  a13=(a13<a00);
  a18=(a25-a13);
  if (res[0]!=0) res[0][219]=a18;
  if (res[0]!=0) res[0][220]=a00;
  if (res[0]!=0) res[0][221]=a00;
  if (res[0]!=0) res[0][222]=a00;
  a13=(a13+a25);
  if (res[0]!=0) res[0][223]=a13;
  return 0;
}

int scara_tutorial_regressor(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem){
  return casadi_f11(arg, res, iw, w, mem);
}

int scara_tutorial_regressor_checkout(void) {
  return 0;
}

void scara_tutorial_regressor_release(int mem) {
  (void)mem;
}

void scara_tutorial_regressor_incref(void) {
}

void scara_tutorial_regressor_decref(void) {
}

casadi_int scara_tutorial_regressor_n_in(void) { return 3;}

casadi_int scara_tutorial_regressor_n_out(void) { return 1;}

casadi_real scara_tutorial_regressor_default_in(casadi_int i) {
  switch (i) {
    default: return 0;
  }
}

const char* scara_tutorial_regressor_name_in(casadi_int i) {
  switch (i) {
    case 0: return "q";
    case 1: return "qd";
    case 2: return "qdd";
    default: return 0;
  }
}

const char* scara_tutorial_regressor_name_out(casadi_int i) {
  switch (i) {
    case 0: return "Y";
    default: return 0;
  }
}

const casadi_int* scara_tutorial_regressor_sparsity_in(casadi_int i) {
  switch (i) {
    case 0: return casadi_s0;
    case 1: return casadi_s0;
    case 2: return casadi_s0;
    default: return 0;
  }
}

const casadi_int* scara_tutorial_regressor_sparsity_out(casadi_int i) {
  switch (i) {
    case 0: return casadi_s4;
    default: return 0;
  }
}

int scara_tutorial_regressor_work(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w) {
  if (sz_arg) *sz_arg = 3;
  if (sz_res) *sz_res = 1;
  if (sz_iw) *sz_iw = 0;
  if (sz_w) *sz_w = 0;
  return 0;
}

int scara_tutorial_regressor_work_bytes(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w) {
  if (sz_arg) *sz_arg = 3*sizeof(const casadi_real*);
  if (sz_res) *sz_res = 1*sizeof(casadi_real*);
  if (sz_iw) *sz_iw = 0*sizeof(casadi_int);
  if (sz_w) *sz_w = 0*sizeof(casadi_real);
  return 0;
}

/* scara_tutorial_base_regressor:(q[4],qd[4],qdd[4])->(Yb[4x22]) */
static int casadi_f12(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem) {
  (void)arg; (void)res; (void)iw; (void)w; (void)mem;
  casadi_real a00, a01, a02, a03, a04, a05, a06, a07, a08, a09, a10, a11;
  casadi_real a12, a13, a14, a15, a16, a17, a18, a19, a20, a21, a22, a23;
  casadi_real a24;
  a00=arg[2]? arg[2][0] : 0;
  if (res[0]!=0) res[0][0]=a00;
  a01=0.;
  if (res[0]!=0) res[0][1]=a01;
  if (res[0]!=0) res[0][2]=a01;
  if (res[0]!=0) res[0][3]=a01;
  a02=arg[1]? arg[1][0] : 0;
  if (res[0]!=0) res[0][4]=a02;
  if (res[0]!=0) res[0][5]=a01;
  if (res[0]!=0) res[0][6]=a01;
  if (res[0]!=0) res[0][7]=a01;
  a03=(a01<a02);
  a04=(a02<a01);
  a05=(a03-a04);
  if (res[0]!=0) res[0][8]=a05;
  if (res[0]!=0) res[0][9]=a01;
  if (res[0]!=0) res[0][10]=a01;
  if (res[0]!=0) res[0][11]=a01;
  a04=(a04+a03);
  if (res[0]!=0) res[0][12]=a04;
  if (res[0]!=0) res[0][13]=a01;
  if (res[0]!=0) res[0][14]=a01;
  if (res[0]!=0) res[0][15]=a01;
  a04=2.5000000000000000e-01;
  a03=arg[0]? arg[0][1] : 0;
  a05=cos(a03);
  a05=(a04*a05);
  a06=(a05*a00);
  a07=casadi_sq(a02);
  a03=sin(a03);
  a04=(a04*a03);
  a03=(a07*a04);
  a08=(a06+a03);
  a09=arg[1]? arg[1][1] : 0;
  a10=casadi_sq(a09);
  a11=(a07+a10);
  a02=(2.*a02);
  a12=(a02*a09);
  a11=(a11+a12);
  a13=(a04*a11);
  a13=(a08-a13);
  a14=arg[2]? arg[2][1] : 0;
  a15=(a00+a14);
  a16=(a15*a05);
  a13=(a13+a16);
  if (res[0]!=0) res[0][16]=a13;
  if (res[0]!=0) res[0][17]=a08;
  if (res[0]!=0) res[0][18]=a01;
  if (res[0]!=0) res[0][19]=a01;
  a08=(a07*a05);
  a13=(a04*a00);
  a16=(a08-a13);
  a17=(a04*a15);
  a17=(a16-a17);
  a18=(a11*a05);
  a17=(a17-a18);
  if (res[0]!=0) res[0][20]=a17;
  if (res[0]!=0) res[0][21]=a16;
  if (res[0]!=0) res[0][22]=a01;
  if (res[0]!=0) res[0][23]=a01;
  if (res[0]!=0) res[0][24]=a15;
  if (res[0]!=0) res[0][25]=a15;
  if (res[0]!=0) res[0][26]=a01;
  if (res[0]!=0) res[0][27]=a01;
  if (res[0]!=0) res[0][28]=a01;
  if (res[0]!=0) res[0][29]=a14;
  if (res[0]!=0) res[0][30]=a01;
  if (res[0]!=0) res[0][31]=a01;
  if (res[0]!=0) res[0][32]=a01;
  if (res[0]!=0) res[0][33]=a09;
  if (res[0]!=0) res[0][34]=a01;
  if (res[0]!=0) res[0][35]=a01;
  if (res[0]!=0) res[0][36]=a01;
  a16=(a01<a09);
  a17=(a09<a01);
  a18=(a16-a17);
  if (res[0]!=0) res[0][37]=a18;
  if (res[0]!=0) res[0][38]=a01;
  if (res[0]!=0) res[0][39]=a01;
  if (res[0]!=0) res[0][40]=a01;
  a17=(a17+a16);
  if (res[0]!=0) res[0][41]=a17;
  if (res[0]!=0) res[0][42]=a01;
  if (res[0]!=0) res[0][43]=a01;
  if (res[0]!=0) res[0][44]=a01;
  if (res[0]!=0) res[0][45]=a01;
  a17=arg[2]? arg[2][2] : 0;
  if (res[0]!=0) res[0][46]=a17;
  if (res[0]!=0) res[0][47]=a01;
  if (res[0]!=0) res[0][48]=a01;
  if (res[0]!=0) res[0][49]=a01;
  a17=arg[1]? arg[1][2] : 0;
  if (res[0]!=0) res[0][50]=a17;
  if (res[0]!=0) res[0][51]=a01;
  if (res[0]!=0) res[0][52]=a01;
  if (res[0]!=0) res[0][53]=a01;
  a16=(a01<a17);
  a17=(a17<a01);
  a18=(a16-a17);
  if (res[0]!=0) res[0][54]=a18;
  if (res[0]!=0) res[0][55]=a01;
  if (res[0]!=0) res[0][56]=a01;
  if (res[0]!=0) res[0][57]=a01;
  a17=(a17+a16);
  if (res[0]!=0) res[0][58]=a17;
  if (res[0]!=0) res[0][59]=a01;
  a17=arg[0]? arg[0][3] : 0;
  a16=cos(a17);
  a18=(a06*a16);
  a19=(a03*a16);
  a18=(a18+a19);
  a17=sin(a17);
  a19=(a08*a17);
  a18=(a18+a19);
  a19=2.0000000000000001e-01;
  a20=(a19*a17);
  a21=(a12*a20);
  a18=(a18+a21);
  a00=(a19*a00);
  a21=(a00*a16);
  a18=(a18+a21);
  a14=(a19*a14);
  a21=(a14*a16);
  a18=(a18+a21);
  a07=(a19*a07);
  a21=(a07*a17);
  a18=(a18+a21);
  a10=(a19*a10);
  a21=(a10*a17);
  a18=(a18+a21);
  a21=(a13*a17);
  a18=(a18-a21);
  a19=(a19*a16);
  a21=(a16*a05);
  a21=(a19+a21);
  a22=(a04*a17);
  a21=(a21-a22);
  a22=arg[2]? arg[2][3] : 0;
  a15=(a15+a22);
  a23=(a21*a15);
  a23=(a18+a23);
  a04=(a04*a16);
  a04=(a20+a04);
  a05=(a17*a05);
  a04=(a04+a05);
  a05=arg[1]? arg[1][3] : 0;
  a24=casadi_sq(a05);
  a11=(a11+a24);
  a02=(a02*a05);
  a11=(a11+a02);
  a09=(2.*a09);
  a09=(a09*a05);
  a11=(a11+a09);
  a09=(a04*a11);
  a23=(a23-a09);
  if (res[0]!=0) res[0][60]=a23;
  a23=(a19*a15);
  a23=(a18+a23);
  a09=(a20*a11);
  a23=(a23-a09);
  if (res[0]!=0) res[0][61]=a23;
  if (res[0]!=0) res[0][62]=a01;
  if (res[0]!=0) res[0][63]=a18;
  a06=(a06*a17);
  a03=(a03*a17);
  a06=(a06+a03);
  a13=(a13*a16);
  a06=(a06+a13);
  a00=(a00*a17);
  a06=(a06+a00);
  a14=(a14*a17);
  a06=(a06+a14);
  a08=(a08*a16);
  a06=(a06-a08);
  a12=(a12*a19);
  a06=(a06-a12);
  a07=(a07*a16);
  a06=(a06-a07);
  a10=(a10*a16);
  a06=(a06-a10);
  a21=(a21*a11);
  a21=(a06+a21);
  a04=(a04*a15);
  a21=(a21+a04);
  a21=(-a21);
  if (res[0]!=0) res[0][64]=a21;
  a19=(a19*a11);
  a19=(a06+a19);
  a20=(a20*a15);
  a19=(a19+a20);
  a19=(-a19);
  if (res[0]!=0) res[0][65]=a19;
  if (res[0]!=0) res[0][66]=a01;
  a06=(-a06);
  if (res[0]!=0) res[0][67]=a06;
  if (res[0]!=0) res[0][68]=a15;
  if (res[0]!=0) res[0][69]=a15;
  if (res[0]!=0) res[0][70]=a01;
  if (res[0]!=0) res[0][71]=a15;
  if (res[0]!=0) res[0][72]=a01;
  if (res[0]!=0) res[0][73]=a01;
  if (res[0]!=0) res[0][74]=a01;
  if (res[0]!=0) res[0][75]=a22;
  if (res[0]!=0) res[0][76]=a01;
  if (res[0]!=0) res[0][77]=a01;
  if (res[0]!=0) res[0][78]=a01;
  if (res[0]!=0) res[0][79]=a05;
  if (res[0]!=0) res[0][80]=a01;
  if (res[0]!=0) res[0][81]=a01;
  if (res[0]!=0) res[0][82]=a01;
  a22=(a01<a05);
  a05=(a05<a01);
  a15=(a22-a05);
  if (res[0]!=0) res[0][83]=a15;
  if (res[0]!=0) res[0][84]=a01;
  if (res[0]!=0) res[0][85]=a01;
  if (res[0]!=0) res[0][86]=a01;
  a05=(a05+a22);
  if (res[0]!=0) res[0][87]=a05;
  return 0;
}

int scara_tutorial_base_regressor(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem){
  return casadi_f12(arg, res, iw, w, mem);
}

int scara_tutorial_base_regressor_checkout(void) {
  return 0;
}

void scara_tutorial_base_regressor_release(int mem) {
  (void)mem;
}

void scara_tutorial_base_regressor_incref(void) {
}

void scara_tutorial_base_regressor_decref(void) {
}

casadi_int scara_tutorial_base_regressor_n_in(void) { return 3;}

casadi_int scara_tutorial_base_regressor_n_out(void) { return 1;}

casadi_real scara_tutorial_base_regressor_default_in(casadi_int i) {
  switch (i) {
    default: return 0;
  }
}

const char* scara_tutorial_base_regressor_name_in(casadi_int i) {
  switch (i) {
    case 0: return "q";
    case 1: return "qd";
    case 2: return "qdd";
    default: return 0;
  }
}

const char* scara_tutorial_base_regressor_name_out(casadi_int i) {
  switch (i) {
    case 0: return "Yb";
    default: return 0;
  }
}

const casadi_int* scara_tutorial_base_regressor_sparsity_in(casadi_int i) {
  switch (i) {
    case 0: return casadi_s0;
    case 1: return casadi_s0;
    case 2: return casadi_s0;
    default: return 0;
  }
}

const casadi_int* scara_tutorial_base_regressor_sparsity_out(casadi_int i) {
  switch (i) {
    case 0: return casadi_s5;
    default: return 0;
  }
}

int scara_tutorial_base_regressor_work(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w) {
  if (sz_arg) *sz_arg = 3;
  if (sz_res) *sz_res = 1;
  if (sz_iw) *sz_iw = 0;
  if (sz_w) *sz_w = 0;
  return 0;
}

int scara_tutorial_base_regressor_work_bytes(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w) {
  if (sz_arg) *sz_arg = 3*sizeof(const casadi_real*);
  if (sz_res) *sz_res = 1*sizeof(casadi_real*);
  if (sz_iw) *sz_iw = 0*sizeof(casadi_int);
  if (sz_w) *sz_w = 0*sizeof(casadi_real);
  return 0;
}

/* scara_tutorial_ik:(pose[4])->(q[4x2],c,r) */
static int casadi_f13(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem) {
  (void)arg; (void)res; (void)iw; (void)w; (void)mem;
  casadi_real a0, a1, a2, a3, a4, a5, a6, a7, a8, a9;
  a0=arg[0]? arg[0][1] : 0;
  a1=arg[0]? arg[0][0] : 0;
  a2=atan2(a0,a1);
  a3=2.0000000000000001e-01;
  a4=1.;
  a5=-1.;
  a1=casadi_sq(a1);
  a0=casadi_sq(a0);
  a1=(a1+a0);
  a0=6.2500000000000000e-02;
  a0=(a1-a0);
  a6=4.0000000000000008e-02;
  a0=(a0-a6);
  a6=1.0000000000000001e-01;
  a0=(a0/a6);
  a7=casadi_fmin(a4,a0);
  a5=casadi_fmax(a5,a7);
  a7=casadi_sq(a5);
  a4=(a4-a7);
  a4=sqrt(a4);
  a4=(a3*a4);
  a7=2.5000000000000000e-01;
  a3=(a3*a5);
  a7=(a7+a3);
  a3=atan2(a4,a7);
  a8=(a2-a3);
  if (res[0]!=0) res[0][0]=a8;
  a5=acos(a5);
  if (res[0]!=0) res[0][1]=a5;
  a8=arg[0]? arg[0][2] : 0;
  a9=2.9999999999999999e-01;
  a8=(a8-a9);
  a8=(a8-a6);
  if (res[0]!=0) res[0][2]=a8;
  a6=arg[0]? arg[0][3] : 0;
  a6=(a6-a2);
  a9=(a6-a5);
  a9=(a9+a3);
  if (res[0]!=0) res[0][3]=a9;
  a4=(-a4);
  a4=atan2(a4,a7);
  a2=(a2-a4);
  if (res[0]!=0) res[0][4]=a2;
  a2=(-a5);
  if (res[0]!=0) res[0][5]=a2;
  if (res[0]!=0) res[0][6]=a8;
  a6=(a6+a4);
  a6=(a6+a5);
  if (res[0]!=0) res[0][7]=a6;
  if (res[1]!=0) res[1][0]=a0;
  a1=sqrt(a1);
  if (res[2]!=0) res[2][0]=a1;
  return 0;
}

int scara_tutorial_ik(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem){
  return casadi_f13(arg, res, iw, w, mem);
}

int scara_tutorial_ik_checkout(void) {
  return 0;
}

void scara_tutorial_ik_release(int mem) {
  (void)mem;
}

void scara_tutorial_ik_incref(void) {
}

void scara_tutorial_ik_decref(void) {
}

casadi_int scara_tutorial_ik_n_in(void) { return 1;}

casadi_int scara_tutorial_ik_n_out(void) { return 3;}

casadi_real scara_tutorial_ik_default_in(casadi_int i) {
  switch (i) {
    default: return 0;
  }
}

const char* scara_tutorial_ik_name_in(casadi_int i) {
  switch (i) {
    case 0: return "pose";
    default: return 0;
  }
}

const char* scara_tutorial_ik_name_out(casadi_int i) {
  switch (i) {
    case 0: return "q";
    case 1: return "c";
    case 2: return "r";
    default: return 0;
  }
}

const casadi_int* scara_tutorial_ik_sparsity_in(casadi_int i) {
  switch (i) {
    case 0: return casadi_s0;
    default: return 0;
  }
}

const casadi_int* scara_tutorial_ik_sparsity_out(casadi_int i) {
  switch (i) {
    case 0: return casadi_s6;
    case 1: return casadi_s3;
    case 2: return casadi_s3;
    default: return 0;
  }
}

int scara_tutorial_ik_work(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w) {
  if (sz_arg) *sz_arg = 1;
  if (sz_res) *sz_res = 3;
  if (sz_iw) *sz_iw = 0;
  if (sz_w) *sz_w = 0;
  return 0;
}

int scara_tutorial_ik_work_bytes(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w) {
  if (sz_arg) *sz_arg = 1*sizeof(const casadi_real*);
  if (sz_res) *sz_res = 3*sizeof(casadi_real*);
  if (sz_iw) *sz_iw = 0*sizeof(casadi_int);
  if (sz_w) *sz_w = 0*sizeof(casadi_real);
  return 0;
}

/* ==== wrappers ==== */

int scara_tutorial_fk_eval_work(const SCARA_TUTORIAL_REAL q[4], SCARA_TUTORIAL_REAL T[16], SCARA_TUTORIAL_INT *iw, SCARA_TUTORIAL_REAL *w) {
  const SCARA_TUTORIAL_REAL *arg[SCARA_TUTORIAL_FK_SZ_ARG] = {q};
  SCARA_TUTORIAL_REAL *res[SCARA_TUTORIAL_FK_SZ_RES] = {T};
  return scara_tutorial_fk(arg, res, iw, w, 0);
}

int scara_tutorial_fk_eval(const SCARA_TUTORIAL_REAL q[4], SCARA_TUTORIAL_REAL T[16]) {
  return scara_tutorial_fk_eval_work(q, T, 0, 0);
}

int scara_tutorial_link_frames_eval_work(const SCARA_TUTORIAL_REAL q[4], SCARA_TUTORIAL_REAL T0[16], SCARA_TUTORIAL_REAL T1[16], SCARA_TUTORIAL_REAL T2[16], SCARA_TUTORIAL_REAL T3[16], SCARA_TUTORIAL_REAL T4[16], SCARA_TUTORIAL_INT *iw, SCARA_TUTORIAL_REAL *w) {
  const SCARA_TUTORIAL_REAL *arg[SCARA_TUTORIAL_LINK_FRAMES_SZ_ARG] = {q};
  SCARA_TUTORIAL_REAL *res[SCARA_TUTORIAL_LINK_FRAMES_SZ_RES] = {T0, T1, T2, T3, T4};
  return scara_tutorial_link_frames(arg, res, iw, w, 0);
}

int scara_tutorial_link_frames_eval(const SCARA_TUTORIAL_REAL q[4], SCARA_TUTORIAL_REAL T0[16], SCARA_TUTORIAL_REAL T1[16], SCARA_TUTORIAL_REAL T2[16], SCARA_TUTORIAL_REAL T3[16], SCARA_TUTORIAL_REAL T4[16]) {
  return scara_tutorial_link_frames_eval_work(q, T0, T1, T2, T3, T4, 0, 0);
}

int scara_tutorial_jacobian_eval_work(const SCARA_TUTORIAL_REAL q[4], SCARA_TUTORIAL_REAL J[24], SCARA_TUTORIAL_INT *iw, SCARA_TUTORIAL_REAL *w) {
  const SCARA_TUTORIAL_REAL *arg[SCARA_TUTORIAL_JACOBIAN_SZ_ARG] = {q};
  SCARA_TUTORIAL_REAL *res[SCARA_TUTORIAL_JACOBIAN_SZ_RES] = {J};
  return scara_tutorial_jacobian(arg, res, iw, w, 0);
}

int scara_tutorial_jacobian_eval(const SCARA_TUTORIAL_REAL q[4], SCARA_TUTORIAL_REAL J[24]) {
  return scara_tutorial_jacobian_eval_work(q, J, 0, 0);
}

int scara_tutorial_mass_matrix_eval_work(const SCARA_TUTORIAL_REAL q[4], SCARA_TUTORIAL_REAL M[16], SCARA_TUTORIAL_INT *iw, SCARA_TUTORIAL_REAL *w) {
  const SCARA_TUTORIAL_REAL *arg[SCARA_TUTORIAL_MASS_MATRIX_SZ_ARG] = {q};
  SCARA_TUTORIAL_REAL *res[SCARA_TUTORIAL_MASS_MATRIX_SZ_RES] = {M};
  return scara_tutorial_mass_matrix(arg, res, iw, w, 0);
}

int scara_tutorial_mass_matrix_eval(const SCARA_TUTORIAL_REAL q[4], SCARA_TUTORIAL_REAL M[16]) {
  return scara_tutorial_mass_matrix_eval_work(q, M, 0, 0);
}

int scara_tutorial_coriolis_eval_work(const SCARA_TUTORIAL_REAL q[4], const SCARA_TUTORIAL_REAL qd[4], SCARA_TUTORIAL_REAL C[16], SCARA_TUTORIAL_INT *iw, SCARA_TUTORIAL_REAL *w) {
  const SCARA_TUTORIAL_REAL *arg[SCARA_TUTORIAL_CORIOLIS_SZ_ARG] = {q, qd};
  SCARA_TUTORIAL_REAL *res[SCARA_TUTORIAL_CORIOLIS_SZ_RES] = {C};
  return scara_tutorial_coriolis(arg, res, iw, w, 0);
}

int scara_tutorial_coriolis_eval(const SCARA_TUTORIAL_REAL q[4], const SCARA_TUTORIAL_REAL qd[4], SCARA_TUTORIAL_REAL C[16]) {
  return scara_tutorial_coriolis_eval_work(q, qd, C, 0, 0);
}

int scara_tutorial_gravity_torque_eval_work(const SCARA_TUTORIAL_REAL q[4], SCARA_TUTORIAL_REAL G[4], SCARA_TUTORIAL_INT *iw, SCARA_TUTORIAL_REAL *w) {
  const SCARA_TUTORIAL_REAL *arg[SCARA_TUTORIAL_GRAVITY_TORQUE_SZ_ARG] = {q};
  SCARA_TUTORIAL_REAL *res[SCARA_TUTORIAL_GRAVITY_TORQUE_SZ_RES] = {G};
  return scara_tutorial_gravity_torque(arg, res, iw, w, 0);
}

int scara_tutorial_gravity_torque_eval(const SCARA_TUTORIAL_REAL q[4], SCARA_TUTORIAL_REAL G[4]) {
  return scara_tutorial_gravity_torque_eval_work(q, G, 0, 0);
}

int scara_tutorial_friction_torque_eval_work(const SCARA_TUTORIAL_REAL qd[4], SCARA_TUTORIAL_REAL F[4], SCARA_TUTORIAL_INT *iw, SCARA_TUTORIAL_REAL *w) {
  const SCARA_TUTORIAL_REAL *arg[SCARA_TUTORIAL_FRICTION_TORQUE_SZ_ARG] = {qd};
  SCARA_TUTORIAL_REAL *res[SCARA_TUTORIAL_FRICTION_TORQUE_SZ_RES] = {F};
  return scara_tutorial_friction_torque(arg, res, iw, w, 0);
}

int scara_tutorial_friction_torque_eval(const SCARA_TUTORIAL_REAL qd[4], SCARA_TUTORIAL_REAL F[4]) {
  return scara_tutorial_friction_torque_eval_work(qd, F, 0, 0);
}

int scara_tutorial_inverse_dynamics_eval_work(const SCARA_TUTORIAL_REAL q[4], const SCARA_TUTORIAL_REAL qd[4], const SCARA_TUTORIAL_REAL qdd[4], SCARA_TUTORIAL_REAL tau[4], SCARA_TUTORIAL_INT *iw, SCARA_TUTORIAL_REAL *w) {
  const SCARA_TUTORIAL_REAL *arg[SCARA_TUTORIAL_INVERSE_DYNAMICS_SZ_ARG] = {q, qd, qdd};
  SCARA_TUTORIAL_REAL *res[SCARA_TUTORIAL_INVERSE_DYNAMICS_SZ_RES] = {tau};
  return scara_tutorial_inverse_dynamics(arg, res, iw, w, 0);
}

int scara_tutorial_inverse_dynamics_eval(const SCARA_TUTORIAL_REAL q[4], const SCARA_TUTORIAL_REAL qd[4], const SCARA_TUTORIAL_REAL qdd[4], SCARA_TUTORIAL_REAL tau[4]) {
  return scara_tutorial_inverse_dynamics_eval_work(q, qd, qdd, tau, 0, 0);
}

int scara_tutorial_forward_dynamics_eval_work(const SCARA_TUTORIAL_REAL q[4], const SCARA_TUTORIAL_REAL qd[4], const SCARA_TUTORIAL_REAL tau[4], SCARA_TUTORIAL_REAL qdd[4], SCARA_TUTORIAL_INT *iw, SCARA_TUTORIAL_REAL *w) {
  const SCARA_TUTORIAL_REAL *arg[SCARA_TUTORIAL_FORWARD_DYNAMICS_SZ_ARG] = {q, qd, tau};
  SCARA_TUTORIAL_REAL *res[SCARA_TUTORIAL_FORWARD_DYNAMICS_SZ_RES] = {qdd};
  return scara_tutorial_forward_dynamics(arg, res, iw, w, 0);
}

int scara_tutorial_forward_dynamics_eval(const SCARA_TUTORIAL_REAL q[4], const SCARA_TUTORIAL_REAL qd[4], const SCARA_TUTORIAL_REAL tau[4], SCARA_TUTORIAL_REAL qdd[4]) {
  return scara_tutorial_forward_dynamics_eval_work(q, qd, tau, qdd, 0, 0);
}

int scara_tutorial_kinetic_energy_eval_work(const SCARA_TUTORIAL_REAL q[4], const SCARA_TUTORIAL_REAL qd[4], SCARA_TUTORIAL_REAL KE[1], SCARA_TUTORIAL_INT *iw, SCARA_TUTORIAL_REAL *w) {
  const SCARA_TUTORIAL_REAL *arg[SCARA_TUTORIAL_KINETIC_ENERGY_SZ_ARG] = {q, qd};
  SCARA_TUTORIAL_REAL *res[SCARA_TUTORIAL_KINETIC_ENERGY_SZ_RES] = {KE};
  return scara_tutorial_kinetic_energy(arg, res, iw, w, 0);
}

int scara_tutorial_kinetic_energy_eval(const SCARA_TUTORIAL_REAL q[4], const SCARA_TUTORIAL_REAL qd[4], SCARA_TUTORIAL_REAL KE[1]) {
  return scara_tutorial_kinetic_energy_eval_work(q, qd, KE, 0, 0);
}

int scara_tutorial_potential_energy_eval_work(const SCARA_TUTORIAL_REAL q[4], SCARA_TUTORIAL_REAL PE[1], SCARA_TUTORIAL_INT *iw, SCARA_TUTORIAL_REAL *w) {
  const SCARA_TUTORIAL_REAL *arg[SCARA_TUTORIAL_POTENTIAL_ENERGY_SZ_ARG] = {q};
  SCARA_TUTORIAL_REAL *res[SCARA_TUTORIAL_POTENTIAL_ENERGY_SZ_RES] = {PE};
  return scara_tutorial_potential_energy(arg, res, iw, w, 0);
}

int scara_tutorial_potential_energy_eval(const SCARA_TUTORIAL_REAL q[4], SCARA_TUTORIAL_REAL PE[1]) {
  return scara_tutorial_potential_energy_eval_work(q, PE, 0, 0);
}

int scara_tutorial_regressor_eval_work(const SCARA_TUTORIAL_REAL q[4], const SCARA_TUTORIAL_REAL qd[4], const SCARA_TUTORIAL_REAL qdd[4], SCARA_TUTORIAL_REAL Y[224], SCARA_TUTORIAL_INT *iw, SCARA_TUTORIAL_REAL *w) {
  const SCARA_TUTORIAL_REAL *arg[SCARA_TUTORIAL_REGRESSOR_SZ_ARG] = {q, qd, qdd};
  SCARA_TUTORIAL_REAL *res[SCARA_TUTORIAL_REGRESSOR_SZ_RES] = {Y};
  return scara_tutorial_regressor(arg, res, iw, w, 0);
}

int scara_tutorial_regressor_eval(const SCARA_TUTORIAL_REAL q[4], const SCARA_TUTORIAL_REAL qd[4], const SCARA_TUTORIAL_REAL qdd[4], SCARA_TUTORIAL_REAL Y[224]) {
  return scara_tutorial_regressor_eval_work(q, qd, qdd, Y, 0, 0);
}

int scara_tutorial_base_regressor_eval_work(const SCARA_TUTORIAL_REAL q[4], const SCARA_TUTORIAL_REAL qd[4], const SCARA_TUTORIAL_REAL qdd[4], SCARA_TUTORIAL_REAL Yb[88], SCARA_TUTORIAL_INT *iw, SCARA_TUTORIAL_REAL *w) {
  const SCARA_TUTORIAL_REAL *arg[SCARA_TUTORIAL_BASE_REGRESSOR_SZ_ARG] = {q, qd, qdd};
  SCARA_TUTORIAL_REAL *res[SCARA_TUTORIAL_BASE_REGRESSOR_SZ_RES] = {Yb};
  return scara_tutorial_base_regressor(arg, res, iw, w, 0);
}

int scara_tutorial_base_regressor_eval(const SCARA_TUTORIAL_REAL q[4], const SCARA_TUTORIAL_REAL qd[4], const SCARA_TUTORIAL_REAL qdd[4], SCARA_TUTORIAL_REAL Yb[88]) {
  return scara_tutorial_base_regressor_eval_work(q, qd, qdd, Yb, 0, 0);
}

int scara_tutorial_ik_eval_work(const SCARA_TUTORIAL_REAL pose[4], SCARA_TUTORIAL_REAL q[8], SCARA_TUTORIAL_REAL c[1], SCARA_TUTORIAL_REAL r[1], SCARA_TUTORIAL_INT *iw, SCARA_TUTORIAL_REAL *w) {
  const SCARA_TUTORIAL_REAL *arg[SCARA_TUTORIAL_IK_SZ_ARG] = {pose};
  SCARA_TUTORIAL_REAL *res[SCARA_TUTORIAL_IK_SZ_RES] = {q, c, r};
  return scara_tutorial_ik(arg, res, iw, w, 0);
}

int scara_tutorial_ik_eval(const SCARA_TUTORIAL_REAL pose[4], SCARA_TUTORIAL_REAL q[8], SCARA_TUTORIAL_REAL c[1], SCARA_TUTORIAL_REAL r[1]) {
  return scara_tutorial_ik_eval_work(pose, q, c, r, 0, 0);
}
