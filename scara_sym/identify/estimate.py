"""Least-squares estimates of the base parameters from logged torques.

    est = least_squares(robot, q, qd, qdd, tau, weighted=True)
    est.values, est.std, est.rel_std       # pi_b (b,), its standard deviations, 100 std / |pi_b| [%]
    est.sigma                              # the per-joint torque noise estimated from the residuals

The model: tau_kj = Y_b(q_k, qd_k, qdd_k)_j . pi_b + e_kj, the noise e_kj independent with a
variance sigma_j^2 per joint. The rows of all samples are stacked (sample-major) and solved

- OLS: pi_b = argmin ||Y pi_b - tau||^2 (one Householder QR of [Y D | tau], D scaling Y's columns to
  unit norm: R, Q^T tau, then back substitution);
  cov = s^2 (Y^T Y)^-1, s^2 = ||r||^2 / (R - b) over the R rows kept;
- WLS (weighted=True): sigma_j^2 = ||r_j||^2 / (R_j - b R_j / R) from the OLS residuals r_j of joint
  j (R_j rows), then the rows divided by sigma_j and solved again; cov = s_w^2 (Y^T W Y)^-1 with
  W = diag(1 / sigma_j^2) and s_w^2 the weighted residual variance (about 1).

Samples near zero speed: the Coulomb term Fc sign(qd) + Fo [qd != 0] jumps at qd = 0, where the
estimated velocity's sign is not to be trusted and real friction sticks (stiction, pre-sliding); the
rows of joint j at samples with |qd_j| < zero_speed_j are left out (default: 2 % of the joint's
largest speed in the log). How many were left out is in `rows_dropped`.

Data that do not excite every base parameter (a joint that never moves, too few samples, motions
that keep two columns proportional) give IdentifiabilityError naming the base parameters the data
leave undetermined (the columns a pivoted QR of the scaled regressor finds dependent), the rank and
how far each joint moved.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg

from ..checks import table
from ..errors import InputError, ScaraSymError

__all__ = ["IdentifiabilityError", "Estimate", "least_squares", "zero_speed_mask", "ZERO_SPEED_FRACTION", "RCOND"]

#: default zero-speed threshold per joint, as a fraction of the joint's largest speed in the log
ZERO_SPEED_FRACTION = 0.02
#: relative singular value (of the column-scaled regressor) below which a direction counts as not excited
RCOND = 1e-9


class IdentifiabilityError(ScaraSymError, ValueError):
    """The data do not determine some base parameters; `names` lists them."""

    def __init__(self, message: str, names=()):
        super().__init__(message)
        self.names = tuple(names)


@dataclass(frozen=True)
class Estimate:
    """A least-squares estimate of the base parameters: names, expressions (b), values, std (b,),
    rel_std (b,) [%], cov (b, b), information (b, b) = cov^-1 (the weighted normal matrix), method
    ("ols" or "wls"), sigma (n,) the per-joint noise std [N m or N], rows_used / rows_dropped (n,),
    residual_rms (n,), prior (b,) the robot file's pi_b, zero_speed (n,) the thresholds used."""

    names: tuple
    expressions: tuple
    values: np.ndarray
    std: np.ndarray
    rel_std: np.ndarray
    cov: np.ndarray
    information: np.ndarray
    method: str
    sigma: np.ndarray
    rows_used: np.ndarray
    rows_dropped: np.ndarray
    residual_rms: np.ndarray
    prior: np.ndarray
    zero_speed: np.ndarray

    def within(self, reference, k: float = 3.0) -> np.ndarray:
        """(b,) bool: |values - reference| <= k std."""
        return np.abs(self.values - np.asarray(reference, dtype=float)) <= k * self.std


def zero_speed_mask(qd, zero_speed=None) -> tuple[np.ndarray, np.ndarray]:
    """(keep (N, n) bool, thresholds (n,)): rows with |qd_j| >= the joint's threshold and qd_j != 0."""
    qd = np.asarray(qd, dtype=float)
    peak = np.abs(qd).max(axis=0)
    if zero_speed is None:
        thr = ZERO_SPEED_FRACTION * peak
    else:
        thr = np.broadcast_to(np.asarray(zero_speed, dtype=float), peak.shape).copy()
        if np.any(~np.isfinite(thr)) or np.any(thr < 0):
            raise InputError(f"least_squares: zero_speed must be >= 0 (one number or one per joint), got {zero_speed!r}")
    keep = np.abs(qd) >= thr
    # a joint at rest never gives a row, whatever the threshold: its Coulomb force there is anything
    # up to breakaway, and the base parameters of a joint in BaseParameters.needs_motion (the SCARA's
    # stroke: Fo3 regrouped with the weight it carries) hold only while it moves
    keep &= qd != 0
    keep &= peak > 0  # a joint that never moves gives no rows
    return keep, thr


@dataclass(frozen=True)
class _Fit:
    """One least-squares solve by a single QR of the column-scaled [Y | y]: x, the triangular factor R of
    Y / norms, the column norms."""

    x: np.ndarray
    R: np.ndarray
    norms: np.ndarray

    def covariance(self, s2: float) -> np.ndarray:
        """s2 (Y^T Y)^-1 from R (no normal matrix formed)."""
        Rinv = scipy.linalg.solve_triangular(self.R, np.eye(self.R.shape[0]))
        return s2 * (Rinv @ Rinv.T) / np.outer(self.norms, self.norms)


