# %% [markdown]
# # 14. A design study
#
# Notebook 7 sized the tutorial's motors for one move. The real question is which motors and
# gear ratios to buy: a design study tries every combination from a catalogue, on the tasks the
# robot must do, and keeps the designs no other beats on both cost and headroom (the Pareto
# front). Each design is the same closed-form robot with new numbers (rotor inertia, gear ratio,
# payload), so no design needs a derivation: the torques of a design along a motion are one call
# of the parametric inverse dynamics with its parameter vector.
#
# Here: three motors and five gear ratios on each of q1 and q2, 225 designs, with a 2 kg payload;
# each must follow the tutorial's example-4 move in 0.5 s within its motors' peak torque, speed
# and rated (RMS) torque, and reach a tray. `scara-sym sweep FILE -o DIR` does the same from the
# command line, on a Dask cluster with `--workers N` or `--scheduler ADDRESS` (docs/study.md).
#
# *Regenerate with `python -m scara_sym.notebooks 14`.*

# %%
import tempfile
from pathlib import Path

import numpy as np
from IPython.display import Image, display

from scara_sym.plots.study import plot_pareto
from scara_sym.study import DesignSpace, read_results, read_study, shipped_studies
from scara_sym.sweep import run

scratch = tempfile.TemporaryDirectory(prefix="scara_sym_nb14_")  # removed when the kernel exits
work = Path(scratch.name)

# %% [markdown]
# ## The study file
#
# The study is a file shipped with the package, `scara_sym/studies/servo_sizing.toml`. `price` and
# `mass` are attributes of our own: the study sums them per design (`motors_price`, `motors_mass`).

# %%
path = shipped_studies()["servo_sizing"]  # scara_sym/studies/servo_sizing.toml
study = read_study(path)
print(f"{study.name}: {study.description or path.name}")
for m in study.motors:
    print(f"  motor {m.name}: Jm {m.Jm:.3g} kg m^2, rated {m.rated_torque:g} N m, peak {m.peak_torque:g} N m, "
          f"{m.max_speed:g} rad/s")
for c in study.choices:
    print(f"  joint q{c.joint + 1}: motors {', '.join(c.motors)}; gear ratios {', '.join(f'{g:g}' for g in c.gears)}")
print("  tasks:", ", ".join(f"{t.name} ({t.type})" for t in study.tasks))
space = DesignSpace(study)
print(f"{len(space)} designs; design 50 is {space[50]}")

# %% [markdown]
# ## Run it, stopped half way and resumed
#
# Designs go in chunks of 25; each finished chunk is written at once, so a study that stops
# (here on purpose after 4 chunks) continues where it stopped. The resumed run evaluates only the
# chunks that are not there yet.

# %%
out = work / "results"
part = run(study, out, max_chunks=4, progress=False)
print(part, "->", sorted(p.name for p in (out / "chunks").iterdir())[:4], "...")
results = run(study, out, resume=True, progress=False)
print(results)
print("every design once:", [r["index"] for r in results.rows] == list(range(len(space))))

# %% [markdown]
# ## Why designs fail
#
# A design is a row whether it passes or not; `reason` names the task and the limit, with how much
# of it the design would need:

# %%
from collections import Counter

why = Counter(r["reason"].split(" over a limit: ")[-1].rsplit(" ", 2)[0] for r in results.rows if not r["feasible"])
for reason, k in why.most_common():
    print(f"{k:4d} designs over the {reason}")
row = next(r for r in results.rows if not r["feasible"])
print("\nfor example design", row["index"], ":", {k: row[k] for k in ("payload", "motor_q1", "G_1", "motor_q2", "G_2")},
      "->", row["reason"])

# %% [markdown]
# ## The Pareto front: the least money for the coolest shoulder motor
#
# Among the feasible designs, those no other design beats on both the motors' price and the RMS
# torque of joint 1's motor against its rated torque (what heats it, move after move):

# %%
front = results.front("motors_price", "move.rms_util_q1")
print(f"{results.n_feasible} feasible designs, {len(front)} on the front:")
for r in front:
    print(f"  #{r['index']:3d}: price {r['motors_price']:5.0f}, q1's RMS at {100 * r['move.rms_util_q1']:5.1f} % of its "
          f"rated torque; q1 {r['motor_q1']} G = {r['G_1']:g}, q2 {r['motor_q2']} G = {r['G_2']:g} "
          f"(most used limit: {r['limiting']})")
display(Image(filename=plot_pareto(results, "motors_price", "move.rms_util_q1", work / "front.png")))

# %% [markdown]
# Each point of that front comes five times, once per gear of q2: in this model q2's motor and
# gear do not change joint 1's torque at all (the rotor inertia $G^2 J_m$ sits on the diagonal of
# $M$, so it loads its own joint only). A criterion of our own over both joints, the larger of the
# two RMS utilisations, with `pareto_front` on any columns (every one minimised):

# %%
from scara_sym.study import pareto_front

worst_rms = np.fmax(results.column("move.rms_util_q1"), results.column("move.rms_util_q2"))
price = np.where(results.column("feasible"), results.column("motors_price"), np.nan)  # infeasible: never on it
for i in sorted(pareto_front(np.column_stack([price, worst_rms])), key=lambda i: (price[i], worst_rms[i], i)):
    r = results.rows[i]
    print(f"  #{i:3d}: price {r['motors_price']:5.0f}, the hotter motor at {100 * worst_rms[i]:5.1f} % of its rated "
          f"torque; q1 {r['motor_q1']} G = {r['G_1']:g}, q2 {r['motor_q2']} G = {r['G_2']:g}")

# %% [markdown]
# The table is plain CSV in the results folder (`results.csv`, floats written so that they read
# back bit for bit); `read_results` reads it back with its types:

# %%
again = read_results(out)
print(len(again), "rows,", len(again.columns), "columns:", ", ".join(c for c, _ in again.columns[:12]), "...")
print("the same numbers:", np.array_equal(again.column("move.rms_util_q1"), results.column("move.rms_util_q1"),
                                          equal_nan=True))
