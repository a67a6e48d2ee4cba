# %% [markdown]
# # 11. Your own robot
#
# Everything in notebooks 1 to 10 works for any serial chain of revolute and prismatic joints,
# in modified or standard D-H. This notebook writes two robot files, a 3-joint elbow arm and the
# tutorial's SCARA carrying a payload, lets `scara_sym.load(path)` derive them, and compares them
# with the default robot. It ends with what needs no derivation at all: new parameters and
# payloads through the parametric Functions (`with_params`, `with_payload`).
#
# *Regenerate with `python -m scara_sym.notebooks 11`.*

# %%
import os

import numpy as np
from IPython.display import Markdown, display

import scara_sym
from scara_sym.display import dh_table
from scara_sym.notebooks import setup
from scara_sym.trajectory import quintic

default = scara_sym.load()
work = setup("nb11")  # numpy prints four fixed decimals; a temporary folder, removed when the kernel exits
# load(path) caches each derivation by the file's content hash (in ~/.cache/scara_sym); a private
# cache makes this notebook derive afresh every time it runs
os.environ["SCARA_SYM_CACHE"] = str(work / "cache")


def load_logged(path):
    """scara_sym.load(path), printing the derivation's progress (temporary paths shortened)."""
    log = []
    robot = scara_sym.load(path, progress=log.append)
    for message in log:
        print("  [derive]", message.replace(str(work), "<tmp>"))
    return robot


# %% [markdown]
# ## A 3-joint elbow arm
#
# A waist about the vertical, then shoulder and elbow about horizontal axes: standard D-H, with a
# twist $\alpha_1 = \pi/2$ between the waist and the shoulder. Joint limits, masses, centres of
# mass and inertias as a designer would enter them; the waist and shoulder have motors, the
# elbow none (the motor table is optional):

# %%
arm_file = work / "arm3.toml"
arm_file.write_text('''\
name = "arm3"
description = "A 3-joint elbow arm (RRR), standard D-H"
convention = "standard"
gravity = [0.0, 0.0, -9.81]

[[joint]]
name = "waist"
type = "revolute"
alpha = 1.5707963267948966     # pi/2: the shoulder axis is horizontal
a = 0.0
d = 0.4
qlim = [-3.141592653589793, 3.141592653589793]
mass = 3.0
com = [0.0, -0.1, 0.0]
inertia = [0.02, 0.01, 0.02, 0.0, 0.0, 0.0]
motor = { Jm = 0.0002, G = 80.0, B = 0.0005 }

[[joint]]
name = "shoulder"
type = "revolute"
alpha = 0.0
a = 0.3
d = 0.0
qlim = [-1.5707963267948966, 1.5707963267948966]
mass = 2.0
com = [-0.15, 0.0, 0.0]
inertia = [0.002, 0.02, 0.02, 0.0, 0.0, 0.0]
motor = { Jm = 0.0002, G = 80.0, B = 0.0005 }

[[joint]]
name = "elbow"
type = "revolute"
alpha = 0.0
a = 0.25
d = 0.0
qlim = [-2.6, 2.6]
mass = 1.0
com = [-0.125, 0.0, 0.0]
inertia = [0.001, 0.006, 0.006, 0.0, 0.0, 0.0]
''')
arm = load_logged(arm_file)
print(arm)
print(dh_table(arm))

# %% [markdown]
# The derivation wrote a generated folder like `generated/scara_tutorial`, with its own
# `equations.md`. The arm's tool pose and the diagonal of its mass matrix:

# %%
eq = (arm.folder / "equations.md").read_text()
display(Markdown(eq[eq.index("## Tool pose"):eq.index("## Geometric Jacobian")]))
mass = eq[eq.index("## Mass matrix"):eq.index("Parameter groups")]
display(Markdown("\n".join(line for line in mass.splitlines()
                           if line.startswith(("$$M_{11}", "$$M_{22}", "$$M_{33}")) or line.startswith("##"))))

# %% [markdown]
# It is not a SCARA, so there is no closed-form IK: `robot.ik` falls back on the numerical
# solver (position only, three joints for three coordinates) and says when it does not converge.
# Its identities hold as for the SCARA, and its gravity torque is no longer zero on the
# revolute joints:

