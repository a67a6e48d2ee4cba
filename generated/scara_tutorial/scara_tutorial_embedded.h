/* GENERATED FILE - DO NOT EDIT. Made by scara-sym 0.1.0 from the robot file scara_tutorial.toml
   (sha256 83f5c3d9050677e25697dec227a688c1da46d4c819998f0e5d3ffee4027c8f44). Regenerate with: scara-sym derive */
/* Embedded C interface of robot 'scara_tutorial': 4 joints (RRPR),
   modified D-H.

   Build: compile scara_tutorial_embedded.c with any C99 compiler and link the math library, e.g.
       cc -std=c99 -O2 -c scara_tutorial_embedded.c
   Check a build on its target: cc -std=c99 -O2 scara_tutorial_selftest.c scara_tutorial_embedded.c -lm && ./a.out
   (exit status 0: every function agrees with the derivation's Python-side values to
   1e-12 relative to the largest entry of each output, on the states of scara_tutorial_test_vectors.h).
   Example: cc -std=c99 -O2 scara_tutorial_example.c scara_tutorial_embedded.c -lm -o example && ./example

   Conventions (scara-sym docs/conventions.md): SI units (m, rad, kg, s, N, N m), angles in rad.
   Every array is flat and column-major (CasADi's order): entry (r, c) of an R x C matrix is
   X[r + R*c]; a 4x4 pose T holds its position in T[12], T[13], T[14].

   Calls: <fn>_eval(inputs..., outputs...) and <fn>_eval_work(inputs..., outputs..., iw, w) return 0
   on success (CasADi's convention; these closed forms do not fail). Inputs and outputs must not
   overlap. <fn>_eval keeps its work arrays (sizes <FN>_SZ_IW, <FN>_SZ_W below) in automatic storage;
   <fn>_eval_work takes them from the caller (a null pointer where the size is 0).
   <fn>(arg, res, iw, w, mem) is CasADi's own entry point, <fn>_work its sizes.

   Memory and threads: nothing is allocated, and the library has no mutable static state: every
   function is re-entrant and thread-safe (concurrent callers need their own iw/w for _eval_work).
   Intermediate values are locals of each function (registers or stack); their number is given per function.

   Precision: SCARA_TUTORIAL_REAL is double unless defined otherwise (the same way) when compiling
   scara_tutorial_embedded.c and its users, e.g. -DSCARA_TUTORIAL_REAL=float for a single-precision FPU (the self-test
   then needs -DSCARA_TUTORIAL_SELFTEST_TOL=1e-5 or so). */
#ifndef SCARA_TUTORIAL_EMBEDDED_H
#define SCARA_TUTORIAL_EMBEDDED_H

