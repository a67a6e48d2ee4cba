# %% [markdown]
# # 4. Inverse kinematics in closed form
#
# Given a tool pose, which joint values reach it? The tutorial solves this numerically
# (`ikine` with the mask `[1 1 1 0 0 1]`: $x$, $y$, $z$ and yaw matter) and remarks that a SCARA
# deserves a closed-form solution with both elbow branches. This notebook derives that closed
# form from the robot's own frames (`derive.inverse_kinematics.derive_scara_ik`), solves the
# tutorial's example 3 with it, shows what happens outside the workspace and at the
# singularity, and compares with the numerical Levenberg-Marquardt solver.
#
# *Tutorial example 3 (section 3.2). Regenerate with `python -m scara_sym.notebooks 04`.*

# %%
import numpy as np
import sympy as sp
from IPython.display import Image, Math, display

import scara_sym
from scara_sym import workspace
from scara_sym.derive.inverse_kinematics import derive_scara_ik
from scara_sym.derive.kinematics import derive_kinematics, make_symbols
from scara_sym.derive.robot_file import read_robot
from scara_sym.notebooks import setup
from scara_sym.plots import plot_robot, plot_workspace

figures = setup("nb04")  # numpy prints four fixed decimals; a temporary folder, removed when the kernel exits
robot = scara_sym.load()
spec = read_robot(scara_sym.default_robot_file())
sym = make_symbols(spec)
kin = derive_kinematics(spec, sym)

# %% [markdown]
# ## The geometry, proved from the frames
#
# The SCARA family is four joints, three revolute and one prismatic, every axis vertical, in any
# order. `derive_scara_ik` checks that the robot belongs to it and reads its geometry off the
# symbolic frames: with $t_k = s_k q_{r_k}$ the revolute angles (signs $s_k = \pm 1$ of the
# axes), it proves that
#
# $$o_{r_1} = c_0,\quad o_{r_2} - o_{r_1} = R_z(t_1)\,u_1,\quad o_{r_3} - o_{r_2} = R_z(t_1 + t_2)\,u_2,\quad
# p - o_{r_3} = R_z(t_1 + t_2 + t_3)\,u_3,$$
# $$R_\text{tool} = R_z(t_1 + t_2 + t_3)\,R_0,\qquad p_z = z_0 + s_P\,q_P$$
#
# with $c_0, u_1, u_2, u_3, R_0, z_0$ constant: the wrist axis moves as a planar two-link arm
# of lengths $\ell_1 = |u_1|$, $\ell_2 = |u_2|$ about $c_0$, carried at a height set by the
# prismatic joint alone. For the tutorial's RRPR:

# %%
ik = derive_scara_ik(kin)
print(f"order {ik.order}: revolute joints {[j + 1 for j in ik.arm]}, prismatic joint {ik.prismatic + 1}, "
      f"axis signs {ik.signs}, tool axis {'down' if ik.tool_down else 'up'}")
display(Math(rf"c_0 = {sp.latex(ik.c0.T)},\ u_1 = {sp.latex(ik.u[0].T)},\ u_2 = {sp.latex(ik.u[1].T)},\ "
             rf"u_3 = {sp.latex(ik.u[2].T)},\ \psi_0 = {sp.latex(ik.psi0)},\ z_0 = {sp.latex(ik.z0)}"))
display(Math(rf"\ell_1 = {sp.latex(ik.l1)},\ \ell_2 = {sp.latex(ik.l2)},\ b_1 = {sp.latex(ik.b[0])},\ "
             rf"b_2 = {sp.latex(ik.b[1])}"))

