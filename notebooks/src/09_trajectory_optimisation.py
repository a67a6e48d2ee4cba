# %% [markdown]
# # 9. Trajectory optimisation
#
# The tutorial's example 4 moves the SCARA from $q = 0$ to $[\pi/2, -\pi/4, 0.1, \pi/2]$ along a
# 5 s quintic, and notebook 7 found that this move uses a few percent of the motors. How fast
# *could* it go? This notebook asks the optimiser: the same rest-to-rest move in minimum time
# under the joint, speed and motor-torque limits, then in minimum effort for a given duration,
# around a keep-out zone, the standard SCARA pick-and-place cycle, and a request that cannot be
# met, with the explanation of why.
#
# `scara_sym.optimize.optimal_trajectory` transcribes the problem by multiple shooting: the
# states $x_k = [q_k; \dot q_k]$ at $N + 1$ knots and a torque $\tau_k$ held over each interval
# are the unknowns, tied by one RK4 step of the generated `forward_dynamics` Function per
# interval, and IPOPT solves it through CasADi with exact derivatives:
#
# $$\min\ T \quad\text{s.t.}\quad x_{k+1} = \text{RK4}(x_k, \tau_k, T/N),\ \ x_0 = [q_0; 0],\ x_N = [q_1; 0],\ \
# q_\text{lo} \le q_k \le q_\text{hi},\ |\dot q_k| \le \dot q_\text{max},\ |\tau_k| \le \tau_\text{max}.$$
#
# *Tutorial example 4, optimised. Regenerate with `python -m scara_sym.notebooks 09`.*

# %%
import re

import numpy as np
from IPython.display import Image, display

import scara_sym
from scara_sym import optimize
from scara_sym.notebooks import setup
from scara_sym.trajectory import quintic

figures = setup("nb09")  # numpy prints four fixed decimals; a temporary folder, removed when the kernel exits
robot = scara_sym.load()
q0 = np.zeros(4)
q1 = np.array([np.pi / 2, -np.pi / 4, 0.1, np.pi / 2])


def untimed(text):
    """A summary or message without its wall-clock solve times, so the stored notebook is reproducible."""
    text = re.sub(r", \d+\.\d+ s \(build \d+\.\d+ s\)", "", text)
    text = re.sub(r"(\d+ it(erations|\.)), \d+\.\d+ s\)", r"\1)", text)
    return text


# %% [markdown]
# ## The limits
#
# They come from the robot file, referred to the link side of the gearboxes: the torque limit
# is the motor's `peak_torque` times $|G|$, the speed limit its `max_speed` divided by $|G|$.
# The default robot's motor figures are assumptions (the tutorial gives none; see notebook 7),
# so the durations below are what *these* motors would allow. `limits=` overrides any of them.

# %%
lim = optimize.Limits.of(robot)
print("position [lo, hi]:\n", lim.position)
print("speed  [rad/s, rad/s, m/s, rad/s]:", lim.speed)
print("torque [N m, N m, N, N m]:        ", lim.torque)

# %% [markdown]
# ## Example 4 in minimum time

# %%
res = optimize.optimal_trajectory(robot, q0, q1, objective="time", N=50, verbose=False)
print(res)
print(untimed(res.summary()))

# %% [markdown]
# Against the tutorial's 5 s quintic (and the fastest quintic these limits allow, which the
# optimiser uses as its warm start):

# %%
t = np.arange(101) * 0.05
q, qd, qdd = quintic(q0, q1, t)
tau_q = robot.inverse_dynamics(q, qd, qdd)
print(f"{'motion':<26} {'duration':>9}   peak |tau| [N m, N m, N, N m]      share of the torque limits")
for label, T, tau in (("quintic (example 4)", 5.0, tau_q),
                      ("fastest feasible quintic", res.warm_start_duration, None),
                      ("minimum time", res.duration, res.tau)):
    if tau is None:
        ts = np.linspace(0, T, 201)
        tau = robot.inverse_dynamics(*quintic(q0, q1, ts))
    peak = np.abs(tau).max(axis=0)
    print(f"{label:<26} {T:8.3f} s   {np.array2string(peak, precision=2):<32} "
          f"{np.array2string(peak / lim.torque, precision=3)}")
