# GENERATED FILE - DO NOT EDIT. Made by scara-sym 0.1.0 from the robot file scara_tutorial.toml
# (sha256 83f5c3d9050677e25697dec227a688c1da46d4c819998f0e5d3ffee4027c8f44). Regenerate with: scara-sym derive
"""Closed forms of robot 'scara_tutorial' (RRPR), rebuilt as CasADi Functions.

Import and call `functions()` (numbers folded in) or `parametric_functions()` (parameter
vector p as the last input). Conventions: scara-sym docs/conventions.md.
"""
import math  # noqa: F401

import casadi as ca

NAME = 'scara_tutorial'
N = 4
JOINT_TYPES = 'RRPR'
CONVENTION = 'modified'
ROBOT_SHA256 = '83f5c3d9050677e25697dec227a688c1da46d4c819998f0e5d3ffee4027c8f44'
PARAM_NAMES = (
    'm_1',
    'rx_1',
    'ry_1',
    'rz_1',
    'Ixx_1',
    'Iyy_1',
    'Izz_1',
    'Ixy_1',
    'Iyz_1',
    'Ixz_1',
    'Jm_1',
    'G_1',
    'B_1',
    'Tc_pos_1',
    'Tc_neg_1',
    'm_2',
    'rx_2',
    'ry_2',
    'rz_2',
    'Ixx_2',
    'Iyy_2',
    'Izz_2',
    'Ixy_2',
    'Iyz_2',
    'Ixz_2',
    'Jm_2',
    'G_2',
    'B_2',
    'Tc_pos_2',
    'Tc_neg_2',
    'm_3',
    'rx_3',
    'ry_3',
    'rz_3',
    'Ixx_3',
    'Iyy_3',
    'Izz_3',
    'Ixy_3',
    'Iyz_3',
    'Ixz_3',
    'Jm_3',
    'G_3',
    'B_3',
    'Tc_pos_3',
    'Tc_neg_3',
    'm_4',
    'rx_4',
    'ry_4',
    'rz_4',
    'Ixx_4',
    'Iyy_4',
    'Izz_4',
    'Ixy_4',
    'Iyz_4',
    'Ixz_4',
    'Jm_4',
    'G_4',
    'B_4',
    'Tc_pos_4',
    'Tc_neg_4',
    'gx',
    'gy',
    'gz',
    'd_1',
    'a_1',
    'a_2',
    'd_4',
    'qmin_1',
    'qmax_1',
    'qmin_2',
    'qmax_2',
    'qmin_3',
    'qmax_3',
    'qmin_4',
    'qmax_4',
)
#: the robot file's parameter vector, in PARAM_NAMES order
PARAMS = (
    2.0,  # m_1
    0.0,  # rx_1
    0.0,  # ry_1
    -0.15,  # rz_1
    0.05,  # Ixx_1
    0.05,  # Iyy_1
    0.01,  # Izz_1
    0.0,  # Ixy_1
    0.0,  # Iyz_1
    0.0,  # Ixz_1
    0.001,  # Jm_1
    100.0,  # G_1
    0.001,  # B_1
    0.0,  # Tc_pos_1
    0.0,  # Tc_neg_1
    1.5,  # m_2
    0.125,  # rx_2
    0.0,  # ry_2
    0.0,  # rz_2
    0.03,  # Ixx_2
    0.03,  # Iyy_2
    0.005,  # Izz_2
    0.0,  # Ixy_2
    0.0,  # Iyz_2
    0.0,  # Ixz_2
    0.001,  # Jm_2
    100.0,  # G_2
    0.001,  # B_2
    0.0,  # Tc_pos_2
    0.0,  # Tc_neg_2
    0.8,  # m_3
    0.1,  # rx_3
    0.0,  # ry_3
    0.0,  # rz_3
    0.01,  # Ixx_3
    0.01,  # Iyy_3
    0.002,  # Izz_3
    0.0,  # Ixy_3
    0.0,  # Iyz_3
    0.0,  # Ixz_3
    0.0005,  # Jm_3
    50.0,  # G_3
    0.0005,  # B_3
    0.0,  # Tc_pos_3
    0.0,  # Tc_neg_3
    0.3,  # m_4
    0.0,  # rx_4
    0.0,  # ry_4
    0.05,  # rz_4
    0.001,  # Ixx_4
    0.001,  # Iyy_4
    0.0005,  # Izz_4
    0.0,  # Ixy_4
    0.0,  # Iyz_4
    0.0,  # Ixz_4
    0.0002,  # Jm_4
    50.0,  # G_4
    0.0002,  # B_4
    0.0,  # Tc_pos_4
    0.0,  # Tc_neg_4
    0.0,  # gx
    0.0,  # gy
    -9.81,  # gz
    0.3,  # d_1
    0.25,  # a_1
    0.2,  # a_2
    0.1,  # d_4
    -3.141592653589793,  # qmin_1
    3.141592653589793,  # qmax_1
    -3.141592653589793,  # qmin_2
    3.141592653589793,  # qmax_2
    0.0,  # qmin_3
    0.2,  # qmax_3
    -3.141592653589793,  # qmin_4
    3.141592653589793,  # qmax_4
)

# the lengths (a1 is p's a_1, ...) stay names in the closed forms, read from p by each builder

