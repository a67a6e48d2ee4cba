"""Trajectory optimisation: minimum-time, minimum-effort and minimum-energy motions under the joint,
speed and motor-torque limits, by direct transcription of the generated dynamics Functions, solved
by IPOPT through CasADi; and the standard SCARA pick-and-place ("Adept") cycle.

    from scara_sym import optimize
    res = optimize.optimal_trajectory(robot, [0, 0, 0, 0], [pi / 2, -pi / 4, 0.1, pi / 2])   # minimum time
    res.duration, res.t, res.q, res.qd, res.qdd, res.tau, res.status, res.iterations
    res.violations["torque"], res.resim.max_deviation        # the checks, see below
    optimize.optimal_trajectory(robot, q0, q1, "effort", T=1.0, via=[Via(0.5, pose=(0.3, 0.1, 0.5, 0))],
                                keep_out=[KeepOut((0.3, 0.0), 0.05)])
    cyc = optimize.pick_and_place_cycle(robot)               # up 25 mm, across 305 mm, down, and back
    optimize.plot_optimal(res, robot, "optimal.png")

The problem, for x = [q; qd] (n joints), over [0, T]:

    minimise   T                               (objective "time")
               int sum_i w_i tau_i^2 dt          ("effort", T given; w_i = 1 / tau_max_i^2 by default)
               int sum_i max(tau_i qd_i, 0) dt   ("energy", T given: the positive mechanical work, the
                                                  energy of scara_sym.sizing; motors do not regenerate)
    subject to x' = [qd; FD(q, qd, tau)], x(0) = [q0; 0], x(T) = [q1; 0]   (rest at both ends)
               q_lo <= q <= q_hi, |qd_i| <= qd_max_i, |tau_i| <= tau_max_i      (link side: the motor's
               peak_torque |G| and max_speed / |G| from the robot file, unless `limits` overrides)
               q(t_v) = q_v at the via points (joint vectors, or poses through the closed-form IK)
               (x - cx)^2 + (y - cy)^2 >= r^2 for the tool position of fk(q) (keep-out cylinders)

Transcription (`method`), N intervals of h = T / N, knots t_k = k h, k = 0..N:

* "shooting" (the default): multiple shooting. The states x_k at the knots and a torque tau_k
  held over [t_k, t_k+1) (zero-order hold, what a digital drive does) are the unknowns; the
  defect x_k+1 - RK4(x_k, tau_k, h) = 0 (`substeps` classic RK4 steps on the generated
  forward_dynamics Function, qdd = M^-1 (tau - C qd - G - F)) ties them. Torque limits are then
  simple bounds on the unknowns, which IPOPT keeps exactly: the minimum-time torques ride their
  limits (bang-bang), and a bang-bang answer with switches at knots is represented exactly.
* "collocation": inverse dynamics as the path constraint. q, qd and qdd at the knots are the
  unknowns, qdd piecewise linear (q a C2 cubic spline: q_k+1 = q_k + h qd_k + h^2 (2 qdd_k +
  qdd_k+1) / 6, qd_k+1 = qd_k + h (qdd_k + qdd_k+1) / 2, exact for that spline); the torque is
  the expression tau_k = ID(q_k, qd_k, qdd_k) = M qdd + C qd + G + F at each knot (no M^-1
  anywhere) with |tau_k| <= tau_max as a nonlinear constraint, and is interpolated linearly.

Measured on the tutorial's SCARA, example 4's move in minimum time (scara_sym.bench_opt, a shared
2-core machine, noisy; N = 50 / 100 / 200): "shooting" solves in 0.07-0.10 / 0.15-0.18 / 0.34-0.46 s
of IPOPT (17 / 19 / 22 iterations), "collocation" in 0.04 / 0.10-0.15 / 0.37-0.96 s (18 / 20 / 23),
building the problem taking 0.02-0.17 s. The durations agree (0.58544 / 0.58527 / 0.58524 s against 0.58552 / 0.58523 /
0.58525 s). What separates them is the check: the "shooting" torques, held, re-simulated by
CVODES reproduce q to 1e-8, while the "collocation" torques, interpolated linearly, reproduce it
to only 2e-4 / 5e-5 / 1e-5 (the spline's true torque is not linear between knots), and its
continuous torque cannot switch at once, so on a bang-bang problem it is O(h) slower (the double
integrator: +2.7e-4 at N = 50, where "shooting" finds T* to 1e-9). The inverse-dynamics form is
the better conditioned one in general (no M^-1), but here M is a 4x4 dominated by the rotor
inertia G^2 Jm and the forward dynamics Function is small (83 instructions) and well
conditioned: "shooting" is the default, "collocation" the comparison (and the choice for a robot
whose M is badly conditioned). The problem is one MX graph of mapped SX Functions (the RK4 step,
the inverse dynamics, fk), so building it costs little at any N; its derivatives are CasADi's
exact ones (IPOPT's exact Hessian).

Coulomb friction |G| Tc sign(qd) is not differentiable: the optimisation and the re-simulation
both use its smooth form |G| Tc tanh(qd / eps) (scara_sym.sizing.smooth_friction_function), with
eps per joint `coulomb_eps` or, by default, the narrowest width whose stiffness one RK4 step can
follow (eps_i = 2 h |G_i| max|Tc_i| / M_ii), and 4 RK4 substeps per interval (`substeps`):
where a joint's speed crosses zero the friction flips within an interval, and one step misses it
(on the PRRR test robot the replay's deviation drops from 1e-3 to 1e-5 with 4). The tutorial's
SCARA has no Coulomb friction: one step, the exact model.

Warm start: the quintic (scara_sym.trajectory.quintic; piecewise through the via points, at
rest at each) over a duration that keeps it within the speed and torque limits: starting from a
per-joint bang-coast-bang lower bound, it is stretched until the quintic's own inverse-dynamics
torques and speeds fit (result.warm_start_duration). For "time" a given T replaces that guess.

Checks on every result: before solving, the endpoints and via points must lie within the joint
limits (LimitError), the via poses must be reachable (UnreachableError from the IK, naming the
via point), no endpoint or via point may be inside a keep-out zone (UnreachableError), and the
gravity (plus static friction) torque at the endpoints, where the robot rests, must be within the
torque limits (LimitError). After solving: `violations` gives each limit's largest violation at
the knots; `resim` replays the optimal torques (zero-order hold for "shooting", linear for
"collocation") through the forward dynamics with CVODES (BDF, rtol 1e-10, atol 1e-12), a
different integrator from the transcription's, from the same start: its largest deviation from
the optimal q at the knots must be within `resim_tol` (default 1e-3 rad or m), and its own limit
violations between the knots are reported too. A solve IPOPT does not finish raises
TrajectoryOptimizationError (a LimitError) naming the constraint that cannot be met: the problem
is solved again with every limit made elastic (position, speed, torque, keep-out, each relaxed by
a slack whose normalised sum is minimised) and the limits that had to be relaxed are reported
with the excess they need, where and when.

Known limitations: the joint, speed and torque limits hold at the knots (the re-simulation
reports what happens between them); the keep-out zones hold at the knots and at 3 points inside
each interval on the cubic Hermite interpolant of (q, qd), and apply to the tool point only, not
to the links; IPOPT finds a local optimum (the warm start decides which, e.g. on which side of a
keep-out zone the tool passes).

The package, one module per job (each reads only those above it):
    objectives     the registry name -> Objective (its cost, reported value, fixed duration or not)
    problem        Limits, Via, KeepOut, Phase, Problem and the argument checks
    results        OptimalTrajectory, Violation, Resimulation
    model          the plant's dynamics with the smooth Coulomb width chosen from the step
    warmstart      the quintic warm start and feasible_duration
    transcription  the NLP (shooting, collocation) and its IPOPT solve
    checks         checks before the solve, violations and re-simulation after, the diagnosis
    optimal        optimal_trajectory
    cycle          pick_and_place_cycle
    path_timing    time_optimal_path: minimum time along a given path (TOPP; its own docstring), with
                   path_timing_paths (the paths) and path_timing_solve (reachability, the NLP)
    (plot_optimal is drawn by scara_sym.plots.optimal and forwarded from here on first use)
"""
from __future__ import annotations

