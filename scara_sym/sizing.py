"""Motor sizing along a trajectory (and, re-exported from scara_sym.plant, the smooth Coulomb friction).

    t = np.arange(101) * 0.05                                   # the tutorial's example 6
    q, qd, qdd = quintic([0, 0, 0, 0], [np.pi / 2, -np.pi / 4, 0.1, np.pi / 2], t)
    report = size_motors(robot, t, q, qd, qdd)                  # tau from robot.inverse_dynamics
    print(report.table())                                       # per joint: peaks, RMS, speeds, power, pass/fail
    report.raise_if_failed()                                    # LimitError naming the joint and the margin
    plot_sizing(report, "sizing.png")

    F = smooth_friction_function(robot, eps=1e-3)               # casadi.Function("friction_smooth", [qd], [F])

Sizing, per joint j, with the link-side torque (or force) tau_j(t) of inverse dynamics
(M qdd + C qd + G + F: rotor inertia G^2 Jm qdd and motor friction already included):
    link side      peak |tau_j| and its time, RMS = sqrt(int tau_j^2 dt / T), peak |qd_j|
    motor shaft    tau_m = tau_j / G_j (the link torque referred back through the gearbox),
                   omega_m = qd_j G_j, peak |tau_m|, RMS tau_m, peak |omega_m|
    power          P_j = tau_j qd_j (= tau_m omega_m) [W]; peak |P_j|; energy int max(P_j, 0) dt [J]
    limits         peak |tau_m| / peak_torque and peak |omega_m| / max_speed from the robot file
Integrals are trapezoidal over the given samples t, divided by the duration T = t[-1] - t[0].
The robot file has no rated (continuous) torque: the RMS torque, the one that heats a motor, is
reported but only checked when the caller passes `rated_torque`; pass/fail is on peak torque and
peak speed. The default robot's limits are assumptions (the tutorial gives none).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .errors import InputError, LimitError
from .spec import JOINT_UNITS
# the smooth Coulomb friction lives in the plant (shared with simulate and optimize); its
# documented names stay importable from here
from .plant import coulomb_exact, coulomb_smooth, coulomb_smooth_casadi, smooth_friction_function

__all__ = ["SizingReport", "size_motors", "plot_sizing", "coulomb_exact", "coulomb_smooth",
           "coulomb_smooth_casadi", "smooth_friction_function"]

#: joint letter -> (effort, speed) units at the link side, from the spec's one vocabulary
_LINK_UNITS = {kind[0].upper(): (units["effort"], units["velocity"]) for kind, units in JOINT_UNITS.items()}
#: shipped robots whose motor limits are assumptions, not data (the tutorial gives none): size_motors
#: says so in its notes
ASSUMED_LIMITS = frozenset({"scara_tutorial"})


# -- sizing ---------------------------------------------------------------------------------------

@dataclass(frozen=True)
class SizingReport:
    """Per-joint torque, speed and power figures of one trajectory against the motor limits.

    Arrays are (n,) unless noted; link-side figures are in N m (revolute) or N (prismatic) and
    rad/s or m/s; motor-shaft figures always in N m and rad/s. A limit the robot file does not
    give is inf (its utilisation 0, the joint passes on it unchecked).
    """

    robot_name: str
    joint_names: tuple
    joint_types: str
    G: np.ndarray                    # gear ratios (motor rad per joint rad or per metre)
    t: np.ndarray                    # (N,) [s]
    tau: np.ndarray                  # (N, n) link-side torque/force
    qd: np.ndarray                   # (N, n) joint speed
    # link side
    peak_torque: np.ndarray          # max |tau|
    peak_torque_time: np.ndarray     # [s], first sample where |tau| peaks
    peak_torque_sample: np.ndarray   # its sample index (int)
    rms_torque: np.ndarray
    peak_speed: np.ndarray           # max |qd|
    # motor shaft
    peak_motor_torque: np.ndarray    # max |tau / G| [N m]
    rms_motor_torque: np.ndarray     # [N m]
    peak_motor_speed: np.ndarray     # max |qd| |G| [rad/s]
    peak_motor_speed_time: np.ndarray
    peak_motor_speed_sample: np.ndarray
    # power and energy
    peak_power: np.ndarray           # max |tau qd| [W]
    energy: np.ndarray               # int max(tau qd, 0) dt [J]
    # limits (motor shaft) and how much of them the move uses
    torque_limit: np.ndarray         # peak_torque of the robot file [N m], inf when absent
    speed_limit: np.ndarray          # max_speed of the robot file [rad/s], inf when absent
    rated_torque: np.ndarray         # continuous torque [N m], inf when not given (the robot file has none)
    torque_utilisation: np.ndarray   # peak_motor_torque / torque_limit
    speed_utilisation: np.ndarray    # peak_motor_speed / speed_limit
    rms_utilisation: np.ndarray      # rms_motor_torque / rated_torque (0 when no rated torque)
    notes: tuple = field(default=())

    # derived ------------------------------------------------------------------------------------
    @property
    def n(self) -> int:
        return len(self.joint_names)

    @property
    def duration(self) -> float:
        return float(self.t[-1] - self.t[0])

    @property
    def tau_motor(self) -> np.ndarray:
        """(N, n) motor-shaft torque tau / G [N m]."""
        return self.tau / self.G

    @property
    def total_energy(self) -> float:
        """Sum over the joints of the positive mechanical work [J]."""
        return float(np.sum(self.energy))

    @property
    def joint_torque_limit(self) -> np.ndarray:
        """The torque limit referred to the link side: peak_torque |G| [N m or N]."""
        return self.torque_limit * np.abs(self.G)

    @property
    def joint_speed_limit(self) -> np.ndarray:
        """The speed limit referred to the link side: max_speed / |G| [rad/s or m/s]."""
        return self.speed_limit / np.abs(self.G)

    @property
    def torque_margin(self) -> np.ndarray:
        """torque_limit - peak_motor_torque [N m] (negative: over the limit by that much)."""
        return self.torque_limit - self.peak_motor_torque

    @property
    def speed_margin(self) -> np.ndarray:
        """speed_limit - peak_motor_speed [rad/s] (negative: over the limit by that much)."""
        return self.speed_limit - self.peak_motor_speed

    @property
    def rms_margin(self) -> np.ndarray:
        """rated_torque - rms_motor_torque [N m] (inf when no rated torque was given)."""
        return self.rated_torque - self.rms_motor_torque

    @property
    def torque_ok(self) -> np.ndarray:
        return self.torque_utilisation <= 1.0

    @property
    def speed_ok(self) -> np.ndarray:
        return self.speed_utilisation <= 1.0

    @property
    def rms_ok(self) -> np.ndarray:
        return self.rms_utilisation <= 1.0

    @property
    def passed(self) -> np.ndarray:
        """(n,) bool: the joint stays within every limit that is known."""
        return self.torque_ok & self.speed_ok & self.rms_ok

    @property
    def ok(self) -> bool:
        return bool(np.all(self.passed))

    def failures(self) -> list[str]:
        """One sentence per limit exceeded: joint, quantity, when, by how much."""
        out = []
        for j in range(self.n):
            name = f"joint {j + 1} ({self.joint_names[j]})"
            if not self.torque_ok[j]:
                k = int(self.peak_torque_sample[j])
                out.append(f"{name}: peak motor torque {self.peak_motor_torque[j]:.4g} N m at t = {self.t[k]:.4g} s "
                           f"(sample {k}) exceeds the {self.torque_limit[j]:.4g} N m limit by "
                           f"{-self.torque_margin[j]:.4g} N m ({100 * self.torque_utilisation[j]:.0f} % of it needed)")
            if not self.speed_ok[j]:
                k = int(self.peak_motor_speed_sample[j])
                out.append(f"{name}: peak motor speed {self.peak_motor_speed[j]:.4g} rad/s at t = {self.t[k]:.4g} s "
                           f"(sample {k}) exceeds the {self.speed_limit[j]:.4g} rad/s limit by "
                           f"{-self.speed_margin[j]:.4g} rad/s ({100 * self.speed_utilisation[j]:.0f} % of it needed)")
            if not self.rms_ok[j]:
                out.append(f"{name}: RMS motor torque {self.rms_motor_torque[j]:.4g} N m exceeds the rated "
                           f"{self.rated_torque[j]:.4g} N m by {-self.rms_margin[j]:.4g} N m "
                           f"({100 * self.rms_utilisation[j]:.0f} % of it needed)")
        return out

    def raise_if_failed(self) -> None:
        """Raise LimitError listing every limit exceeded (nothing when all joints pass)."""
        bad = self.failures()
        if bad:
            raise LimitError(f"{self.robot_name}: the trajectory needs more than the motors allow:\n  "
                             + "\n  ".join(bad))

    # output -------------------------------------------------------------------------------------
    def table(self) -> str:
        """A text table: link side, motor shaft, limits and utilisation; joints over a limit marked."""
        def num(v, unit=""):
            if not np.isfinite(v):
                return "-"
            return f"{v:.4g}" + (f" {unit}" if unit else "")

        def pct(v, limit):
            return "no limit" if not np.isfinite(limit) else f"{100 * v:.1f} %"

        def grid(header, rows):
            widths = [max(len(str(r[c])) for r in [header, *rows]) for c in range(len(header))]
            line = lambda r: "  ".join(str(x).ljust(w) if c < 2 else str(x).rjust(w)  # noqa: E731
                                       for c, (x, w) in enumerate(zip(r, widths))).rstrip()
            return [line(header), "  ".join("-" * w for w in widths), *map(line, rows)]

        N = self.t.shape[0]
        lines = [f"Motor sizing: {self.robot_name}, t = {self.t[0]:.4g} .. {self.t[-1]:.4g} s ({N} samples, "
                 f"T = {self.duration:.4g} s)", "",
                 "Link side (after the gearbox; N m for revolute joints, N for prismatic)"]
        rows = []
        for j in range(self.n):
            eu, su = _LINK_UNITS[self.joint_types[j]]
            rows.append([self.joint_names[j], self.joint_types[j], num(self.peak_torque[j], eu),
                         num(self.peak_torque_time[j], "s"), num(self.rms_torque[j], eu), num(self.peak_speed[j], su),
                         num(self.peak_power[j], "W"), num(self.energy[j], "J")])
        lines += grid(["joint", "type", "peak |tau|", "at t", "RMS tau", "peak |qd|", "peak |P|", "energy"], rows)
        lines += ["", "Motor shaft (tau_m = tau / G, omega_m = qd |G|) against the motor limits"]
        rows = []
        for j in range(self.n):
            mark = "ok" if self.passed[j] else "OVER: " + ", ".join(
                w for w, bad in (("torque", not self.torque_ok[j]), ("speed", not self.speed_ok[j]),
                                 ("RMS", not self.rms_ok[j])) if bad)
            row = [self.joint_names[j], f"{self.G[j]:g}", num(self.peak_motor_torque[j], "N m"),
                   num(self.rms_motor_torque[j], "N m"), num(self.torque_limit[j], "N m"),
                   pct(self.torque_utilisation[j], self.torque_limit[j]), num(self.torque_margin[j], "N m"),
                   num(self.peak_motor_speed[j], "rad/s"), num(self.speed_limit[j], "rad/s"),
                   pct(self.speed_utilisation[j], self.speed_limit[j]), num(self.speed_margin[j], "rad/s")]
            if np.any(np.isfinite(self.rated_torque)):
                row += [num(self.rated_torque[j], "N m"), pct(self.rms_utilisation[j], self.rated_torque[j])]
            rows.append(row + [mark])
        header = ["joint", "G", "peak |tau_m|", "RMS tau_m", "tau limit", "used", "margin",
                  "peak |omega_m|", "omega limit", "used", "margin"]
        if np.any(np.isfinite(self.rated_torque)):
            header += ["rated", "RMS used"]
        lines += grid(header + ["status"], rows)
        lines += ["", f"total positive work: {self.total_energy:.4g} J; "
                      + ("every joint within its limits" if self.ok else
                         f"{int(np.sum(~self.passed))} joint(s) OVER a limit:")]
        lines += [f"  ! {f}" for f in self.failures()]
        lines += [f"note: {x}" for x in self.notes]
        return "\n".join(lines)

    def __str__(self) -> str:
        return self.table()

    def as_dict(self) -> dict:
        """Plain Python numbers (JSON-ready): a limit that is not given is None."""
        def vec(a):
            return [None if isinstance(x, float) and not math.isfinite(x) else x for x in np.asarray(a).tolist()]

        return {
            "robot": self.robot_name, "duration": self.duration, "samples": int(self.t.shape[0]),
            "ok": self.ok, "total_energy": self.total_energy, "notes": list(self.notes), "failures": self.failures(),
            "joints": [
                {"name": self.joint_names[j], "type": self.joint_types[j], "G": float(self.G[j]),
                 "link_units": {"torque": _LINK_UNITS[self.joint_types[j]][0],
                                "speed": _LINK_UNITS[self.joint_types[j]][1]},
                 "peak_torque": float(self.peak_torque[j]), "peak_torque_time": float(self.peak_torque_time[j]),
                 "rms_torque": float(self.rms_torque[j]), "peak_speed": float(self.peak_speed[j]),
                 "peak_motor_torque": float(self.peak_motor_torque[j]),
                 "rms_motor_torque": float(self.rms_motor_torque[j]),
                 "peak_motor_speed": float(self.peak_motor_speed[j]),
                 "peak_power": float(self.peak_power[j]), "energy": float(self.energy[j]),
                 **dict(zip(("torque_limit", "speed_limit", "rated_torque", "torque_margin", "speed_margin",
                             "rms_margin"),
                            vec([self.torque_limit[j], self.speed_limit[j], self.rated_torque[j],
                                 self.torque_margin[j], self.speed_margin[j], self.rms_margin[j]]))),
                 "torque_utilisation": float(self.torque_utilisation[j]),
                 "speed_utilisation": float(self.speed_utilisation[j]),
                 "rms_utilisation": float(self.rms_utilisation[j]) if np.isfinite(self.rated_torque[j]) else None,
                 "passed": bool(self.passed[j])}
                for j in range(self.n)],
        }


def _series(name: str, value, shape: tuple) -> np.ndarray:
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise InputError(f"size_motors: argument '{name}' must be numbers, got {type(value).__name__}") from None
    if arr.shape != shape:
        raise InputError(f"size_motors: argument '{name}' must have shape {shape}, got {arr.shape}")
    bad = np.argwhere(~np.isfinite(arr))
    if bad.size:
        idx = tuple(int(i) for i in bad[0])
        where = f"sample {idx[0]}" + (f", joint {idx[1] + 1}" if len(idx) > 1 else "")
        raise InputError(f"size_motors: argument '{name}' is not finite at {where} (value {float(arr[idx])!r})")
    return arr


def _rms(t: np.ndarray, x: np.ndarray) -> np.ndarray:
    """sqrt(int x^2 dt / T), trapezoidal over the samples, per column."""
    return np.sqrt(np.trapezoid(x ** 2, t, axis=0) / (t[-1] - t[0]))


def size_motors(robot, t, q, qd, qdd, tau=None, rated_torque=None) -> SizingReport:
    """Size the motors of `robot` for the trajectory (t, q, qd, qdd).

    t: (N,) strictly increasing [s], N >= 2; q, qd, qdd: (N, n). tau: (N, n) link-side torques to
    use instead of robot.inverse_dynamics(q, qd, qdd) (e.g. a simulation's). rated_torque: optional
    (n,) continuous motor torques [N m] to check the RMS against (the robot file has none).
    Limits come from robot.spec.joints[j].motor (peak_torque [N m], max_speed [rad/s] at the shaft).
    """
    n = robot.n
    t = np.asarray(t, dtype=float)
    if t.ndim != 1 or t.shape[0] < 2:
        raise InputError(f"size_motors: argument 't' must be a 1-D time vector of at least 2 samples, got shape "
                         f"{t.shape}")
    t = _series("t", t, t.shape)
    step = np.flatnonzero(~(np.diff(t) > 0))
    if step.size:
        k = int(step[0]) + 1
        raise InputError(f"size_motors: argument 't' must be strictly increasing, but t[{k}] = {t[k]!r} is not "
                         f"greater than t[{k - 1}] = {t[k - 1]!r}")
    N = t.shape[0]
    q, qd, qdd = (_series(nm, v, (N, n)) for nm, v in (("q", q), ("qd", qd), ("qdd", qdd)))
    tau = robot.inverse_dynamics(q, qd, qdd) if tau is None else _series("tau", tau, (N, n))
    tau = np.asarray(tau, dtype=float).reshape(N, n)

    motors = [j.motor for j in robot.spec.joints]
    G = np.array([m.G for m in motors], dtype=float)
    torque_limit = np.array([m.peak_torque for m in motors], dtype=float)
    speed_limit = np.array([m.max_speed for m in motors], dtype=float)
    notes = []
    if rated_torque is None:
        rated = np.full(n, np.inf)
        notes.append("the robot file gives no rated (continuous) motor torque: the RMS torque is reported, not "
                     "checked; pass/fail uses the peak torque and the maximum speed only")
    else:
        rated = _series("rated_torque", np.broadcast_to(np.asarray(rated_torque, dtype=float), (n,)), (n,))
        if np.any(rated <= 0):
            j = int(np.flatnonzero(rated <= 0)[0])
            raise InputError(f"size_motors: rated_torque of joint {j + 1} must be > 0 N m, got {rated[j]!r}")
    if robot.name in ASSUMED_LIMITS:
        notes.append("the tutorial gives no motor limits: the default robot's peak_torque and max_speed are "
                     "assumptions (see its robot file); put your motors' data sheet figures there")
    missing = [f"joint {j + 1}" for j in range(n) if not (np.isfinite(torque_limit[j]) and np.isfinite(speed_limit[j]))]
    if missing:
        notes.append(f"no peak_torque / max_speed in the robot file for {', '.join(missing)}: not checked there")

    abs_tau = np.abs(tau)
    k_tau = np.argmax(abs_tau, axis=0)
    tau_m = tau / G
    omega_m = np.abs(qd) * np.abs(G)
    k_speed = np.argmax(omega_m, axis=0)
    power = tau * qd
    cols = np.arange(n)
    peak_motor_torque = abs_tau[k_tau, cols] / np.abs(G)
    peak_motor_speed = omega_m[k_speed, cols]
    rms_motor = _rms(t, tau_m)
    with np.errstate(divide="ignore", invalid="ignore"):
        rms_use = np.where(np.isfinite(rated), rms_motor / rated, 0.0)
    names = tuple(getattr(j, "name", None) or f"q{i + 1}" for i, j in enumerate(robot.spec.joints))
    return SizingReport(
        robot_name=robot.name, joint_names=names, joint_types=robot.joint_types, G=G, t=t, tau=tau, qd=qd,
        peak_torque=abs_tau[k_tau, cols], peak_torque_time=t[k_tau], peak_torque_sample=k_tau,
        rms_torque=_rms(t, tau), peak_speed=np.max(np.abs(qd), axis=0),
        peak_motor_torque=peak_motor_torque, rms_motor_torque=rms_motor, peak_motor_speed=peak_motor_speed,
        peak_motor_speed_time=t[k_speed], peak_motor_speed_sample=k_speed,
        peak_power=np.max(np.abs(power), axis=0), energy=np.trapezoid(np.maximum(power, 0.0), t, axis=0),
        torque_limit=torque_limit, speed_limit=speed_limit, rated_torque=rated,
        torque_utilisation=peak_motor_torque / torque_limit, speed_utilisation=peak_motor_speed / speed_limit,
        rms_utilisation=rms_use, notes=tuple(notes))


def __getattr__(name: str):
    """plot_sizing is drawn by scara_sym.plots.sizing; the old name is forwarded on first use."""
    if name == "plot_sizing":
        from .plots.sizing import plot_sizing

        return plot_sizing
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
