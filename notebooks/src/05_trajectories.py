# %% [markdown]
# # 5. Trajectories
#
# A trajectory gives every joint a position, velocity and acceleration at each sample time, so
# the motors can follow it smoothly. This notebook builds the tutorial's joint-space move with
# a quintic polynomial (MATLAB's `jtraj`), the same move with a trapezoidal velocity profile
# (`lspb`), a path through via points with speed limits (`mstraj`), and the tool along a
# Cartesian straight line (`ctraj` + IK at every sample), where the tutorial's own example turns
# out to leave the workspace.
#
# *Tutorial examples 4 and 5 (section 3.3). Regenerate with `python -m scara_sym.notebooks 05`.*

# %%
import numpy as np
from IPython.display import Image, display

import scara_sym
from scara_sym.notebooks import setup
from scara_sym.plots import animate, plot_joint_trajectory
from scara_sym.trajectory import cartesian_line, quintic, trapezoidal, via_points

figures = setup("nb05")  # numpy prints four fixed decimals; a temporary folder, removed when the kernel exits
robot = scara_sym.load()

q_start = np.zeros(4)
q_end = np.array([np.pi / 2, -np.pi / 4, 0.1, np.pi / 2])
t = np.arange(101) * 0.05  # the tutorial's 0:0.05:5, 101 samples

# %% [markdown]
# ## Quintic polynomial (example 4)
#
# Per joint, with $s = (t - t_0)/T$ and $h = q_1 - q_0$, a rest-to-rest quintic is
#
# $$q(s) = q_0 + h\,(10 s^3 - 15 s^4 + 6 s^5),$$
#
# the lowest-degree polynomial with position, velocity and acceleration prescribed at both ends
# (here zero velocity and acceleration). Its peak speed is $\tfrac{15}{8} h / T$ at mid-time and
# its peak acceleration $\tfrac{10}{\sqrt 3} h / T^2$.

# %%
q, qd, qdd = quintic(q_start, q_end, t)
T = t[-1] - t[0]
h = q_end - q_start
print("shapes", q.shape, qd.shape, qdd.shape)
print("end point reached exactly:", np.array_equal(q[-1], q_end), "; at rest at both ends:",
      np.allclose(qd[[0, -1]], 0) and np.allclose(qdd[[0, -1]], 0))
print("peak |qd| :", np.abs(qd).max(axis=0), " 15/8 h/T:", 15 / 8 * np.abs(h) / T)
print("peak |qdd|:", np.abs(qdd).max(axis=0), " (10/sqrt 3) h/T^2:", 10 / np.sqrt(3) * np.abs(h) / T**2,
      "(sampled every 0.05 s, so a little below)")
print("tool position at the end:", robot.fk(q[-1])[:3, 3], "m")
plot_joint_trajectory(t, q, qd, qdd, robot, figures / "quintic.png", title="quintic, t = 0:0.05:5")
display(Image(filename=figures / "quintic.png"))

# %% [markdown]
# The tutorial animates the move with the tool's trail (`plot(q, 'trail', 'r-')`):

# %%
animate(robot, q, figures / "quintic.gif", fps=10, stride=2, trail=True, t=t, title="example 4: joint-space quintic")
display(Image(filename=figures / "quintic.gif"))

# %% [markdown]
# ## Trapezoidal velocity (LSPB)
#
# Constant acceleration $a$ for a blend time $t_b$, cruise at $V$, constant deceleration:
#
# $$t_b = T - \frac{h}{V},\qquad a = \frac{V}{t_b},$$
#
# with the toolbox's default cruise speed $V = 1.5\,h/T$ (so $t_b = T/3$ and
# $a = 4.5\,h/T^2$). Compared with the quintic it reaches a lower peak speed ($1.5$ against
# $1.875\,h/T$) at the cost of jumps in the acceleration:

# %%
qt, qdt, qddt = trapezoidal(q_start, q_end, t)
print("peak |qd| :", np.abs(qdt).max(axis=0), " 1.5 h/T:", 1.5 * np.abs(h) / T)
print("peak |qdd|:", np.abs(qddt).max(axis=0), " 4.5 h/T^2:", 4.5 * np.abs(h) / T**2)
plot_joint_trajectory(t, qt, qdt, qddt, robot, figures / "trapezoidal.png", title="trapezoidal (LSPB), same move")
display(Image(filename=figures / "trapezoidal.png"))

# %% [markdown]
# ## Through via points (mstraj)
#
# Several points in a row, each segment at the highest speed the slowest joint allows (here the
# motors' joint speed limits from the robot file, `max_speed / G`), with parabolic blends of
# duration $t_{acc}$ around each via point so the velocity changes smoothly. The blend passes
# near, not through, an intermediate point (by $(v_{k+1} - v_k)\,t_{acc}/8$, where $v_k$ is the
# velocity of segment $k$).

