"""Velocities and accelerations from logged positions: zero-phase low-pass filtering and differentiation.

    qf, qd, qdd = joint_derivatives(t, q, cutoff=None)

The method: scipy.signal's Butterworth low-pass (`butter`, 4th order, second-order sections) run
forward and backward (`sosfiltfilt`), then central differences (`numpy.gradient`), the filter once
more on each derivative. Why this one:

- zero phase: the forward-backward pass has no delay, so q, qd, qdd stay aligned with the logged
  torques (a causal filter's lag would bias every inertial parameter);
- a flat pass band with an explicit cutoff in Hz: the excitation's harmonics (a few Hz) pass
  unchanged while encoder quantisation and noise, broadband, are cut above it. A Savitzky-Golay
  filter (`savgol_filter`, deriv=1, 2) is also zero-phase, but its band edge follows from a window
  length and a polynomial degree, and its stop band leaks (side lobes), which differentiation
  amplifies;
- second-order sections (`sos`) are numerically safe at low cutoffs relative to the sample rate,
  where the transfer-function form loses precision.

The default cutoff is a fifth of the Nyquist frequency (rate / 10), at most 20 Hz: far above the
excitation's band for the defaults of scara_sym.identify.excitation, well below the noise.
Padding is odd (scipy's default), which continues a log that starts and ends at rest smoothly.
"""
from __future__ import annotations

import numpy as np
from scipy import signal

from ..checks import positive_number
from ..errors import InputError

__all__ = ["default_cutoff", "lowpass", "joint_derivatives", "ORDER"]

#: the Butterworth filter's order (each pass; forward-backward doubles the attenuation)
ORDER = 4


def default_cutoff(rate: float) -> float:
    """The default cutoff [Hz] for a sample rate [Hz]: min(rate / 10, 20)."""
    return min(rate / 10.0, 20.0)


def lowpass(x, rate: float, cutoff: float) -> np.ndarray:
    """x (N, ...) filtered along axis 0 by the zero-phase Butterworth low-pass at `cutoff` Hz."""
    nyq = 0.5 * rate
    if not cutoff < nyq:
        raise InputError(f"lowpass: the cutoff {cutoff:g} Hz must be below the Nyquist frequency {nyq:g} Hz "
                         f"(half the sample rate {rate:g} Hz)")
    sos = signal.butter(ORDER, cutoff / nyq, output="sos")
    x = np.asarray(x, dtype=float)
    padlen = min(3 * (2 * len(sos) + 1) * 4, x.shape[0] - 1)
    return signal.sosfiltfilt(sos, x, axis=0, padlen=padlen)


def joint_derivatives(t, q, cutoff: float | None = None, qd=None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(q_filtered, qd, qdd), each (N, n), from positions q (N, n) sampled at the constant times t (N,).

    cutoff [Hz]: the low-pass cutoff (default: default_cutoff(rate)). qd: measured velocities, when
    the log has them: then only qdd is estimated (from qd), and qd is returned filtered."""
    t = np.asarray(t, dtype=float)
    h = float(np.median(np.diff(t)))
    rate = 1.0 / h
    fc = default_cutoff(rate) if cutoff is None else positive_number(cutoff, "cutoff", "joint_derivatives")
    qf = lowpass(q, rate, fc)
    if qd is None:
        v = lowpass(np.gradient(qf, h, axis=0), rate, fc)
    else:
        v = lowpass(qd, rate, fc)
    a = lowpass(np.gradient(v, h, axis=0), rate, fc)
    return qf, v, a
