"""Controllers for closed-loop simulation, each one a CasADi expression of the measured state.

    from scara_sym import control
    pd = control.PD(Kp=[80, 60, 50, 10], Kd=[15, 10, 8, 2], q_des=[0.785, 0.524, 0.05, 0])
    pdg = control.PDGravity(Kp, Kd, q_des)                          # PD + G(q)
    ct = control.ComputedTorque(None, Kp, Kd, (t, q_d, qd_d, qdd_d))  # on the plant's own model
    ct_bad = control.ComputedTorque(robot.with_params(m_4=0.6), Kp, Kd, (t, q_d, qd_d, qdd_d))
    pid = control.PID(Kp, Ki, Kd, q_des, integral_limit=0.5)
    real = control.Saturated(control.Discrete(control.Sensor(pd, counts=4096, q_noise=1e-4, seed=1),
                                              rate=500.0))          # motor limits, 500 Hz, encoders
    robot.simulate(real, q0, qd0, t_final=5.0, dt=1e-3)             # scara_sym.simulate.simulate

Sign conventions (every controller): a positive position error q_d - q gives a positive torque,
a positive velocity (at rest target) a negative one; torques act in the joint's positive
direction, as in tau = M qdd + C qd + G + F (docs/conventions.md).

The protocol. A controller is digital: `simulate` evaluates it at the plant's samples t_k = k dt
and holds its torque over each step (zero-order hold). `controller.build(ctx)` returns a `Law`:

* `function`: a casadi.Function (t, q, qd, z, w) -> (tau, z_next) on SX symbols, where z (nz,)
  is the controller's internal state (a PID integral, a held torque, a previous encoder
  reading) carried from one evaluation to the next, and w (nw,) the sample's row of exogenous
  inputs (reference samples, noise samples, sample-instant flags);
* `w`: the (K, nw) array of those inputs at the K evaluation times ctx.t, computed in numpy
  before the run (so a seeded noise sequence is an input, and the graph stays deterministic);
* `z0(q0, qd0)`: the internal state at the start.

Wrappers (Saturated, Discrete, Sensor) build their inner controller's Law and call its Function
inside their own, so any stack of them is one expression and the closed loop stays one CasADi
graph. References (q_d, qd_d, qdd_d) are sampled at the evaluation times in numpy (see
`Reference`): a constant target, samples with their times, or a Python function of t.
"""
from __future__ import annotations

from .base import Controller, Law, LoopContext
from .laws import (PD, PID, ComputedTorque, ConstantTorque, FunctionController, PDGravity,
                   as_controller)
from .reference import Reference
from .wrappers import Discrete, Saturated, Sensor, encoder_resolution

__all__ = ["Controller", "Law", "LoopContext", "Reference", "PD", "PDGravity", "ComputedTorque", "PID",
           "ConstantTorque", "FunctionController", "Saturated", "Discrete", "Sensor", "as_controller",
           "encoder_resolution"]
