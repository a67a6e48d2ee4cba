# %% [markdown]
# # 1. The D-H model and its frames
#
# This notebook builds the tutorial's 4-DOF SCARA from its robot file and shows what the
# derivation makes of it: the Denavit-Hartenberg table, each link's transform
# $T_{i-1,i}$ as a closed form, and the frames drawn at $q = 0$. It ends with the two mistakes
# of the tutorial's MATLAB code that this project does not copy.
#
# *Tutorial example 1 (sections 2.2, 2.3). Regenerate the stored outputs with
# `python -m scara_sym.notebooks 01`.*

# %%
import dataclasses

import numpy as np
import sympy as sp
from IPython.display import Image, Math, display

import scara_sym
from scara_sym.derive.kinematics import derive_kinematics, make_symbols
from scara_sym.derive.robot_file import read_robot
from scara_sym.display import dh_table
from scara_sym.notebooks import setup
from scara_sym.plots import plot_robot

figures = setup("nb01")  # numpy prints four fixed decimals; a temporary folder, removed when the kernel exits
robot = scara_sym.load()  # the committed generated code of the default robot: no derivation
robot

# %% [markdown]
# ## The robot file
#
# A robot is described by a TOML file: one `[[joint]]` table per joint with its D-H row, its
# type and limits, the inertial parameters of the link it moves and its motor. Fields are named,
# so the order of a parameter vector cannot be mixed up, and the file is validated when read
# (an error names the file, the joint, the field and the value). This is the default robot's file:

# %%
path = scara_sym.default_robot_file()
print(f"# {path.name}\n")
print(path.read_text())

# %% [markdown]
# `read_robot` turns the file into an immutable, validated `RobotSpec`, the one model every
# later stage reads; `robot.spec` is the same object for a loaded robot.

# %%
spec = read_robot(path)
assert spec == dataclasses.replace(robot.spec, source=spec.source)
print(spec.name, spec.convention, spec.joint_types, "gravity", spec.gravity)
for j in spec.joints:
    print(f"  {j.name}: {j.type:9}  alpha={j.alpha:g}  a={j.a:g}  d={j.d:g}  theta={j.theta:g}  "
          f"qlim={j.qlim[0]:.4g}..{j.qlim[1]:.4g}  mass={j.mass:g} kg")

# %% [markdown]
# ## The D-H table
#
# The modified (Craig) convention places frame $i$ on joint $i$'s axis. The row of joint $i$
# holds $\alpha_{i-1}, a_{i-1}$ (twist and length of the common normal from axis $i-1$) and
# $d_i, \theta_i$ (offset and angle along and about axis $i$). For a revolute joint
# $\theta_i = q_i$ is the variable, for the prismatic joint 3 it is $d_3 = q_3$.
# The table as the toolbox's `SerialLink.display()` prints it:

# %%
print(dh_table(robot))

# %% [markdown]
# ## Each link transform in closed form
#
# In the modified convention the transform from frame $i-1$ to frame $i$ is the product of four
# elementary motions,
#
# $$T_{i-1,i} = R_x(\alpha_{i-1})\, T_x(a_{i-1})\, R_z(\theta_i)\, T_z(d_i).$$
#
# The derivation's first stage (`derive.kinematics.derive_kinematics`) builds them with sympy.
# Lengths that are not zero stay symbols ($a_1$, $a_2$, $d_1$, $d_4$) so the closed forms read
# like a textbook; their numbers are kept beside them (`sym.consts`) and substituted only when
# code is written. Factors that are the identity (zero twists, zero lengths) are left out:
# `kin.steps[i]` lists the factors that remain.

# %%
sym = make_symbols(spec)
kin = derive_kinematics(spec, sym)
print("lengths kept as symbols:", {str(s): v for s, v in sym.consts.items()})

elementary = {"Rx": lambda v: sp.Matrix([[1, 0, 0, 0], [0, sp.cos(v), -sp.sin(v), 0], [0, sp.sin(v), sp.cos(v), 0], [0, 0, 0, 1]]),
              "Rz": lambda v: sp.Matrix([[sp.cos(v), -sp.sin(v), 0, 0], [sp.sin(v), sp.cos(v), 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]),
              "Tx": lambda v: sp.Matrix([[1, 0, 0, v], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]),
              "Tz": lambda v: sp.Matrix([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, v], [0, 0, 0, 1]])}
names = {"Rx": "R_x", "Rz": "R_z", "Tx": "T_x", "Tz": "T_z"}
for i, steps in enumerate(kin.steps):
    T = sp.eye(4)
    for kind, value in steps:
        T = T * elementary[kind](value)
    factors = r"\,".join(f"{names[k]}({sp.latex(v)})" for k, v in steps)
    display(Math(rf"T_{{{i}{i + 1}}} = {factors} = {sp.latex(T)}"))

