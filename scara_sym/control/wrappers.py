"""Wrappers around a controller: motor-limit saturation, sample-and-hold at a controller rate, and
encoder quantisation and measurement noise."""
from __future__ import annotations

import math

import casadi as ca
import numpy as np

from ..errors import InputError
from .base import Controller, Law, LoopContext, fmt, law_function, per_joint, symbols
from .laws import as_controller

__all__ = ["Saturated", "Discrete", "Sensor", "encoder_resolution"]


class Saturated(Controller):
    """The inner controller's torque clipped to the motors' limits: tau = clip(tau_c, -L, L).

    limits: None (each joint's motor.joint_torque_limit = peak_torque |G| from the robot file;
    inf where the file gives none), a scalar or (n,) [N m or N]."""

    def __init__(self, controller, limits=None):
        self.inner = _require(controller, "Saturated")
        self.limits = limits

    def torque_limits(self, robot) -> np.ndarray:
        if self.limits is None:
            return np.array([j.motor.joint_torque_limit for j in robot.spec.joints], dtype=float)
        return per_joint(self.limits, robot.n, "limits", "Saturated")

    def build(self, ctx: LoopContext) -> Law:
        inner = self.inner.build(ctx)
        L = self.torque_limits(ctx.robot)
        t, q, qd, z, wv = symbols(ctx.n, inner.nz, inner.nw)
        m = inner.n_params
        p = ca.SX.sym("p", m + ctx.n)  # the inner law's parameters, then the torque limits
        tau_c, z_next = inner.parametric(t, q, qd, z, wv, p[:m])
        tau = ca.fmin(ca.fmax(tau_c, -p[m:]), p[m:])
        return Law(None, inner.w, inner.z0, self.__repr__,
                   parametric=law_function("saturated", t, q, qd, z, wv, tau, z_next, p),
                   p=np.concatenate([inner.p, L]))

    def __repr__(self):
        lim = "motor limits" if self.limits is None else f"limits={self.limits}"
        return f"Saturated({self.inner!r}, {lim})"


class Discrete(Controller):
    """Sample-and-hold: the inner controller runs at `rate` [Hz] (period 1/rate, a whole number
    m of plant steps) and its torque is held between its samples; the plant is stepped finer.

    At plant sample k the inner law is evaluated (and its state advanced) only when k is a
    multiple of m (k = 0 included); otherwise the last torque is output again. The inner
    controller is built with dt = 1/rate (a PID integrates at its own period)."""

    def __init__(self, controller, rate: float):
        self.inner = _require(controller, "Discrete")
        try:
            self.rate = float(rate)
        except (TypeError, ValueError):
            raise InputError(f"Discrete: rate must be a number of Hz, got {rate!r}") from None
        if not (self.rate > 0 and math.isfinite(self.rate)):
            raise InputError(f"Discrete: rate must be positive and finite, got {rate!r} Hz")

    def steps_per_sample(self, dt: float) -> int:
        """m = (1 / rate) / dt, which must be a whole number >= 1."""
        ratio = 1.0 / (self.rate * dt)
        m = round(ratio)
        if m < 1 or abs(ratio - m) > 1e-9 * max(1.0, ratio):
            raise InputError(f"Discrete: the controller period 1/{self.rate:g} Hz = {1 / self.rate:g} s must be a "
                             f"whole multiple of the plant step dt = {dt:g} s (ratio {ratio:.6g}); choose dt = "
                             f"{1 / self.rate:g} / m")
        return int(m)

    def build(self, ctx: LoopContext) -> Law:
        n = ctx.n
        m = self.steps_per_sample(ctx.dt)
        inner = self.inner.build(LoopContext(ctx.robot, ctx.dt * m, ctx.t))
        K = len(ctx.t)
        flags = (np.arange(K) % m == 0).astype(float)[:, None]
        w = np.hstack([flags, inner.w])
        t, q, qd, z, wv = symbols(n, inner.nz + n, inner.nw + 1)
        p = ca.SX.sym("p", inner.n_params)
        zi, held = z[:inner.nz], z[inner.nz:]
        flag = wv[0]
        tau_c, zi_next = inner.parametric(t, q, qd, zi, wv[1:], p)
        tau = ca.if_else(flag > 0.5, tau_c, held)
        z_next = ca.vertcat(ca.if_else(flag > 0.5, zi_next, zi), tau)

        def z0(q0, qd0):
            return np.concatenate([inner.z0(q0, qd0), np.zeros(n)])

        return Law(None, w, z0, self.__repr__, parametric=law_function("discrete", t, q, qd, z, wv, tau, z_next, p),
                   p=inner.p)

    def __repr__(self):
        return f"Discrete({self.inner!r}, rate={self.rate:g} Hz)"


