# %% [markdown]
# # 8. Forward dynamics and control
#
# Notebook 7 went from a motion to the torques it needs. Simulation goes the other way: given the
# torques a controller commands, how does the robot move? That is the forward dynamics,
#
# $$\ddot q = M(q)^{-1}\,\big(\tau - C(q, \dot q)\,\dot q - G(q) - F(\dot q)\big),$$
#
# integrated in time. This notebook shows how the generated `forward_dynamics` Function solves
# it (an $LDL^T$ factorisation, never an inverse) and checks it against the inverse dynamics,
# reproduces the tutorial's example 7 (a PD regulator, simulated with the tutorial's own explicit
# scheme) and explains why its prismatic joint ends 0.216 m short and below its limit, then
# does better: PD with gravity compensation, computed torque on a quintic (with a perfect and
# with a deliberately wrong model), and a 200 Hz digital controller reading encoders. It ends by
# comparing the integrators.
#
# *Tutorial example 7 (section 4.4). Regenerate with `python -m scara_sym.notebooks 08`.*

# %%
import io
import warnings

import casadi as ca
import numpy as np
from IPython.display import Image, display
from matplotlib.figure import Figure

import scara_sym
from scara_sym import control
from scara_sym.notebooks import setup
from scara_sym.plots import plot_responses
from scara_sym.simulate import JointLimitWarning
from scara_sym.trajectory import quintic

figures = setup("nb08")  # numpy prints four fixed decimals; a temporary folder, removed when the kernel exits
robot = scara_sym.load()


def sci(a, digits=1):
    """A vector in scientific notation, for errors spanning many orders of magnitude."""
    return "[" + ", ".join(f"{x:.{digits}e}" for x in np.asarray(a, dtype=float).ravel()) + "]"


