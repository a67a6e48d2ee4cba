# %% [markdown]
# # 13. Identifying the robot's dynamic parameters
#
# Every torque this toolkit computes is as good as the masses, inertias and friction in the robot
# file, and the tutorial's are invented. On a real robot they are identified: run an exciting
# trajectory, log the joint positions and the motor torques, fit. The dynamics are linear in the
# standard parameters, $\tau = Y(q, \dot q, \ddot q)\,\pi$, and the torques determine exactly the
# base parameters $\pi_b = K \pi$ (derived in closed form, `robot.base_parameters`), so the fit is
# least squares on the base regressor $Y_b$:
#
# 1. **design the excitation**: a finite Fourier series per joint, at rest at both ends, optimised by
#    IPOPT for the condition number of the stacked $Y_b$ under the joint, speed and torque limits;
# 2. **measure**: here a simulated "true" robot, other than the file (heavier links, more friction,
#    a 1 kg payload), with torque noise and encoder quantisation;
# 3. **identify**: zero-phase filtered derivatives, weighted least squares, then the closest
#    physically consistent parameters with the file as prior, written as a robot file;
# 4. **validate** on a new trajectory: the identified robot predicts the true robot's torques, the
#    nominal file does not.
#
# The same loop from the command line: `scara-sym excite`, then `scara-sym identify` (README).
#
# *Regenerate with `python -m scara_sym.notebooks 13`.*

# %%
import re

import numpy as np
from IPython.display import Image, display

import scara_sym
from scara_sym import identify
from scara_sym.notebooks import setup
from scara_sym.plots import plot_joint_trajectory
from scara_sym.plots.identify import plot_identification

folder = setup("nb13")  # numpy prints four fixed decimals; a temporary folder, removed when the kernel exits
robot = scara_sym.load()
bp = robot.base_parameters
print(f"{robot.name}: {len(bp.standard_names)} standard parameters, {len(bp)} base parameters")
print(bp.table())

# %% [markdown]
# ## 1. The excitation
#
# Five harmonics of 0.1 Hz per joint over 10 s, within 90 % of every limit of the robot file.
# The figure reported is the condition number of the stacked base regressor (columns scaled to
# unit norm) over the 5001 samples, beside that of the random Fourier series the optimiser
# starts from.

# %%
exc = robot.excitation(duration=10.0, harmonics=5, rate=500.0, max_iter=40)
print(re.sub(r" \(\d+\.\d+ s\)", "", exc.summary()))  # without the wall-clock time
display(Image(filename=str(plot_joint_trajectory(exc.t, exc.q, exc.qd, exc.qdd, robot, folder / "exc.png",
                                                 title="Excitation trajectory"))))

# %% [markdown]
# ## 2. The "measurements"
#
# The true robot: masses +15 %, the forearm's centre of mass moved, viscous friction 1.6 times the
# file's, Coulomb friction the file does not have, and a 1 kg payload 3 cm below the flange. Torque
# noise of 1 % of each joint's peak torque; positions quantised by a 16-bit encoder on the link.

# %%
p = robot.params.copy()
names = robot.param_names
for key, value in {"m_1": 2.3, "m_2": 1.7, "m_3": 0.9, "m_4": 0.35, "rx_2": 0.14}.items():
    p[names.index(key)] = value
for j in range(1, robot.n + 1):
    p[names.index(f"B_{j}")] *= 1.6
    p[names.index(f"Tc_pos_{j}")] = 0.02 / j
    p[names.index(f"Tc_neg_{j}")] = -0.015 / j
true = robot.with_params(p).with_payload(1.0, (0.0, 0.0, 0.03), (1e-3, 1e-3, 5e-4, 0.0, 0.0, 0.0))

rng = np.random.default_rng(12)
quantum = 2 * np.pi / 2 ** 16


def measured(q, qd, qdd):
    """Encoder positions and noisy torques of the true robot along (q, qd, qdd)."""
    tau = true.inverse_dynamics(q, qd, qdd)
    noise = 0.01 * np.abs(tau).max(axis=0)
    return np.round(q / quantum) * quantum, tau + noise * rng.standard_normal(tau.shape)


q_meas, tau_meas = measured(exc.q, exc.qd, exc.qdd)
identify.write_log(folder / "DATA.csv", exc.t, q_meas, tau=tau_meas)  # t, q1..q4, tau1..tau4
print((folder / "DATA.csv").read_text().splitlines()[0])

# %% [markdown]
# ## 3. Identification
#
# `robot.identify` reads the log, estimates $\dot q, \ddot q$ (Butterworth low-pass forward and
# backward, so without lag, then differences), solves weighted least squares (the noise variance of
# each joint estimated from the residuals; samples near zero speed left out of the Coulomb
# friction's rows), and projects the estimate onto the physically consistent set (positive
# definite pseudo-inertia of every link, friction and rotor inertia $\ge 0$) in the estimate's own
# metric, with the robot file as the prior for what the torques cannot see.

# %%
ident = robot.identify(folder / "DATA.csv")
print(identify.report_text(ident).replace(str(folder) + "/", ""))
ident.write(folder / "IDENTIFIED.toml")
truth = bp.values(true.standard_parameters())
z = (ident.estimate.values - truth) / ident.estimate.std
print(f"estimate - truth, in standard deviations: largest |z| = {np.abs(z).max():.2f}")

# %% [markdown]
# ## 4. Validation on a new trajectory
#
# Another Fourier series (the optimiser's random start, other coefficients). The true robot's
# noise-free torques against the predictions of the identified robot file and of the nominal one.

# %%
q_v, qd_v, qdd_v = identify.fourier(exc.t, *exc.random, exc.base_frequency)
tau_true = true.inverse_dynamics(q_v, qd_v, qdd_v)
identified = robot.with_params(list(scara_sym.spec.read_robot(folder / "IDENTIFIED.toml").params()))
rel = {}
for label, model in (("identified file", identified), ("nominal file", robot)):
    _, rel[label] = identify.torque_errors(model.inverse_dynamics(q_v, qd_v, qdd_v), tau_true)
    print(f"{label:>16}: relative RMS torque error per joint " + ", ".join(f"{100 * x:6.2f} %" for x in rel[label]))
assert np.all(rel["identified file"] < 0.03) and np.all(rel["nominal file"] > 0.1)

q_vm, tau_vm = measured(q_v, qd_v, qdd_v)
identify.write_log(folder / "VAL.csv", exc.t, q_vm, tau=tau_vm)
ident = robot.identify(folder / "DATA.csv", validate=folder / "VAL.csv")
display(Image(filename=str(plot_identification(ident, folder / "torques.png"))))

# %% [markdown]
# The identified file predicts the true robot's torques on a trajectory it was not fitted on to a
# fraction of a percent, where the nominal file is off by tens of percent (the payload and the
# friction it does not know). On the measured validation log the remaining error is the 1 % noise.
