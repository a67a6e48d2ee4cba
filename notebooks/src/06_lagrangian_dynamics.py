# %% [markdown]
# # 6. Lagrangian dynamics: M, C and G
#
# The equation of motion, every term at the link side of the gearboxes, is
#
# $$\tau = M(q)\,\ddot q + C(q, \dot q)\,\dot q + G(q) + F(\dot q).$$
#
# This notebook follows the derivation's second stage (`derive.dynamics.derive_dynamics`):
# $M$ from the kinetic energy, $C$ from the Christoffel symbols of $M$, $G$ from the potential
# energy, each in closed form over named *parameter groups* $k_j$. It then shows what this
# robot's numbers make of them (for the tutorial's SCARA $M$ depends on $q_2$ alone), checks the
# textbook properties on random states with the generated Functions, and shows how much the
# motors' reflected rotor inertia weighs against the arm's own.
#
# *Tutorial section 4.2. Regenerate with `python -m scara_sym.notebooks 06`.*

# %%
import numpy as np
import sympy as sp
from IPython.display import Math, display

import scara_sym
from scara_sym.derive.equations import latex_names
from scara_sym.derive.kinematics import link_jacobians
from scara_sym.derive.pipeline import derive
from scara_sym.derive.robot_file import read_robot
from scara_sym.display import dynamics_table, rotor_inertia_table
from scara_sym.notebooks import setup

setup()  # numpy prints four fixed decimals
robot = scara_sym.load()
spec = read_robot(scara_sym.default_robot_file())
d = derive(spec, progress=lambda message: print("[derive]", message))  # all stages, with the symbolic checks
sym, kin, dyn, n = d.sym, d.kin, d.dyn, spec.n
names = latex_names(d)  # LaTeX names: m_{2}, r_{2x}, I_{2zz}, J_{m2}, \dot{q}_{1}, k_{0}, ...


def tex(e):
    return sp.latex(e, symbol_names=names)


# %% [markdown]
# The dynamic parameters, as the robot file gives them (each link's centre of mass and inertia
# in its own D-H frame, the inertia about the centre of mass):

# %%
print(dynamics_table(robot))

# %% [markdown]
# ## M from the kinetic energy
#
# Link $i$ moves with the velocity $v_{c,i} = J_{v,i}(q)\,\dot q$ of its centre of mass and the
# angular velocity $\omega_i = J_{\omega,i}(q)\,\dot q$; the rotor of motor $i$ turns $G_i$ times
# faster than its joint. The kinetic energy is a quadratic form in $\dot q$,
#
# $$T = \sum_i \tfrac12 m_i |v_{c,i}|^2 + \tfrac12 \omega_i^T I_i\, \omega_i + \tfrac12 G_i^2 J_{m,i}\,\dot q_i^2
# = \tfrac12 \dot q^T M(q)\, \dot q,$$
# $$M(q) = \sum_i m_i J_{v,i}^T J_{v,i} + J_{\omega,i}^T I_i J_{\omega,i} + \operatorname{diag}(G_i^2 J_{m,i}).$$
#
# The derivation writes each link's Jacobians in the link's own frame (`link_jacobians`), where
# the inertia tensor $I_i$ is constant. For the last link, for instance:

# %%
for i in (1, 3):
    Jv, Jw = link_jacobians(kin, i)
    display(Math(rf"J_{{v,{i + 1}}} = {tex(Jv)},\qquad J_{{\omega,{i + 1}}} = {tex(Jw)}"))

# %% [markdown]
# Every parameter stays a symbol, and the coefficients that recur are named once as parameter
# groups $k_j$ (`dyn.groups`), so the general closed form stays short and the parametric
# Functions take new masses or a payload without a new derivation. The general $M_{11}$ and
# $M_{22}$, and the groups:

# %%
for r, c in ((0, 0), (1, 1)):
    display(Math(rf"M_{{{r + 1}{c + 1}}} = {tex(dyn.M[r, c])}"))
for k, e in dyn.groups.order:
    display(Math(rf"{tex(k)} = {tex(e)}"))

# %% [markdown]
# ## This robot's numbers: M depends on $q_2$ alone
#
# Most of the tutorial's parameters are zero: link 4's centre of mass lies on its axis
# ($r_{4x} = r_{4y} = 0$), no centre of mass is off the arm's line ($r_{iy} = 0$), no products of
# inertia, gravity only along $z$. Substituting those zeros (and the groups they empty) leaves
# the textbook form of a SCARA:

# %%
zero = {s: 0 for s, v in zip(sym.params, spec.params()) if v == 0}
groups = dyn.groups.substitution()
zero_groups = {k: 0 for k, e in groups.items() if sp.expand(e.subs(zero)) == 0}


def special(e):
    return sp.expand(sp.sympify(e).subs(zero).subs(zero_groups))


M = dyn.M.applyfunc(special)
display(Math(r"M(q) = " + tex(M)))
print("joint variables M depends on:", sorted(map(str, M.free_symbols & set(sym.q))))

# %% [markdown]
# With the numbers in, $M(q_2)$ (kg m$^2$; kg for the prismatic joint 3). The constant $10$
# and more on the diagonal of joints 1 and 2 is the rotor: $G^2 J_m = 100^2 \times 0.001$.

# %%
values = {**dict(zip(sym.params, spec.params())), **sym.consts}
k_values = {k: float(e.subs(values)) for k, e in dyn.groups.order}
for k in sorted(set().union(*(e.free_symbols for e in M)) - set(sym.q), key=str):
    print(f"{k} = {k_values[k]:.6g}")
display(Math(r"M(q_2) = " + sp.latex(M.subs(k_values).evalf(6))))

# %% [markdown]
# ## C from the Christoffel symbols
#
# Lagrange's equations $\frac{d}{dt}\frac{\partial T}{\partial \dot q} - \frac{\partial T}{\partial q}
# + \frac{\partial V}{\partial q} = \tau$ give the velocity terms as $C(q, \dot q)\,\dot q$ with
#
# $$C_{kj} = \sum_i \Gamma_{kij}\,\dot q_i,\qquad
# \Gamma_{kij} = \tfrac12\left(\frac{\partial M_{kj}}{\partial q_i} + \frac{\partial M_{ki}}{\partial q_j}
# - \frac{\partial M_{ij}}{\partial q_k}\right),$$
#
# the one choice of $C$ (among all with the same $C\dot q$) that makes $\dot M - 2C$
# skew-symmetric. Here only $\partial M / \partial q_2$ is non-zero, so:

# %%
C = dyn.C.applyfunc(special)
display(Math(r"C(q, \dot q) = " + tex(C)))
display(Math(r"C(q, \dot q)\,\dot q = " + tex((C * sp.Matrix(sym.qd)).applyfunc(sp.factor))))

# %% [markdown]
# $-k_1 \sin q_2\,(2\dot q_1 \dot q_2 + \dot q_2^2)$ is the Coriolis and centrifugal torque on the
# shoulder, $k_1 \sin q_2\,\dot q_1^2$ the centrifugal torque on the elbow, with
# $k_1 = a_1 (a_2 m_3 + a_2 m_4 + m_2 r_{2x} + m_3 r_{3x})$.
#
# ## G from the potential energy
#
# $V(q) = -\sum_i m_i\, g \cdot p_{c,i}(q)$ with $g$ the physical acceleration of gravity
# (`gravity = [0, 0, -9.81]`, down) and $p_{c,i}$ the centre of mass of link $i$ in the world,
# and $G(q) = \partial V / \partial q$. The general form, then this robot's:

# %%
display(Math(r"V = " + tex(dyn.potential)))
display(Math(r"G(q)^T = " + tex(dyn.G.T)))
display(Math(r"V = " + tex(special(dyn.potential)) + r",\qquad G(q)^T = " + tex(dyn.G.applyfunc(special).T)))
print(f"k14 = g_z (m3 + m4) = {k_values[sp.Symbol('k14', real=True)]:.4f} N: joint 3 carries links 3 and 4")

# %% [markdown]
# With every axis vertical, gravity does no work on the revolute joints: only the prismatic
# joint 3 feels it, a constant $-k_{14} = (m_3 + m_4)\,9.81 = 10.79$ N.
#
# ## Friction, and the whole equation
#
# The motors' viscous and Coulomb friction referred to the link side,
# $F_i = B_i G_i^2 \dot q_i + |G_i|\, T_{c,i}^{\pm}$ (the Coulomb value selected by the sign of
# $\dot q_i$), completes $\tau$. The derivation checks symbolically that
# $\tau = M\ddot q + C\dot q + G + F$, that $M$ is symmetric and $\dot M - 2C$ skew-symmetric,
# before it writes any code (the `[derive] checks passed` line above).

# %%
for i in range(n):
    display(Math(rf"F_{{{i + 1}}} = {tex(dyn.F[i])}"))
tau = dyn.tau.applyfunc(special)
for i in range(n):
    display(Math(rf"\tau_{{{i + 1}}} = {tex(tau[i])}"))

