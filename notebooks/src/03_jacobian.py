# %% [markdown]
# # 3. The geometric Jacobian
#
# The Jacobian maps joint velocities to the tool's linear and angular velocity, both in the base
# frame: $[v;\ \omega] = J(q)\,\dot q$, a $6 \times n$ matrix with rows $[v;\ \omega]$ (linear
# first). This notebook derives it column by column from the frames, checks it against
# derivatives of the forward kinematics (symbolic and finite differences of the generated `fk`),
# and finds where it loses rank: the elbow singularity, with the manipulability
# $w = a_1 a_2 |\sin q_2|$.
#
# *Regenerate with `python -m scara_sym.notebooks 03`.*

# %%
import io

import numpy as np
import sympy as sp
from IPython.display import Image, Math, display
from matplotlib.figure import Figure

import scara_sym
from scara_sym.derive.kinematics import derive_kinematics, make_symbols, tidy
from scara_sym.notebooks import setup

setup()  # numpy prints four fixed decimals
robot = scara_sym.load()
spec = robot.spec
kin = derive_kinematics(spec, make_symbols(spec))  # stage 1 of the derivation, step by step in notebook 02
sym = kin.sym
q1, q2, q3, q4 = sym.q


def show(fig):
    """Display a matplotlib Figure as a PNG."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=100)
    display(Image(buf.getvalue()))


# %% [markdown]
# ## Column by column
#
# Joint $j$ turns (or slides) about the $z$ axis of its frame. With $z_j$ and $o_j$ that axis
# and the frame's origin, and $p$ the tool point, all in the base frame:
#
# $$J_j = \begin{bmatrix} z_j \times (p - o_j) \\ z_j \end{bmatrix} \text{ (revolute)},\qquad
# J_j = \begin{bmatrix} z_j \\ 0 \end{bmatrix} \text{ (prismatic)}.$$
#
# In the modified convention joint $j$'s axis is the $z$ axis of frame $j$ (`kin.axis_frame`).

# %%
p = kin.tool_pose[:3, 3]
columns = []
for j, joint in enumerate(spec.joints):
    F = kin.frames[kin.axis_frame[j]]
    z, o = F[:3, 2], F[:3, 3]
    if joint.type == "revolute":
        col = sp.Matrix.vstack(z.cross(p - o), z)
    else:
        col = sp.Matrix.vstack(z, sp.zeros(3, 1))
    columns.append(col.applyfunc(tidy))
    display(Math(rf"z_{j + 1} = {sp.latex(z.T)},\ o_{j + 1} = {sp.latex(o.T)},\ "
                 rf"J_{j + 1} = {sp.latex(columns[-1].T)}^T"))
J = sp.Matrix.hstack(*columns)
assert J == kin.jacobian  # what the derivation's stage computed
display(Math(r"J(q) = " + sp.latex(kin.jacobian)))

# %% [markdown]
# ## Checks against the forward kinematics
#
# The linear rows are the derivative of the tool position, $J_v = \partial p / \partial q$,
# and the angular rows say the tool turns about the vertical at
# $\dot\psi = \dot q_1 + \dot q_2 + \dot q_4$, the derivative of the yaw
# $\psi = q_1 + q_2 + q_4$ found in notebook 2. Symbolically:

# %%
Jv = p.jacobian(sym.q).applyfunc(tidy)
print("J_v == dp/dq:", (kin.jacobian[:3, :] - Jv).applyfunc(sp.simplify) == sp.zeros(3, 4))
print("omega rows:", kin.jacobian[3:, :].tolist(), "= d(q1 + q2 + q4)/dq about z")

# %% [markdown]
# And numerically: central differences of the generated `fk` at random configurations, the
# angular part from $R(q + h e_j) R(q - h e_j)^T \approx I + 2h\,[\omega_j]_\times$.

# %%
rng = np.random.default_rng(3)
h = 1e-6
worst = 0.0
for _ in range(200):
    q = rng.uniform(robot.qlim[:, 0], robot.qlim[:, 1])
    Jq = robot.jacobian(q)
    Jfd = np.zeros((6, 4))
    for j in range(4):
        e = np.zeros(4)
        e[j] = h
        Tp, Tm = robot.fk(q + e), robot.fk(q - e)
        Jfd[:3, j] = (Tp[:3, 3] - Tm[:3, 3]) / (2 * h)
        W = Tp[:3, :3] @ Tm[:3, :3].T
        Jfd[3:, j] = np.array([W[2, 1] - W[1, 2], W[0, 2] - W[2, 0], W[1, 0] - W[0, 1]]) / (4 * h)
    worst = max(worst, np.abs(Jq - Jfd).max())
print(f"largest |J - finite differences| over 200 random configurations: {worst:.1e}")

# %% [markdown]
# For example 2's configuration, the Jacobian and the tool velocity of a unit speed on each
# joint in turn (the columns):

# %%
q_ex2 = np.array([np.pi / 4, -np.pi / 6, 0.1, np.pi / 3])
print("J(q) =\n", robot.jacobian(q_ex2))

# %% [markdown]
# ## Manipulability and the elbow singularity
#
# A SCARA moves in four task coordinates: $v_x, v_y, v_z$ and $\omega_z$ (the rows
# $\omega_x, \omega_y$ are zero for every $q$). The square task Jacobian keeps those rows; its
# determinant is Yoshikawa's manipulability $w = \sqrt{\det(J_t J_t^T)} = |\det J_t|$:

# %%
Jt = kin.jacobian.extract([0, 1, 2, 5], [0, 1, 2, 3])
det = sp.simplify(sp.expand_trig(Jt.det()))
display(Math(r"\det J_t = " + sp.latex(det)))

# %% [markdown]
# $$w(q) = a_1 a_2\, |\sin q_2|,$$
#
# independent of $q_1$, $q_3$, $q_4$. It vanishes where the arm is stretched ($q_2 = 0$) or
# folded back ($q_2 = \pm\pi$): there $J_t$ has rank 3 and the tool cannot move along the
# arm's radial direction, whatever the joint speeds. `robot.manipulability` evaluates the
# measure from the generated Jacobian; it agrees with the closed form:

# %%
a1, a2 = spec.joints[1].a, spec.joints[2].a
Q = rng.uniform(robot.qlim[:, 0], robot.qlim[:, 1], size=(1000, 4))
w = robot.manipulability(Q)
print(f"max |w - a1 a2 |sin q2|| over 1000 samples: {np.abs(w - a1 * a2 * np.abs(np.sin(Q[:, 1]))).max():.1e}")
print(f"largest w = a1 a2 = {a1 * a2:.4f} m^2 at q2 = +-pi/2")
for q2_ in (0.0, np.pi / 2, np.pi):
    qs = np.array([0.3, q2_, 0.1, 0.0])
    s = np.linalg.svd(robot.jacobian(qs)[[0, 1, 2, 5]], compute_uv=False)
    print(f"q2 = {q2_:.4f}: singular values of J_t {s}, rank {int((s > 1e-12 * s[0]).sum())}, "
          f"distance from the singularity {robot.singularity_distance(qs):.4f} rad")

# %% [markdown]
# At the stretched arm the lost direction is the radial one: the null space of $J_t^T$ there is
# the unit vector along the arm, the direction no joint velocity reaches. Near the singularity
# the joint speeds a given tool speed needs grow like $1 / |\sin q_2|$; notebook 5's Cartesian
# line checks them against the motors.

# %%
qs = np.array([0.3, 0.0, 0.1, 0.0])
U, s, Vt = np.linalg.svd(robot.jacobian(qs)[[0, 1, 2, 5]])
print("unreachable task direction [vx, vy, vz, wz]:", U[:, -1] * np.sign(U[0, -1]),
      " arm direction (x, y):", np.array([np.cos(0.3), np.sin(0.3)]))

q2s = np.linspace(-np.pi, np.pi, 721)
Qs = np.column_stack([np.zeros_like(q2s), q2s, np.full_like(q2s, 0.1), np.zeros_like(q2s)])
fig = Figure(figsize=(7, 3.2), layout="constrained")
ax = fig.add_subplot()
ax.plot(q2s, robot.manipulability(Qs), lw=2, label="robot.manipulability(q)")
ax.plot(q2s, a1 * a2 * np.abs(np.sin(q2s)), "k--", lw=1, label=r"$a_1 a_2 |\sin q_2|$")
for s_ in (-np.pi, 0, np.pi):
    ax.axvline(s_, color="C3", lw=0.8)
ax.set_xlabel(r"$q_2$ [rad]")
ax.set_ylabel(r"$w$ [m$^2$]")
ax.set_title("Manipulability against the elbow angle (red: singular, arm stretched or folded)", fontsize=9)
ax.legend(fontsize=8)
ax.grid(alpha=0.4)
show(fig)