def show(fig):
    """Display a matplotlib Figure as a PNG."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=100)
    display(Image(buf.getvalue()))


# %% [markdown]
# ## The forward dynamics: a linear solve with M
#
# $M(q)$ is symmetric positive definite, so $M \ddot q = b$ with $b = \tau - C\dot q - G - F$
# has a unique solution, and the derivation writes it as an $LDL^T$ factorisation unrolled
# into the expression graph: $M = L D L^T$ with $L$ unit lower triangular and $D$ diagonal,
# then one forward and one backward substitution. No inverse is formed, and entries of $M$ that
# are exactly zero fold away while the graph is built. This is the helper every generated module
# carries (`generated/scara_tutorial/scara_tutorial.py`):

# %%
source = (robot.folder / f"{robot.name}.py").read_text().splitlines()
start = next(i for i, line in enumerate(source) if line.startswith("def _solve_spd"))
end = next(i for i in range(start + 1, len(source)) if source[i].strip() and not source[i][0].isspace())
print("\n".join(source[start:end]).rstrip())

# %% [markdown]
# For this SCARA the factorisation is small because $M$ is sparse and depends on $q_2$ alone
# (notebook 6). Evaluated on CasADi symbols, the generated `mass_matrix` shows its structure:
# joint 3, the vertical stroke, is decoupled from the others ($M_{3j} = 0$ for $j \ne 3$,
# $M_{33} = m_3 + m_4 + G_3^2 J_{m3} = 2.35$ kg), so its row of the forward dynamics is simply
# $\ddot q_3 = (\tau_3 - G_3 - F_3) / M_{33}$:

# %%
q_sx = ca.SX.sym("q", 4)
print("M(q) =", robot.functions["mass_matrix"](q_sx))
fd = robot.functions["forward_dynamics"]
print(fd, f"- {fd.n_instructions()} instructions (inverse dynamics: "
      f"{robot.functions['inverse_dynamics'].n_instructions()})")

# %% [markdown]
# The same steps in numpy, at one state, give the generated Function's answer, and so does
# numpy's general solver; the factors show how well conditioned the problem is (the rotors'
# $G^2 J_m$ make $M$ nearly diagonal):

# %%
def ldl_solve(M, b):
    """x with M x = b by LDL^T (the algorithm of _solve_spd, in numpy); also returns L and D."""
    n = len(b)
    L, D = np.eye(n), np.zeros(n)
    for j in range(n):
        D[j] = M[j, j] - np.sum(L[j, :j] ** 2 * D[:j])
        for i in range(j + 1, n):
            L[i, j] = (M[i, j] - np.sum(L[i, :j] * L[j, :j] * D[:j])) / D[j]
    y = np.zeros(n)
    for i in range(n):
        y[i] = b[i] - L[i, :i] @ y[:i]
    x = np.zeros(n)
    for i in reversed(range(n)):
        x[i] = y[i] / D[i] - L[i + 1:, i] @ x[i + 1:]
    return x, L, D


q = np.array([0.3, -1.2, 0.1, 0.5])
qd = np.array([0.5, -0.2, 0.05, 1.0])
tau = np.array([2.0, -1.0, 12.0, 0.1])
M = robot.mass_matrix(q)
b = tau - robot.coriolis(q, qd) @ qd - robot.gravity_torque(q) - robot.friction_torque(qd)
x, L, D = ldl_solve(M, b)
print("L =\n", L, "\nD =", D)
print("qdd, numpy LDL^T:          ", x)
print("qdd, robot.forward_dynamics:", robot.forward_dynamics(q, qd, tau))
print(f"difference {np.abs(x - robot.forward_dynamics(q, qd, tau)).max():.1e}; from np.linalg.solve "
      f"{np.abs(np.linalg.solve(M, b) - x).max():.1e}; cond(M) = {np.linalg.cond(M):.1f} "
      f"(motor terms off: {np.linalg.cond(robot.without_motors().mass_matrix(q)):.0f})")

# %% [markdown]
# ### Checked against the inverse dynamics
#
# Forward and inverse dynamics are each other's inverse: for any state and acceleration,
# $FD(q, \dot q, ID(q, \dot q, \ddot q)) = \ddot q$, and for any torque
# $ID(q, \dot q, FD(q, \dot q, \tau)) = \tau$. On 10,000 random states within the joint limits,
# in one batch call each:

# %%
rng = np.random.default_rng(8)
Q = rng.uniform(robot.qlim[:, 0], robot.qlim[:, 1], size=(10_000, 4))
QD, QDD = 2 * rng.standard_normal((10_000, 4)), 5 * rng.standard_normal((10_000, 4))
TAU = 20 * rng.standard_normal((10_000, 4))
for r, label in ((robot, "with motor terms"), (robot.without_motors(), "rigid body only ")):
    e1 = np.abs(r.forward_dynamics(Q, QD, r.inverse_dynamics(Q, QD, QDD)) - QDD).max()
    e2 = np.abs(r.inverse_dynamics(Q, QD, r.forward_dynamics(Q, QD, TAU)) - TAU).max()
    print(f"{label}: max |FD(ID(qdd)) - qdd| = {e1:.1e} rad/s^2,  max |ID(FD(tau)) - tau| = {e2:.1e} N m")

# %% [markdown]
# ## Example 7: the tutorial's PD regulator
#
# The tutorial drives the robot from rest at $q = 0$ to $q_d = [\pi/4, \pi/6, 0.05, 0]$ with
#
# $$\tau = K_p (q_d - q) - K_d \dot q,\qquad K_p = \operatorname{diag}(80, 60, 50, 10),\quad
# K_d = \operatorname{diag}(15, 10, 8, 2),$$
#
# and integrates the forward dynamics for 5 s with its own explicit scheme at $dt = 0.01$ s:
# $q_{k+1} = q_k + \dot q_k\,dt + \ddot q_k\,dt^2/2$, $\dot q_{k+1} = \dot q_k + \ddot q_k\,dt$,
# the torque computed at each step and held over it. `robot.simulate(..., method="tutorial")`
# is that scheme exactly; the controller and the plant are one CasADi graph, stepped 500 times
# in a single call. Joint-limit excursions are reported as events (and as a
# `JointLimitWarning`, caught here to print it):

# %%
Kp = np.diag([80.0, 60.0, 50.0, 10.0])
Kd = np.diag([15.0, 10.0, 8.0, 2.0])
q_des = np.array([np.pi / 4, np.pi / 6, 0.05, 0.0])
zero = np.zeros(4)
with warnings.catch_warnings(record=True) as caught:
    warnings.simplefilter("always", JointLimitWarning)
    pd_run = robot.simulate(control.PD(Kp, Kd, q_des), zero, zero, 5.0, 0.01, method="tutorial")
print(pd_run)
print("warning:", caught[0].category.__name__, "-", caught[0].message)
print("\nres.events:")
for event in pd_run.events:
    print(" ", repr(event))
print("\nfinal q     =", pd_run.q[-1])
print("final error =", q_des - pd_run.q[-1], "[rad, rad, m, rad]")
warnings.simplefilter("ignore", JointLimitWarning)  # the later runs' events are printed where they matter

# %% [markdown]
# Joints 1, 2 and 4 reach their targets (joints 1 and 2 within 2 mrad after 5 s: their
# inertia is mostly the rotors' 10 kg m$^2$, so they move slowly). Joint 3 does not: it sinks
# below its lower limit $q_3 = 0$ at the very first step, overshoots to $-0.205$ m at 0.74 s and
# settles at $-0.166$ m, 0.216 m short of its target 0.05 m.
#
# ### Why 0.216 m
#
# Joint 3 moves vertically and carries links 3 and 4 ($m_3 + m_4 = 1.1$ kg), and the PD law
# has no term for their weight. Its row of the dynamics is a mass on a spring with a constant
# load,
#
# $$M_{33}\,\ddot q_3 + (K_{d3} + B_3 G_3^2)\,\dot q_3 + K_{p3}\,(q_3 - q_{d3}) = -(m_3 + m_4)\,g,$$
#
# so at rest the spring $K_{p3}$ must hold the weight: the error settles at
#
# $$e_3 = q_{d3} - q_3 = \frac{(m_3 + m_4)\,g}{K_{p3}} = \frac{1.1 \times 9.81}{50} = 0.216\ \text{m},$$
#
# which puts $q_3$ at $0.05 - 0.216 = -0.166$ m, 0.166 m below the end of its stroke. The same
# row predicts the overshoot: $\omega_n = \sqrt{K_{p3}/M_{33}}$ and damping ratio
# $\zeta = (K_{d3} + B_3 G_3^2) / (2\sqrt{K_{p3} M_{33}})$ give a peak $e^{-\pi\zeta/\sqrt{1-\zeta^2}}$
# of the step beyond the final value (close to the simulation; the explicit scheme adds a little):

# %%
m34 = robot.spec.joints[2].mass + robot.spec.joints[3].mass
g = -robot.spec.gravity[2]
M33 = robot.mass_matrix(zero)[2, 2]
c33 = Kd[2, 2] + robot.spec.joints[2].motor.B * robot.spec.joints[2].motor.G ** 2
e_ss = m34 * g / Kp[2, 2]
zeta = c33 / (2 * np.sqrt(Kp[2, 2] * M33))
q3_final = q_des[2] - e_ss  # from q3 = 0, a step of q3_final, overshooting by the fraction below
deepest = q3_final + q3_final * np.exp(-np.pi * zeta / np.sqrt(1 - zeta**2))
print(f"steady-state error (m3 + m4) g / Kp3 = {m34} x {g} / {Kp[2, 2]:g} = {e_ss:.4f} m; simulated "
      f"{q_des[2] - pd_run.q[-1, 2]:.4f} m")
print(f"M33 = {M33:.4f} kg, damping {c33:.4f} N s/m, zeta = {zeta:.3f}: predicted deepest q3 = {deepest:.4f} m; "
      f"simulated {pd_run.events[0].peak_value:.4f} m at t = {pd_run.events[0].peak_time:.2f} s")

# %% [markdown]
# A real joint 3 would hit its end stop instead: `joint_limits="stop"` makes the limits hard
# stops (perfectly inelastic), and then the joint rests on the stop, 0.05 m short:

# %%
stopped = robot.simulate(control.PD(Kp, Kd, q_des), zero, zero, 5.0, 0.01, method="tutorial", joint_limits="stop")
print("with hard stops: final q =", stopped.q[-1], "| events:", len(stopped.events))
print(" ", stopped.events[0])

# %% [markdown]
# ## Better controllers
#
# ### PD with gravity compensation
#
# Adding the model's gravity torque, $\tau = K_p e - K_d \dot q + G(q)$, removes the load from
# the spring: joint 3 reaches its target and never leaves its stroke. (From here on the
# simulations use RK4, the tutorial's scheme being the comparison of the last section.)

# %%
pdg_run = robot.simulate(control.PDGravity(Kp, Kd, q_des), zero, zero, 5.0, 0.01, method="rk4")
print("PD + G(q): final error", sci(q_des - pdg_run.q[-1]), "| limit events:", len(pdg_run.events),
      "| q3 range", pdg_run.q[:, 2].min().round(4), "..", pdg_run.q[:, 2].max().round(4), "m")

# %% [markdown]
# ### Computed torque on a quintic
#
# Computed torque cancels the whole model and imposes linear error dynamics:
#
# $$\tau = M(q)\,\big(\ddot q_d + K_d(\dot q_d - \dot q) + K_p(q_d - q)\big) + C(q, \dot q)\,\dot q + G(q) + F(\dot q)
# \ \Rightarrow\ \ddot e + K_d \dot e + K_p e = 0.$$
#
# Here it follows a 2 s quintic to the same target (held afterwards), with $K_p = 400$,
# $K_d = 40$ on every joint (critically damped at 20 rad/s). On the exact model the tracking
# error is only what the torque's hold over each 10 ms step leaves:

# %%
t = np.arange(501) * 0.01
t_ref = t[t <= 2.0]
ref = quintic(zero, q_des, t_ref)  # q_d, qd_d, qdd_d at t_ref; the last sample is held after 2 s
Kp_ct, Kd_ct = np.diag([400.0] * 4), np.diag([40.0] * 4)
ct_run = robot.simulate(control.ComputedTorque(None, Kp_ct, Kd_ct, (t_ref, *ref)), zero, zero, 5.0, 0.01,
                        method="rk4")
print("computed torque, exact model:  max tracking error", sci(np.abs(ct_run.q[:201] - ref[0]).max(axis=0)),
      "| final error", sci(q_des - ct_run.q[-1]))

# %% [markdown]
# With a wrong model, the cancellation is incomplete. `robot.with_params(m_4=0.6)` is the same
# robot with link 4's mass doubled (0.3 kg more than the plant); the controller built on it
# over-compensates joint 3's weight by $\Delta m_4\, g = 2.94$ N, and the error dynamics no
# longer settle at zero but where $\hat M_{33} K_{p3}\, e_3 = -\Delta m_4\, g$:

# %%
wrong = robot.with_params(m_4=0.6, label="link 4 at 0.6 kg")
ct_bad = robot.simulate(control.ComputedTorque(wrong, Kp_ct, Kd_ct, (t_ref, *ref)), zero, zero, 5.0, 0.01,
                        method="rk4")
M33_hat = wrong.mass_matrix(zero)[2, 2]
print(wrong)
print("computed torque, m_4 = 0.6 kg: max tracking error", sci(np.abs(ct_bad.q[:201] - ref[0]).max(axis=0)),
      "| final error", sci(q_des - ct_bad.q[-1]))
print(f"predicted e3 = -0.3 x {g} / ({M33_hat:.2f} x 400) = {-0.3 * g / (M33_hat * 400):.3e} m")

# %% [markdown]
# ### A digital controller with encoders
#
# A real controller samples at its own rate and reads quantised positions. `control.Discrete`
# runs the inner law at 200 Hz and holds its torque between samples while the plant is stepped
# at 1 ms; `control.Sensor` rounds each joint's position to its encoder's resolution (4096
# counts per motor revolution behind the gearbox: $2\pi / (4096\, G)$), and could add seeded
# noise too. Wrapped around the PD + gravity law:

# %%
print("encoder resolution at the joints:", sci(control.encoder_resolution(robot, 4096), 3), "[rad, rad, m, rad]")
digital = control.Discrete(control.Sensor(control.PDGravity(Kp, Kd, q_des), counts=4096), rate=200.0)
print(digital)
dig_run = robot.simulate(digital, zero, zero, 5.0, 0.001, method="rk4")
print("final error", sci(q_des - dig_run.q[-1]), "| limit events:", len(dig_run.events))
noisy = control.Discrete(control.Sensor(control.PDGravity(Kp, Kd, q_des), counts=4096, q_noise=2e-5, qd_noise=2e-3,
                                        seed=1), rate=200.0)
noisy_run = robot.simulate(noisy, zero, zero, 5.0, 0.001, method="rk4")
print("with seeded noise (seed 1): final error", sci(q_des - noisy_run.q[-1]))

# %% [markdown]
# The errors of joints 3 and 4 end within about an encoder count; joints 1 and 2 are still
# converging, as in the continuous PD + gravity run. All of them on one plot
# (`scara_sym.plots.plot_responses`; the shaded band is outside the joint limits):

# %%
runs = {"PD, tutorial's scheme (example 7)": pd_run, "PD + gravity compensation": pdg_run,
        "computed torque, 2 s quintic": ct_run, "computed torque, model m_4 = 0.6 kg": ct_bad,
        "PD + gravity, 200 Hz, 4096-count encoders": dig_run}
plot_responses(runs, robot, figures / "responses.png", q_des=q_des, title="example 7: PD and better controllers")
display(Image(filename=figures / "responses.png"))

# %% [markdown]
# ## The integrators
#
# `simulate` offers the tutorial's scheme, explicit Euler, classic RK4 and SUNDIALS' CVODES
# (variable step and order within each sample interval). All hold the controller's torque over
# each step, so at the same $dt$ they integrate the same problem and differ only in how
# accurately. The PD run of example 7 with each, against CVODES at tight tolerances:

# %%
pd = control.PD(Kp, Kd, q_des)
reference = robot.simulate(pd, zero, zero, 5.0, 0.01, method="cvodes", rtol=1e-11, atol=1e-13)
print(f"{'method':<10} {'final q3 [m]':>14} {'max |q - q_ref| over the run':>30} {'|final state - ref|':>21}")
for method in ("tutorial", "euler", "rk4", "cvodes"):
    r = robot.simulate(pd, zero, zero, 5.0, 0.01, method=method)
    dq = np.abs(r.q - reference.q).max()
    dx = np.abs(np.concatenate([r.q[-1] - reference.q[-1], r.qd[-1] - reference.qd[-1]])).max()
    print(f"{method:<10} {r.q[-1, 2]:14.6f} {dq:30.2e} {dx:21.2e}")

# %% [markdown]
# The tutorial's scheme and Euler update the velocity by an Euler step: they are first-order
# accurate, with errors of one to five milliradians or millimetres at 10 ms. RK4 is fourth order; at
# 10 ms it is already closer to the reference than CVODES at its default tolerances (rtol
# $10^{-8}$, restarted at each of the 500 samples, where the held torque jumps). Halving $dt$
# halves the tutorial scheme's error (each run compared with CVODES at the same $dt$, since the
# controller's sample time changes with it); RK4's difference stays at the reference's own
# accuracy, about $10^{-9}$:

# %%
for dt in (0.01, 0.005, 0.0025):
    ref_dt = robot.simulate(pd, zero, zero, 5.0, dt, method="cvodes", rtol=1e-11, atol=1e-13)
    errs = [np.abs(robot.simulate(pd, zero, zero, 5.0, dt, method=m).q - ref_dt.q).max() for m in ("tutorial", "rk4")]
    print(f"dt = {dt:<7g} tutorial's scheme {errs[0]:.2e}   rk4 {errs[1]:.2e}")

# %% [markdown]
# ### Energy in free motion
#
# Without motors there is no friction, and with no torque doing work the total energy
# $E = \tfrac12 \dot q^T M \dot q + V(q)$ must stay constant. That checks $M$ and $C$ together
# (with the Christoffel $C$, $\dot q^T (\dot M - 2C)\, \dot q = 0$; any other $C$ would make
# energy appear or vanish) and the integrator. The rigid-body robot (`robot.without_motors()`)
# is thrown from $q = [0, 1, 0.1, 0]$ with $\dot q = [2, -3, 0, 5]$. Joint 3 is held against
# gravity by a constant force equal to its weight (`control.ConstantTorque`). The force does no
# work because joint 3 does not move, and the potential energy stays constant. The revolute joints
# spin freely past their limits (`joint_limits="ignore"`). With `controller=None` joint 3 would
# fall through its stroke instead, turning potential into kinetic energy.

# %%
rigid = robot.without_motors()
q0, qd0 = np.array([0.0, 1.0, 0.1, 0.0]), np.array([2.0, -3.0, 0.0, 5.0])
hold = control.ConstantTorque([0.0, 0.0, rigid.gravity_torque(q0)[2], 0.0])
print(hold, "N")
free = {}
for method, opts in (("tutorial", {}), ("euler", {}), ("rk4", {}), ("cvodes", {}),
                     ("cvodes", {"rtol": 1e-11, "atol": 1e-13})):
    label = method + (" (rtol 1e-11)" if opts else "")
    free[label] = rigid.simulate(hold, q0, qd0, 2.0, 0.01, method=method, joint_limits="ignore", **opts)
KE0, PE0 = (float(e[0]) for e in free["rk4"].energy())
print(f"E(0) = KE + PE = {KE0:.6f} + {PE0:.6f} J")
fig = Figure(figsize=(7, 3.2), layout="constrained")
ax = fig.subplots()
for label, r in free.items():
    KE, PE = r.energy()
    drift = np.abs(KE + PE - KE0 - PE0)
    print(f"{label:<20} max |E(t) - E(0)| over 2 s = {drift.max():.2e} J ({drift.max() / KE0:.1e} of the kinetic energy)")
    ax.semilogy(r.t[1:], np.maximum(drift[1:], 1e-16), label=label)
ax.set_xlabel("t [s]")
ax.set_ylabel("|E(t) - E(0)| [J]")
ax.set_title("free motion, rigid body, dt = 10 ms: energy error", fontsize=10)
ax.grid(True, alpha=0.4)
ax.legend(fontsize=7)
show(fig)

# %% [markdown]
# The two first-order schemes gain or lose 3 to 4 % of the kinetic energy. RK4 keeps it to
# $4 \times 10^{-7}$ J and CVODES to its tolerance. With the motors on, the rotors carry most of the
# kinetic energy, the viscous friction dissipates most of it within the 2 s, and the balance
# $E(t) - E(0) = \int \dot q^T (\tau - F(\dot q))\, dt$ holds (the integral by the trapezoidal
# rule over the 1 ms samples):

# %%
r = robot.simulate(hold, q0, qd0, 2.0, 0.001, method="rk4", joint_limits="ignore")
KE, PE = r.energy()
E = KE + PE
power = np.einsum("ki,ki->k", r.qd, r.tau - robot.friction_torque(r.qd))
work = np.concatenate([[0.0], np.cumsum((power[1:] + power[:-1]) / 2 * np.diff(r.t))])
print(f"kinetic energy {KE[0]:.4f} J at t = 0, {KE[-1]:.4f} J at 2 s; friction work {-work[-1]:.4f} J")
print(f"max |E(t) - E(0) - work(t)| = {np.abs(E - E[0] - work).max():.1e} J")