# %%
q = np.array([0.3, 0.5, -0.8])
T = arm.fk(q)
print("has a closed-form IK:", arm.has_closed_form_ik)
print("tool position", T[:3, 3], "-> ik:", arm.ik(T, q_ref=[0.0, 0.3, -0.5]))
try:
    far = np.eye(4)
    far[:3, 3] = [1.0, 0.0, 0.4]
    arm.ik(far, q_ref=[0.0, 0.3, -0.5])
except scara_sym.UnreachableError as e:
    print("out of reach:", e)
rng = np.random.default_rng(9)
Q = rng.uniform(arm.qlim[:, 0], arm.qlim[:, 1], size=(2000, 3))
QD, QDD = rng.standard_normal((2000, 3)), rng.standard_normal((2000, 3))
print("M positive definite everywhere:", bool((np.linalg.eigvalsh(arm.mass_matrix(Q)) > 0).all()))
print(f"forward dynamics inverts inverse dynamics: "
      f"{np.abs(arm.forward_dynamics(Q, QD, arm.inverse_dynamics(Q, QD, QDD)) - QDD).max():.1e}")
print("G(q) at q = [0.3, 0.5, -0.8]:", arm.gravity_torque(q), "N m")

# %% [markdown]
# ## The tutorial's SCARA with a payload, as a robot file
#
# A 0.5 kg payload with its centre of mass 2 cm along the tool's $z$ axis, $(0, 0, 0.02)$ m in
# the tool frame, and its own inertia $10^{-4}$ kg m$^2$ about each axis. Merged
# into link 4 (the tool frame is link 4's frame for this robot) by the parallel-axis theorem,
#
# $$m = m_4 + m_p,\quad c = \frac{m_4 c_4 + m_p c_p}{m},\quad
# I = \sum_k I_k + m_k\left(|d_k|^2 E - d_k d_k^T\right),\ d_k = c_k - c,$$
#
# link 4 becomes 0.8 kg; the rest of the file is the default robot's:

# %%
m4, c4, I4 = 0.3, np.array([0.0, 0.0, 0.05]), np.diag([0.001, 0.001, 0.0005])
mp, cp, Ip = 0.5, np.array([0.0, 0.0, 0.02]), np.diag([1e-4, 1e-4, 1e-4])
m = m4 + mp
c = (m4 * c4 + mp * cp) / m
I = sum(Ik + mk * ((ck - c) @ (ck - c) * np.eye(3) - np.outer(ck - c, ck - c)) for mk, ck, Ik in ((m4, c4, I4), (mp, cp, Ip)))
print(f"merged link 4: m = {m} kg, com = {c} m, inertia diagonal {np.diag(I)} kg m^2")

text = scara_sym.default_robot_file().read_text()
link4 = text.index('name = "q4"')
old = ('mass = 0.3\ncom = [0.0, 0.0, 0.05]\ninertia = [0.001, 0.001, 0.0005, 0.0, 0.0, 0.0]')
new = (f"mass = {float(m)!r}\ncom = [0.0, 0.0, {float(c[2])!r}]\n"
       f"inertia = [{float(I[0, 0])!r}, {float(I[1, 1])!r}, {float(I[2, 2])!r}, 0.0, 0.0, 0.0]   # link 4 with a 0.5 kg payload")
assert text.count(old) == 1 and text.index(old) > link4
payload_file = work / "scara_payload.toml"
payload_file.write_text(text.replace(old, new).replace('name = "scara_tutorial"', 'name = "scara_payload"'))
carrying = load_logged(payload_file)

# %% [markdown]
# Compared with the default robot along the tutorial's quintic (example 6): the prismatic joint
# now lifts 1.6 kg (15.70 N), and the arm's own inertia grows by a fifth; the revolute joints'
# torques barely change, since the motors' rotor inertia and friction make most of them
# (notebook 7):

# %%
t = np.arange(101) * 0.05
qt, qdt, qddt = quintic([0, 0, 0, 0], [np.pi / 2, -np.pi / 4, 0.1, np.pi / 2], t)
for label, r in (("default", default), ("payload 0.5 kg", carrying)):
    peaks = np.abs(r.inverse_dynamics(qt, qdt, qddt)).max(axis=0)
    print(f"{label:<15} G(0) = {r.gravity_torque(np.zeros(4))}  peak |tau| = {peaks}")
print("rigid-body M(0), default:\n", default.without_motors().mass_matrix(np.zeros(4)))
print("rigid-body M(0), with payload:\n", carrying.without_motors().mass_matrix(np.zeros(4)))