def groups(p):
    """Parameter groups k (each a polynomial in p) the closed forms are written in."""
    m_1 = p[0]
    rx_1 = p[1]
    ry_1 = p[2]
    rz_1 = p[3]
    Izz_1 = p[6]
    Jm_1 = p[10]
    G_1 = p[11]
    m_2 = p[15]
    rx_2 = p[16]
    ry_2 = p[17]
    rz_2 = p[18]
    Izz_2 = p[21]
    Jm_2 = p[25]
    G_2 = p[26]
    m_3 = p[30]
    rx_3 = p[31]
    ry_3 = p[32]
    rz_3 = p[33]
    Izz_3 = p[36]
    Jm_3 = p[40]
    G_3 = p[41]
    m_4 = p[45]
    rx_4 = p[46]
    ry_4 = p[47]
    rz_4 = p[48]
    Izz_4 = p[51]
    Jm_4 = p[55]
    G_4 = p[56]
    gx = p[60]
    gy = p[61]
    gz = p[62]
    d1 = p[63]
    a1 = p[64]
    a2 = p[65]
    d4 = p[66]
    k0 = Izz_1 + Izz_2 + Izz_3 + Izz_4 + Jm_1*G_1**2 + m_1*rx_1**2 + m_1*ry_1**2 + m_2*a1**2 + m_2*rx_2**2 + m_2*ry_2**2 + m_3*a1**2 + m_3*a2**2 + m_3*rx_3**2 + m_3*ry_3**2 + m_4*a1**2 + m_4*a2**2 + m_4*rx_4**2 + m_4*ry_4**2 + 2*a2*m_3*rx_3
    k1 = a1*a2*m_3 + a1*a2*m_4 + a1*m_2*rx_2 + a1*m_3*rx_3
    k2 = a1*m_2*ry_2 + a1*m_3*ry_3
    k3 = Izz_2 + Izz_3 + Izz_4 + m_2*rx_2**2 + m_2*ry_2**2 + m_3*a2**2 + m_3*rx_3**2 + m_3*ry_3**2 + m_4*a2**2 + m_4*rx_4**2 + m_4*ry_4**2 + 2*a2*m_3*rx_3
    k4 = Izz_4 + m_4*rx_4**2 + m_4*ry_4**2
    k5 = Izz_2 + Izz_3 + Izz_4 + Jm_2*G_2**2 + m_2*rx_2**2 + m_2*ry_2**2 + m_3*a2**2 + m_3*rx_3**2 + m_3*ry_3**2 + m_4*a2**2 + m_4*rx_4**2 + m_4*ry_4**2 + 2*a2*m_3*rx_3
    k6 = m_3 + m_4 + Jm_3*G_3**2
    k7 = Izz_4 + Jm_4*G_4**2 + m_4*rx_4**2 + m_4*ry_4**2
    k8 = gx*m_4*ry_4 - gy*m_4*rx_4
    k9 = gx*m_4*rx_4 + gy*m_4*ry_4
    k10 = a2*gy*m_3 + a2*gy*m_4 + gy*m_2*rx_2 + gy*m_3*rx_3 - gx*m_2*ry_2 - gx*m_3*ry_3
    k11 = a2*gx*m_3 + a2*gx*m_4 + gx*m_2*rx_2 + gx*m_3*rx_3 + gy*m_2*ry_2 + gy*m_3*ry_3
    k12 = a1*gy*m_2 + a1*gy*m_3 + a1*gy*m_4 + gy*m_1*rx_1 - gx*m_1*ry_1
    k13 = a1*gx*m_2 + a1*gx*m_3 + a1*gx*m_4 + gx*m_1*rx_1 + gy*m_1*ry_1
    k14 = gz*m_3 + gz*m_4
    k15 = d1*gz*m_1 + d1*gz*m_2 + d1*gz*m_3 + d1*gz*m_4 + d4*gz*m_4 + gz*m_1*rz_1 + gz*m_2*rz_2 + gz*m_3*rz_3 + gz*m_4*rz_4
    return [k0, k1, k2, k3, k4, k5, k6, k7, k8, k9, k10, k11, k12, k13, k14, k15]


def ik_geometry(p):
    """SCARA-family geometry behind the closed-form IK, from the lengths in p: joints arm = (r1, r2, r3)
    and prismatic, axis signs (r1, r2, r3, P), first axis c0, link lengths l1, l2 and angles b1, b2, tool
    offset u3 from the yaw axis, yaw offset psi0, tool height z0 at q_P = 0 (derive/inverse_kinematics.py)
    """
    d1 = p[63]
    a1 = p[64]
    a2 = p[65]
    d4 = p[66]
    return {
        'order': 'RRPR',
        'arm': (0, 1, 3),
        'prismatic': 2,
        'signs': (1, 1, 1, 1),
        'c0': (0.0, 0.0),
        'l1': float(a1),
        'l2': float(a2),
        'b1': 0.0,
        'b2': 0.0,
        'u3': (0.0, 0.0),
        'psi0': 0.0,
        'z0': float(d1 + d4),
        'tool_down': False,
    }


#: ik_geometry at the robot file's parameters
IK_GEOMETRY = ik_geometry(PARAMS)


def base_parameter_matrix(p):
    """The base parameters' matrix (per base parameter: {column of pi: coefficient}, the other
    entries zero) at the lengths and gravity of the parameter vector p (exact: a function of them)."""
    gz = p[62]
    a1 = p[64]
    a2 = p[65]
    return (
        {9: 1.0, 10: 1.0, 14: float(a1**2), 28: float(a1**2), 42: float(a1**2)},
        {11: 1.0},
        {12: 1.0},
        {13: 1.0},
        {15: 1.0, 28: float(a2), 29: 1.0, 42: float(a2)},
        {16: 1.0, 30: 1.0},
        {23: 1.0, 28: float(a2**2), 29: float(2*a2), 37: 1.0, 42: float(a2**2)},
        {24: 1.0},
        {25: 1.0},
        {26: 1.0},
        {27: 1.0},
        {28: 1.0, 38: 1.0, 42: 1.0},
        {39: 1.0},
        {40: 1.0},
        {28: float(-gz), 41: 1.0, 42: float(-gz)},
        {43: 1.0},
        {44: 1.0},
        {51: 1.0},
        {52: 1.0},
        {53: 1.0},
        {54: 1.0},
        {55: 1.0},
    )


