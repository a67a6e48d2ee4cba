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

The default cutoff follows the positions' own band: ten times the frequency below which 99.9 % of
the power of the detrended positions lies (the largest over the joints; FFT of q minus the line
through its end points, which removes most of the leakage of a log that is not periodic), clipped
to [0.5 Hz, rate / 10]. Differentiating twice amplifies noise as f^2 and the noise passing the filter
grows as fc^(5/2) in qdd, so a cutoff far above the motion's band only adds noise: for the 0.1-0.5 Hz
excitation of scara_sym.identify.excitation it is 4-5 Hz; with noise in qdd, least squares is biased
(errors in variables) toward smaller inertias, which a low cutoff keeps negligible.
Padding is odd (scipy's default), which continues a log that starts and ends at rest smoothly.
"""
from __future__ import annotations

import numpy as np
from scipy import signal

from ..checks import positive_number
from ..errors import InputError

__all__ = ["default_cutoff", "lowpass", "joint_derivatives", "ORDER", "BAND_FACTOR", "BAND_POWER"]

#: the Butterworth filter's order (each pass; forward-backward doubles the attenuation)
ORDER = 4


#: the default cutoff is BAND_FACTOR times the frequency holding BAND_POWER of the positions' power
BAND_FACTOR = 10.0
BAND_POWER = 0.999


def default_cutoff(rate: float, q=None) -> float:
    """The default cutoff [Hz] for positions q (N, n) at a sample rate [Hz] (see the module docstring);
    rate / 10 without q."""
    top = rate / 10.0
    if q is None:
        return top
    q = np.asarray(q, dtype=float).reshape(len(q), -1)
    N = q.shape[0]
    ramp = np.linspace(0.0, 1.0, N)[:, None]
    x = q - (q[:1] + ramp * (q[-1:] - q[:1]))
    P = np.abs(np.fft.rfft(x, axis=0)) ** 2
    f = np.fft.rfftfreq(N, 1.0 / rate)
    band = 0.0
    for j in range(P.shape[1]):
        c = np.cumsum(P[1:, j])
        if c.size and c[-1] > 0:
            band = max(band, float(f[1 + np.searchsorted(c, BAND_POWER * c[-1])]))
    return float(np.clip(BAND_FACTOR * band, min(0.5, top), top))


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
    fc = default_cutoff(rate, q if qd is None else qd) if cutoff is None else positive_number(cutoff, "cutoff", "joint_derivatives")
    qf = lowpass(q, rate, fc)
    if qd is None:
        v = lowpass(np.gradient(qf, h, axis=0), rate, fc)
    else:
        v = lowpass(qd, rate, fc)
    a = lowpass(np.gradient(v, h, axis=0), rate, fc)
    return qf, v, a
