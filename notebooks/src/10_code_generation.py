# %% [markdown]
# # 10. Code generation: what `generated/` holds and how to call it
#
# The derivation ends by writing one folder per robot, `generated/<robot>/`. Nothing downstream
# re-derives a formula: the runtime, the C code and the equations for people all come from the
# same CasADi Functions, built from the closed forms of notebooks 2 to 6. This notebook opens
# the default robot's folder: the manifest, the generated Python module, the C source, calling
# that C through CasADi, the embedded C with its self-test, composing the Functions, and
# `equations.md`.
#
# *Regenerate with `python -m scara_sym.notebooks 10`; the folder itself with `scara-sym derive`.*

# %%
import json
import os
import shutil
import subprocess
import tempfile
from pathlib import Path

import casadi as ca
import numpy as np
from IPython.display import Markdown, display

import scara_sym
from scara_sym.notebooks import setup

setup()  # numpy prints four fixed decimals
robot = scara_sym.load()
folder = robot.folder  # the committed generated/scara_tutorial
for f in sorted(folder.iterdir()):
    if f.is_file():
        print(f"{f.name:<34} {f.stat().st_size:>8} bytes")

# %% [markdown]
# | file | what it is |
# |---|---|
# | `robot.toml` | the exact bytes of the robot file it was derived from |
# | `scara_tutorial.py` | an importable module that rebuilds every Function with casadi alone (no sympy) |
# | `scara_tutorial.c`, `.h` | CasADi's C code of every Function, numeric and parametric (`_p`) |
# | `scara_tutorial_embedded.c`, `.h` | the same numeric Functions for embedded use: prefixed, re-entrant, typed calls with shapes and units documented, work sizes as constants |
# | `scara_tutorial_selftest.c`, `_test_vectors.h`, `_test_vectors.json` | a self-test of the embedded C on a target, against values the derivation computed in Python |
# | `scara_tutorial_example.c` | a small `main` that calls a few of the embedded functions |
# | `equations.md` | the closed forms in LaTeX, for people |
# | `manifest.json` | hashes of all of the above, tool versions, instruction counts |
#
# ## The manifest
#
# `scara_sym.load()` refuses a folder whose files do not match the manifest's hashes (an edited
# or half-written folder). The instruction counts measure the arithmetic of each Function,
# with the robot's numbers folded in and, for the parametric variants, with the parameter
# vector $p$ as an input:

# %%
manifest = json.loads((folder / "manifest.json").read_text())
print("robot:", manifest["robot"], manifest["joint_types"], "| regenerate with:", manifest["regenerate"])
print("tools:", manifest["tools"], "| parameter groups:", manifest["parameter_groups"])
print(f"\n{'Function':<18} {'instructions':>12} {'parametric':>11}")
for name in sorted(manifest["instructions"]):
    print(f"{name:<18} {manifest['instructions'][name]:>12} {manifest['instructions_parametric'][name]:>11}")

# %% [markdown]
# The whole inverse dynamics of the SCARA, $M\ddot q + C\dot q + G + F$, is 71 operations: the
# closed form with the zero parameters folded away. With every parameter free it is 522.
#
# ## The generated Python module
#
# It starts with the robot's facts and parameter vector, defines the parameter groups $k_j$ as
# functions of $p$, then one builder per Function. Its first lines, and the mass matrix:

# %%
source = (folder / f"{robot.name}.py").read_text().splitlines()
print("\n".join(source[:16]))
print("    ...")
start = next(i for i, line in enumerate(source) if line.startswith("def _mass_matrix"))
end = next(i for i in range(start + 1, len(source)) if source[i].startswith("def "))
print("\n".join(source[start:end]).rstrip())

# %% [markdown]
# `robot.functions` holds those Functions with the numbers in (`robot.parametric_functions`
# with $p$ as the last input). Each is an ordinary `casadi.Function`, named inputs and outputs:

# %%
for name, f in sorted(robot.functions.items()):
    print(f)
print(robot.parametric_functions["inverse_dynamics"])

# %% [markdown]
# ## The C code
#
# `scara_tutorial.c` is CasADi's code generation of every Function: self-contained C89, no
# dependency, each function with CasADi's calling convention
# `int f(const double** arg, double** res, casadi_int* iw, double* w, int mem)` plus helpers that
# describe its inputs and outputs. The header's first declarations:

# %%
header = (folder / f"{robot.name}.h").read_text().splitlines()
first = next(i for i, line in enumerate(header) if line.startswith("int fk("))
print("\n".join(header[first:first + 18]))
exported = [line.split("(")[0].split()[-1] for line in header if line.startswith("int ") and "(const casadi_real** arg" in line]
print(f"\n{len(exported)} Functions in the C file:", ", ".join(exported))

# %% [markdown]
# A controller can compile this file with its own code. Here it is compiled into a shared
# library and loaded back with `casadi.external`, which calls the C through the same Function
# interface; the results equal the runtime's:

# %%
cc = os.environ.get("CC") or shutil.which("cc") or shutil.which("gcc")
if cc is None:
    print("no C compiler on this machine: skipping the compilation")