# %% [markdown]
# The derivation's frames $T_{0i} = T_{01} \cdots T_{i-1,i}$ (`kin.frames`) are these products,
# simplified by folding angle sums ($\cos q_1 \cos q_2 - \sin q_1 \sin q_2 \to \cos(q_1 + q_2)$).
# They are checked here against the product of the matrices above, and against the generated
# `link_frames` Function at a random configuration:

# %%
rng = np.random.default_rng(1)
q = rng.uniform(robot.qlim[:, 0], robot.qlim[:, 1])
values = {**dict(zip(sym.q, q)), **sym.consts}
generated = robot.link_frames(q)  # (n + 1, 4, 4): frames 0..4 in the world
for i in range(spec.n + 1):
    symbolic = np.array(kin.frames[i].subs(values), dtype=float)
    print(f"frame {i}: |T_0{i}(sympy) - link_frames(q)[{i}]| = {np.abs(symbolic - generated[i]).max():.1e}")

# %% [markdown]
# ## The frames at $q = 0$
#
# With every joint at zero the arm is stretched along the base $x$ axis: joint 1's frame sits at
# the base height $d_1 = 0.3$ m, joint 2's at $x = a_1 = 0.25$ m, joints 3 and 4 at
# $x = a_1 + a_2 = 0.45$ m, and the tool at $z = d_1 + q_3 + d_4 = 0.4$ m. All joint axes are
# vertical ($z_i$ parallel to $z_0$): that is what makes a SCARA.

# %%
F = robot.link_frames(np.zeros(4))
for i, T in enumerate(F):
    print(f"frame {i}: origin {T[:3, 3]}  z axis {T[:3, 2]}")
plot_robot(robot, np.zeros(4), path=figures / "robot_q0.png", frames=True, title="scara_tutorial at q = 0, frames 0..4")
display(Image(filename=figures / "robot_q0.png"))

# %% [markdown]
# ## Where the tutorial's code is wrong
#
# ### 1. The order of the `Link` vector
#
# The tutorial writes `Link([0, 0, 0.3, 0, 0], 'modified')` and comments the vector as
# `[alpha a d theta sigma]`. The toolbox reads that form as `[theta d a alpha sigma]`, so the
# code does not build the robot of its own table. Read the toolbox's way, the four vectors
# `[0 0 0.3 0 0]`, `[0 0.25 0 0 0]`, `[0 0.2 0 0 1]`, `[0 0 0.1 0 0]` give $a_0 = 0.3$,
# $d_2 = 0.25$, $a_3 = 0.1$ and nothing else (the 0.2 lands in $d_3$, which the prismatic joint's
# variable replaces). Here is that robot, derived by the same stage:

# %%
joints = list(spec.joints)
as_toolbox_reads = [dataclasses.replace(joints[0], a=0.3, d=0.0), dataclasses.replace(joints[1], a=0.0, d=0.25),
                    dataclasses.replace(joints[2], a=0.0), dataclasses.replace(joints[3], a=0.1, d=0.0)]
wrong = dataclasses.replace(spec, joints=tuple(as_toolbox_reads))
kin_wrong = derive_kinematics(wrong, make_symbols(wrong))
display(Math(r"T_\text{toolbox's reading} = " + sp.latex(kin_wrong.tool_pose)))
display(Math(r"T_\text{table} = " + sp.latex(kin.tool_pose)))

# %% [markdown]
# The toolbox's reading moves joint 1's axis 0.3 m off the base, puts joint 2 on the same axis
# as joint 1 ($q_1$ and $q_2$ appear only as $q_1 + q_2$: one of them is redundant) and leaves a
# single 0.1 m arm. Its Jacobian has rank 3 everywhere instead of 4:

# %%
J_wrong = kin_wrong.jacobian
print("rank of J, toolbox's reading:", J_wrong.rank(), "   rank of J, the table's robot:", kin.jacobian.rank())

# %% [markdown]
# The robot file has named fields (`alpha`, `a`, `d`, `theta`), so this mix-up cannot happen.
#
# ### 2. The sign of gravity
#
# The tutorial sets `scara_robot_dyn.gravity = [0, 0, -9.81]`. In the MATLAB toolbox that
# property is the *base acceleration* that stands in for gravity (its default `[0 0 9.81]`
# means gravity pointing down), so the tutorial's line turns gravity upward. In this project
# `gravity` is the physical acceleration of gravity: `[0, 0, -9.81]` points down.
#
# The vertical joint 3 shows the difference: holding links 3 and 4 (1.1 kg) needs an upward
# force $G_3 = (m_3 + m_4)\,g = 10.79$ N. With the flipped sign the model would say $-10.79$ N.

# %%
q0 = np.zeros(4)
print("gravity", robot.spec.gravity, "-> G(q) =", robot.gravity_torque(q0), "[N m, N m, N, N m]")
flipped = robot.with_params(gz=+9.81, label="gravity flipped as in the tutorial")
print("gravity (0, 0, +9.81) -> G(q) =", flipped.gravity_torque(q0))