#: the base parameters (derive/base_parameters.py): pi_b = matrix @ pi, tau = Y pi = Yb pi_b with
#: Yb = Y[:, kept]; matrix at this robot's geometry and gravity (base_parameter_matrix(p) at others);
#: valid for gravity whose zero components are those of gravity_pattern False; exact: regrouping
#: found in exact arithmetic (then the matrix follows the lengths and gravity of p)
BASE_PARAMETERS = {
    'names': ('Izz1R', 'Fv1', 'Fc1', 'Fo1', 'mx2R', 'my2R', 'Izz2R', 'Ia2', 'Fv2', 'Fc2', 'Fo2', 'Ia3R', 'Fv3', 'Fc3', 'Fo3R', 'mx4', 'my4', 'Izz4', 'Ia4', 'Fv4', 'Fc4', 'Fo4'),
    'expressions': (
        'Ia1 + Izz1 + a1**2*m2 + a1**2*m3 + a1**2*m4',
        'Fv1',
        'Fc1',
        'Fo1',
        'a2*m3 + a2*m4 + mx2 + mx3',
        'my2 + my3',
        'Izz2 + Izz3 + a2**2*m3 + a2**2*m4 + 2*a2*mx3',
        'Ia2',
        'Fv2',
        'Fc2',
        'Fo2',
        'Ia3 + m3 + m4',
        'Fv3',
        'Fc3',
        'Fo3 - gz*m3 - gz*m4',
        'mx4',
        'my4',
        'Izz4',
        'Ia4',
        'Fv4',
        'Fc4',
        'Fo4',
    ),
    'latex': (
        'I_{a1} + I_{zz1} + a_{1}^{2} m_{2} + a_{1}^{2} m_{3} + a_{1}^{2} m_{4}',
        'F_{v1}',
        'F_{c1}',
        'F_{o1}',
        'a_{2} m_{3} + a_{2} m_{4} + m_{x2} + m_{x3}',
        'm_{y2} + m_{y3}',
        'I_{zz2} + I_{zz3} + a_{2}^{2} m_{3} + a_{2}^{2} m_{4} + 2 a_{2} m_{x3}',
        'I_{a2}',
        'F_{v2}',
        'F_{c2}',
        'F_{o2}',
        'I_{a3} + m_{3} + m_{4}',
        'F_{v3}',
        'F_{c3}',
        'F_{o3} - g_{z} m_{3} - g_{z} m_{4}',
        'm_{x4}',
        'm_{y4}',
        'I_{zz4}',
        'I_{a4}',
        'F_{v4}',
        'F_{c4}',
        'F_{o4}',
    ),
    'kept': (9, 11, 12, 13, 15, 16, 23, 24, 25, 26, 27, 38, 39, 40, 41, 43, 44, 51, 52, 53, 54, 55),
    'matrix': base_parameter_matrix(PARAMS),
    'exact': True,
    'gravity_pattern': (False, False, True),
    'gravity_dependent': True,
    'needs_motion': (3,),
    'geometry': (('a1', 0.25), ('a2', 0.2), ('d1', 0.3), ('d4', 0.1)),
}


def _fk(q, p, k):
    """Tool pose in the world frame: T(q) = base T_01 ... T_{n-1,n} tool"""
    q1 = q[0]
    q2 = q[1]
    q3 = q[2]
    q4 = q[3]
    d1 = p[63]
    a1 = p[64]
    a2 = p[65]
    d4 = p[66]
    x0 = q1 + q2
    x1 = x0 + q4
    x2 = ca.cos(x1)
    x3 = ca.sin(x1)
    return [
        _matrix([[x2, -x3, 0, a1*ca.cos(q1) + a2*ca.cos(x0)], [x3, x2, 0, a1*ca.sin(q1) + a2*ca.sin(x0)], [0, 0, 1, d1 + d4 + q3], [0, 0, 0, 1]]),  # T
    ]


def _link_frames(q, p, k):
    """World pose of each link frame 0..n (0: the base, n: the last link, no tool): T_i(q) = base
    T_01 ... T_{i-1,i}"""
    q1 = q[0]
    q2 = q[1]
    q3 = q[2]
    q4 = q[3]
    d1 = p[63]
    a1 = p[64]
    a2 = p[65]
    d4 = p[66]
    x0 = ca.cos(q1)
    x1 = ca.sin(q1)
    x2 = q1 + q2
    x3 = ca.cos(x2)
    x4 = ca.sin(x2)
    x5 = -x4
    x6 = x0*a1
    x7 = x1*a1
    x8 = x6 + x3*a2
    x9 = x7 + x4*a2
    x10 = d1 + q3
    x11 = x2 + q4
    x12 = ca.cos(x11)
    x13 = ca.sin(x11)
    return [
        _matrix([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]),  # T0
        _matrix([[x0, -x1, 0, 0], [x1, x0, 0, 0], [0, 0, 1, d1], [0, 0, 0, 1]]),  # T1
        _matrix([[x3, x5, 0, x6], [x4, x3, 0, x7], [0, 0, 1, d1], [0, 0, 0, 1]]),  # T2
        _matrix([[x3, x5, 0, x8], [x4, x3, 0, x9], [0, 0, 1, x10], [0, 0, 0, 1]]),  # T3
        _matrix([[x12, -x13, 0, x8], [x13, x12, 0, x9], [0, 0, 1, x10 + d4], [0, 0, 0, 1]]),  # T4
    ]


