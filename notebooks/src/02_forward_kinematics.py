# %% [markdown]
# # 2. Forward kinematics
#
# The tool pose is the product of the link transforms of notebook 1,
#
# $$T(q) = \text{base}\; T_{01}(q_1)\, T_{12}(q_2)\, T_{23}(q_3)\, T_{34}(q_4)\; \text{tool},$$
#
# (base and tool are the identity for this robot). This notebook forms the product symbolically,
# simplifies it, reads the SCARA's geometry off the result, and checks the generated `fk`
# Function against it, first on the tutorial's example 2, then on many random configurations.
#
# *Tutorial example 2 (section 3.1). Regenerate with `python -m scara_sym.notebooks 02`.*

# %%
import numpy as np
import sympy as sp
from IPython.display import Math, display

import scara_sym
from scara_sym.derive.kinematics import derive_kinematics, make_symbols, tidy
from scara_sym.derive.robot_file import read_robot
from scara_sym.notebooks import setup
from scara_sym.transforms import transl, zyz_angles

setup()  # numpy prints four fixed decimals
robot = scara_sym.load()
spec = read_robot(scara_sym.default_robot_file())
sym = make_symbols(spec)
kin = derive_kinematics(spec, sym)
q1, q2, q3, q4 = sym.q

# %% [markdown]
# ## The product, before and after simplification
#
# Multiplying the four matrices as they are gives products of sines and cosines of the
# separate joint angles:

# %%
mats = {"Rx": lambda v: sp.Matrix([[1, 0, 0, 0], [0, sp.cos(v), -sp.sin(v), 0], [0, sp.sin(v), sp.cos(v), 0], [0, 0, 0, 1]]),
        "Rz": lambda v: sp.Matrix([[sp.cos(v), -sp.sin(v), 0, 0], [sp.sin(v), sp.cos(v), 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]),
        "Tx": lambda v: sp.Matrix([[1, 0, 0, v], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]),
        "Tz": lambda v: sp.Matrix([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, v], [0, 0, 0, 1]])}
T_raw = sp.eye(4)
for steps in kin.steps:
    for kind, value in steps:
        T_raw = T_raw * mats[kind](value)
T_raw = T_raw.applyfunc(sp.expand)
display(Math(r"T_{01}T_{12}T_{23}T_{34} = " + sp.latex(T_raw)))

# %% [markdown]
# The derivation folds every sum of angle products back into the sine or cosine of an angle sum
# (`derive.kinematics.tidy`: expand, then sympy's `TR10i`, the angle-addition formulas read
# right to left); this is `kin.tool_pose`, the expression behind the generated `fk`:

# %%
display(Math(r"T(q) = " + sp.latex(kin.tool_pose)))
assert (kin.tool_pose - T_raw.applyfunc(tidy)).applyfunc(sp.simplify) == sp.zeros(4, 4)

# %% [markdown]
# Read off the closed form, the SCARA's geometry is plain:
#
# $$x = a_1 \cos q_1 + a_2 \cos(q_1 + q_2), \qquad y = a_1 \sin q_1 + a_2 \sin(q_1 + q_2), \qquad
# z = d_1 + q_3 + d_4,$$
#
# the rotation is a pure rotation about the vertical by the yaw $\psi = q_1 + q_2 + q_4$, and the
# tool axis always points up: a planar two-link arm ($a_1$, $a_2$) carried at a height set by the
# prismatic joint alone.

# %%
x, y, z = kin.tool_pose[:3, 3]
psi = q1 + q2 + q4
Rz = sp.Matrix([[sp.cos(psi), -sp.sin(psi), 0], [sp.sin(psi), sp.cos(psi), 0], [0, 0, 1]])
assert kin.tool_pose[:3, :3] == Rz
display(Math(rf"x = {sp.latex(x)},\quad y = {sp.latex(y)},\quad z = {sp.latex(z)},\quad "
             rf"R = R_z(\psi),\ \psi = {sp.latex(psi)}"))

# %% [markdown]
# ## Example 2: $q = [\pi/4, -\pi/6, 0.1, \pi/3]$
#
# Substituting the exact angles gives the pose in closed form; with the lengths
# $a_1 = 0.25$, $a_2 = 0.2$, $d_1 = 0.3$, $d_4 = 0.1$ m it is the tutorial's position
# $[0.3700, 0.2285, 0.5000]$ m and yaw $\pi/4 - \pi/6 + \pi/3 = 5\pi/12$ (75 degrees).

# %%
q_exact = {q1: sp.pi / 4, q2: -sp.pi / 6, q3: sp.Rational(1, 10), q4: sp.pi / 3}
T_exact = kin.tool_pose.subs(q_exact)
display(Math(r"T\left(\tfrac{\pi}{4}, -\tfrac{\pi}{6}, \tfrac{1}{10}, \tfrac{\pi}{3}\right) = "
             + sp.latex(T_exact)))
T_sym = np.array(T_exact.subs(sym.consts).evalf(30), dtype=float)

q = np.array([np.pi / 4, -np.pi / 6, 0.1, np.pi / 3])
T = robot.fk(q)  # the generated Function, through numpy
print("generated fk(q) =\n", T)
print("position [x, y, z] =", transl(T), "m")
print("largest difference from the exact closed form:", f"{np.abs(T - T_sym).max():.1e}")
assert np.allclose(transl(T), [0.3700, 0.2285, 0.5000], atol=5e-5)

# %% [markdown]
# ### Orientation as ZYZ Euler angles
#
# The tutorial prints the orientation with `tr2rpy(T, 'zyz')`, which is roll-pitch-yaw, not ZYZ
# Euler angles. The toolbox's ZYZ angles are `tr2eul`, $R = R_z(\phi) R_y(\theta) R_z(\psi)$;
# a SCARA's tool axis is always vertical, so every pose is in the singular case $\theta = 0$,
# where `tr2eul` sets $\phi = 0$ and $\psi$ is the yaw:

# %%
phi, theta, psi = zyz_angles(T)
print(f"ZYZ [phi, theta, psi] = [{phi:.4f}, {theta:.4f}, {psi:.4f}] rad; "
      f"psi = {np.degrees(psi):.2f} deg = 5 pi / 12: {np.isclose(psi, 5 * np.pi / 12)}")

# %% [markdown]
# ## The generated Function against the closed form, everywhere
#
# `robot.fk` calls the CasADi Function `robot.functions["fk"]` written from `kin.tool_pose`.
# The same expression evaluated by sympy's `lambdify` (numpy) agrees with it to rounding at
# 2,000 random configurations within the joint limits, and the CasADi Function can be called
# directly as well:

# %%
print(robot.functions["fk"])
f = sp.lambdify([sym.q], kin.tool_pose.subs(sym.consts), "numpy")
rng = np.random.default_rng(2)
Q = rng.uniform(robot.qlim[:, 0], robot.qlim[:, 1], size=(2000, 4))
T_batch = robot.fk(Q)  # one call for the whole batch: (2000, 4, 4)
T_ref = np.stack([np.array(f(qk), dtype=float) for qk in Q])
print("batch shape", T_batch.shape, "; largest difference from lambdify:", f"{np.abs(T_batch - T_ref).max():.1e}")
print("casadi call, example 2, position:", np.array(robot.functions["fk"](q))[:3, 3])
