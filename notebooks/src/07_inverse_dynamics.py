# %% [markdown]
# # 7. Inverse dynamics along the trajectory, and motor sizing
#
# Given a motion $q(t)$, what must each joint's motor deliver? The inverse dynamics answers it
# sample by sample,
#
# $$\tau(t) = M(q)\,\ddot q + C(q, \dot q)\,\dot q + G(q) + F(\dot q),$$
#
# here along the tutorial's quintic of notebook 5 (example 6, which the tutorial computes with
# the toolbox's recursive Newton-Euler `rne`). This notebook computes it in one batch call,
# splits it into its terms, compares it with and without the motor terms, checks it against a
# recursive Newton-Euler written here from scratch, and turns the peaks into the figures a motor
# is chosen by.
#
# *Tutorial example 6 (section 4.3). Regenerate with `python -m scara_sym.notebooks 07`.*

# %%
import numpy as np
from IPython.display import Image, display

import scara_sym
from scara_sym.notebooks import setup
from scara_sym.plots import plot_joint_torques
from scara_sym.sizing import plot_sizing, size_motors
from scara_sym.trajectory import quintic

figures = setup("nb07")  # numpy prints four fixed decimals; a temporary folder, removed when the kernel exits
robot = scara_sym.load()
rigid = robot.without_motors()

t = np.arange(101) * 0.05  # 0:0.05:5
q, qd, qdd = quintic([0, 0, 0, 0], [np.pi / 2, -np.pi / 4, 0.1, np.pi / 2], t)

# %% [markdown]
# ## The torques, one call for the whole trajectory
#
# `robot.inverse_dynamics` takes the (101, 4) arrays at once and returns (101, 4): joint
# torques in N m for the revolute joints, the force in N for the prismatic joint 3.

# %%
tau = robot.inverse_dynamics(q, qd, qdd)
tau_rigid = rigid.inverse_dynamics(q, qd, qdd)
print("tau shape", tau.shape)
for label, T in (("with motor terms", tau), ("rigid body only ", tau_rigid)):
    k = np.argmax(np.abs(T), axis=0)
    print(f"peak |tau| {label}: {np.abs(T).max(axis=0)}  at t = {t[k]} s")

# %% [markdown]
# With the motors, joint 1 needs 7.56 N m and joint 2 3.69 N m; the arm alone (motor terms off)
# needs a fraction of that. Joint 3's force is almost all the weight of links 3 and 4,
# $(m_3 + m_4)\,g = 10.79$ N.
#
# ## What the torque is made of
#
# Splitting $\tau$ into its terms, with the inertia term split again into the arm's own and
# the rotors' $G^2 J_m \ddot q$, shows where the effort goes (peak magnitude of each term):

# %%
Mq = robot.mass_matrix(q)
M_rigid = rigid.mass_matrix(q)
terms = {
    "arm inertia M_arm qdd": np.einsum("kij,kj->ki", M_rigid, qdd),
    "rotor inertia G^2 Jm qdd": np.einsum("kij,kj->ki", Mq - M_rigid, qdd),
    "Coriolis/centrifugal C qd": np.einsum("kij,kj->ki", robot.coriolis(q, qd), qd),
    "gravity G": robot.gravity_torque(q),
    "friction F": robot.friction_torque(qd),
}
print(f"{'term':<28}" + "".join(f"{'joint ' + str(j + 1):>12}" for j in range(4)))
for name, value in terms.items():
    print(f"{name:<28}" + "".join(f"{v:12.4f}" for v in np.abs(value).max(axis=0)))
print("sum of the terms - tau:", f"{np.abs(sum(terms.values()) - tau).max():.1e}")

# %% [markdown]
# On joints 1, 2 and 4 the motors' own terms dominate: the viscous friction
# $B G^2 \dot q$ ($B G^2 = 0.001 \times 100^2 = 10$ N m s/rad at the link side of joint 1) and the
# rotor inertia $G^2 J_m \ddot q$, each one to two orders of magnitude above what the arm's mass
# asks for. The Coriolis and centrifugal torques are negligible at these speeds.
#
# ## A check by recursive Newton-Euler
#
# The tutorial's `rne` propagates velocities and accelerations outward from the base and forces
# inward from the tool. Written here from scratch for the modified D-H convention (Craig,
# *Introduction to Robotics*, 6.5), with gravity entering as an upward acceleration of the base
# and the motor terms added as the toolbox adds them, it must give the same torques as the
# Lagrangian closed form:

# %%
def rne(robot, q, qd, qdd):
    """Joint torques of one state by recursive Newton-Euler (modified D-H), motor terms included."""
    spec, n = robot.spec, robot.n
    F = robot.link_frames(q)  # world poses of frames 0..n
    T = [np.linalg.inv(F[i]) @ F[i + 1] for i in range(n)]  # T_{i,i+1}
    z = np.array([0.0, 0.0, 1.0])
    w, dw, dv = np.zeros(3), np.zeros(3), -np.array(spec.gravity)
    forces, moments = [], []
    for i, joint in enumerate(spec.joints):
        R, p = T[i][:3, :3], T[i][:3, 3]
        dv = R.T @ (np.cross(dw, p) + np.cross(w, np.cross(w, p)) + dv)
        if joint.type == "revolute":
            dw = R.T @ dw + np.cross(R.T @ w, qd[i] * z) + qdd[i] * z
            w = R.T @ w + qd[i] * z
        else:
            w, dw = R.T @ w, R.T @ dw
            dv = dv + 2 * np.cross(w, qd[i] * z) + qdd[i] * z
        r = np.array(joint.com)
        xx, yy, zz, xy, yz, xz = joint.inertia
        I = np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]])
        dvc = np.cross(dw, r) + np.cross(w, np.cross(w, r)) + dv
        forces.append(joint.mass * dvc)
        moments.append(I @ dw + np.cross(w, I @ w))
    tau = np.zeros(n)
    f, m = np.zeros(3), np.zeros(3)
    for i in reversed(range(n)):
        if i + 1 < n:
            R, p = T[i + 1][:3, :3], T[i + 1][:3, 3]
            f_next, m_next = R @ f, R @ m
        else:
            p, f_next, m_next = np.zeros(3), np.zeros(3), np.zeros(3)
        r = np.array(spec.joints[i].com)
        m = moments[i] + m_next + np.cross(r, forces[i]) + np.cross(p, f_next)
        f = forces[i] + f_next
        tau[i] = m @ z if spec.joints[i].type == "revolute" else f @ z
    for i, joint in enumerate(spec.joints):  # the motor terms, as the toolbox's rne adds them
        G, mot = joint.motor.G, joint.motor
        tc = mot.Tc[0] if qd[i] > 0 else mot.Tc[1] if qd[i] < 0 else 0.0
        tau[i] += G**2 * mot.Jm * qdd[i] + mot.B * G**2 * qd[i] + abs(G) * tc
    return tau


tau_rne = np.array([rne(robot, q[k], qd[k], qdd[k]) for k in range(len(t))])
print(f"max |tau_RNE - tau_Lagrange| along the trajectory: {np.abs(tau_rne - tau).max():.1e}")
rng = np.random.default_rng(7)
Q = rng.uniform(robot.qlim[:, 0], robot.qlim[:, 1], size=(200, 4))
QD, QDD = rng.standard_normal((200, 4)), rng.standard_normal((200, 4))
diff = max(np.abs(rne(robot, a, b, c) - robot.inverse_dynamics(a, b, c)).max() for a, b, c in zip(Q, QD, QDD))
print(f"and at 200 random states: {diff:.1e}")

# %% [markdown]
# ## The torque curves
#
# Solid with the motor terms, dashed the rigid body alone; the peaks are marked:

# %%
plot_joint_torques(t, tau, robot, figures / "torques.png", tau_rigid=tau_rigid,
                   title="example 6: inverse dynamics along the quintic")
display(Image(filename=figures / "torques.png"))