# %%
limits = np.array([j.motor.joint_speed_limit for j in robot.spec.joints])
print("joint speed limits [rad/s, rad/s, m/s, rad/s]:", limits)
vias = [[np.pi / 2, 0.0, 0.05, 0.0], [np.pi / 2, -np.pi / 2, 0.15, np.pi / 2], [0.0, -np.pi / 4, 0.1, 0.0]]
traj = via_points(vias, dt=0.01, qd_max=0.5 * limits, t_acc=0.3, q0=q_start)
print(f"{len(traj.t)} samples over {traj.t[-1]:.2f} s; via times {traj.via_times} s")
print("segment durations", traj.segment_durations, "s, set by joints", traj.slowest_joint + 1)
print("largest speed per joint:", np.abs(traj.qd).max(axis=0), "(half the limits:", 0.5 * limits, ")")
print("how far the blends pass from the intermediate points:\n", traj.via_offset[1:-1])
plot_joint_trajectory(traj.t, traj.q, traj.qd, traj.qdd, robot, figures / "via.png",
                      title="through via points, half the motor speed limits, 0.3 s blends")
display(Image(filename=figures / "via.png"))

# %% [markdown]
# ## A Cartesian straight line (example 5)
#
# For the tool to move along a straight line, the line is sampled in task space,
# $p(s) = p_0 + s\,(p_1 - p_0)$ and $\psi(s) = \psi_0 + s\,\Delta\psi$ with a quintic time
# scaling $s(t)$, and the closed-form IK of notebook 4 solves every sample on one elbow branch
# (so the arm never flips mid-path); the joint speeds
# $\dot q = J_t^{-1}[v_x, v_y, v_z, \omega_z]$ are checked against the motors.
#
# The tutorial's line goes from `transl(0.3, 0.1, 0.4)` to `transl(-0.2, 0.3, 0.2) * trotz(pi/2)`
# in 100 steps. Its end point is at $z = 0.2$ m, but the tool height is
# $d_1 + q_3 + d_4 = 0.4 + q_3$ with $q_3 \in [0, 0.2]$: every sample after the first is below
# the workspace. A numerical `ikine` returns garbage there without a word; `cartesian_line`
# refuses the line and names the first sample out of reach:

# %%
t_line = np.linspace(0.0, 5.0, 100)
start = (0.3, 0.1, 0.4, 0.0)  # x, y, z [m], yaw [rad]
try:
    cartesian_line(robot, start, (-0.2, 0.3, 0.2, np.pi / 2), t_line)
except scara_sym.UnreachableError as e:
    print("refused:", e)

# %% [markdown]
# The same line ending at $z = 0.5$ m is inside the workspace. The IK holds the tool on the
# line to rounding, and the joint speeds stay within the motors' limits:

# %%
path = cartesian_line(robot, start, (-0.2, 0.3, 0.5, np.pi / 2), t_line)
print(f"{len(path.t)} samples on the '{path.branch}' branch")
print(f"largest distance of the tool from the line: {path.position_error.max():.1e} m")
print("peak joint speeds:", np.abs(path.qd).max(axis=0), " limits:", limits)
p_fk = robot.fk(path.q)[:, :3, 3]
direction = (path.positions[-1] - path.positions[0]) / np.linalg.norm(path.positions[-1] - path.positions[0])
off_line = p_fk - path.positions[0] - ((p_fk - path.positions[0]) @ direction)[:, None] * direction
print(f"distance of fk(q) from the straight line through the end points: {np.linalg.norm(off_line, axis=1).max():.1e} m")

# the joint-space quintic between the same end configurations is not straight in task space
q_joint, _, _ = quintic(path.q[0], path.q[-1], t_line)
p_joint = robot.fk(q_joint)[:, :3, 3]
off = p_joint - path.positions[0] - ((p_joint - path.positions[0]) @ direction)[:, None] * direction
print(f"for comparison, a joint-space quintic between the same configurations strays "
      f"{np.linalg.norm(off, axis=1).max() * 1000:.1f} mm from the line")

plot_joint_trajectory(path.t, path.q, path.qd, path.qdd, robot, figures / "line.png",
                      title="joint trajectory of the Cartesian line")
display(Image(filename=figures / "line.png"))
animate(robot, path.q, figures / "line.gif", fps=10, stride=2, trail=True, desired=path.positions, t=path.t,
        title="example 5 (reachable variant): dashed, the desired line")
display(Image(filename=figures / "line.gif"))