print(f"\nminimum time / 5 s quintic = {res.duration / 5:.3f}; re-simulated by CVODES: "
      f"max |q_sim - q_opt| = {res.resim.max_deviation:.1e} rad (tolerance {res.resim.tolerance:g})")

# %% [markdown]
# The answer is 0.585 s, an eighth of the tutorial's 5 s. The re-simulation is the check that
# matters: the optimal torques, held over each interval, replayed open loop through the forward
# dynamics by a different integrator (CVODES, BDF, tight tolerances) reproduce the optimal
# motion to $10^{-8}$ rad, so the transcription's single RK4 step per interval is not what
# makes the motion possible. Which limits are active shows on the plot (dashed: the 5 s
# quintic; the red dashed lines the limits):

# %%
optimize.plot_optimal(res, robot, figures / "minimum_time.png", compare=("quintic 5 s", t, q, qd, tau_q))
display(Image(filename=figures / "minimum_time.png"))

# %% [markdown]
# (The 5 s comparison squeezes the optimal motion into the first eighth of the time axis.)
# Joint 1 sets the pace: it moves furthest and carries the most inertia (its rotor's
# $G^2 J_m = 10$ kg m$^2$ plus the whole arm). Its torque is bang-bang at $\pm 380$ N m, and
# between the two bangs it coasts at its speed limit of 3.14 rad/s. There its torque is mostly
# the viscous friction $B G^2 \dot q_1 = 10 \times 3.14 = 31.4$ N m. Joint 2 rides its torque
# limit in the same phases, in the opposite direction: its acceleration's reaction through the
# coupling $M_{12}$ helps joint 1 a little. Joints 3 and 4 have time to spare; a small effort
# regularisation makes their torques unique. The share of the knots where each limit is active:

# %%
at_torque = np.abs(res.tau[:-1]) >= lim.torque * (1 - 1e-4)
at_speed = np.abs(res.qd) >= lim.speed * (1 - 1e-4)
print("knots at the torque limit:", np.array2string(at_torque.mean(axis=0), precision=2),
      "  at the speed limit:", np.array2string(at_speed.mean(axis=0), precision=2))
print("between the knots:", "; ".join(str(v) for v in res.resim.violations.values() if not v.ok) or "nothing exceeded")

# %% [markdown]
# The limits hold at the knots. Between them the re-simulation shows joint 1 passing its speed
# limit by a few $10^{-6}$ rad/s, as a knot-based transcription allows.
#
# ## Minimum effort for a given duration
#
# `objective="effort"` fixes the duration and minimises $\int \sum_i (\tau_i / \tau_{\max,i})^2\, dt$
# (the weights $1/\tau_{\max,i}^2$ by default), a smooth motion that spreads the effort over
# the time given. For a 1 s move against the quintic of the same duration:

# %%
eff = optimize.optimal_trajectory(robot, q0, q1, objective="effort", T=1.0, N=50, verbose=False)
print(untimed(eff.summary()))
ts = np.linspace(0, 1.0, 501)
qs, qds, qdds = quintic(q0, q1, ts)
tau_s = robot.inverse_dynamics(qs, qds, qdds)
effort_quintic = np.trapezoid(np.sum((tau_s / lim.torque) ** 2, axis=1), ts)
print(f"\neffort: optimal {eff.objective_value:.4f}, quintic over 1 s {effort_quintic:.4f} "
      f"({1 - eff.objective_value / effort_quintic:.0%} less)")
print("peak |tau|: optimal", np.array2string(eff.peak_torque, precision=2),
      " quintic", np.array2string(np.abs(tau_s).max(axis=0), precision=2))
print("joint 1 torque at t = 0, 0.1, ..., 1 s:", np.array2string(eff.tau[::5, 0], precision=1))

# %% [markdown]
# Joint 1's torque is almost all $G^2 J_m \ddot q + B G^2 \dot q$, linear in the motion, and
# it dominates the weighted effort. The optimum is therefore close to the cubic that minimises
# $\int \ddot q_1^2\, dt$: its acceleration, and with it the torque, falls almost linearly from
# +98 N m to $-97$ N m. The quintic's acceleration instead rises and falls within each half of
# the move, and costs almost a third more effort, with a higher peak.
#
# ## A keep-out zone
#
# `KeepOut((x, y), r)` is a vertical cylinder the tool point must stay out of (at the knots and
# at three points inside each interval). The minimum-time tool path of example 4 sweeps along
# the outer edge of the workspace; a 5 cm cylinder at $(0.36, 0.25)$ m stands in its way:

# %%
zone = optimize.KeepOut((0.36, 0.25), 0.05)
P = robot.fk(res.q)[:, :3, 3]
print(f"the unconstrained path passes {(zone.radius - zone.depth(P).max()) * 1000:.1f} mm from the zone's axis, "
      f"{zone.depth(P).max() * 1000:.1f} mm inside it")
ko = optimize.optimal_trajectory(robot, q0, q1, objective="time", N=50, verbose=False, keep_out=[zone])
P_ko = robot.fk(ko.q)[:, :3, 3]
print(untimed(ko.summary()))
print(f"\nduration {ko.duration:.4f} s against {res.duration:.4f} s without the zone (+{(ko.duration - res.duration) * 1000:.1f} ms); "
      f"clearance from the zone (negative: inside) {-zone.depth(P_ko).max():.1e} m at the knots, "
      f"{-zone.depth(robot.fk(ko.resim.q)[:, :3, 3]).max():.1e} m along the re-simulation")
print(f"elbow q2: down to {ko.q[:, 1].min():.3f} rad (without the zone {res.q[:, 1].min():.3f} rad)")
optimize.plot_optimal(ko, robot, figures / "keep_out.png")
display(Image(filename=figures / "keep_out.png"))

# %% [markdown]
# The tool now bends inwards around the zone, its path touching the cylinder (the constraint is
# active): joint 2 folds the elbow further, to $-1.08$ rad, and opens it again, at its own speed
# limit. The detour costs 19 ms. IPOPT finds a local optimum: the warm start decides on which
# side of a zone the tool passes.
#
# ## The pick-and-place cycle
#
# The standard SCARA benchmark ("Adept cycle"): up 25 mm, across 305 mm, down 25 mm, and back,
# at rest at both ends. `pick_and_place_cycle` solves each half as one minimum-time problem of
# three phases with their own durations (vertical legs with the tool's $x, y$ fixed, a level
# leg across); the optimiser chooses when each leg hands over to the next. By default the cycle
# runs tangentially through $(0.30, 0, 0.45)$ m, well inside this robot's workspace:

# %%
cycle = optimize.pick_and_place_cycle(robot, verbose=False)
print(untimed(cycle.summary()))
print(f"\ncycle time {cycle.cycle_time:.4f} s; legs [ms]:", np.array2string(cycle.leg_times * 1000, precision=1))
optimize.plot_optimal(cycle, robot, figures / "cycle.png")
display(Image(filename=figures / "cycle.png"))

# %% [markdown]
# 0.970 s for the whole cycle under the assumed motors, with the tool resting at each corner
# (the vertical legs have no $x$-$y$ speed, the level leg no vertical speed);
# `overshoot=` lets the across leg rise and round the corners.
#
# ## When no trajectory exists
#
# Asking for the move in 0.5 s, shorter than its minimum time, cannot succeed. IPOPT reports the
# problem infeasible; `optimal_trajectory` then solves it again with every limit made elastic
# (each relaxed by a slack whose normalised sum is minimised) and raises a
# `TrajectoryOptimizationError` naming the limits that would have to give, and by how much:

# %%
try:
    optimize.optimal_trajectory(robot, q0, q1, objective="effort", T=0.5, N=50, verbose=False)
except optimize.TrajectoryOptimizationError as e:
    print(type(e).__name__ + ":", untimed(str(e)))
    print("\ne.diagnosis:", e.diagnosis)
    print("e.result:", e.result)

# %% [markdown]
# Only joint 1's speed limit is named: it would need 4.02 rad/s against 3.14. Some requests fail
# before any solve. A joint 3 motor too weak to hold links 3 and 4 against gravity
# ($(m_3 + m_4)\, g = 10.79$ N) could never rest at the endpoints:

# %%
try:
    optimize.optimal_trajectory(robot, q0, q1, verbose=False, limits={"torque": [380, 380, 10, 48]})
except scara_sym.LimitError as e:
    print(type(e).__name__ + ":", e)
