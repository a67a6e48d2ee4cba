"""The whole identification: a log in, the identified robot and its figures out.

    ident = identify(robot, "DATA.csv", validate="OTHER.csv")
    ident.estimate, ident.consistent, ident.spec      # least squares, the consistent result, its RobotSpec
    ident.errors["identification"]["consistent"]      # (rms (n,), relative rms (n,)) of the torque prediction
    ident.write("IDENTIFIED.toml")                     # a complete robot file

Steps: read the log (scara_sym.identify.data), estimate qd and qdd where the log has none
(scara_sym.identify.derivatives), least squares (estimate.least_squares), the closest physically
consistent parameters (consistent.consistent_parameters), and the torque predictions of the robot
file ("nominal"), the least-squares estimate ("least squares") and the consistent one
("consistent") on the identification log and on the validation log: per joint the RMS error and
the relative RMS error RMS(tau_pred - tau) / RMS(tau), over every sample.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError
from .consistent import PRIOR_WEIGHT, Consistent, consistent_parameters
from .data import LogData, read_log
from .derivatives import default_cutoff, joint_derivatives
from .estimate import Estimate, least_squares
from .regression import require_regressor
from .robotfile import write_robot_file

__all__ = ["Prepared", "Identification", "prepare", "identify", "torque_errors", "MODELS"]

#: the torque predictions compared, in the order the report shows them
MODELS = ("nominal", "least squares", "consistent")


@dataclass(frozen=True)
class Prepared:
    """One log ready for the regression: t (N,), q (filtered), qd, qdd, tau (N, n), source, cutoff [Hz] (None
    when the log had qd and qdd), derivatives ("measured", "qdd estimated" or "estimated")."""

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    tau: np.ndarray
    source: str
    cutoff: float | None
    derivatives: str


def prepare(log: LogData, cutoff: float | None = None) -> Prepared:
    """qd, qdd of a log: the logged ones when it has both, else estimated (joint_derivatives)."""
    if log.qd is not None and log.qdd is not None:
        return Prepared(log.t, log.q, log.qd, log.qdd, log.tau, log.source, None, "measured")
    fc = default_cutoff(log.rate, log.q if log.qd is None else log.qd) if cutoff is None else float(cutoff)
    q, qd, qdd = joint_derivatives(log.t, log.q, fc, qd=log.qd)
    return Prepared(log.t, q, qd, qdd, log.tau, log.source, fc, "estimated" if log.qd is None else "qdd estimated")


def torque_errors(tau_pred, tau) -> tuple[np.ndarray, np.ndarray]:
    """(rms (n,), relative rms (n,)) of tau_pred - tau over the samples; relative to RMS(tau)."""
    e = np.asarray(tau_pred) - np.asarray(tau)
    rms = np.sqrt(np.mean(e ** 2, axis=0))
    ref = np.sqrt(np.mean(np.asarray(tau) ** 2, axis=0))
    return rms, np.where(ref > 0, rms / np.where(ref > 0, ref, 1.0), np.inf)


@dataclass
class Identification:
    """The result of `identify`: the robot (the prior), estimate, consistent, spec (the identified RobotSpec,
    named `<name>_identified`), logs {"identification": Prepared, "validation": Prepared or absent},
    predictions {log: {model: tau (N, n)}}, errors {log: {model: (rms, relative rms)}}."""

    robot: object
    estimate: Estimate
    consistent: Consistent
    spec: object
    logs: dict
    predictions: dict = field(default_factory=dict)
    errors: dict = field(default_factory=dict)

    def description(self) -> str:
        src = self.logs["identification"].source
        val = self.logs.get("validation")
        return (f"{self.robot.spec.name} identified by scara-sym from {src}"
                + (f", validated on {val.source}" if val is not None else "")
                + f"; {self.estimate.method.upper()} estimate of {len(self.estimate.names)} base parameters, made "
                  f"physically consistent with the robot file as prior (weight {self.consistent.prior_weight:g})")

    def toml(self) -> str:
        from .robotfile import robot_toml

        return robot_toml(self.spec, self.description(), self._comments())

    def _comments(self):
        rel = self.errors["identification"]["consistent"][1]
        out = ["Identified robot file written by scara-sym identify (its description says from which data).",
               "Parameters: the physically consistent estimate closest to the least-squares one; the original",
               "robot file supplies what the data cannot see. Geometry, gear ratios and limits are the original's.",
               "Relative RMS torque error on the identification log, per joint: "
               + ", ".join(f"{100 * x:.3g} %" for x in rel)]
        if "validation" in self.errors:
            out.append("On the validation log: " + ", ".join(f"{100 * x:.3g} %" for x in
                                                             self.errors["validation"]["consistent"][1]))
        return out

    def write(self, path) -> str:
        """Write the identified robot file (checked by reading it back); returns its text."""
        return write_robot_file(path, self.spec, self.description(), self._comments())


def _as_log(robot, data, who: str) -> LogData:
    if isinstance(data, LogData):
        return data
    if isinstance(data, (str, bytes)) or hasattr(data, "__fspath__"):
        return read_log(data, robot)
    raise InputError(f"identify: {who} must be a path of a CSV log or a LogData, got {type(data).__name__}")


def identify(robot, data, validate=None, weighted: bool = True, cutoff: float | None = None, zero_speed=None,
             prior_weight: float = PRIOR_WEIGHT, progress=None) -> Identification:
    """Identify `robot`'s dynamic parameters from a log (a CSV path or a LogData), optionally checked on a
    validation log; see the module docstring. progress: a callable receiving one line per step."""
    require_regressor(robot, "identify")
    say = progress or (lambda msg: None)
    log = _as_log(robot, data, "data")
    say(f"read {log.source}: {log.n_samples} samples at {log.rate:.6g} Hz")
    prep = prepare(log, cutoff)
    say(f"derivatives: {prep.derivatives}" + (f" (zero-phase Butterworth low-pass at {prep.cutoff:.3g} Hz)"
                                               if prep.cutoff else ""))
    est = least_squares(robot, prep.q, prep.qd, prep.qdd, prep.tau, weighted=weighted, zero_speed=zero_speed,
                        source=log.source)
    say(f"{est.method.upper()}: {len(est.names)} base parameters; torque noise per joint "
        + ", ".join(f"{s:.3g}" for s in est.sigma))
    cons = consistent_parameters(robot, est, prior_weight)
    say(f"consistent estimate: IPOPT {cons.status} after {cons.iterations} iterations; largest shift from least "
        f"squares {np.max(np.abs(cons.distance)):.3g} std")
    name = f"{robot.spec.name}_identified"
    from dataclasses import replace

    spec = replace(cons.spec, name=name if name.isidentifier() else robot.spec.name)
    logs = {"identification": prep}
    if validate is not None:
        vlog = _as_log(robot, validate, "validate")
        if vlog.q.shape[1] != robot.n:
            raise InputError(f"identify: the validation log has {vlog.q.shape[1]} joints, the robot {robot.n}")
        logs["validation"] = prepare(vlog, cutoff)
        say(f"validation: {vlog.source}, {vlog.n_samples} samples")
    ident = Identification(robot=robot, estimate=est, consistent=cons, spec=spec, logs=logs)
    K = np.asarray(robot.base_parameters.matrix)
    thetas = {"nominal": est.prior, "least squares": est.values, "consistent": K @ cons.pi}
    for key, p in logs.items():
        Yb = np.asarray(robot.base_regressor(p.q, p.qd, p.qdd))
        ident.predictions[key] = {m: Yb @ thetas[m] for m in MODELS}
        ident.errors[key] = {m: torque_errors(ident.predictions[key][m], p.tau) for m in MODELS}
    return ident