def _jacobian(q, p, k):
    """Geometric Jacobian of the tool point in the world frame: [v; omega] = J(q) qd"""
    q1 = q[0]
    q2 = q[1]
    a1 = p[64]
    a2 = p[65]
    x0 = q1 + q2
    x1 = a2*ca.sin(x0)
    x2 = a2*ca.cos(x0)
    return [
        _matrix([[-x1 - a1*ca.sin(q1), -x1, 0, 0], [x2 + a1*ca.cos(q1), x2, 0, 0], [0, 0, 1, 0], [0, 0, 0, 0], [0, 0, 0, 0], [1, 1, 0, 1]]),  # J
    ]


def _mass_matrix(q, p, k):
    """Joint-space inertia, symmetric positive definite, rotor inertia included: M(q) = sum_i m_i
    Jv_i^T Jv_i + Jw_i^T I_i Jw_i + diag(G^2 Jm)"""
    q2 = q[1]
    q4 = q[3]
    m_4 = p[45]
    rx_4 = p[46]
    ry_4 = p[47]
    a1 = p[64]
    a2 = p[65]
    k0 = k[0]
    k1 = k[1]
    k2 = k[2]
    k3 = k[3]
    k4 = k[4]
    k5 = k[5]
    k6 = k[6]
    k7 = k[7]
    x0 = ca.cos(q2)
    x1 = ca.sin(q2)
    x2 = x1*k2
    x3 = ca.cos(q4)
    x4 = ca.sin(q4)
    x5 = a1*m_4
    x6 = x1*x5
    x7 = x4*x6*rx_4
    x8 = x4*ry_4
    x9 = x0*x5*x8
    x10 = x3*x6*ry_4
    x11 = a2*m_4
    x12 = x11*x8
    x13 = 2*x12
    x14 = x13 - 2*x3*a2*m_4*rx_4
    x15 = x10 + x7 + x9 - x0*x3*a1*m_4*rx_4
    x16 = k3 - x14 - x15 - x2 + x0*k1
    x17 = k4 - x12 - x15 + x3*a2*m_4*rx_4
    x18 = x11*x3*rx_4
    x19 = x18 + k4 - x12
    return [
        _matrix([[k0 - x14 - 2*x10 - 2*x2 - 2*x7 - 2*x9 + 2*x0*k1 + 2*x0*x3*a1*m_4*rx_4, x16, 0, x17], [x16, k5 - x13 + 2*x18, 0, x19], [0, 0, k6, 0], [x17, x19, 0, k7]]),  # M
    ]


def _coriolis(q, qd, p, k):
    """Coriolis/centrifugal matrix from the Christoffel symbols of M: C(q, qd)_kj = sum_i Gamma_kij
    qd_i"""
    q2 = q[1]
    q4 = q[3]
    qd1 = qd[0]
    qd2 = qd[1]
    qd4 = qd[3]
    m_4 = p[45]
    rx_4 = p[46]
    ry_4 = p[47]
    a1 = p[64]
    a2 = p[65]
    k1 = k[1]
    k2 = k[2]
    x0 = ca.sin(q2)
    x1 = k1*qd2
    x2 = ca.cos(q2)
    x3 = k2*qd2
    x4 = ca.sin(q4)
    x5 = a1*m_4
    x6 = x5*ry_4
    x7 = x6*qd2 + x6*qd4
    x8 = x5*rx_4
    x9 = x8*qd2 + x8*qd4
    x10 = -x9
    x11 = ca.cos(q4)
    x12 = a2*m_4
    x13 = x12*rx_4
    x14 = x13*qd4
    x15 = x14*x4
    x16 = x12*ry_4
    x17 = x16*qd4
    x18 = x11*x17
    x19 = x15 + x18
    x20 = k1*qd1
    x21 = k2*qd1
    x22 = x6*qd1
    x23 = x22 + x7
    x24 = x0*x4
    x25 = x8*qd1
    x26 = -x25 - x9
    x27 = x2*x4
    x28 = x0*x11
    x29 = x11*x2
    x30 = x23*x24 + x26*x27 + x26*x28 - x23*x29
    x31 = -x15 - x18
    x32 = x13*qd1 + x13*qd2
    x33 = x16*qd1 + x16*qd2
    x34 = x11*(-x17 - x33) + x4*(-x14 - x32)
    x35 = x22*x29 + x25*x27 + x25*x28 - x22*x24
    x36 = x11*x33 + x32*x4
    return [
        _matrix([[-x19 - x0*x1 - x2*x3 + x0*x10*x11 + x0*x4*x7 + x10*x2*x4 - x11*x2*x7, x30 + x31 + x0*(-x1 - x20) + x2*(-x21 - x3), 0, x30 + x34], [x31 + x35 + x0*x20 + x2*x21, -x19, 0, x34], [0, 0, 0, 0], [x35 + x36, x36, 0, 0]]),  # C
    ]


def _gravity_torque(q, p, k):
    """Gravity torque: G(q) = dV/dq"""
    q1 = q[0]
    q2 = q[1]
    q4 = q[3]
    k8 = k[8]
    k9 = k[9]
    k10 = k[10]
    k11 = k[11]
    k12 = k[12]
    k13 = k[13]
    k14 = k[14]
    x0 = q1 + q2
    x1 = x0 + q4
    x2 = k8*ca.cos(x1) + k9*ca.sin(x1)
    x3 = x2 + k11*ca.sin(x0) - k10*ca.cos(x0)
    return [
        _matrix([[x3 + k13*ca.sin(q1) - k12*ca.cos(q1)], [x3], [-k14], [x2]]),  # G
    ]


