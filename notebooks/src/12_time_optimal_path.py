# %% [markdown]
# # 12. Minimum time along a given path
#
# Notebook 9 let the optimiser choose the path. Much of a SCARA's work fixes it: a straight line
# between two stations, a contour to dispense along, a via-point path around fixtures. Then only
# the timing $s(t)$ along the path $q(s)$ is free, and the question is the fastest one the limits
# allow (time-optimal path parameterisation). Along the path, with $x = \dot s^2$ and $u = \ddot s$,
#
# $$\dot q = q'(s)\,\dot s,\qquad \ddot q = q'(s)\,u + q''(s)\,x,\qquad
# \tau = \underbrace{M q'}_{a(s)} u + \underbrace{(M q'' + C(q, q') q')}_{b(s)} x
# + \underbrace{B G^2 q'}_{d(s)} \dot s + \underbrace{G(q) + |G| T_c(\operatorname{sign} q')}_{c(s)},$$
#
# so every torque limit is a pair of lines in $(u, x)$ at each grid point, apart from the viscous
# term $d\,\dot s$. `time_optimal_path` computes $a, b, c, d$ from the generated Functions in a few
# batch calls over the grid, then runs TOPP-RA's reachability analysis (the sets of $x$ from which
# the end can still be reached, backwards; the largest reachable $x$, forwards), each per-point
# problem in closed form; for viscous friction and jerk limits, an IPOPT problem in $\dot s$ on the
# same grid, warm-started by it.
#
# *Regenerate with `python -m scara_sym.notebooks 12`.*

# %%
from pathlib import Path

import numpy as np
from IPython.display import Image, display

import scara_sym
from scara_sym import optimize
from scara_sym.cartesian import cartesian_line
from scara_sym.notebooks import setup
from scara_sym.plots.phase import plot_path_timing

figures = setup("nb12")  # numpy prints four fixed decimals; a temporary folder, removed when the kernel exits
robot = scara_sym.load()
rigid = robot.with_params(B_1=0.0, B_2=0.0, B_3=0.0, B_4=0.0, label="no viscous friction")


def untimed(text):
    """A summary without its solve times (they differ from run to run)."""
    import re

    return re.sub(r"; solve time [0-9.]+ ms( \(\+ build [0-9.]+ ms, (\d+ IPOPT iterations)\))?", r" (\2)",
                  text).replace(" ()", "")


# %% [markdown]
# ## A line with a corner
#
# The tool from $(0.30, -0.10)$ to $(0.30, 0.10)$ and on to $(0.20, 0.10)$ m at $z = 0.45$ m,
# through the closed-form IK on one elbow branch. At the corner the direction of $q'(s)$ jumps,
# so the tool must stop there ($\dot s = 0$). First without viscous friction, where the
# reachability analysis alone solves it:

# %%
corner = np.array([(0.30, -0.10, 0.45, 0.0), (0.30, 0.10, 0.45, 0.0), (0.20, 0.10, 0.45, 0.0)])
res = rigid.time_optimal_path(corner, cartesian=True, grid=101)
print(untimed(res.summary()))
plot_path_timing(res, rigid, figures / "corner.png")
display(Image(filename=figures / "corner.png"))

# %% [markdown]
# In the phase plane (bottom) the answer rides the maximum velocity curve where a limit binds
# and otherwise accelerates or brakes at the torque limit of joint 1 or 2 (the shaded spans),
# down to $\dot s = 0$ at the corner. The two legs timed one at a time add up to the same
# duration. With the robot file's viscous friction $B G^2 \dot q$ (joint 1 and 2: 10 N m s/rad
# at the link), the NLP takes over:

# %%
visc = robot.time_optimal_path(corner, cartesian=True, grid=101)
print(untimed(visc.summary()))
print(f"\nviscous friction changes the duration by {100 * (visc.duration - res.duration) / res.duration:+.2f} %")

# %% [markdown]
# ## Extra limits
#
# Joint acceleration and jerk limits, the tool's speed and its acceleration along the path:

# %%
for limits in ({"tool_speed": 0.5}, {"acceleration": 30.0}, {"jerk": 2000.0}):
    r = rigid.time_optimal_path(corner, cartesian=True, grid=101, limits=limits, check=False)
    print(f"{str(limits):<24} {r.duration:.4f} s ({r.method}); active: "
          f"{', '.join(sorted({name for name, _a, _b in r.active_spans()}))}")

# %% [markdown]
# ## The integrations
#
# `cartesian_line(..., duration="min")` and `via_points(..., duration="min", robot=robot)` time
# the same geometric path in minimum time; `pick_and_place_cycle(..., path="fixed")` times the
# standard cycle (up 25 mm, across 305 mm, down and back) along fixed lines, with sharp corners
# (the tool stops) or corners rounded by arcs, beside the free cycle of notebook 9 (0.970 s):

# %%
line = cartesian_line(robot, (0.3, 0.1, 0.4, 0.0), (-0.2, 0.3, 0.5, np.pi / 2), duration="min", grid=101)
print(f"the tutorial's line (reachable variant): {line.t[-1]:.3f} s instead of 5 s, largest IK error "
      f"{line.position_error.max():.0e} m")
for blend in (0.0, 0.01):
    cyc = optimize.pick_and_place_cycle(robot, verbose=False, path="fixed", blend=blend, grid=101)
    print(f"fixed cycle, corner radius {blend * 1000:4.0f} mm: {cyc.cycle_time:.3f} s; legs [ms]",
          np.array2string(cyc.leg_times * 1000, precision=1))

# %% [markdown]
# ## When the path cannot be followed
#
# A joint 3 motor too weak to hold links 3 and 4 against gravity: no timing helps, and the
# error names the joint, the path point and the shortfall:

# %%
try:
    rigid.time_optimal_path(corner, cartesian=True, limits={"torque": [380, 380, 5, 48]})
except optimize.PathInfeasibleError as e:
    print(type(e).__name__ + ":", e)