#ifdef __cplusplus
extern "C" {
#endif

#ifndef SCARA_TUTORIAL_REAL
#define SCARA_TUTORIAL_REAL double
#endif
#ifndef SCARA_TUTORIAL_INT
#define SCARA_TUTORIAL_INT int
#endif

#define SCARA_TUTORIAL_N 4
#define SCARA_TUTORIAL_JOINT_TYPES "RRPR"
#define SCARA_TUTORIAL_ROBOT_SHA256 "83f5c3d9050677e25697dec227a688c1da46d4c819998f0e5d3ffee4027c8f44"

/* Joint limits [joint][0: lower, 1: upper] (1: rad, 2: rad, 3: m, 4: rad) */
extern const SCARA_TUTORIAL_REAL scara_tutorial_qlim[4][2];

/* ---- scara_tutorial_fk -------------------------------------------------------------------------
   Tool pose in the world frame: T(q) = base T_01 ... T_{n-1,n} tool.
   in  q[4]: joint positions (1: rad, 2: rad, 3: m, 4: rad)
   out T[16]: 4x4, column-major T[r + 4*c] (row r, column c); homogeneous pose, T[3] = T[7] = T[11]
         = 0, T[15] = 1: rotation columns T[0..2], T[4..6], T[8..10], position x, y, z T[12], T[13],
         T[14] (m)
   work: 0 ints, 0 reals; 7 intermediate values as locals; 41 CasADi instructions */
#define SCARA_TUTORIAL_FK_SZ_ARG 1
#define SCARA_TUTORIAL_FK_SZ_RES 1
#define SCARA_TUTORIAL_FK_SZ_IW 0
#define SCARA_TUTORIAL_FK_SZ_W 0
int scara_tutorial_fk_eval(const SCARA_TUTORIAL_REAL q[4], SCARA_TUTORIAL_REAL T[16]);
int scara_tutorial_fk_eval_work(const SCARA_TUTORIAL_REAL q[4], SCARA_TUTORIAL_REAL T[16], SCARA_TUTORIAL_INT *iw, SCARA_TUTORIAL_REAL *w);
int scara_tutorial_fk(const SCARA_TUTORIAL_REAL **arg, SCARA_TUTORIAL_REAL **res, SCARA_TUTORIAL_INT *iw, SCARA_TUTORIAL_REAL *w, int mem);
int scara_tutorial_fk_work(SCARA_TUTORIAL_INT *sz_arg, SCARA_TUTORIAL_INT *sz_res, SCARA_TUTORIAL_INT *sz_iw, SCARA_TUTORIAL_INT *sz_w);

/* ---- scara_tutorial_link_frames ----------------------------------------------------------------
   World pose of each link frame 0..n (0: the base, n: the last link, no tool): T_i(q) = base T_01
   ... T_{i-1,i}.
   in  q[4]: joint positions (1: rad, 2: rad, 3: m, 4: rad)
   out T0[16]: 4x4, column-major T0[r + 4*c] (row r, column c); pose of link frame i (T0: the base),
         laid out as fk's T (m)
   out T1[16]: 4x4, column-major T1[r + 4*c] (row r, column c); pose of link frame i (T0: the base),
         laid out as fk's T (m)
   out T2[16]: 4x4, column-major T2[r + 4*c] (row r, column c); pose of link frame i (T0: the base),
         laid out as fk's T (m)
   out T3[16]: 4x4, column-major T3[r + 4*c] (row r, column c); pose of link frame i (T0: the base),
         laid out as fk's T (m)
   out T4[16]: 4x4, column-major T4[r + 4*c] (row r, column c); pose of link frame i (T0: the base),
         laid out as fk's T (m)
   work: 0 ints, 0 reals; 10 intermediate values as locals; 109 CasADi instructions */
#define SCARA_TUTORIAL_LINK_FRAMES_SZ_ARG 1
#define SCARA_TUTORIAL_LINK_FRAMES_SZ_RES 5
#define SCARA_TUTORIAL_LINK_FRAMES_SZ_IW 0
#define SCARA_TUTORIAL_LINK_FRAMES_SZ_W 0
int scara_tutorial_link_frames_eval(const SCARA_TUTORIAL_REAL q[4], SCARA_TUTORIAL_REAL T0[16], SCARA_TUTORIAL_REAL T1[16], SCARA_TUTORIAL_REAL T2[16], SCARA_TUTORIAL_REAL T3[16], SCARA_TUTORIAL_REAL T4[16]);
int scara_tutorial_link_frames_eval_work(const SCARA_TUTORIAL_REAL q[4], SCARA_TUTORIAL_REAL T0[16], SCARA_TUTORIAL_REAL T1[16], SCARA_TUTORIAL_REAL T2[16], SCARA_TUTORIAL_REAL T3[16], SCARA_TUTORIAL_REAL T4[16], SCARA_TUTORIAL_INT *iw, SCARA_TUTORIAL_REAL *w);
int scara_tutorial_link_frames(const SCARA_TUTORIAL_REAL **arg, SCARA_TUTORIAL_REAL **res, SCARA_TUTORIAL_INT *iw, SCARA_TUTORIAL_REAL *w, int mem);
int scara_tutorial_link_frames_work(SCARA_TUTORIAL_INT *sz_arg, SCARA_TUTORIAL_INT *sz_res, SCARA_TUTORIAL_INT *sz_iw, SCARA_TUTORIAL_INT *sz_w);

/* ---- scara_tutorial_jacobian -------------------------------------------------------------------
   Geometric Jacobian of the tool point in the world frame: [v; omega] = J(q) qd.
   in  q[4]: joint positions (1: rad, 2: rad, 3: m, 4: rad)
   out J[24]: 6x4, column-major J[r + 6*j] (row r, column j); rows 0-2 linear velocity v (m/s), rows
         3-5 angular velocity omega (rad/s), per unit joint rate
   work: 0 ints, 0 reals; 6 intermediate values as locals; 43 CasADi instructions */
#define SCARA_TUTORIAL_JACOBIAN_SZ_ARG 1
#define SCARA_TUTORIAL_JACOBIAN_SZ_RES 1
#define SCARA_TUTORIAL_JACOBIAN_SZ_IW 0
#define SCARA_TUTORIAL_JACOBIAN_SZ_W 0
int scara_tutorial_jacobian_eval(const SCARA_TUTORIAL_REAL q[4], SCARA_TUTORIAL_REAL J[24]);
int scara_tutorial_jacobian_eval_work(const SCARA_TUTORIAL_REAL q[4], SCARA_TUTORIAL_REAL J[24], SCARA_TUTORIAL_INT *iw, SCARA_TUTORIAL_REAL *w);
int scara_tutorial_jacobian(const SCARA_TUTORIAL_REAL **arg, SCARA_TUTORIAL_REAL **res, SCARA_TUTORIAL_INT *iw, SCARA_TUTORIAL_REAL *w, int mem);
int scara_tutorial_jacobian_work(SCARA_TUTORIAL_INT *sz_arg, SCARA_TUTORIAL_INT *sz_res, SCARA_TUTORIAL_INT *sz_iw, SCARA_TUTORIAL_INT *sz_w);

/* ---- scara_tutorial_mass_matrix ----------------------------------------------------------------
   Joint-space inertia, symmetric positive definite, rotor inertia included: M(q) = sum_i m_i Jv_i^T
   Jv_i + Jw_i^T I_i Jw_i + diag(G^2 Jm).
   in  q[4]: joint positions (1: rad, 2: rad, 3: m, 4: rad)
   out M[16]: 4x4, column-major M[i + 4*j] (row i, column j); mass matrix (kg m^2 between revolute
         joints, kg m between a revolute and a prismatic one, kg between prismatic ones)
   work: 0 ints, 0 reals; 3 intermediate values as locals; 31 CasADi instructions */
#define SCARA_TUTORIAL_MASS_MATRIX_SZ_ARG 1
#define SCARA_TUTORIAL_MASS_MATRIX_SZ_RES 1
#define SCARA_TUTORIAL_MASS_MATRIX_SZ_IW 0
#define SCARA_TUTORIAL_MASS_MATRIX_SZ_W 0
int scara_tutorial_mass_matrix_eval(const SCARA_TUTORIAL_REAL q[4], SCARA_TUTORIAL_REAL M[16]);
int scara_tutorial_mass_matrix_eval_work(const SCARA_TUTORIAL_REAL q[4], SCARA_TUTORIAL_REAL M[16], SCARA_TUTORIAL_INT *iw, SCARA_TUTORIAL_REAL *w);
int scara_tutorial_mass_matrix(const SCARA_TUTORIAL_REAL **arg, SCARA_TUTORIAL_REAL **res, SCARA_TUTORIAL_INT *iw, SCARA_TUTORIAL_REAL *w, int mem);
int scara_tutorial_mass_matrix_work(SCARA_TUTORIAL_INT *sz_arg, SCARA_TUTORIAL_INT *sz_res, SCARA_TUTORIAL_INT *sz_iw, SCARA_TUTORIAL_INT *sz_w);

/* ---- scara_tutorial_coriolis -------------------------------------------------------------------
   Coriolis/centrifugal matrix from the Christoffel symbols of M: C(q, qd)_kj = sum_i Gamma_kij
   qd_i; dM/dt - 2C is skew-symmetric.
   in  q[4]: joint positions (1: rad, 2: rad, 3: m, 4: rad)
   in  qd[4]: joint velocities (1: rad/s, 2: rad/s, 3: m/s, 4: rad/s)
   out C[16]: 4x4, column-major C[i + 4*j] (row i, column j); Coriolis/centrifugal matrix; C qd is
         the velocity torque, in the units of tau
   work: 0 ints, 0 reals; 4 intermediate values as locals; 30 CasADi instructions */
#define SCARA_TUTORIAL_CORIOLIS_SZ_ARG 2
#define SCARA_TUTORIAL_CORIOLIS_SZ_RES 1
#define SCARA_TUTORIAL_CORIOLIS_SZ_IW 0
#define SCARA_TUTORIAL_CORIOLIS_SZ_W 0
int scara_tutorial_coriolis_eval(const SCARA_TUTORIAL_REAL q[4], const SCARA_TUTORIAL_REAL qd[4], SCARA_TUTORIAL_REAL C[16]);
int scara_tutorial_coriolis_eval_work(const SCARA_TUTORIAL_REAL q[4], const SCARA_TUTORIAL_REAL qd[4], SCARA_TUTORIAL_REAL C[16], SCARA_TUTORIAL_INT *iw, SCARA_TUTORIAL_REAL *w);
int scara_tutorial_coriolis(const SCARA_TUTORIAL_REAL **arg, SCARA_TUTORIAL_REAL **res, SCARA_TUTORIAL_INT *iw, SCARA_TUTORIAL_REAL *w, int mem);
int scara_tutorial_coriolis_work(SCARA_TUTORIAL_INT *sz_arg, SCARA_TUTORIAL_INT *sz_res, SCARA_TUTORIAL_INT *sz_iw, SCARA_TUTORIAL_INT *sz_w);

/* ---- scara_tutorial_gravity_torque -------------------------------------------------------------
   Gravity torque: G(q) = dV/dq.
   in  q[4]: joint positions (1: rad, 2: rad, 3: m, 4: rad)
   out G[4]: gravity torque (1: N m, 2: N m, 3: N, 4: N m)
   work: 0 ints, 0 reals; 2 intermediate values as locals; 6 CasADi instructions */
#define SCARA_TUTORIAL_GRAVITY_TORQUE_SZ_ARG 1
#define SCARA_TUTORIAL_GRAVITY_TORQUE_SZ_RES 1
#define SCARA_TUTORIAL_GRAVITY_TORQUE_SZ_IW 0
#define SCARA_TUTORIAL_GRAVITY_TORQUE_SZ_W 0
int scara_tutorial_gravity_torque_eval(const SCARA_TUTORIAL_REAL q[4], SCARA_TUTORIAL_REAL G[4]);
int scara_tutorial_gravity_torque_eval_work(const SCARA_TUTORIAL_REAL q[4], SCARA_TUTORIAL_REAL G[4], SCARA_TUTORIAL_INT *iw, SCARA_TUTORIAL_REAL *w);
int scara_tutorial_gravity_torque(const SCARA_TUTORIAL_REAL **arg, SCARA_TUTORIAL_REAL **res, SCARA_TUTORIAL_INT *iw, SCARA_TUTORIAL_REAL *w, int mem);
int scara_tutorial_gravity_torque_work(SCARA_TUTORIAL_INT *sz_arg, SCARA_TUTORIAL_INT *sz_res, SCARA_TUTORIAL_INT *sz_iw, SCARA_TUTORIAL_INT *sz_w);

/* ---- scara_tutorial_friction_torque ------------------------------------------------------------
   Friction torque the motor adds, at the link side: F(qd) = B G^2 qd + |G| Tc(sign qd); Tc(sign qd)
   is Tc_pos for qd > 0, Tc_neg for qd < 0, 0 at rest.
   in  qd[4]: joint velocities (1: rad/s, 2: rad/s, 3: m/s, 4: rad/s)
   out F[4]: friction torque (1: N m, 2: N m, 3: N, 4: N m)
   work: 0 ints, 0 reals; 2 intermediate values as locals; 15 CasADi instructions */
#define SCARA_TUTORIAL_FRICTION_TORQUE_SZ_ARG 1
#define SCARA_TUTORIAL_FRICTION_TORQUE_SZ_RES 1
#define SCARA_TUTORIAL_FRICTION_TORQUE_SZ_IW 0
#define SCARA_TUTORIAL_FRICTION_TORQUE_SZ_W 0
int scara_tutorial_friction_torque_eval(const SCARA_TUTORIAL_REAL qd[4], SCARA_TUTORIAL_REAL F[4]);
int scara_tutorial_friction_torque_eval_work(const SCARA_TUTORIAL_REAL qd[4], SCARA_TUTORIAL_REAL F[4], SCARA_TUTORIAL_INT *iw, SCARA_TUTORIAL_REAL *w);
int scara_tutorial_friction_torque(const SCARA_TUTORIAL_REAL **arg, SCARA_TUTORIAL_REAL **res, SCARA_TUTORIAL_INT *iw, SCARA_TUTORIAL_REAL *w, int mem);
int scara_tutorial_friction_torque_work(SCARA_TUTORIAL_INT *sz_arg, SCARA_TUTORIAL_INT *sz_res, SCARA_TUTORIAL_INT *sz_iw, SCARA_TUTORIAL_INT *sz_w);

/* ---- scara_tutorial_inverse_dynamics -----------------------------------------------------------
   Inverse dynamics at the link side of the gearbox: tau = M(q) qdd + C(q, qd) qd + G(q) + F(qd).
   in  q[4]: joint positions (1: rad, 2: rad, 3: m, 4: rad)
   in  qd[4]: joint velocities (1: rad/s, 2: rad/s, 3: m/s, 4: rad/s)
   in  qdd[4]: joint accelerations (1: rad/s^2, 2: rad/s^2, 3: m/s^2, 4: rad/s^2)
   out tau[4]: joint torques/forces at the link side (1: N m, 2: N m, 3: N, 4: N m)
   work: 0 ints, 0 reals; 14 intermediate values as locals; 71 CasADi instructions */
#define SCARA_TUTORIAL_INVERSE_DYNAMICS_SZ_ARG 3
#define SCARA_TUTORIAL_INVERSE_DYNAMICS_SZ_RES 1
#define SCARA_TUTORIAL_INVERSE_DYNAMICS_SZ_IW 0
#define SCARA_TUTORIAL_INVERSE_DYNAMICS_SZ_W 0
int scara_tutorial_inverse_dynamics_eval(const SCARA_TUTORIAL_REAL q[4], const SCARA_TUTORIAL_REAL qd[4], const SCARA_TUTORIAL_REAL qdd[4], SCARA_TUTORIAL_REAL tau[4]);
int scara_tutorial_inverse_dynamics_eval_work(const SCARA_TUTORIAL_REAL q[4], const SCARA_TUTORIAL_REAL qd[4], const SCARA_TUTORIAL_REAL qdd[4], SCARA_TUTORIAL_REAL tau[4], SCARA_TUTORIAL_INT *iw, SCARA_TUTORIAL_REAL *w);
int scara_tutorial_inverse_dynamics(const SCARA_TUTORIAL_REAL **arg, SCARA_TUTORIAL_REAL **res, SCARA_TUTORIAL_INT *iw, SCARA_TUTORIAL_REAL *w, int mem);
int scara_tutorial_inverse_dynamics_work(SCARA_TUTORIAL_INT *sz_arg, SCARA_TUTORIAL_INT *sz_res, SCARA_TUTORIAL_INT *sz_iw, SCARA_TUTORIAL_INT *sz_w);

/* ---- scara_tutorial_forward_dynamics -----------------------------------------------------------
   Forward dynamics, by an LDL^T factorisation of M (no inverse formed): qdd = M^-1 (tau - C qd - G
   - F).
   in  q[4]: joint positions (1: rad, 2: rad, 3: m, 4: rad)
   in  qd[4]: joint velocities (1: rad/s, 2: rad/s, 3: m/s, 4: rad/s)
   in  tau[4]: joint torques/forces at the link side (1: N m, 2: N m, 3: N, 4: N m)
   out qdd[4]: joint accelerations (1: rad/s^2, 2: rad/s^2, 3: m/s^2, 4: rad/s^2)
   work: 0 ints, 0 reals; 12 intermediate values as locals; 83 CasADi instructions */
#define SCARA_TUTORIAL_FORWARD_DYNAMICS_SZ_ARG 3
#define SCARA_TUTORIAL_FORWARD_DYNAMICS_SZ_RES 1
#define SCARA_TUTORIAL_FORWARD_DYNAMICS_SZ_IW 0
#define SCARA_TUTORIAL_FORWARD_DYNAMICS_SZ_W 0
int scara_tutorial_forward_dynamics_eval(const SCARA_TUTORIAL_REAL q[4], const SCARA_TUTORIAL_REAL qd[4], const SCARA_TUTORIAL_REAL tau[4], SCARA_TUTORIAL_REAL qdd[4]);
int scara_tutorial_forward_dynamics_eval_work(const SCARA_TUTORIAL_REAL q[4], const SCARA_TUTORIAL_REAL qd[4], const SCARA_TUTORIAL_REAL tau[4], SCARA_TUTORIAL_REAL qdd[4], SCARA_TUTORIAL_INT *iw, SCARA_TUTORIAL_REAL *w);
int scara_tutorial_forward_dynamics(const SCARA_TUTORIAL_REAL **arg, SCARA_TUTORIAL_REAL **res, SCARA_TUTORIAL_INT *iw, SCARA_TUTORIAL_REAL *w, int mem);
int scara_tutorial_forward_dynamics_work(SCARA_TUTORIAL_INT *sz_arg, SCARA_TUTORIAL_INT *sz_res, SCARA_TUTORIAL_INT *sz_iw, SCARA_TUTORIAL_INT *sz_w);

/* ---- scara_tutorial_kinetic_energy -------------------------------------------------------------
   Kinetic energy, rotors included: KE = qd^T M qd / 2.
   in  q[4]: joint positions (1: rad, 2: rad, 3: m, 4: rad)
   in  qd[4]: joint velocities (1: rad/s, 2: rad/s, 3: m/s, 4: rad/s)
   out KE[1]: kinetic energy (J)
   work: 0 ints, 0 reals; 7 intermediate values as locals; 43 CasADi instructions */
#define SCARA_TUTORIAL_KINETIC_ENERGY_SZ_ARG 2
#define SCARA_TUTORIAL_KINETIC_ENERGY_SZ_RES 1
#define SCARA_TUTORIAL_KINETIC_ENERGY_SZ_IW 0
#define SCARA_TUTORIAL_KINETIC_ENERGY_SZ_W 0
int scara_tutorial_kinetic_energy_eval(const SCARA_TUTORIAL_REAL q[4], const SCARA_TUTORIAL_REAL qd[4], SCARA_TUTORIAL_REAL KE[1]);
int scara_tutorial_kinetic_energy_eval_work(const SCARA_TUTORIAL_REAL q[4], const SCARA_TUTORIAL_REAL qd[4], SCARA_TUTORIAL_REAL KE[1], SCARA_TUTORIAL_INT *iw, SCARA_TUTORIAL_REAL *w);
int scara_tutorial_kinetic_energy(const SCARA_TUTORIAL_REAL **arg, SCARA_TUTORIAL_REAL **res, SCARA_TUTORIAL_INT *iw, SCARA_TUTORIAL_REAL *w, int mem);
int scara_tutorial_kinetic_energy_work(SCARA_TUTORIAL_INT *sz_arg, SCARA_TUTORIAL_INT *sz_res, SCARA_TUTORIAL_INT *sz_iw, SCARA_TUTORIAL_INT *sz_w);

/* ---- scara_tutorial_potential_energy -----------------------------------------------------------
   Potential energy of gravity, zero at the world origin: PE = -sum_i m_i g . p_ci.
   in  q[4]: joint positions (1: rad, 2: rad, 3: m, 4: rad)
   out PE[1]: potential energy (J)
   work: 0 ints, 0 reals; 3 intermediate values as locals; 6 CasADi instructions */
#define SCARA_TUTORIAL_POTENTIAL_ENERGY_SZ_ARG 1
#define SCARA_TUTORIAL_POTENTIAL_ENERGY_SZ_RES 1
#define SCARA_TUTORIAL_POTENTIAL_ENERGY_SZ_IW 0
#define SCARA_TUTORIAL_POTENTIAL_ENERGY_SZ_W 0
int scara_tutorial_potential_energy_eval(const SCARA_TUTORIAL_REAL q[4], SCARA_TUTORIAL_REAL PE[1]);
int scara_tutorial_potential_energy_eval_work(const SCARA_TUTORIAL_REAL q[4], SCARA_TUTORIAL_REAL PE[1], SCARA_TUTORIAL_INT *iw, SCARA_TUTORIAL_REAL *w);
int scara_tutorial_potential_energy(const SCARA_TUTORIAL_REAL **arg, SCARA_TUTORIAL_REAL **res, SCARA_TUTORIAL_INT *iw, SCARA_TUTORIAL_REAL *w, int mem);
int scara_tutorial_potential_energy_work(SCARA_TUTORIAL_INT *sz_arg, SCARA_TUTORIAL_INT *sz_res, SCARA_TUTORIAL_INT *sz_iw, SCARA_TUTORIAL_INT *sz_w);

/* ---- scara_tutorial_regressor ------------------------------------------------------------------
   Joint torques as a linear function of the 14 standard parameters of each joint
   (scara_sym.parameters: m, m c, inertia about the link frame's origin, G^2 Jm, G^2 B, Fc, Fo): tau
   = Y(q, qd, qdd) pi; Y depends on the geometry and gravity only; with pi = standard_parameters it
   is the inverse dynamics (exact Coulomb term: Fc sign(qd) + Fo [qd != 0]).
   in  q[4]: joint positions (1: rad, 2: rad, 3: m, 4: rad)
   in  qd[4]: joint velocities (1: rad/s, 2: rad/s, 3: m/s, 4: rad/s)
   in  qdd[4]: joint accelerations (1: rad/s^2, 2: rad/s^2, 3: m/s^2, 4: rad/s^2)
   out Y[224]: 4x56, column-major Y[i + 4*k] (row i, column k); regressor: column k is the torque of
         joint i per unit of standard parameter k (m1, mx1, ..., Fo1, m2, ...), in the units of tau
         per unit of that parameter
   work: 0 ints, 0 reals; 26 intermediate values as locals; 387 CasADi instructions */
#define SCARA_TUTORIAL_REGRESSOR_SZ_ARG 3
#define SCARA_TUTORIAL_REGRESSOR_SZ_RES 1
#define SCARA_TUTORIAL_REGRESSOR_SZ_IW 0
#define SCARA_TUTORIAL_REGRESSOR_SZ_W 0
int scara_tutorial_regressor_eval(const SCARA_TUTORIAL_REAL q[4], const SCARA_TUTORIAL_REAL qd[4], const SCARA_TUTORIAL_REAL qdd[4], SCARA_TUTORIAL_REAL Y[224]);
int scara_tutorial_regressor_eval_work(const SCARA_TUTORIAL_REAL q[4], const SCARA_TUTORIAL_REAL qd[4], const SCARA_TUTORIAL_REAL qdd[4], SCARA_TUTORIAL_REAL Y[224], SCARA_TUTORIAL_INT *iw, SCARA_TUTORIAL_REAL *w);
int scara_tutorial_regressor(const SCARA_TUTORIAL_REAL **arg, SCARA_TUTORIAL_REAL **res, SCARA_TUTORIAL_INT *iw, SCARA_TUTORIAL_REAL *w, int mem);
int scara_tutorial_regressor_work(SCARA_TUTORIAL_INT *sz_arg, SCARA_TUTORIAL_INT *sz_res, SCARA_TUTORIAL_INT *sz_iw, SCARA_TUTORIAL_INT *sz_w);

/* ---- scara_tutorial_base_regressor -------------------------------------------------------------
   The regressor's columns of the base parameters, the minimal combinations of the standard
   parameters the torques determine: tau = Y_b(q, qd, qdd) pi_b, pi_b = matrix pi; valid for gravity
   with the robot file's zero components (the base parameters are derived for that pattern); the
   generated module takes the columns BASE_PARAMETERS['kept'] of the regressor.
   in  q[4]: joint positions (1: rad, 2: rad, 3: m, 4: rad)
   in  qd[4]: joint velocities (1: rad/s, 2: rad/s, 3: m/s, 4: rad/s)
   in  qdd[4]: joint accelerations (1: rad/s^2, 2: rad/s^2, 3: m/s^2, 4: rad/s^2)
   out Yb[88]: 4x22, column-major Yb[i + 4*k] (row i, column k); base regressor: column k is the
         torque of joint i per unit of base parameter k (BASE_PARAMETERS names, expressions and
         matrix)
   work: 0 ints, 0 reals; 25 intermediate values as locals; 219 CasADi instructions */
#define SCARA_TUTORIAL_BASE_REGRESSOR_SZ_ARG 3
#define SCARA_TUTORIAL_BASE_REGRESSOR_SZ_RES 1
#define SCARA_TUTORIAL_BASE_REGRESSOR_SZ_IW 0
#define SCARA_TUTORIAL_BASE_REGRESSOR_SZ_W 0
int scara_tutorial_base_regressor_eval(const SCARA_TUTORIAL_REAL q[4], const SCARA_TUTORIAL_REAL qd[4], const SCARA_TUTORIAL_REAL qdd[4], SCARA_TUTORIAL_REAL Yb[88]);
int scara_tutorial_base_regressor_eval_work(const SCARA_TUTORIAL_REAL q[4], const SCARA_TUTORIAL_REAL qd[4], const SCARA_TUTORIAL_REAL qdd[4], SCARA_TUTORIAL_REAL Yb[88], SCARA_TUTORIAL_INT *iw, SCARA_TUTORIAL_REAL *w);
int scara_tutorial_base_regressor(const SCARA_TUTORIAL_REAL **arg, SCARA_TUTORIAL_REAL **res, SCARA_TUTORIAL_INT *iw, SCARA_TUTORIAL_REAL *w, int mem);
int scara_tutorial_base_regressor_work(SCARA_TUTORIAL_INT *sz_arg, SCARA_TUTORIAL_INT *sz_res, SCARA_TUTORIAL_INT *sz_iw, SCARA_TUTORIAL_INT *sz_w);

/* ---- scara_tutorial_ik -------------------------------------------------------------------------
   Closed-form inverse kinematics of a SCARA pose, both elbow branches: cos B = (|w|^2 - l1^2 -
   l2^2) / (2 l1 l2), elbow angle B = +-acos(cos B); no joint-limit check, angles not wrapped.
   in  pose[4]: x, y, z of the tool point and yaw = atan2(T[1], T[0]) of the tool frame (m, m, m,
         rad)
   out q[8]: 4x2, column-major q[i + 4*k] (row i, column k); column k = elbow branch k (0: elbow
         angle +acos c, 1: -acos c) (1: rad, 2: rad, 3: m, 4: rad)
   out c[1]: cosine of the elbow angle before clamping: |c| > 1 means out of reach (the branches are
         computed with c clamped to [-1, 1])
   out r[1]: distance of the wrist point from the first axis (m)
   work: 0 ints, 0 reals; 10 intermediate values as locals; 52 CasADi instructions */
#define SCARA_TUTORIAL_IK_SZ_ARG 1
#define SCARA_TUTORIAL_IK_SZ_RES 3
#define SCARA_TUTORIAL_IK_SZ_IW 0
#define SCARA_TUTORIAL_IK_SZ_W 0
int scara_tutorial_ik_eval(const SCARA_TUTORIAL_REAL pose[4], SCARA_TUTORIAL_REAL q[8], SCARA_TUTORIAL_REAL c[1], SCARA_TUTORIAL_REAL r[1]);
int scara_tutorial_ik_eval_work(const SCARA_TUTORIAL_REAL pose[4], SCARA_TUTORIAL_REAL q[8], SCARA_TUTORIAL_REAL c[1], SCARA_TUTORIAL_REAL r[1], SCARA_TUTORIAL_INT *iw, SCARA_TUTORIAL_REAL *w);
int scara_tutorial_ik(const SCARA_TUTORIAL_REAL **arg, SCARA_TUTORIAL_REAL **res, SCARA_TUTORIAL_INT *iw, SCARA_TUTORIAL_REAL *w, int mem);
int scara_tutorial_ik_work(SCARA_TUTORIAL_INT *sz_arg, SCARA_TUTORIAL_INT *sz_res, SCARA_TUTORIAL_INT *sz_iw, SCARA_TUTORIAL_INT *sz_w);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* SCARA_TUTORIAL_EMBEDDED_H */