# %% [markdown]
# ## No derivation needed: `with_payload` and `with_params`
#
# Every parameter stayed a symbol while deriving, so the parametric Functions take a new
# parameter vector. `robot.with_payload` merges a payload into the last link exactly as above
# and gives the same robot, to rounding, without a new derivation:

# %%
quick = default.with_payload(0.5, com=(0.0, 0.0, 0.02), inertia=(1e-4, 1e-4, 1e-4, 0.0, 0.0, 0.0))
print(quick)
X = rng.uniform(default.qlim[:, 0], default.qlim[:, 1], size=(1000, 4))
XD, XDD = rng.standard_normal((1000, 4)), rng.standard_normal((1000, 4))
print("max |tau(with_payload) - tau(derived file)| over 1000 random states:",
      f"{np.abs(quick.inverse_dynamics(X, XD, XDD) - carrying.inverse_dynamics(X, XD, XDD)).max():.1e}")

# %% [markdown]
# `with_params` changes any named entry of the parameter vector (`robot.param_names`). Moving
# link 4's centre of mass off its axis ($r_{4x} = 2$ cm) brings in the terms that were zero
# before: $M$ now depends on $q_4$ as well as $q_2$ (notebook 6's general form), and
# $\partial M / \partial q_4 \ne 0$:

# %%
offset = default.with_params(rx_4=0.02)
q_a, q_b = np.array([0.0, 0.5, 0.1, 0.0]), np.array([0.0, 0.5, 0.1, 1.5])
print("default M(q4 = 0) - M(q4 = 1.5):\n", default.mass_matrix(q_a) - default.mass_matrix(q_b))
print("rx_4 = 0.02: M(q4 = 0) - M(q4 = 1.5):\n", offset.mass_matrix(q_a) - offset.mass_matrix(q_b))

# %% [markdown]
# ## From a URDF
#
# A robot that comes as URDF loads the same way: `scara_sym.load("arm.urdf", base=..., tip=...)`
# takes the serial chain from the base link to the tip link and writes it as a robot file in
# general joint frames (each joint's `origin = { xyz, rpy }` and `axis`, URDF's meaning), then
# derives it. Here a double pendulum, written as URDF: joint 1 about y, joint 2 without an `<axis>`
# (URDF's default, x). Its closed-form $M$ with the file's numbers:

# %%
import sympy as sp

from scara_sym import urdf
from scara_sym.derive.pipeline import derive

pendulum_urdf = work / "pendulum2.urdf"
pendulum_urdf.write_text("""<robot name="pendulum2">
  <link name="world"/>
  <joint name="shoulder" type="revolute">
    <parent link="world"/> <child link="upper"/> <origin xyz="0 0 1.0"/> <axis xyz="0 1 0"/>
    <limit lower="-3.14" upper="3.14" effort="30" velocity="5"/>
  </joint>
  <link name="upper"><inertial><origin xyz="0 0 -0.25"/><mass value="1.0"/>
    <inertia ixx="0.0210" iyy="0.0210" izz="0.0005" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="elbow" type="revolute">
    <parent link="upper"/> <child link="lower"/> <origin xyz="0 0 -0.5"/>
    <limit lower="-3.14" upper="3.14" effort="20" velocity="5"/>
  </joint>
  <link name="lower"><inertial><origin xyz="0 0 -0.2"/><mass value="0.7"/>
    <inertia ixx="0.0094" iyy="0.0094" izz="0.0003" ixy="0" ixz="0" iyz="0"/></inertial></link>
</robot>
""")
pendulum = scara_sym.load(pendulum_urdf, progress=lambda m: None)
print(pendulum)
spec = pendulum.spec
d = derive(spec, (pendulum.folder / "robot.toml").read_bytes(), progress=lambda m: None, check=False)
numbers = {**dict(zip(d.sym.params, spec.params())), **d.sym.consts}
M = d.dyn.M.xreplace(d.dyn.groups.substitution()).xreplace(numbers)
M = M.applyfunc(lambda e: sp.nsimplify(sp.expand(e), tolerance=1e-12, rational=True))
display(Markdown(f"$$M(q) = {sp.latex(M)}$$"))
q = np.array([0.3, -0.8])
print("M(q) numerically, from the generated Functions:\n", pendulum.mass_matrix(q))
print("the closed form at the same q:\n", np.array(M.subs(dict(zip(d.sym.q, q))), dtype=float))
