"""How fast scara-sym's closed-form functions are, next to Pinocchio and roboticstoolbox-python.

    scara-sym bench                    # the default robot: prints the table (30-60 s on a quiet 2-core machine, up to 2-3x that under load)
    scara-sym bench --robot my.toml    # another robot file (or a generated folder)
    scara-sym bench --quick            # a fast, rougher run
    scara-sym bench --json out.json    # also save the results (and the table) as JSON
    scara-sym bench --png out.png      # also save a chart of the times and the ratios
    python -m scara_sym.bench          # the same without the command-line entry point

One run measures, for one robot:

* one call of fk, jacobian, mass_matrix, inverse_dynamics, forward_dynamics and ik through the
  public `Robot` methods (numpy in, numpy out), through the raw CasADi path
  (`robot.functions[name](numpy args)`, the ordinary casadi call, which returns a `casadi.DM`),
  and through the peers' Python calls for the same quantity;
* a batch of 10,000 points of each: scara-sym's one call with (N, n) arrays (N poses for ik),
  the raw CasADi path `functions[name].map(N, "serial")` on (n, N) arrays, and the peers'
  batch calls where they have one, else a Python loop of their single calls;
* 5 s of closed-loop PD at 1 ms (5,000 RK4 steps, scara_sym.bench_sim): the compiled CasADi loop
  against an RK4 loop in Python around Pinocchio's aba and around roboticstoolbox's accel, and
  the repeated `robot.simulate(control.PD(Kp_i, Kd_i, q_des), q0, qd0, 5.0, 0.001)` call with new
  gains each time against the loop alone, the best call against the loop's best run (on the
  default robot only: bench_sim's regulator is written for it).

The peers are optional; each column is filled when its package is installed:

* Pinocchio (`pip install pin`, or `pip install 'scara-sym[bench]'`): its model is built here
  from `robot.spec` with the project's conventions (D-H rows -> JointModelRZ / JointModelPZ
  placements, link inertia about the centre of mass in the link frame, armature G^2 Jm,
  gravity: scara_sym.bench.pinocchio_model, the builder the tests' reference uses too). scara-sym's torques include motor friction F(qd) = B G^2 qd + |G| Tc(sign qd),
  Pinocchio's do not, so the Pinocchio side adds it to `rnea` (and subtracts it before `aba`)
  in numpy, as a user would. Pinocchio has no inverse kinematics: its ik cells stay empty.
* roboticstoolbox-python (`pip install roboticstoolbox-python`, "rtb-python" in the table): the
  robot is built as a DHRobot of RevoluteMDH / PrismaticMDH links (RevoluteDH / PrismaticDH for
  a standard-D-H robot file) with m, r, I ([Ixx Iyy Izz Ixy Iyz Ixz], the robot file's order),
  Jm, G, B, Tc, qlim, base, tool and gravity (rtb's `gravity` is, like the robot file's, the
  acceleration of gravity: [0, 0, -9.81] points down). Its rne includes the motor inertia
  G^2 Jm and the friction, so it is compared as it is. Each rtb cell times rtb's fastest call
  for the quantity: fk, the Jacobian and the numerical IK through the C/C++ ETS of the robot
  (`robot.ets()`, built once), the dynamics through the DHRobot's C rne; the DHRobot's own
  fkine, jacob0, ik_LM and ikine_LM are timed too and printed under the table.
  IK: rtb's Levenberg-Marquardt from the middle of the joint limits with the SCARA mask
  [1 1 1 0 0 1] and tol = 1e-18 (rtb's E = e^T W e / 2; |e| below about 1.4e-9, since its
  default tol = 1e-6 leaves |e| about 1e-3, a millimetre, not comparable with a closed form);
  scara-sym's own numerical solver robot.ik_numeric from the same start is timed as a reference.
  (rtb 1.5.0's DHRobot.ik_LM multiplies the target by the inverse tool although the DHRobot's
  ETS already ends with the tool: for a robot file with a tool transform its solutions miss the
  target; the check below catches it and the table's footnote says so. ets.ik_LM is unaffected.)

Before timing, every side is checked to compute the same numbers (IK: the pose of each
solution, since numerical and closed-form IK may land on different elbow branches).

Timing is timeit's: each measurement is the best (minimum) over several repeats of the mean
time per call (or per point) of a loop long enough to be timed reliably (a callable whose one
loop takes long gets fewer repeats, at least three). Times are noisy on shared machines; the
ratios (peer time / scara-sym time; > 1: scara-sym is faster) are what to read. `measure()`
returns the results as a dict; `format_table()` prints them; `save_chart()` draws them.

The package, by job:
    rows             the quantities, one row's layout and ratios
    timing           best_times (timeit, interleaved repeats)
    pinocchio_model  RobotSpec -> pinocchio.Model, the one builder (also tests/pinocchio_ref.py's)
    peers            PinocchioSide, RtbSide and the calls timed of each
    operations       measure(): one call and batches of each quantity, the ik rows
    simulation       the closed-loop simulation (`scara-sym bench-sim`, scara_sym.bench_sim)
    optimisation     trajectory-optimisation solve times (`scara-sym bench-opt`, scara_sym.bench_opt)
    report, chart    the printed table; the PNG chart
    command          main(): `scara-sym bench`
"""
from __future__ import annotations

from .chart import save_chart
from .command import main
from .operations import measure
from .peers import PinocchioSide, RtbSide, rtb_loop
from .report import format_ratio, format_table
from .rows import BATCH, MACHINE_NOTE, SINGLE
from .timing import best_times

__all__ = ["measure", "format_table", "format_ratio", "best_times", "save_chart", "PinocchioSide", "RtbSide",
           "rtb_loop", "main", "SINGLE", "BATCH", "MACHINE_NOTE"]