from .cycle import TUTORIAL_PLACE, PickAndPlaceCycle, pick_and_place_cycle
from .objectives import OBJECTIVES
from .optimal import optimal_trajectory
from .path_timing import PathInfeasibleError, PathLimits, TimeOptimalPath, time_optimal_path
from .path_timing_paths import CallablePath, CartesianCurve, JointSpline, blended_polyline, corner_path
from .problem import METHODS, KeepOut, Limits, TrajectoryOptimizationError, Via
from .results import OptimalTrajectory, Resimulation, Violation
from .warmstart import feasible_duration

__all__ = ["optimal_trajectory", "pick_and_place_cycle", "plot_optimal", "OptimalTrajectory", "PickAndPlaceCycle",
           "Limits", "Via", "KeepOut", "Violation", "Resimulation", "TrajectoryOptimizationError", "OBJECTIVES",
           "METHODS", "TUTORIAL_PLACE", "feasible_duration", "time_optimal_path", "TimeOptimalPath", "PathLimits",
           "PathInfeasibleError", "JointSpline", "CallablePath", "CartesianCurve", "corner_path", "blended_polyline"]


def __getattr__(name: str):
    """plot_optimal is drawn by scara_sym.plots.optimal; the old name is forwarded on first use, so that
    optimisation never imports plotting."""
    if name == "plot_optimal":
        from ..plots.optimal import plot_optimal

        return plot_optimal
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
