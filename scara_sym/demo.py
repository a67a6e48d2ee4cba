"""The tutorial's examples 1 to 8 on the default robot, with the figures printed and the
plots written (`scara-sym demo`, or `python -m scara_sym demo`).

    from scara_sym import demo
    result = demo.run("demo_out")      # prints; returns the figures as a dict

Example 1: the model (D-H table, dynamic parameters, gravity, reflected rotor inertia), drawn at q = 0.
Example 2: forward kinematics of q = [pi/4, -pi/6, 0.1, pi/3]: pose, position, ZYZ Euler angles.
Example 3: closed-form IK of fk([pi/3, pi/4, 0.15, -pi/4]): both elbow branches with their FK errors.
Example 4: the quintic from [0, 0, 0, 0] to [pi/2, -pi/4, 0.1, pi/2], t = 0:0.05:5: curves, animation;
the same move in minimum time under the motor limits, and the standard pick-and-place cycle time, free
and along a fixed path.
Example 5: the tutorial's Cartesian line refused (unreachable), the reachable variant animated, and
the same line in minimum time (time_optimal_path).
Example 6: inverse dynamics along example 4's quintic, with and without the motor terms; peak
torques; the motor sizing table.
Example 7: the tutorial's PD run exactly, then PD + gravity compensation, computed torque and a
discrete controller with encoder quantisation; the steady-state errors and the q3 limit event.
Example 8: the workspace: Monte Carlo cloud and the exact bounds.
"""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from .display import describe
from .transforms import transl, zyz_angles
from .trajectory import quintic

__all__ = ["run", "EXAMPLE2_Q", "EXAMPLE6_Q0", "EXAMPLE6_Q1", "EXAMPLE6_T"]

#: example 2's joint vector [rad, rad, m, rad]
EXAMPLE2_Q = np.array([np.pi / 4, -np.pi / 6, 0.1, np.pi / 3])
#: example 4/6's trajectory: from, to [rad, rad, m, rad], and t = 0:0.05:5 [s] (101 samples)
EXAMPLE6_Q0 = np.zeros(4)
EXAMPLE6_Q1 = np.array([np.pi / 2, -np.pi / 4, 0.1, np.pi / 2])
EXAMPLE6_T = np.arange(101) * 0.05

TUTORIAL_CORRECTIONS = """\
Where the tutorial's MATLAB code is wrong (this model follows its D-H table instead):
  - Link([0, 0, 0.3, 0, 0], 'modified') is commented as [alpha a d theta sigma], but the toolbox
    reads the vector as [theta d a alpha sigma]: the code builds a = 0.3 instead of d1 = 0.3, and
    so on for every link, a different robot from the table. The table is the intended robot.
  - gravity = [0 0 -9.81]: in the toolbox that property is the base acceleration standing in for
    gravity (default [0 0 9.81], gravity down), so the tutorial's line turns gravity upward. Here
    gravity is the physical acceleration of gravity, [0, 0, -9.81] m/s^2: down."""


def _heading(text: str, out) -> None:
    print("\n" + "=" * 100, file=out)
    print(text, file=out)
    print("=" * 100, file=out)


def _vec(a, fmt: str = "{:.4f}") -> str:
    return "[" + ", ".join(fmt.format(float(x)) for x in np.ravel(a)) + "]"


