"""The derivation: robot file -> sympy closed forms -> CasADi Functions -> generated/<robot>/.

Stages, each a module named after what it produces: kinematics (frames, tool pose, Jacobian),
dynamics (M, C, G, F, energies, over canonical's TrigRing), inverse_kinematics (the SCARA
family's closed form), then pipeline (stages, checks, writers: python_writer, c_writer,
equations). It reads the model from scara_sym.spec and raises scara_sym.errors; nothing of the
runtime above them.
"""