# %% [markdown]
# ## The properties, checked numerically with the generated Functions
#
# On 10,000 random states ($q$ within the limits, $\dot q$ standard normal):
#
# - $M(q)$ is symmetric positive definite (its smallest eigenvalue is positive);
# - $\dot M - 2C$ is skew-symmetric, with $\dot M = \sum_i \frac{\partial M}{\partial q_i}\dot q_i$
#   from central differences of the generated `mass_matrix` along $\dot q$;
# - the forward dynamics inverts the inverse dynamics.

# %%
rng = np.random.default_rng(6)
N = 10_000
Q = rng.uniform(robot.qlim[:, 0], robot.qlim[:, 1], size=(N, n))
QD = rng.standard_normal((N, n))
QDD = rng.standard_normal((N, n))

Mq = robot.mass_matrix(Q)
eig = np.linalg.eigvalsh(Mq)
print(f"M symmetric: max |M - M^T| = {np.abs(Mq - Mq.transpose(0, 2, 1)).max():.1e}; "
      f"eigenvalues in [{eig.min():.4f}, {eig.max():.4f}]")

h = 1e-6
Mdot = (robot.mass_matrix(Q + h * QD) - robot.mass_matrix(Q - h * QD)) / (2 * h)
S = Mdot - 2 * robot.coriolis(Q, QD)
print(f"dM/dt - 2C skew: max |S + S^T| = {np.abs(S + S.transpose(0, 2, 1)).max():.1e} "
      f"(|S| up to {np.abs(S).max():.2f})")

tau_num = robot.inverse_dynamics(Q, QD, QDD)
back = robot.forward_dynamics(Q, QD, tau_num)
print(f"forward_dynamics(inverse_dynamics(qdd)) - qdd: max {np.abs(back - QDD).max():.1e}")

# %% [markdown]
# ### Energy balance
#
# Along any motion the power balance is $\frac{d}{dt}(T + V) = \dot q^T (\tau - F)$: the motors'
# power less what friction takes. Integrating the forward dynamics under an arbitrary torque
# (gravity compensation plus sinusoids) with a fixed-step RK4, and the work done as a fourth
# state, the generated `kinetic_energy` and `potential_energy` must account for it:

# %%
def torque(t, q):
    return robot.gravity_torque(q) + np.array([2.0 * np.sin(2 * t), 1.0 * np.cos(3 * t), 0.5 * np.sin(t), 0.05])


def rates(t, x):
    q, qd = x[:n], x[n:2 * n]
    tau = torque(t, q)
    qdd = robot.forward_dynamics(q, qd, tau)
    power = qd @ (tau - robot.friction_torque(qd))
    return np.concatenate([qd, qdd, [power]])


x = np.concatenate([[0.1, 0.5, 0.1, 0.0], [0.3, -0.2, 0.0, 1.0], [0.0]])
dt, steps = 1e-3, 2000
E0 = robot.kinetic_energy(x[:n], x[n:2 * n]) + robot.potential_energy(x[:n])
worst = 0.0
for k in range(steps):
    t = k * dt
    k1 = rates(t, x)
    k2 = rates(t + dt / 2, x + dt / 2 * k1)
    k3 = rates(t + dt / 2, x + dt / 2 * k2)
    k4 = rates(t + dt, x + dt * k3)
    x = x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    E = robot.kinetic_energy(x[:n], x[n:2 * n]) + robot.potential_energy(x[:n])
    worst = max(worst, abs(E - E0 - x[-1]))
print(f"after {steps * dt:.1f} s: energy change {E - E0:+.6f} J, work of tau - F {x[-1]:+.6f} J, "
      f"largest mismatch along the way {worst:.1e} J")

# %% [markdown]
# ## The reflected rotor inertia dominates
#
# A motor turning $G$ times faster than its joint contributes $G^2 J_m$ to the joint's inertia:
# with $G = 100$ and $J_m = 0.001$ kg m$^2$, 10 kg m$^2$ on joints 1 and 2, about twenty times
# the arm's own inertia about the shoulder (0.53 kg m$^2$ stretched out). The motors' inertia is
# what the drives mostly accelerate, and a rigid-body-only tool (Pinocchio, for one) computes
# very different torques. `robot.without_motors()` gives that model
# for comparison:

# %%
print(rotor_inertia_table(robot))
rigid = robot.without_motors()
print("\nM(q = 0) with motor terms:\n", robot.mass_matrix(np.zeros(4)))
print("M(q = 0), rigid body only:\n", rigid.mass_matrix(np.zeros(4)))