def _friction_torque(qd, p, k):
    """Friction torque the motor adds, at the link side: F(qd) = B G^2 qd + |G| Tc(sign qd)"""
    qd1 = qd[0]
    qd2 = qd[1]
    qd3 = qd[2]
    qd4 = qd[3]
    G_1 = p[11]
    B_1 = p[12]
    Tc_pos_1 = p[13]
    Tc_neg_1 = p[14]
    G_2 = p[26]
    B_2 = p[27]
    Tc_pos_2 = p[28]
    Tc_neg_2 = p[29]
    G_3 = p[41]
    B_3 = p[42]
    Tc_pos_3 = p[43]
    Tc_neg_3 = p[44]
    G_4 = p[56]
    B_4 = p[57]
    Tc_pos_4 = p[58]
    Tc_neg_4 = p[59]
    return [
        _matrix([[(Tc_neg_1*_lt0(qd1) + Tc_pos_1*_gt0(qd1))*abs(G_1) + B_1*qd1*G_1**2], [(Tc_neg_2*_lt0(qd2) + Tc_pos_2*_gt0(qd2))*abs(G_2) + B_2*qd2*G_2**2], [(Tc_neg_3*_lt0(qd3) + Tc_pos_3*_gt0(qd3))*abs(G_3) + B_3*qd3*G_3**2], [(Tc_neg_4*_lt0(qd4) + Tc_pos_4*_gt0(qd4))*abs(G_4) + B_4*qd4*G_4**2]]),  # F
    ]


def _inverse_dynamics(q, qd, qdd, p, k):
    """Inverse dynamics at the link side of the gearbox: tau = M(q) qdd + C(q, qd) qd + G(q) + F(qd)"""
    q1 = q[0]
    q2 = q[1]
    q4 = q[3]
    qd1 = qd[0]
    qd2 = qd[1]
    qd3 = qd[2]
    qd4 = qd[3]
    qdd1 = qdd[0]
    qdd2 = qdd[1]
    qdd3 = qdd[2]
    qdd4 = qdd[3]
    G_1 = p[11]
    B_1 = p[12]
    Tc_pos_1 = p[13]
    Tc_neg_1 = p[14]
    G_2 = p[26]
    B_2 = p[27]
    Tc_pos_2 = p[28]
    Tc_neg_2 = p[29]
    G_3 = p[41]
    B_3 = p[42]
    Tc_pos_3 = p[43]
    Tc_neg_3 = p[44]
    m_4 = p[45]
    rx_4 = p[46]
    ry_4 = p[47]
    G_4 = p[56]
    B_4 = p[57]
    Tc_pos_4 = p[58]
    Tc_neg_4 = p[59]
    a1 = p[64]
    a2 = p[65]
    k0 = k[0]
    k1 = k[1]
    k2 = k[2]
    k3 = k[3]
    k4 = k[4]
    k5 = k[5]
    k6 = k[6]
    k7 = k[7]
    k8 = k[8]
    k9 = k[9]
    k10 = k[10]
    k11 = k[11]
    k12 = k[12]
    k13 = k[13]
    k14 = k[14]
    x0 = ca.cos(q2)
    x1 = k1*qdd1
    x2 = 2*qd1
    x3 = x2*qd2
    x4 = qd2**2
    x5 = ca.sin(q2)
    x6 = k2*qdd1
    x7 = a1*m_4
    x8 = x7*ry_4
    x9 = qd4**2
    x10 = x8*qd4
    x11 = 2*qd2
    x12 = x10*x11 + x10*x2 + x3*x8 + x4*x8 + x8*x9 - a1*m_4*qdd2*rx_4 - a1*m_4*qdd4*rx_4 - 2*a1*m_4*qdd1*rx_4
    x13 = ca.cos(q4)
    x14 = x0*x13
    x15 = ca.sin(q4)
    x16 = x15*x5
    x17 = x8*qdd1
    x18 = x7*rx_4
    x19 = x18*qd4
    x20 = -2*x17 - x11*x19 - x18*x3 - x18*x4 - x18*x9 - x19*x2 - x8*qdd2 - x7*qdd4*ry_4
    x21 = x0*x15
    x22 = x13*x5
    x23 = q1 + q2
    x24 = x23 + q4
    x25 = k8*ca.cos(x24) + k9*ca.sin(x24)
    x26 = a2*m_4
    x27 = x26*x9
    x28 = x26*ry_4
    x29 = x28*qd4
    x30 = x28*qdd1
    x31 = x28*qdd2
    x32 = x26*rx_4
    x33 = x32*qd4
    x34 = x13*(-x11*x29 - x2*x29 - x27*ry_4 + a2*m_4*qdd4*rx_4 + 2*a2*m_4*qdd1*rx_4 + 2*a2*m_4*qdd2*rx_4) + x15*(-2*x30 - 2*x31 - x11*x33 - x2*x33 - x27*rx_4 - x26*qdd4*ry_4) + k11*ca.sin(x23) + k4*qdd4 - k10*ca.cos(x23)
    x35 = qd1**2
    x36 = x18*qdd1 + x35*x8
    x37 = -x17 + x18*x35
    x38 = x25 + x14*x36 + x21*x37 + x22*x37 - x16*x36
    return [
        _matrix([[x25 + x34 + x0*(2*x1 + k1*qdd2 - x3*k2 - x4*k2) + x12*x16 + x20*x21 + x20*x22 + x5*(-2*x6 - x3*k1 - x4*k1 - k2*qdd2) + k0*qdd1 + k13*ca.sin(q1) + k3*qdd2 + (Tc_neg_1*_lt0(qd1) + Tc_pos_1*_gt0(qd1))*abs(G_1) - x12*x14 - k12*ca.cos(q1) + B_1*qd1*G_1**2], [x34 + x38 + x0*(x1 + x35*k2) + x5*(-x6 + x35*k1) + k3*qdd1 + k5*qdd2 + (Tc_neg_2*_lt0(qd2) + Tc_pos_2*_gt0(qd2))*abs(G_2) + B_2*qd2*G_2**2], [-k14 + k6*qdd3 + (Tc_neg_3*_lt0(qd3) + Tc_pos_3*_gt0(qd3))*abs(G_3) + B_3*qd3*G_3**2], [x38 + x13*(x28*x3 + x28*x35 + x28*x4 + x32*qdd1 + x26*qdd2*rx_4) + x15*(-x30 - x31 + x3*x32 + x32*x35 + x32*x4) + k4*qdd1 + k4*qdd2 + k7*qdd4 + (Tc_neg_4*_lt0(qd4) + Tc_pos_4*_gt0(qd4))*abs(G_4) + B_4*qd4*G_4**2]]),  # tau
    ]