else:
    scratch = tempfile.TemporaryDirectory(prefix="scara_sym_nb10_")  # removed when the kernel exits
    build = Path(scratch.name)
    lib = build / f"{robot.name}.so"
    subprocess.run([cc, "-O2", "-shared", "-fPIC", "-o", str(lib), str(folder / f"{robot.name}.c"), "-lm"], check=True)
    M_c = ca.external("mass_matrix", str(lib))
    tau_c = ca.external("inverse_dynamics", str(lib))
    print(M_c)
    q = np.array([0.3, -1.2, 0.1, 0.5])
    qd, qdd = np.array([0.5, -0.2, 0.05, 1.0]), np.array([1.0, 2.0, -0.5, 0.0])
    print("M from the C library:\n", np.array(M_c(q)))
    print("max |M_C - robot.mass_matrix| =", np.abs(np.array(M_c(q)) - robot.mass_matrix(q)).max())
    print("max |tau_C - robot.inverse_dynamics| =",
          np.abs(np.array(tau_c(q, qd, qdd)).ravel() - robot.inverse_dynamics(q, qd, qdd)).max())

# %% [markdown]
# The runtime does the same behind the methods: `robot.backend` says how the Functions are
# evaluated. With a C compiler, each Function is compiled on its first call (together with a
# mapped variant for batches) and cached by content hash; without one, CasADi's interpreter runs
# them (`SCARA_SYM_BACKEND=interpreted` forces that).

# %%
print(robot.backend.replace(str(Path.home()), "~"))

# %% [markdown]
# ## The embedded C
#
# For a controller's firmware, `scara_tutorial_embedded.h` wraps each numeric Function in a typed
# call, `scara_tutorial_<name>_eval(inputs..., outputs...)`: no allocation, no mutable static
# state, every array flat and column-major, shapes and units in the comment above it. The
# inverse dynamics, for instance:

# %%
emb = (folder / f"{robot.name}_embedded.h").read_text().splitlines()
first = next(i for i, line in enumerate(emb) if line.startswith(f"/* ---- {robot.name}_inverse_dynamics "))
last = next(i for i in range(first, len(emb)) if emb[i].startswith(f"int {robot.name}_inverse_dynamics_eval("))
print("\n".join(emb[first:last + 1]))

# %% [markdown]
# The self-test is the check to run on a new target (another compiler, a single-precision FPU):
# it calls every function on the states of `scara_tutorial_test_vectors.h` and compares with the
# values the derivation computed in Python. The example `main` prints a few results, which
# agree with the runtime's:

# %%
if cc is None:
    print("no C compiler on this machine: skipping the compilation")
else:
    for prog in ("selftest", "example"):
        exe = build / prog
        subprocess.run([cc, "-std=c99", "-O2", "-o", str(exe), str(folder / f"{robot.name}_{prog}.c"),
                        str(folder / f"{robot.name}_embedded.c"), "-lm"], check=True)
        run = subprocess.run([str(exe)], capture_output=True, text=True, check=True)
        print(f"$ ./{prog}\n{run.stdout}")
    lines = run.stdout.splitlines()  # the example's state and its inverse dynamics, read off its output

    def numbers(prefix):
        line = next(x for x in lines if prefix in x)
        return np.array(line.split(prefix, 1)[1].split(), dtype=float)

    state = [numbers(key) for key in (" q = ", " qd = ", " qdd = ")]
    tau_example = numbers("tau (N m | N) = ")
    print("robot.inverse_dynamics at the example's state:", robot.inverse_dynamics(*state),
          f"(largest difference from the printed values {np.abs(robot.inverse_dynamics(*state) - tau_example).max():.0e}, "
          f"their 6 decimals)")

# %% [markdown]
# ## Composing the Functions
#
# Because they are CasADi Functions, they compose symbolically: evaluate them on CasADi
# symbols, differentiate, map over a batch, build a new Function and generate its C in turn.
# For instance the sensitivity of the torque to the configuration, $\partial \tau / \partial q$,
# which a trajectory optimiser needs (notebook 9's gets all its derivatives this way), without deriving
# anything by hand:

# %%
qs, qds, qdds = ca.SX.sym("q", 4), ca.SX.sym("qd", 4), ca.SX.sym("qdd", 4)
tau_sym = robot.functions["inverse_dynamics"](qs, qds, qdds)
dtau_dq = ca.Function("dtau_dq", [qs, qds, qdds], [ca.jacobian(tau_sym, qs)], ["q", "qd", "qdd"], ["dtau_dq"])
print(dtau_dq)
print(np.array(dtau_dq(q, qd, qdd)))
h = 1e-6
fd = np.column_stack([(robot.inverse_dynamics(q + h * e, qd, qdd) - robot.inverse_dynamics(q - h * e, qd, qdd)) / (2 * h)
                      for e in np.eye(4)])
print(f"against central differences: {np.abs(np.array(dtau_dq(q, qd, qdd)) - fd).max():.1e}")
batch = robot.functions["inverse_dynamics"].map(101)
print(batch)

# %% [markdown]
# ## equations.md
#
# The same closed forms for people, written by the derivation (`derive/equations.py`). It
# renders on a repository page; its first sections:

# %%
text = (folder / "equations.md").read_text()
cut = text.index("## Mass matrix")
display(Markdown(text[text.index("# Closed forms"):cut]))