# %% [markdown]
# ## Sizing the motors
#
# A motor sees the joint torque divided by the gear ratio, $\tau_m = \tau / G$, and turns at
# $\omega_m = G \dot q$. Its peak torque must cover the largest $|\tau_m|$; its rated
# (continuous) torque the RMS value over the duty cycle,
# $\tau_\text{rms} = \sqrt{\tfrac1T \int \tau_m^2\, dt}$, the one that heats it; its speed the
# largest $|\omega_m|$. `scara_sym.sizing.size_motors` computes these per joint along a
# trajectory, at the link and at the motor shaft, with the power $\tau \dot q$ and the positive
# work, and checks them against the robot file's motor limits (`peak_torque`, `max_speed`).
# Given `tau`, it sizes for those torques (here the ones computed above; without it, it calls
# `robot.inverse_dynamics` itself):

# %%
report = size_motors(robot, t, q, qd, qdd, tau=tau)
print(report.table())

# %% [markdown]
# The figures are the ones a hand computation gives: the peak $|\tau_m|$ is the peak of
# $|\tau| / G$, the RMS the trapezoidal integral of $\tau_m^2$ over the 101 samples:

# %%
G = report.G
tau_m = tau / G
rms = np.sqrt(np.sum((tau_m[1:]**2 + tau_m[:-1]**2) / 2 * np.diff(t)[:, None], axis=0) / (t[-1] - t[0]))
for label, a, b in (("peak |tau_m|", report.peak_motor_torque, np.abs(tau_m).max(axis=0)),
                    ("RMS tau_m", report.rms_motor_torque, rms),
                    ("peak omega_m", report.peak_motor_speed, np.abs(G * qd).max(axis=0))):
    print(f"{label:<13} by hand {np.array2string(b, precision=5)}, largest difference from the report {np.abs(a - b).max():.1e}")

# %% [markdown]
# The same on one page: each joint's torque against time with its peak marked (the limit,
# $\pm$ `peak_torque` $\cdot\, G$ at the link side, is written in the legend when it lies far off
# the curve's scale), and the share of each motor's peak torque and speed the move uses:

# %%
plot_sizing(report, figures / "sizing.png", title="motor sizing along example 6's quintic")
display(Image(filename=figures / "sizing.png"))

# %% [markdown]
# **The limits are assumptions.** The tutorial gives no motors' data: the `peak_torque` and
# `max_speed` in the default robot file are plausible figures for small AC servo motors
# (3000 rpm = 314 rad/s, a peak torque about three times the rated torque of a motor of that
# rotor inertia), and the file says so; the report's notes repeat it. For a real robot, put the
# data sheet's figures in the robot file (and pass `rated_torque=` to have the RMS checked).
#
# **Viscous motor friction dominates joint 1's peak.** At $t = 1.7$ s, where joint 1 needs its
# 7.56 N m, the torque is made of:

# %%
k = int(report.peak_torque_sample[0])
parts = {"viscous friction B G^2 qd1": robot.friction_torque(qd[k])[0],
         "rotor inertia G^2 Jm qdd1": ((Mq[k] - M_rigid[k]) @ qdd[k])[0],
         "arm inertia (M_arm qdd)_1": (M_rigid[k] @ qdd[k])[0],
         "Coriolis/centrifugal (C qd)_1": (robot.coriolis(q[k], qd[k]) @ qd[k])[0],
         "gravity G_1": robot.gravity_torque(q[k])[0]}
print(f"joint 1 at t = {t[k]:.2f} s: tau_1 = {tau[k, 0]:.4f} N m")
for name, value in parts.items():
    print(f"  {name:<31} {value:8.4f} N m  {value / tau[k, 0]:7.1%}")