def _kinetic_energy(q, qd, p, k):
    """Kinetic energy, rotors included: KE = qd^T M qd / 2"""
    q2 = q[1]
    q4 = q[3]
    qd1 = qd[0]
    qd2 = qd[1]
    qd3 = qd[2]
    qd4 = qd[3]
    m_4 = p[45]
    rx_4 = p[46]
    ry_4 = p[47]
    a1 = p[64]
    a2 = p[65]
    k0 = k[0]
    k1 = k[1]
    k2 = k[2]
    k3 = k[3]
    k4 = k[4]
    k5 = k[5]
    k6 = k[6]
    k7 = k[7]
    x0 = qd1*qd2
    x1 = k4*qd4
    x2 = qd1**2
    x3 = qd2**2
    x4 = ca.cos(q2)
    x5 = ca.sin(q2)
    x6 = ca.cos(q4)
    x7 = a1*m_4
    x8 = x7*rx_4
    x9 = qd1*qd4
    x10 = x2*x7
    x11 = x0*x8 + x10*rx_4 + x8*x9
    x12 = ca.sin(q4)
    x13 = x7*ry_4
    x14 = -x0*x13 - x10*ry_4 - x13*x9
    x15 = a2*m_4
    x16 = x15*rx_4
    x17 = x16*qd4
    x18 = 2*x0
    x19 = x15*ry_4
    x20 = x19*qd4
    return [
        _matrix([[x0*k3 + x1*qd1 + x1*qd2 + x12*(-x18*x19 - x19*x2 - x19*x3 - x20*qd1 - x20*qd2) + x4*(x0*k1 + x2*k1) + x5*(-x0*k2 - x2*k2) + x6*(x16*x18 + x16*x2 + x16*x3 + x17*qd1 + x17*qd2) + x2*k0/2 + x3*k5/2 + k6*qd3**2/2 + k7*qd4**2/2 + x11*x4*x6 + x12*x14*x4 + x14*x5*x6 - x11*x12*x5]]),  # KE
    ]


def _potential_energy(q, p, k):
    """Potential energy of gravity, zero at the world origin: PE = -sum_i m_i g . p_ci"""
    q1 = q[0]
    q2 = q[1]
    q3 = q[2]
    q4 = q[3]
    k8 = k[8]
    k9 = k[9]
    k10 = k[10]
    k11 = k[11]
    k12 = k[12]
    k13 = k[13]
    k14 = k[14]
    k15 = k[15]
    x0 = q1 + q2
    x1 = x0 + q4
    return [
        _matrix([[-k15 + k8*ca.sin(x1) - k10*ca.sin(x0) - k11*ca.cos(x0) - k12*ca.sin(q1) - k13*ca.cos(q1) - k14*q3 - k9*ca.cos(x1)]]),  # PE
    ]