# %% [markdown]
# ## Inverting it: both elbow branches
#
# For a pose $(x, y, z, \psi)$ the wrist axis is at $w = (x, y) - c_0 - R_z(\psi - \psi_0)\,u_3$.
# The law of cosines in the triangle $(c_0, o_{r_2}, w)$ gives the elbow angle $B$:
#
# $$\cos B = \frac{|w|^2 - \ell_1^2 - \ell_2^2}{2 \ell_1 \ell_2},\qquad B = \pm \arccos(\cos B),$$
#
# real only when $|\cos B| \le 1$, i.e. $|\ell_1 - \ell_2| \le |w| \le \ell_1 + \ell_2$. The two
# signs are the two elbow branches. The shoulder follows from the direction of $w$ minus the
# angle the forearm adds,
#
# $$A = \operatorname{atan2}(w_y, w_x) - \operatorname{atan2}(\ell_2 \sin B,\ \ell_1 + \ell_2 \cos B),$$
#
# then $t_1 = A - b_1$, $t_2 = B - b_2 + b_1$, the yaw joint takes what is left,
# $t_3 = \psi - \psi_0 - t_1 - t_2$, and the stroke is $q_P = s_P (z - z_0)$.
# With $c_B = \cos B$ (clamped to $[-1, 1]$ in the generated code), the derived solutions:

# %%
x, y, z, yaw = ik.pose
display(Math(rf"|w| = {sp.latex(ik.radius)},\qquad c_B = {sp.latex(ik.cos_elbow)}"))
clamped = sp.Max(-1, sp.Min(1, ik.cos_elbow))
cB = sp.Symbol("c_B")
for label, solution in (("B \\ge 0", ik.solutions[0]), ("B \\le 0", ik.solutions[1])):
    readable = solution.xreplace({clamped: cB})
    display(Math(rf"\text{{branch }} {label}:\quad q = " + sp.latex(readable)))

# %% [markdown]
# These expressions are the generated `ik` Function: one call gives both branches (the columns
# of `q`), $\cos B$ and $|w|$, for one pose or a batch. `robot.ik_all`, `robot.ik` and
# `robot.ik_solutions` build on it: they shift revolute angles by $2\pi$ into the limits where
# that brings them in, drop branches outside the limits, and say why a pose is unreachable.

# %%
print(robot.functions["ik"])

# %% [markdown]
# ## Example 3: the pose of $q = [\pi/3, \pi/4, 0.15, -\pi/4]$
#
# The tutorial takes the pose `fk([pi/3, pi/4, 0.15, -pi/4])` and asks `ikine` for it from
# $q_0 = [0, 0, 0.1, 0]$. The closed form gives both solutions; each reproduces the pose to
# rounding. The first is the configuration we started from, the second the other elbow:

# %%
q_target = np.array([np.pi / 3, np.pi / 4, 0.15, -np.pi / 4])
T = robot.fk(q_target)
res = robot.ik_solutions(T)
print("target position", T[:3, 3], "m, yaw", f"{np.degrees(res.pose[3]):.2f} deg")
for qk, branch in zip(res.q, res.branch):
    err = np.linalg.norm(robot.fk(qk)[:3, 3] - T[:3, 3])
    yaw_err = np.angle(np.exp(1j * (np.arctan2(robot.fk(qk)[1, 0], robot.fk(qk)[0, 0]) - res.pose[3])))
    print(f"  {branch}: q = {qk}   position error {err:.1e} m, yaw error {abs(yaw_err):.1e} rad")

# the symbolic solution evaluated by sympy, as a check on the generated Function
values = {x: T[0, 3], y: T[1, 3], z: T[2, 3], yaw: res.pose[3], **sym.consts}
q_sympy = np.array([[float(e.subs(values)) for e in s] for s in ik.solutions])
print("sympy's evaluation of the two branches:\n", q_sympy)
q0 = np.array([0.0, 0.0, 0.1, 0.0])
print("the solution nearest the tutorial's q0:", robot.ik(T, q_ref=q0))

# %%
fig_paths = []
for k, (qk, branch) in enumerate(zip(res.q, res.branch)):
    fig_paths.append(figures / f"branch{k}.png")
    plot_robot(robot, qk, path=fig_paths[-1], title=f"example 3, {branch}: q = {np.round(qk, 3)}")
for p in fig_paths:
    display(Image(filename=p, width=420))