# %% [markdown]
# Joint 1 there turns at $\dot q_1 = 0.475$ rad/s, and the motor's viscous friction, reflected
# through the gearbox, is $B G^2 = 0.001 \times 100^2 = 10$ N m s/rad at the link: 4.75 N m,
# almost two thirds of the peak. The rotor inertia $G^2 J_m = 10$ kg m$^2$ adds another third;
# the arm itself asks for 1.5 %. A model without the motor terms (`robot.without_motors()`,
# dashed in the torque curves above) would size joint 1's motor for a fiftieth of what it
# needs. Since friction grows with the speed and inertia with the acceleration, a faster move
# shifts the balance towards the rotor inertia.
#
# ## How fast could the robot go?
#
# This slow five-second move uses a few percent of the (assumed) motors. Scaling time is the
# quick way to see how fast it could go: running the same path $s$ times faster multiplies the
# accelerations by $s^2$ and the speeds by $s$, so the inertial torques grow with $s^2$, friction
# with $s$, gravity stays. The motor speeds $G \dot q$ grow with $s$ too, and they give out first
# here (joint 1's motor turns at 58.9 rad/s in the five-second move, its limit is 314 rad/s):

# %%
print(f"{'move':>8} {'peak torque used per motor':>34} {'peak speed used per motor':>34}")
for s in (1, 2, 4, 5, 6, 8):
    ts = t / s
    qs, qds, qdds = quintic([0, 0, 0, 0], [np.pi / 2, -np.pi / 4, 0.1, np.pi / 2], ts)
    r = size_motors(robot, ts, qs, qds, qdds)
    flag = "  <- over a motor's limit" if not r.ok else ""
    print(f"{ts[-1]:6.2f} s {np.array2string(r.torque_utilisation, precision=3):>34} "
          f"{np.array2string(r.speed_utilisation, precision=3):>34}{flag}")

# %% [markdown]
# A quintic that keeps every motor within its limits lasts about 0.94 s; the same move in
# *minimum time*, with the torques riding their limits, takes 0.585 s (notebook 9). What the
# motors do when the torque is not prescribed but computed by a feedback law is notebook 8's
# subject.

# %% [markdown]
# ## The torques are linear in the parameters
#
# Written with the 14 *standard parameters* of each joint (mass, first moments $m c$, the inertia
# about the link frame's origin, rotor inertia $G^2 J_m$, viscous friction $G^2 B$, Coulomb
# friction and its offset), the inverse dynamics is a matrix times a vector: $\tau = Y(q, \dot q,
# \ddot q)\,\pi$. The regressor $Y$ is derived symbolically with the rest and holds no masses at
# all, only the geometry and gravity; this is what identification from measured torques rests on.

# %%
pi = robot.standard_parameters()
Y = robot.regressor(q, qd, qdd)  # (samples, 4, 56)
print(f"Y: {Y.shape}, |Y pi - inverse_dynamics| = {np.abs(Y @ pi - robot.inverse_dynamics(q, qd, qdd)).max():.1e} N m")

# %% [markdown]
# Not every one of the 56 parameters shows in the torques: link 1 only turns about the vertical,
# so only one of its inertias counts, and it adds to the rotor's; the masses beyond the elbow act
# on joint 1 only through $a_1^2 (m_2 + m_3 + m_4)$. The derivation finds the *base parameters*,
# the combinations the torques determine, exactly (solved and verified in the lengths as
# symbols, not by rounding a numerical factorisation), and writes them into equations.md:

# %%
bp = robot.base_parameters
print(f"{len(bp)} base parameters of {len(bp.standard_names)}:")
print(bp.table())
Yb = robot.base_regressor(q, qd, qdd)
moving = qd[:, 2] != 0  # the quintic starts and ends at rest
print(f"|Y pi - Y_b pi_b| while joint 3 moves: {np.abs(Y @ pi - Yb @ bp.values(pi))[moving].max():.1e} N m")

# %% [markdown]
# One regrouping needs motion: on the vertical stroke, the weight of links 3 and 4 is a constant
# force, and so is the Coulomb offset $F_{o3}$ while joint 3 moves; the torques of moving states
# determine only $F_{o3} - g_z (m_3 + m_4)$. At rest ($\dot q_3 = 0$) the offset is off and the
# weight stays, which only static samples would show (`bp.needs_motion` lists such joints):

# %%
print(f"needs motion: joint {bp.needs_motion}; at rest the difference is the weight "
      f"{np.abs(Y @ pi - Yb @ bp.values(pi))[~moving, 2].max():.3f} N = (m3 + m4) g")