def _regressor(q, qd, qdd, p, k):
    """Joint torques as a linear function of the 14 standard parameters of each joint
    (scara_sym.parameters: m, m c, inertia about the link frame's origin, G^2 Jm, G^2 B, Fc, Fo):
    tau = Y(q, qd, qdd) pi"""
    q1 = q[0]
    q2 = q[1]
    q4 = q[3]
    qd1 = qd[0]
    qd2 = qd[1]
    qd3 = qd[2]
    qd4 = qd[3]
    qdd1 = qdd[0]
    qdd2 = qdd[1]
    qdd3 = qdd[2]
    qdd4 = qdd[3]
    gx = p[60]
    gy = p[61]
    gz = p[62]
    a1 = p[64]
    a2 = p[65]
    x0 = ca.sin(q1)
    x1 = x0*gx
    x2 = ca.cos(q1)
    x3 = x2*gy
    x4 = x2*gx
    x5 = x0*gy
    x6 = _lt0(qd1)
    x7 = _gt0(qd1)
    x8 = ca.cos(q2)
    x9 = x8*a1
    x10 = x9*qdd1
    x11 = x1*x8
    x12 = ca.sin(q2)
    x13 = x12*x4
    x14 = x12*x5
    x15 = qd1**2
    x16 = x12*a1
    x17 = x15*x16
    x18 = x3*x8
    x19 = x10 + x11 + x13 + x14 + x17 - x18
    x20 = x16*qdd1
    x21 = x4*x8
    x22 = x5*x8
    x23 = x12*x3
    x24 = x15*x9
    x25 = x1*x12
    x26 = x21 + x22 + x23 + x24 - x20 - x25
    x27 = qdd1 + qdd2
    x28 = qd2**2
    x29 = 2*qd1
    x30 = x29*qd2
    x31 = x15 + x28 + x30
    x32 = x19 - x16*x31
    x33 = x26 - x16*x27
    x34 = x9 + a2
    x35 = a2*qdd1
    x36 = a2*qdd2
    x37 = x35 + x36
    x38 = x19 + x37
    x39 = x15*a2
    x40 = x28*a2
    x41 = x39 + x40 + x30*a2
    x42 = x26 + x41
    x43 = ca.cos(q4)
    x44 = x43*a2
    x45 = ca.sin(q4)
    x46 = x44 + x43*x9 - x16*x45
    x47 = x45*a2
    x48 = x10*x43 + x11*x43 + x13*x43 + x14*x43 + x17*x43 + x21*x45 + x22*x45 + x23*x45 + x24*x45 + x30*x47 + x35*x43 + x36*x43 + x39*x45 + x40*x45 - x18*x43 - x20*x45 - x25*x45
    x49 = x47 + x16*x43 + x45*x9
    x50 = x10*x45 + x11*x45 + x13*x45 + x14*x45 + x17*x45 + x20*x43 + x25*x43 + x35*x45 + x36*x45 - x18*x45 - x21*x43 - x22*x43 - x23*x43 - x24*x43 - x30*x44 - x39*x43 - x40*x43
    x51 = x27 + qdd4
    x52 = x31 + qd4**2 + x29*qd4 + 2*qd2*qd4
    x53 = _lt0(qd2)
    x54 = _gt0(qd2)
    x55 = qdd3 - gz
    x56 = _lt0(qd3)
    x57 = _gt0(qd3)
    x58 = _lt0(qd4)
    x59 = _gt0(qd4)
    return [
        _matrix([[0, x1 - x3, x4 + x5, 0, 0, 0, 0, 0, 0, qdd1, qdd1, qd1, x7 - x6, x6 + x7, x19*x9 - x16*x26, x32 + x27*x9, x33 - x31*x9, 0, 0, 0, 0, 0, 0, x27, 0, 0, 0, 0, x34*x38 - x16*x42, x32 + x37 + x27*x34, x33 + x41 - x31*x34, 0, 0, 0, 0, 0, 0, x27, 0, 0, 0, 0, x46*x48 + x49*x50, x48 + x46*x51 - x49*x52, -x50 - x46*x52 - x49*x51, 0, 0, 0, 0, 0, 0, x51, 0, 0, 0, 0], [0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, x19, x26, 0, 0, 0, 0, 0, 0, x27, qdd2, qd2, x54 - x53, x53 + x54, x38*a2, x38 + x27*a2, x42 - x31*a2, 0, 0, 0, 0, 0, 0, x27, 0, 0, 0, 0, x44*x48 + x47*x50, x48 + x44*x51 - x47*x52, -x50 - x44*x52 - x47*x51, 0, 0, 0, 0, 0, 0, x51, 0, 0, 0, 0], [0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, x55, 0, 0, 0, 0, 0, 0, 0, 0, 0, qdd3, qd3, x57 - x56, x56 + x57, x55, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0], [0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, x48, -x50, 0, 0, 0, 0, 0, 0, x51, qdd4, qd4, x59 - x58, x58 + x59]]),  # Y
    ]


def _ik(pose, p, k):
    """Closed-form inverse kinematics of a SCARA pose, both elbow branches: cos B = (|w|^2 - l1^2 -
    l2^2) / (2 l1 l2), elbow angle B = +-acos(cos B)"""
    x = pose[0]
    y = pose[1]
    z = pose[2]
    yaw = pose[3]
    d1 = p[63]
    a1 = p[64]
    a2 = p[65]
    d4 = p[66]
    x0 = ca.atan2(y, x)
    x1 = x**2
    x2 = y**2
    x3 = (x1 + x2 - a1**2 - a2**2)/(2*a1*a2)
    x4 = ca.fmax(-1, ca.fmin(1, x3))
    x5 = a2*ca.sqrt(1 - x4**2)
    x6 = a1 + x4*a2
    x7 = ca.atan2(x5, x6)
    x8 = ca.atan2(-x5, x6)
    x9 = ca.acos(x4)
    x10 = -x9
    x11 = z - d1 - d4
    x12 = yaw - x0
    return [
        _matrix([[x0 - x7, x0 - x8], [x9, x10], [x11, x11], [x10 + x12 + x7, x12 + x8 + x9]]),  # q
        _matrix([[x3]]),  # c
        _matrix([[ca.sqrt(x1 + x2)]]),  # r
    ]


def _matrix(rows):
    """Dense SX matrix from nested lists of SX expressions or numbers."""
    return ca.densify(ca.vertcat(*[ca.horzcat(*[ca.SX(x) for x in row]) for row in rows]))


def _gt0(x):
    return x > 0


def _lt0(x):
    return x < 0