# %% [markdown]
# ## Poses out of reach
#
# The closed form knows exactly why a pose cannot be reached, and `UnreachableError` says which
# constraint failed and by how much: the wrist radius outside $[|\ell_1 - \ell_2|, \ell_1 + \ell_2]
# = [50, 450]$ mm, the height outside the stroke $z \in [d_1 + d_4, d_1 + d_4 + 0.2] = [400, 600]$ mm,
# or a tool axis that is not vertical (a SCARA cannot tilt its tool).

# %%
tilted = T.copy()
c, s = np.cos(0.1), np.sin(0.1)
tilted[:3, :3] = T[:3, :3] @ np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
cases = {"too far": (0.5, 0.0, 0.5, 0.0), "too close to the base axis": (0.01, 0.0, 0.5, 0.0),
         "too low (example 5's end point)": (-0.2, 0.3, 0.2, np.pi / 2), "tool tilted by 0.1 rad": tilted}
for what, pose in cases.items():
    try:
        robot.ik(pose)
    except scara_sym.UnreachableError as e:
        print(f"{what}:\n  {e}\n")

# %% [markdown]
# The reachable set is the annulus $r \in [50, 450]$ mm extruded over $z \in [400, 600]$ mm
# (`workspace.bounds`, exact from the geometry and the limits); the tutorial's Monte Carlo cloud
# (example 8, 5000 random joint vectors) fills it:

# %%
bounds = workspace.bounds(robot)
print(bounds.describe())
cloud = workspace.monte_carlo(robot, 5000, seed=0)
print("every Monte Carlo point inside the exact bounds:", bool(bounds.contains(cloud).all()))
plot_workspace(cloud, figures / "workspace.png", bounds=bounds.as_dict(), max_points=2000,
               title="example 8: 5000 Monte Carlo samples and the exact bounds")
display(Image(filename=figures / "workspace.png"))

# %% [markdown]
# ## The singularity: arm stretched or folded
#
# At $|\cos B| = 1$ the two branches coincide ($B = 0$: arm stretched, $|w| = \ell_1 + \ell_2$;
# $B = \pi$: folded, $|w| = |\ell_1 - \ell_2|$). This is where the Jacobian of notebook 3 loses
# rank, and the closed form reports it: one branch, `elbow 0`. Folded, $q_2 = \pi$ and
# $q_2 = -\pi$ are both within the limits, and so are $q_4 \pm \pi$, hence four joint vectors
# for the same pose:

# %%
for pose in [(0.45, 0.0, 0.5, 0.0), (0.05, 0.0, 0.5, 0.0)]:
    r = robot.ik_solutions(pose)
    print(f"pose {pose}: {r.singular}, branches {r.branch}\n{r.q}\n")

# %% [markdown]
# ## The numerical solver for comparison
#
# `robot.ik_numeric` is Levenberg-Marquardt with the toolbox's mask: it minimises the masked
# pose error $e = [p^* - p(q);\ \log(R^* R(q)^T)]$ with steps
# $\Delta q = (J^T J + \lambda I)^{-1} J^T e$. It finds one solution, the one its start leads
# to, and it needs a start. Robots outside the SCARA family rely on it. From the tutorial's
# $q_0$ it lands on the first branch; from another start on the second:

# %%
mask = [1, 1, 1, 0, 0, 1]
for start in ([0.0, 0.0, 0.1, 0.0], [2.0, -1.0, 0.1, 0.0]):
    num = robot.ik_numeric(T, q0=start, mask=mask)
    print(f"from q0 = {start}: q = {num.q}, converged {num.converged}, residual {num.residual:.1e}, "
          f"{num.iterations} iterations")

# %% [markdown]
# Where no solution exists, a numerical `ikine` returns whatever its last iterate was; this
# solver says it did not converge, and the closed form says why:

# %%
T_low = np.eye(4)
T_low[:3, 3] = [-0.2, 0.3, 0.2]
num = robot.ik_numeric(T_low, q0=[0.0, 0.0, 0.1, 0.0], mask=mask)
print(f"numerical: converged {num.converged}, residual {num.residual:.3f}, q = {num.q}\n  reason: {num.reason}")
try:
    robot.ik(T_low)
except scara_sym.UnreachableError as e:
    print("closed form:", e)
