"""References for the tracking controllers: q_d(t), qd_d(t), qdd_d(t) sampled at the law's times."""
from __future__ import annotations

import numpy as np

from ..errors import InputError
from .base import fmt

__all__ = ["Reference"]


class Reference:
    """A joint-space reference q_d(t), qd_d(t), qdd_d(t) [rad or m, per s, per s^2].

    Reference.constant(q)                 a fixed target (qd_d = qdd_d = 0)
    Reference(t, q, qd=None, qdd=None)    samples at times t (M,), q (M, n): linear
                                          interpolation between samples, the first / last
                                          sample held outside [t[0], t[-1]]; a missing qd or
                                          qdd is np.gradient of the one before it
    Reference.function(f)                 a Python function of t (a float): f(t) -> q, or
                                          (q, qd, qdd); with q alone, qd and qdd are central
                                          differences (step 1e-4 s; pass all three for exactness)
    Reference.make(x, n)                  any of these from what a user passes: a Reference, an
                                          object with t and q attributes (qd, qdd optional; e.g.
                                          a ViaPointTrajectory), a tuple (t, q[, qd[, qdd]]), a
                                          callable, or a vector (a constant target)

    `sample(times, n)` gives (K, 3n): [q_d, qd_d, qdd_d] at each time, the rows fed to the
    controller's law as exogenous inputs.
    """

    def __init__(self, t=None, q=None, qd=None, qdd=None, *, _const=None, _func=None):
        self._const, self._func = _const, _func
        self.t = self.q = self.qd = self.qdd = None
        if _const is not None or _func is not None:
            return
        who = "Reference"
        try:
            t = np.asarray(t, dtype=float)
            q = np.asarray(q, dtype=float)
        except (TypeError, ValueError):
            raise InputError(f"{who}: t and q must be arrays of numbers") from None
        if t.ndim != 1 or t.shape[0] < 2 or not np.all(np.isfinite(t)) or np.any(np.diff(t) <= 0):
            raise InputError(f"{who}: t must be a strictly increasing finite vector of at least 2 times, "
                             f"got shape {t.shape}")
        if q.ndim == 1:
            q = q[:, None]
        if q.ndim != 2 or q.shape[0] != t.shape[0]:
            raise InputError(f"{who}: q must have shape ({t.shape[0]}, n) to match t, got {q.shape}")
        derived = []
        for name, given in (("qd", qd), ("qdd", qdd)):
            if given is None:
                arr = np.gradient(q if name == "qd" else derived[0], t, axis=0)
            else:
                arr = np.asarray(given, dtype=float)
                if arr.ndim == 1:
                    arr = arr[:, None]
                if arr.shape != q.shape:
                    raise InputError(f"{who}: {name} must have the shape of q {q.shape}, got {arr.shape}")
            derived.append(arr)
        for name, arr in (("q", q), ("qd", derived[0]), ("qdd", derived[1])):
            bad = np.argwhere(~np.isfinite(arr))
            if bad.size:
                raise InputError(f"{who}: {name} is not finite at sample {bad[0][0]}, joint {bad[0][1] + 1}")
        self.t, self.q, self.qd, self.qdd = t, q, derived[0], derived[1]

    @classmethod
    def constant(cls, q) -> "Reference":
        arr = np.asarray(q, dtype=float).reshape(-1)
        if not np.all(np.isfinite(arr)):
            raise InputError(f"Reference: the target must be finite, got {fmt(arr)}")
        return cls(_const=arr)

    @classmethod
    def function(cls, f) -> "Reference":
        if not callable(f):
            raise InputError(f"Reference.function: expected a callable f(t), got {f!r}")
        return cls(_func=f)

    @classmethod
    def make(cls, x, n: int, who: str = "reference") -> "Reference":
        if isinstance(x, Reference):
            ref = x
        elif hasattr(x, "t") and hasattr(x, "q") and not isinstance(x, np.ndarray):
            ref = cls(x.t, x.q, getattr(x, "qd", None), getattr(x, "qdd", None))
        elif callable(x):
            ref = cls.function(x)
        elif isinstance(x, (tuple, list)) and 2 <= len(x) <= 4 and np.ndim(x[0]) == 1 and np.ndim(x[1]) >= 1 \
                and len(x[0]) == len(x[1]) and len(x[0]) >= 2 and np.ndim(x[1]) == 2:
            ref = cls(*x)
        else:
            try:
                arr = np.asarray(x, dtype=float)
            except (TypeError, ValueError):
                raise InputError(f"{who}: expected a target vector of {n} numbers, samples (t, q[, qd[, qdd]]), "
                                 f"a trajectory object or a function of t; got {x!r}") from None
            if arr.shape != (n,):
                raise InputError(f"{who}: a constant target must have shape ({n},), got shape {arr.shape}")
            ref = cls.constant(arr)
        if ref._const is not None and ref._const.shape != (n,):
            raise InputError(f"{who}: the target has {ref._const.shape[0]} entries but the robot has {n} joints")
        if ref.q is not None and ref.q.shape[1] != n:
            raise InputError(f"{who}: the reference has {ref.q.shape[1]} joints but the robot has {n}")
        return ref

    @property
    def is_constant(self) -> bool:
        return self._const is not None

    def sample(self, times, n: int) -> np.ndarray:
        """[q_d, qd_d, qdd_d] at each of `times` (K,): shape (K, 3n)."""
        times = np.asarray(times, dtype=float).reshape(-1)
        K = times.shape[0]
        if self._const is not None:
            return np.hstack([np.tile(self._const, (K, 1)), np.zeros((K, 2 * n))])
        if self._func is not None:
            return self._sample_function(times, n)
        out = np.empty((K, 3 * n))
        for block, arr in enumerate((self.q, self.qd, self.qdd)):
            for j in range(n):
                out[:, block * n + j] = np.interp(times, self.t, arr[:, j])
        return out

    def _call(self, t: float, n: int):
        try:
            r = self._func(float(t))
        except Exception as e:  # the user's function: say which time broke it
            raise InputError(f"Reference.function: the reference function failed at t = {t:g} s "
                             f"({e.__class__.__name__}: {e})") from e
        if isinstance(r, tuple) and len(r) == 3:
            parts = [np.asarray(p, dtype=float).reshape(-1) for p in r]
        else:
            parts = [np.asarray(r, dtype=float).reshape(-1)]
        for p in parts:
            if p.shape != (n,) or not np.all(np.isfinite(p)):
                raise InputError(f"Reference.function: at t = {t:g} s the function returned {fmt(p)}; expected "
                                 f"{n} finite numbers (q) or a tuple (q, qd, qdd) of them")
        return parts

    def _sample_function(self, times, n: int) -> np.ndarray:
        out = np.empty((times.shape[0], 3 * n))
        h = 1e-4
        for k, tk in enumerate(times):
            parts = self._call(tk, n)
            if len(parts) == 3:
                out[k] = np.concatenate(parts)
            else:
                qm, qp = self._call(tk - h, n)[0], self._call(tk + h, n)[0]
                q = parts[0]
                out[k] = np.concatenate([q, (qp - qm) / (2 * h), (qp - 2 * q + qm) / (h * h)])
        return out

    def __repr__(self):
        if self._const is not None:
            return f"Reference.constant({fmt(self._const)})"
        if self._func is not None:
            return f"Reference.function({getattr(self._func, '__name__', 'f')})"
        return f"Reference(samples: {self.t.shape[0]} over [{self.t[0]:g}, {self.t[-1]:g}] s)"