def _solve_spd(M, b):
    """x with M x = b for symmetric positive definite M, by an unrolled LDL^T factorisation.

    M: n x n SX, b: n x 1 SX. No inverse is formed; exact zeros of M fold away.
    """
    n = b.shape[0]
    L = [[0] * n for _ in range(n)]
    D = [0] * n
    for j in range(n):
        D[j] = M[j, j] - sum((L[j][k] * L[j][k] * D[k] for k in range(j)), ca.SX(0))
        for i in range(j + 1, n):
            L[i][j] = (M[i, j] - sum((L[i][k] * L[j][k] * D[k] for k in range(j)), ca.SX(0))) / D[j]
    y = [0] * n
    for i in range(n):
        y[i] = b[i] - sum((L[i][k] * y[k] for k in range(i)), ca.SX(0))
    x = [0] * n
    for i in reversed(range(n)):
        x[i] = y[i] / D[i] - sum((L[k][i] * x[k] for k in range(i + 1, n)), ca.SX(0))
    return ca.vertcat(*x)


#: name -> (inputs, outputs, builder, documentation), from scara-sym's table of quantities
SIGNATURES = {
    "fk": (["q"], ["T"], "fk",
           "Tool pose in the world frame: T(q) = base T_01 ... T_{n-1,n} tool"),
    "link_frames": (["q"], ["T0", "T1", "T2", "T3", "T4"], "link_frames",
                    "World pose of each link frame 0..n (0: the base, n: the last link, no tool): "
                    "T_i(q) = base T_01 ... T_{i-1,i}"),
    "jacobian": (["q"], ["J"], "jacobian",
                 "Geometric Jacobian of the tool point in the world frame: [v; omega] = J(q) qd"),
    "mass_matrix": (["q"], ["M"], "mass_matrix",
                    "Joint-space inertia, symmetric positive definite, rotor inertia included: M(q) ="
                    " sum_i m_i Jv_i^T Jv_i + Jw_i^T I_i Jw_i + diag(G^2 Jm)"),
    "coriolis": (["q", "qd"], ["C"], "coriolis",
                 "Coriolis/centrifugal matrix from the Christoffel symbols of M: C(q, qd)_kj = sum_i "
                 "Gamma_kij qd_i"),
    "gravity_torque": (["q"], ["G"], "gravity_torque",
                       "Gravity torque: G(q) = dV/dq"),
    "friction_torque": (["qd"], ["F"], "friction_torque",
                        "Friction torque the motor adds, at the link side: F(qd) = B G^2 qd + |G| "
                        "Tc(sign qd)"),
    "inverse_dynamics": (["q", "qd", "qdd"], ["tau"], "inverse_dynamics",
                         "Inverse dynamics at the link side of the gearbox: tau = M(q) qdd + C(q, qd)"
                         " qd + G(q) + F(qd)"),
    "forward_dynamics": (["q", "qd", "tau"], ["qdd"], None,
                         "Forward dynamics, by an LDL^T factorisation of M (no inverse formed): qdd ="
                         " M^-1 (tau - C qd - G - F)"),
    "kinetic_energy": (["q", "qd"], ["KE"], "kinetic_energy",
                       "Kinetic energy, rotors included: KE = qd^T M qd / 2"),
    "potential_energy": (["q"], ["PE"], "potential_energy",
                         "Potential energy of gravity, zero at the world origin: PE = -sum_i m_i g . "
                         "p_ci"),
    "regressor": (["q", "qd", "qdd"], ["Y"], "regressor",
                  "Joint torques as a linear function of the 14 standard parameters of each joint "
                  "(scara_sym.parameters: m, m c, inertia about the link frame's origin, G^2 Jm, G^2 "
                  "B, Fc, Fo): tau = Y(q, qd, qdd) pi"),
    "base_regressor": (["q", "qd", "qdd"], ["Yb"], None,
                       "The regressor's columns of the base parameters, the minimal combinations of "
                       "the standard parameters the torques determine: tau = Y_b(q, qd, qdd) pi_b, "
                       "pi_b = matrix pi"),
    "ik": (["pose"], ["q", "c", "r"], "ik",
           "Closed-form inverse kinematics of a SCARA pose, both elbow branches: cos B = (|w|^2 - "
           "l1^2 - l2^2) / (2 l1 l2), elbow angle B = +-acos(cos B)"),
}


def _build(p, parametric):
    q, qd, qdd, tau = (ca.SX.sym(s, N) for s in ("q", "qd", "qdd", "tau"))
    pose = ca.SX.sym("pose", 4)
    psym = ca.SX.sym("p", len(PARAM_NAMES)) if parametric else None
    pv = psym if parametric else p
    k = groups(pv)
    variables = {"q": q, "qd": qd, "qdd": qdd, "tau": tau, "pose": pose}
    out = {}
    for name, (ins, outs, builder, doc) in SIGNATURES.items():
        if name == "base_regressor":  # the regressor's columns of the base parameters
            exprs = [_regressor(q, qd, qdd, pv, k)[0][:, list(BASE_PARAMETERS["kept"])]]
        elif builder is None:  # forward dynamics: factorise M, never invert it
            M = _mass_matrix(q, pv, k)[0]
            h = _inverse_dynamics(q, qd, [0] * N, pv, k)[0]
            exprs = [_solve_spd(M, tau - h)]
        else:
            exprs = globals()["_" + builder](*[variables[i] for i in ins], pv, k)
        args = [variables[i] for i in ins] + ([psym] if parametric else [])
        names = list(ins) + (["p"] if parametric else [])
        fname = name + ("_p" if parametric else "")
        out[name] = ca.Function(fname, args, exprs, names, outs, {"cse": True})
    return out


def functions(p=None):
    """The numeric Functions: parameter vector p (default: the robot file's PARAMS) folded in."""
    return _build(tuple(float(x) for x in (PARAMS if p is None else p)), parametric=False)


def parametric_functions():
    """The same Functions with the parameter vector p as their last input."""
    return _build(None, parametric=True)