def encoder_resolution(robot, counts) -> np.ndarray:
    """Joint-side resolution (n,) [rad or m] of encoders with `counts` per motor revolution
    (a scalar or (n,)) behind gear ratios G: 2 pi / (counts |G|)."""
    c = per_joint(counts, robot.n, "counts", "encoder_resolution")
    if np.any(c <= 0):
        raise InputError(f"encoder_resolution: counts per revolution must be positive, got {fmt(c)}")
    G = np.array([abs(j.motor.G) for j in robot.spec.joints], dtype=float)
    return 2 * math.pi / (c * G)


class Sensor(Controller):
    """What the inner controller sees: encoder-quantised, noisy measurements of (q, qd).

    q_meas = res round(q / res) + n_q, res > 0 (joints with res = 0 unquantised);
    qd_meas = qd + n_qd                             velocity="measured" (a tachometer), or
    qd_meas = (q_meas_k - q_meas_{k-1}) / dt         velocity="difference" (from the encoder,
                                                    at the controller's period; starts at 0).
    resolution: scalar or (n,) [rad or m]; or counts: encoder counts per motor revolution
    (resolution 2 pi / (counts |G|), see encoder_resolution). q_noise, qd_noise: standard
    deviations (scalar or (n,)) of Gaussian noise drawn from np.random.default_rng(seed)
    before the run and fed to the graph as inputs, so a seed reproduces a run exactly.
    """

    def __init__(self, controller, resolution=None, counts=None, q_noise=0.0, qd_noise=0.0,
                 velocity: str = "measured", seed: int | None = 0):
        self.inner = _require(controller, "Sensor")
        if resolution is not None and counts is not None:
            raise InputError("Sensor: give resolution or counts, not both")
        if velocity not in ("measured", "difference"):
            raise InputError(f"Sensor: velocity must be 'measured' or 'difference', got {velocity!r}")
        self.resolution, self.counts = resolution, counts
        self.q_noise, self.qd_noise, self.velocity, self.seed = q_noise, qd_noise, velocity, seed

    def resolutions(self, robot) -> np.ndarray:
        if self.counts is not None:
            return encoder_resolution(robot, self.counts)
        return per_joint(self.resolution, robot.n, "resolution", "Sensor", default=0.0)

    def build(self, ctx: LoopContext) -> Law:
        n = ctx.n
        res = self.resolutions(ctx.robot)
        sq = per_joint(self.q_noise, n, "q_noise", "Sensor")
        sqd = per_joint(self.qd_noise, n, "qd_noise", "Sensor")
        rng = np.random.default_rng(self.seed)
        K = len(ctx.t)
        noise = rng.standard_normal((K, 2 * n)) * np.concatenate([sq, sqd])
        inner = self.inner.build(ctx)
        diff = self.velocity == "difference"
        nz_own = n if diff else 0
        t, q, qd, z, wv = symbols(n, inner.nz + nz_own, inner.nw + 2 * n)
        p = ca.SX.sym("p", inner.n_params)
        quantise = ca.Function("quantise", [q], [_quantise(q, res)])
        q_meas = quantise(q) + wv[:n]
        if diff:
            prev = z[inner.nz:]
            qd_meas = (q_meas - prev) / ctx.dt
        else:
            qd_meas = qd + wv[n:2 * n]
        tau, zi_next = inner.parametric(t, q_meas, qd_meas, z[:inner.nz], wv[2 * n:], p)
        z_next = ca.vertcat(zi_next, q_meas) if diff else zi_next
        w = np.hstack([noise, inner.w])

        def z0(q0, qd0):
            # the previous reading of a differencing sensor starts at the first reading (no noise),
            # so that a robot at rest starts with a zero velocity estimate
            own = np.array(quantise(q0), dtype=float).reshape(-1) if diff else np.zeros(0)
            return np.concatenate([inner.z0(q0, qd0), own])

        return Law(None, w, z0, self.__repr__, parametric=law_function("sensor", t, q, qd, z, wv, tau, z_next, p),
                   p=inner.p)

    def __repr__(self):
        parts = [repr(self.inner)]
        if self.counts is not None:
            parts.append(f"counts={self.counts}")
        elif self.resolution is not None:
            parts.append(f"resolution={self.resolution}")
        if np.any(np.asarray(self.q_noise) != 0) or np.any(np.asarray(self.qd_noise) != 0):
            parts.append(f"q_noise={self.q_noise}, qd_noise={self.qd_noise}, seed={self.seed}")
        if self.velocity != "measured":
            parts.append(f"velocity={self.velocity!r}")
        return f"Sensor({', '.join(parts)})"


def _quantise(q, res: np.ndarray):
    parts = []
    for j in range(q.shape[0]):
        r = float(res[j])
        parts.append(q[j] if r == 0 or not math.isfinite(r) else r * ca.floor(q[j] / r + 0.5))
    return ca.vertcat(*parts)


def _require(controller, who: str) -> Controller:
    c = as_controller(controller)
    if c is None:
        raise InputError(f"{who}: wraps a scara_sym.control controller or a casadi.Function; got {controller!r} "
                         f"(a plain Python callable cannot be composed into the CasADi graph)")
    return c