def _qr(Y, y) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(R (b, b), Q^T y (b,), norms) of the column-scaled Y, from one QR of [Y / norms | y]."""
    norms = np.linalg.norm(Y, axis=0)
    scale = np.where(norms > 0, norms, 1.0)
    Ra = np.linalg.qr(np.column_stack([Y / scale, y]), mode="r")
    b = Y.shape[1]
    return Ra[:b, :b], Ra[:b, b], norms


def _rank_check(R, norms, names, q, rows: int, source: str):
    """IdentifiabilityError unless the scaled regressor (its factor R) has full column rank. A pivoted QR
    of R sees what one of Y would (the same column inner products) at b x b cost."""
    b = R.shape[1]
    if rows < b:
        raise IdentifiabilityError(f"{source}: {rows} usable torque rows for {b} base parameters; more samples "
                                   f"(with the joints moving) are needed", names)
    zero = np.flatnonzero(norms == 0)
    _, Rp, piv = scipy.linalg.qr(R, pivoting=True)
    d = np.abs(np.diag(Rp))
    r = int(np.sum(d > RCOND * d[0])) if d.size and d[0] > 0 else 0
    if r == b and zero.size == 0:
        return
    bad = sorted(set(piv[r:].tolist()) | set(zero.tolist()))
    moves = ", ".join(f"joint {j + 1} {np.ptp(q[:, j]):.3g}" for j in range(q.shape[1]))
    listed = ", ".join(names[k] for k in bad)
    raise IdentifiabilityError(
        f"{source}: the data do not excite the base parameter{'s' if len(bad) > 1 else ''} {listed} "
        f"(rank {min(r, b - zero.size)} of {b}: {'their regressor columns are zero or ' if zero.size else 'their columns are '}"
        f"combinations of the others on these samples); range of motion: {moves}. Record a log with "
        f"every joint moving in both directions (`scara-sym excite` designs one)", [names[k] for k in bad])


def _fit(R, qty, norms) -> _Fit:
    return _Fit(scipy.linalg.solve_triangular(R, qty) / norms, R, norms)


def least_squares(robot, q, qd, qdd, tau, weighted: bool = True, zero_speed=None, source: str = "data") -> Estimate:
    """The OLS or WLS estimate of `robot`'s base parameters from samples q, qd, qdd, tau (N, n) (see the
    module docstring). IdentifiabilityError when the data do not determine them; source names the data."""
    n = robot.n
    q = table(q, "q", "least_squares", expected=f"(N, {n}) samples", columns=n, row="sample")
    qd, qdd, tau = (table(x, name, "least_squares", expected=f"(N, {n}) samples like q {q.shape}", columns=n,
                          row="sample") for name, x in (("qd", qd), ("qdd", qdd), ("tau", tau)))
    for name, x in (("qd", qd), ("qdd", qdd), ("tau", tau)):
        if x.shape != q.shape:
            raise InputError(f"least_squares: argument '{name}' must have the shape of q {q.shape}, got {x.shape}")
    bp = robot.base_parameters
    names = tuple(bp.names)
    b = len(names)
    keep, thr = zero_speed_mask(qd, zero_speed)
    Yb = np.asarray(robot.base_regressor(q, qd, qdd)).reshape(q.shape[0], n, b)
    Y = Yb[keep]  # (R, b): sample-major rows of the kept (sample, joint) pairs
    y = tau[keep]
    joint_of_row = np.nonzero(keep)[1]
    R = Y.shape[0]
    Rf, qty, norms = _qr(Y, y)
    _rank_check(Rf, norms, names, q, R, source)
    x = _fit(Rf, qty, norms).x
    r = y - Y @ x
    rows = np.bincount(joint_of_row, minlength=n)
    if weighted:
        dof = np.maximum(rows - b * rows / R, 1.0)
        sigma = np.sqrt(np.bincount(joint_of_row, weights=r ** 2, minlength=n) / dof)
        sigma = np.where(rows > 0, np.maximum(sigma, 1e-12 * np.max(sigma, initial=1.0)), 1.0)
        w = 1.0 / sigma[joint_of_row]
        Yw, yw = Y * w[:, None], y * w
        fit = _fit(*_qr(Yw, yw))
        x = fit.x
        rw = yw - Yw @ x
        s2 = float(rw @ rw) / max(R - b, 1)
        cov = fit.covariance(s2)
        info = (fit.R.T @ fit.R) * np.outer(fit.norms, fit.norms) / s2
        r = y - Y @ x
        method = "wls"
    else:
        s2 = float(r @ r) / max(R - b, 1)
        sigma = np.full(n, np.sqrt(s2))
        cov = _Fit(x, Rf, norms).covariance(s2)
        info = (Rf.T @ Rf) * np.outer(norms, norms) / s2
        method = "ols"
    std = np.sqrt(np.clip(np.diag(cov), 0.0, None))
    with np.errstate(divide="ignore"):
        rel = np.where(x != 0, 100.0 * std / np.abs(x), np.inf)
    rms = np.sqrt(np.bincount(joint_of_row, weights=r ** 2, minlength=n) / np.maximum(rows, 1))
    prior = bp.values(robot.standard_parameters())
    return Estimate(names=names, expressions=tuple(bp.expressions), values=x, std=std, rel_std=rel, cov=cov,
                    information=0.5 * (info + info.T), method=method, sigma=sigma, rows_used=rows,
                    rows_dropped=q.shape[0] - rows, residual_rms=rms, prior=prior, zero_speed=thr)