def _peaks(t: np.ndarray, tau: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per joint: peak |tau|, its time and the signed value there."""
    k = np.argmax(np.abs(tau), axis=0)
    cols = np.arange(tau.shape[1])
    return np.abs(tau[k, cols]), t[k], tau[k, cols]


def example1(robot, out=sys.stdout) -> None:
    """Example 1: print the model."""
    _heading("Example 1 (tutorial 2.3, 4.2): the model, modified D-H", out)
    print(describe(robot), file=out)
    print("", file=out)
    print(TUTORIAL_CORRECTIONS, file=out)


def example2(robot, out=sys.stdout) -> dict:
    """Example 2: forward kinematics of EXAMPLE2_Q."""
    q = EXAMPLE2_Q
    _heading("Example 2 (tutorial 3.1): forward kinematics", out)
    T = robot.fk(q)
    p = transl(T)
    eul = zyz_angles(T)
    print(f"q = [pi/4, -pi/6, 0.1, pi/3] = {_vec(q)}  [rad, rad, m, rad]", file=out)
    print("Tool pose T = fk(q):", file=out)
    for row in T:
        print("    " + "  ".join(f"{v:9.4f}" for v in row), file=out)
    print(f"Position [x, y, z] = {_vec(p)} m", file=out)
    print(f"ZYZ Euler angles [phi, theta, psi] = {_vec(eul)} rad = {_vec(np.degrees(eul), '{:.2f}')} deg", file=out)
    print("  (the toolbox's tr2eul convention: the tool z axis is vertical, the singular case theta = 0, where\n"
          "   tr2eul sets phi = 0 and psi is the yaw, here q1 + q2 + q4 = 5 pi/12. The tutorial calls\n"
          "   tr2rpy(T, 'zyz'), which is roll-pitch-yaw, not ZYZ Euler angles.)", file=out)
    return {"q": q, "pose": T, "position": p, "zyz": eul}


#: example 3's target configuration and the toolbox's starting guess
EXAMPLE3_Q = np.array([np.pi / 3, np.pi / 4, 0.15, -np.pi / 4])
EXAMPLE3_Q0 = np.array([0.0, 0.0, 0.1, 0.0])
#: example 5's line as the tutorial writes it (unreachable: z = 0.2 is below the stroke), and the reachable variant
EXAMPLE5_START = (0.3, 0.1, 0.4, 0.0)
EXAMPLE5_END = (-0.2, 0.3, 0.2, np.pi / 2)
EXAMPLE5_END_REACHABLE = (-0.2, 0.3, 0.5, np.pi / 2)
EXAMPLE5_T = np.linspace(0.0, 5.0, 100)


def example3(robot, out=sys.stdout) -> dict:
    """Example 3: closed-form IK of fk(EXAMPLE3_Q), both elbow branches, each with its FK error."""
    _heading("Example 3 (tutorial 3.2): inverse kinematics, closed form, both elbow branches", out)
    T = robot.fk(EXAMPLE3_Q)
    res = robot.ik_solutions(T)
    print(f"Target: fk([pi/3, pi/4, 0.15, -pi/4]), position {_vec(T[:3, 3])} m, yaw "
          f"{np.degrees(np.arctan2(T[1, 0], T[0, 0])):.2f} deg (the toolbox's mask [1 1 1 0 0 1]: x, y, z, yaw)", file=out)
    errors = []
    for q, branch in zip(res.q, res.branch):
        e = float(np.abs(robot.fk(q)[:3, 3] - T[:3, 3]).max())
        errors.append(e)
        print(f"  {branch}:  q = {_vec(q)}   position error {e:.1e} m", file=out)
    q_near = robot.ik(T, q_ref=EXAMPLE3_Q0)
    print(f"Nearest to the tutorial's q0 = {_vec(EXAMPLE3_Q0, '{:g}')}: {_vec(q_near)} "
          f"(a numerical ikine from q0 converges to one of the two, depending on q0; the closed form gives both)", file=out)
    num = robot.ik_numeric(T, q0=EXAMPLE3_Q0, mask=[1, 1, 1, 0, 0, 1])
    print(f"For comparison, Levenberg-Marquardt from q0: {_vec(num.q)}, converged={num.converged}, residual "
          f"{num.residual:.1e} after {num.iterations} iterations", file=out)
    return {"ik_solutions": res.q, "ik_branches": res.branch, "ik_errors": errors, "ik_nearest": q_near}


def example4(robot, out_dir: Path, out=sys.stdout) -> dict:
    """Example 4: the quintic joint trajectory's curves and an animation with the tool's trail."""
    from .plots import animate, plot_joint_trajectory

    _heading("Example 4 (tutorial 3.3): joint-space quintic trajectory, curves and animation", out)
    t = EXAMPLE6_T
    q, qd, qdd = quintic(EXAMPLE6_Q0, EXAMPLE6_Q1, t)
    print(f"Quintic from {_vec(EXAMPLE6_Q0, '{:g}')} to [pi/2, -pi/4, 0.1, pi/2], t = 0:0.05:5 ({len(t)} samples): "
          f"end position {_vec(robot.fk(q[-1])[:3, 3])} m", file=out)
    out_dir.mkdir(parents=True, exist_ok=True)
    files = {
        "example4_curves": plot_joint_trajectory(t, q, qd, qdd, robot, out_dir / "example4_joint_trajectory.png",
                                                 title="quintic trajectory, t = 0:0.05:5"),
        "example4_animation": animate(robot, q, out_dir / "example4_animation.gif", fps=20, trail=True,
                                      title="joint-space quintic"),
    }
    return {"files": files}


def example5(robot, out_dir: Path, out=sys.stdout) -> dict:
    """Example 5: the tutorial's straight line refused (unreachable), then the reachable variant, animated."""
    from .cartesian import cartesian_line
    from .errors import UnreachableError
    from .plots import animate

    _heading("Example 5 (tutorial 3.3): Cartesian straight line, closed-form IK at every sample", out)
    print(f"The tutorial's line: from transl{EXAMPLE5_START[:3]} to transl{EXAMPLE5_END[:3]} * trotz(pi/2), "
          f"{len(EXAMPLE5_T)} steps", file=out)
    refusal = ""
    try:
        cartesian_line(robot, EXAMPLE5_START, EXAMPLE5_END, EXAMPLE5_T)
    except UnreachableError as e:
        refusal = str(e)
        print("  REFUSED: " + refusal, file=out)
        print("  (the tool height is d1 + q3 + d4 = 0.4 + q3 with q3 in [0, 0.2]; a numerical ikine returns garbage "
              "here without a word)", file=out)
    path = cartesian_line(robot, EXAMPLE5_START, EXAMPLE5_END_REACHABLE, EXAMPLE5_T)
    print(f"The same line ending at z = 0.5 m: {len(path.t)} samples on the {path.branch} branch, largest tool "
          f"position error {path.position_error.max():.1e} m, peak joint speeds {_vec(np.abs(path.qd).max(axis=0))}", file=out)
    fastest = cartesian_line(robot, EXAMPLE5_START, EXAMPLE5_END_REACHABLE, duration="min", grid=101)
    timing = fastest.timing
    spans = ", ".join(sorted({name for name, _a, _b in timing.active_spans()}))
    print(f"The same line in minimum time (cartesian_line(..., duration='min'), the robot file's limits and friction): "
          f"{timing.duration:.3f} s instead of 5 s ({timing.method}, {len(timing.s)} grid points, "
          f"{1e3 * (timing.solve_time + timing.build_time):.0f} ms); limits at their bound: {spans}", file=out)
    out_dir.mkdir(parents=True, exist_ok=True)
    files = {"example5_animation": animate(robot, path.q, out_dir / "example5_line.gif", fps=20, trail=True,
                                           desired=path.positions, title="Cartesian straight line (dashed: desired)")}
    return {"line_refusal": refusal, "line_error": float(path.position_error.max()), "line_min_time": timing.duration,
            "files": files}


def example8(robot, out_dir: Path, out=sys.stdout, n: int = 5000) -> dict:
    """Example 8: the Monte Carlo workspace cloud and the exact bounds from the joint limits."""
    from . import workspace
    from .plots import plot_workspace

    _heading("Example 8 (tutorial 5.1): workspace, Monte Carlo and exact bounds", out)
    b = workspace.bounds(robot)
    P = workspace.monte_carlo(robot, n, seed=0)
    inside = bool(b.contains(P).all())
    r = np.hypot(P[:, 0] - b.center[0], P[:, 1] - b.center[1])
    print(f"Exact bounds from the joint limits: {b.describe()}", file=out)
    print(f"Monte Carlo: {n} random joint vectors within the limits; cloud r in [{r.min() * 1000:.1f}, "
          f"{r.max() * 1000:.1f}] mm, z in [{P[:, 2].min() * 1000:.1f}, {P[:, 2].max() * 1000:.1f}] mm; "
          f"all inside the exact bounds: {inside}", file=out)
    out_dir.mkdir(parents=True, exist_ok=True)
    files = {"example8_workspace": out_dir / "example8_workspace.png"}
    plot_workspace(P, files["example8_workspace"], bounds=b.as_dict(),
                   title=f"workspace: {n} Monte Carlo samples and the exact bounds")
    return {"bounds": b, "cloud_inside": inside, "files": files}


#: example 7: the tutorial's PD regulator
EXAMPLE7_KP = np.array([80.0, 60.0, 50.0, 10.0])
EXAMPLE7_KD = np.array([15.0, 10.0, 8.0, 2.0])
EXAMPLE7_TARGET = np.array([np.pi / 4, np.pi / 6, 0.05, 0.0])


def example7(robot, out_dir: Path, out=sys.stdout) -> dict:
    """Example 7: the tutorial's PD run exactly, then PD + gravity compensation, computed torque and a
    discrete controller with encoder quantisation; final errors and the q3 limit violation printed."""
    import warnings

    from . import control
    from .plots import plot_responses
    from .simulate import JointLimitWarning

    _heading("Example 7 (tutorial 4.4): forward dynamics, a PD regulator and better controllers", out)
    z = np.zeros(robot.n)
    runs = {}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", JointLimitWarning)  # the events are printed below
        runs["PD, tutorial's scheme (dt 0.01)"] = robot.simulate(
            control.PD(EXAMPLE7_KP, EXAMPLE7_KD, EXAMPLE7_TARGET), z, z, 5.0, 0.01, method="tutorial")
        runs["PD + gravity compensation (RK4)"] = robot.simulate(
            control.PDGravity(EXAMPLE7_KP, EXAMPLE7_KD, EXAMPLE7_TARGET), z, z, 5.0, 0.01, method="rk4")
        t = np.arange(501) * 0.01
        qd_ref = quintic(z, EXAMPLE7_TARGET, t[t <= 2.0])
        tt = t[t <= 2.0]
        runs["computed torque, 2 s quintic (RK4)"] = robot.simulate(
            control.ComputedTorque(None, np.array([400.0] * 4), np.array([40.0] * 4), (tt, *qd_ref)),
            z, z, 5.0, 0.01, method="rk4")
        runs["PD + gravity, 200 Hz, 4096-count encoders (RK4, 1 ms)"] = robot.simulate(
            control.Discrete(control.Sensor(control.PDGravity(EXAMPLE7_KP, EXAMPLE7_KD, EXAMPLE7_TARGET), counts=4096),
                             rate=200.0), z, z, 5.0, 0.001, method="rk4")
    print(f"Target {_vec(EXAMPLE7_TARGET)}, from rest at zero, 5 s; Kp = diag({_vec(EXAMPLE7_KP, '{:g}')[1:-1]}), "
          f"Kd = diag({_vec(EXAMPLE7_KD, '{:g}')[1:-1]})", file=out)
    print(f"  {'controller':<56} {'error at 5 s [rad, rad, m, rad]':<44} limit events", file=out)
    errors = {}
    for label, res in runs.items():
        err = EXAMPLE7_TARGET - res.q[-1]
        errors[label] = err
        ev = "; ".join(f"q{e.joint + 1} beyond its {e.side} limit from t = {e.time:.2f} s, by up to {e.excess:.4f} {e.unit}"
                       for e in res.events) or "none"
        print(f"  {label:<56} {_vec(err, '{:+.4f}'):<44} {ev}", file=out)
    g_err = 1.1 * 9.81 / EXAMPLE7_KP[2]
    print("  The tutorial's PD has no gravity compensation while joint 3 is vertical: q3 cannot hold its target.",
          file=out)
    print(f"  Its steady-state error is (m3 + m4) g / Kp3 = 1.1 x 9.81 / 50 = {g_err:.3f} m, which drives q3 below its "
          "lower limit 0", file=out)
    print(f"  (the run above: {errors[next(iter(errors))][2]:.4f} m at 5 s). Gravity compensation or computed torque "
          "removes it.", file=out)
    out_dir.mkdir(parents=True, exist_ok=True)
    path = out_dir / "example7_responses.png"
    plot_responses(runs, robot, path, q_des=EXAMPLE7_TARGET, title="PD (the tutorial's) and better controllers")
    tut = runs["PD, tutorial's scheme (dt 0.01)"]
    return {"sim_final_q": tut.q[-1], "sim_final_qd": tut.qd[-1], "sim_events": tut.events, "sim_errors": errors,
            "files": {"example7_responses": path}}


def example4_optimal(robot, out_dir: Path, out=sys.stdout) -> dict:
    """Example 4 in minimum time under the motor limits, beside the 5 s quintic; the pick-and-place cycle."""
    from . import optimize

    _heading("Example 4, optimised: the same joint move in minimum time under the motor limits (IPOPT)", out)
    res = optimize.optimal_trajectory(robot, EXAMPLE6_Q0, EXAMPLE6_Q1, objective="time", N=50, verbose=False)
    t = EXAMPLE6_T
    q, qd, qdd = quintic(EXAMPLE6_Q0, EXAMPLE6_Q1, t)
    tau_q = robot.inverse_dynamics(q, qd, qdd)
    limits = np.array([j.motor.joint_torque_limit for j in robot.spec.joints])
    print(f"  quintic:      duration 5.000 s, peak |tau| {_vec(np.abs(tau_q).max(axis=0), '{:.2f}')}", file=out)
    print(f"  minimum time: duration {res.duration:.3f} s, peak |tau| {_vec(np.abs(res.tau).max(axis=0), '{:.2f}')} "
          f"(limits {_vec(limits, '{:g}')}); {res.status}, {res.iterations} iterations, "
          f"re-simulated by CVODES within {res.resim.max_deviation:.1e}", file=out)
    cycle = optimize.pick_and_place_cycle(robot, verbose=False)
    print(f"  the standard SCARA cycle (up 25 mm, across 305 mm, down 25 mm and back) at "
          f"{_vec(optimize.TUTORIAL_PLACE, '{:g}')} m: {cycle.cycle_time:.3f} s", file=out)
    sharp = optimize.pick_and_place_cycle(robot, verbose=False, path="fixed", blend=0.0, grid=101)
    fixed = optimize.pick_and_place_cycle(robot, verbose=False, path="fixed", grid=101)
    print(f"  the same cycle along a fixed path, timed by time_optimal_path: straight lines (the tool stops at the "
          f"corners, as on the free cycle's level legs) {sharp.cycle_time:.3f} s, so choosing the path gains "
          f"{100 * (sharp.cycle_time - cycle.cycle_time) / sharp.cycle_time:.1f} %; with the corners rounded by "
          f"{fixed.blend * 1000:g} mm arcs (no stop) {fixed.cycle_time:.3f} s", file=out)
    out_dir.mkdir(parents=True, exist_ok=True)
    path = out_dir / "example4_minimum_time.png"
    optimize.plot_optimal(res, robot, path, compare=("quintic 5 s", t, q, qd, tau_q))
    return {"min_time": res.duration, "min_time_result": res, "cycle_time": cycle.cycle_time,
            "fixed_cycle_time": fixed.cycle_time, "sharp_cycle_time": sharp.cycle_time,
            "files": {"example4_minimum_time": path}}


def example6(robot, out_dir: Path, out=sys.stdout) -> dict:
    """Example 6: inverse dynamics along the quintic trajectory, with and without motor terms."""
    from .plots import plot_joint_torques

    t = EXAMPLE6_T
    _heading("Example 6 (tutorial 3.3, 4.3): inverse dynamics along the quintic trajectory", out)
    q, qd, qdd = quintic(EXAMPLE6_Q0, EXAMPLE6_Q1, t)
    rigid = robot.without_motors()
    tau = robot.inverse_dynamics(q, qd, qdd)          # one batch call over the 101 samples
    tau_rigid = rigid.inverse_dynamics(q, qd, qdd)
    peaks, times, signed = _peaks(t, tau)
    peaks_r, times_r, signed_r = _peaks(t, tau_rigid)
    print(f"Quintic from {_vec(EXAMPLE6_Q0, '{:g}')} to [pi/2, -pi/4, 0.1, pi/2], t = 0:0.05:5 "
          f"({len(t)} samples), zero boundary velocity and acceleration", file=out)
    print(f"  peak |qd|  = {_vec(np.abs(qd).max(axis=0))}  [rad/s, rad/s, m/s, rad/s]", file=out)
    print(f"  peak |qdd| = {_vec(np.abs(qdd).max(axis=0))}  [rad/s^2, rad/s^2, m/s^2, rad/s^2]", file=out)
    print("Peak joint torque / force, tau = M(q) qdd + C(q, qd) qd + G(q) + F(qd):", file=out)
    limits = [j.motor.joint_torque_limit for j in robot.spec.joints]
    header = (f"  {'joint':>5}  {'unit':>4}  {'peak |tau| (motors)':>20}  {'at t':>7}  "
              f"{'rigid body only':>16}  {'at t':>7}  {'joint limit*':>12}")
    print(header, file=out)
    for j in range(robot.n):
        unit = "N m" if robot.joint_types[j] == "R" else "N"
        lim = f"{limits[j]:12.1f}" if np.isfinite(limits[j]) else f"{'-':>12}"
        print(f"  {j + 1:>5}  {unit:>4}  {peaks[j]:20.4f}  {times[j]:6.2f}s  {peaks_r[j]:16.4f}  {times_r[j]:6.2f}s  "
              f"{lim}", file=out)
    print("  motors: the reflected rotor inertia G^2 Jm and viscous friction B G^2 qd included (the toolbox's rne);\n"
          "  rigid body only: robot.without_motors(), as tools without motor models compute it.\n"
          "  * motor peak_torque x G from the robot file: ASSUMED figures, not the tutorial's; the\n"
          "    prismatic joint's peak is mostly the weight of links 3 and 4, (m3 + m4) g = 1.1 x 9.81 = 10.79 N.",
          file=out)
    from .sizing import plot_sizing, size_motors

    report = size_motors(robot, t, q, qd, qdd, tau=tau)
    print("", file=out)
    print(report.table(), file=out)
    out_dir.mkdir(parents=True, exist_ok=True)
    sizing_png = out_dir / "example6_sizing.png"
    plot_sizing(report, sizing_png)
    files = {
        "example6_sizing": sizing_png,
        "example6_torques": plot_joint_torques(t, tau, robot, out_dir / "example6_joint_torques.png", tau_rigid=tau_rigid,
                                      title="inverse dynamics along the quintic (solid: with motor terms, "
                                            "dashed: rigid body only)"),
    }
    return {"t": t, "q": q, "qd": qd, "qdd": qdd, "tau": tau, "tau_rigid": tau_rigid, "sizing": report,
            "peaks": peaks, "peak_times": times, "peak_values": signed,
            "peaks_rigid": peaks_r, "peak_times_rigid": times_r, "peak_values_rigid": signed_r, "files": files}


def run(out_dir: str | Path = "demo_out", robot=None, out=None, draw: bool = True) -> dict:
    """Run examples 1, 2 and 6, print their figures to `out` (stdout by default) and write the
    PNGs into `out_dir`. Returns a dict: pose (4, 4), position (3,) [m], zyz (3,) [rad],
    peaks and peaks_rigid (n,) [N m or N], peak_times (n,) [s], files (name -> Path), and the
    trajectory and torques (t, q, qd, qdd, tau, tau_rigid)."""
    out = sys.stdout if out is None else out
    if robot is None:
        from .robot import load

        robot = load()
    out_dir = Path(out_dir)
    example1(robot, out)
    files = {}
    if draw:
        from .plots import plot_robot

        out_dir.mkdir(parents=True, exist_ok=True)
        files["example1_robot"] = out_dir / "example1_robot_q0.png"
        plot_robot(robot, np.zeros(robot.n), path=files["example1_robot"], frames=True, title=f"{robot.name} at q = 0")
    result = example2(robot, out)
    result.update(example3(robot, out))
    for example in (example4, example4_optimal, example5, example6, example7, example8):
        part = example(robot, out_dir, out)
        files.update(part.pop("files"))
        result.update(part)
    result["files"] = files
    _heading("Files written", out)
    for name, path in result["files"].items():
        print(f"  {name:<11} {path}", file=out)
    return result
