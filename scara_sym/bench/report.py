"""The benchmark's results as the printed table: the rows by section with both peers' ratios,
what each column and each peer call is, the ik and simulation notes, how closely the sides agree,
and the machine."""
from __future__ import annotations

from .peers import PIN_CORE
from .rows import AGREE_TOL, MACHINE_NOTE, SIM
from .simulation import repeated_line

__all__ = ["format_table", "format_ratio", "fmt", "sections", "SECTION_SCALE"]


def fmt(x, width=12) -> str:
    if x is None:
        return f"{'-':>{width}}"
    return f"{x:>{width}.3f}" if x < 10 else f"{x:>{width}.2f}" if x < 1000 else f"{x:>{width}.0f}"


def format_ratio(ratio) -> str:
    """The ratio as printed in the table (tests look for exactly this text)."""
    if ratio is None:
        return "-"
    return f"{ratio:.2f}" if ratio < 100 else f"{ratio:.0f}"


SECTION_SCALE = {"single": 1.0, "batch": 1.0, "simulation": 1e-3}  # the simulation section in ms


def sections(res: dict):
    s = res["settings"]
    sim = next((r for r in res["rows"] if r["kind"] == "simulation"), None)
    sim_title = (f"closed-loop simulation: {sim['t_final']:g} s of PD at {sim['dt'] * 1e3:g} ms, {sim['steps']} RK4 "
                 f"steps [ms per run]") if sim else ""
    return (("single", "one call [us per call]"), ("batch", f"batch of {s['points']} points [us per point]"),
            ("simulation", sim_title))


def table_line(r: dict) -> str:
    k = SECTION_SCALE[r["kind"]]

    def sc(x):
        return None if x is None else x * k
    return (f"  {r['quantity']:<20}{fmt(sc(r['scara_sym_us']))}{fmt(sc(r['pinocchio_us']))}"
            f"{format_ratio(r['ratio']):>9}{fmt(sc(r['rtb_us']))}{format_ratio(r['rtb_ratio']):>9}"
            f"{fmt(sc(r['casadi_us']), 14)}")


def format_table(res: dict) -> str:
    """The results as the printed table, with what each column is and the machine note."""
    s, m = res["settings"], res["machine"]
    rows = res["rows"]
    lines = [f"scara-sym bench: {res['robot']} ({res['n']} joints {res['joint_types']}); best of {s['repeat']} "
             f"repeats{', --quick' if res['quick'] else ''}",
             f"{'':<22}{'scara-sym':>12}{'pinocchio':>12}{'ratio':>9}{'rtb-python':>12}{'ratio':>9}"
             f"{'casadi call':>14}"]
    for kind, title in sections(res):
        section = [r for r in rows if r["kind"] == kind]
        if section:
            lines.append(title)
            lines.extend(table_line(r) for r in section)
        if kind == "simulation" and section and section[0].get("repeated_simulate_us") is not None:
            r = section[0]
            lines.append(f"  {'repeated simulate':<20}{fmt(r['repeated_simulate_us'] * 1e-3)}  ms per simulate() call "
                         f"with new gains = {r['repeated_simulate_ratio']:.2f}x the loop alone (best of each; aim <= 2x)")
    lines.append("ratio = peer time / scara-sym time (> 1: scara-sym faster), for pinocchio and rtb-python alike.")
    lines.append("scara-sym: the Robot method, numpy in and out (a batch: one call with (N, n) arrays).")
    lines.append("casadi call: robot.functions[name](numpy args), the ordinary casadi call, returning a DM "
                 "(a batch: functions[name].map(N, 'serial') on (n, N) arrays).")
    ik1 = next((r for r in rows if r["quantity"] == "ik" and r["kind"] == "single"), None)
    if ik1 is not None:
        info = res["ik"]
        q0 = "[" + ", ".join(f"{x:g}" for x in info["q0"]) + "]"
        text = (f"ik: per pose, the mean over {ik1['poses']} poses (fk of random configurations); scara-sym: "
                f"{ik1['scara_sym_calls']}")
        if info["closed_form"]:
            text += " (casadi call: functions['ik'] on (x, y, z, yaw), both elbow branches)"
        if info["mask"] is not None:
            text += (f"; the numerical IKs start from q0 = {q0} (the middle of the joint limits), mask "
                     f"{info['mask']}")
        text += "; Pinocchio has none."
        lines.append(text)
        if info["closed_form"] and ik1.get("scara_sym_numeric_us") is not None:
            lines.append(f"  reference: scara-sym's own numerical LM, robot.ik_numeric(T, q0, mask): "
                         f"{ik1['scara_sym_numeric_us']:.1f} us per pose, {ik1['scara_sym_numeric_converged']} "
                         f"converged (not in the ratios).")
    sim = next((r for r in rows if r["kind"] == "simulation"), None)
    if sim is not None:
        text = f"{SIM}: scara-sym = {sim['scara_sym_calls']}"
        extra = [f"interpreted {sim['casadi_interpreted_us'] / 1e3:.2f} ms"]
        if sim.get("simulate_call_us") is not None:
            extra.append(f"the whole simulate() call {sim['simulate_call_us'] / 1e3:.2f} ms")
        lines.append(text + " (" + ", ".join(extra) + "); the peers: RK4 loops in Python (scara-sym bench-sim).")
        rep = sim.get("bench_sim", {}).get("repeated_simulate")
        if rep is not None:
            lines.append(repeated_line(rep) + ".")
    elif res.get("simulation_skipped"):
        lines.append(f"{SIM}: {res['simulation_skipped']}")
    if res["pinocchio_available"]:
        lines.append(f"pinocchio {m['pinocchio']}: its Python calls, a Python loop over the points for a batch; "
                     "friction B G^2 qd + |G| Tc(sign qd) added to rnea / subtracted before aba in numpy.")
        for r in rows:
            if r["kind"] == "single" and r["quantity"] != "ik":
                extra = ""
                if r["pinocchio_core_us"] is not None:
                    extra = f" ({PIN_CORE[r['quantity']]} alone {r['pinocchio_core_us']:.3f} us)"
                lines.append(f"  {r['quantity']}: {r['pinocchio_calls']}{extra}")
        if res["pinocchio_crba_symmetric"]:
            lines.append("  (Pinocchio's Python crba already returns the symmetric M, so no symmetrising is added.)")
    else:
        lines.append(f"Pinocchio: not measured ({res['pinocchio_missing']}), its columns are empty. "
                     "It is optional: pip install pin (or scara-sym[bench]) for the comparison.")
    if res["rtb_available"]:
        lines.append(f"rtb-python: roboticstoolbox-python {m['roboticstoolbox']}, the robot as a DHRobot of "
                     "(Revolute|Prismatic)(M)DH links from robot.spec (motor Jm, G, B, Tc included, as in its rne):")
        for r in rows:
            if r["kind"] != "single" or r["rtb_calls"] is None:
                continue
            text = f"  {r['quantity']}: {r['rtb_calls']}"
            others = []
            for label, us in r["rtb_other_us"].items():
                err = r["rtb_other_max_rel_diff"].get(label)
                bad = f" (WRONG: off by {err:.1e})" if err is not None and err > AGREE_TOL else ""
                others.append(f"{label}: {us:.1f} us{bad}")
            if others:
                text += "; " + "; ".join(others)
            if r.get("rtb_converged"):
                conv = list(dict.fromkeys(r["rtb_converged"].values()))
                text += ("; each converged on " + conv[0] if len(conv) == 1 else
                         "; converged " + ", ".join(f"{k}: {v}" for k, v in r["rtb_converged"].items()))
            lines.append(text)
        batch = [f"{r['quantity']} {r['rtb_calls']}" for r in rows if r["kind"] == "batch" and r["rtb_calls"]]
        if batch:
            lines.append("  batches: " + "; ".join(batch) + ".")
    else:
        lines.append(f"roboticstoolbox-python: not measured ({res['rtb_missing']}), its columns are empty. "
                     "It is optional: pip install roboticstoolbox-python for the comparison.")
    lines.extend(agreement(res))
    lines.append(f"Note: {MACHINE_NOTE}")
    lines.append(f"Machine: {m['processor']}, {m['cpu_count']} CPUs, {m['platform']}; Python {m['python']}, "
                 f"numpy {m['numpy']}, casadi {m['casadi']}; run took {res['elapsed_s']:.1f} s.")
    if m.get("backend"):
        lines.append(f"scara-sym backend: {m['backend']}")
    return "\n".join(lines)


def agreement(res: dict) -> list[str]:
    """The lines that say how closely the sides agree (checked before timing)."""
    rows, parts = res["rows"], []

    def worst(key, kinds):
        vals = [r[key] for r in rows if r["kind"] in kinds and r["quantity"] != "ik" and r[key] is not None]
        return max(vals) if vals else None
    for key, who in (("max_rel_diff", "pinocchio"), ("rtb_max_rel_diff", "rtb-python")):
        same = worst(key, ("single", "batch"))
        sim = worst(key, ("simulation",))
        if same is not None:
            parts.append(f"{who} within {same:.1e}" + (f" (closed-loop states within {sim:.1e})"
                                                        if sim is not None else ""))
    if not parts:
        return []
    text = "Same numbers, checked before timing: " + ", ".join(parts) + " (relative to max(1, |x|))"
    ik = [r for r in rows if r["quantity"] == "ik"]
    ours = [r["max_pose_error"] for r in ik if r.get("max_pose_error") is not None]
    theirs = [r["rtb_max_rel_diff"] for r in ik if r["rtb_max_rel_diff"] is not None]
    within = ([f"{max(ours):.1e} (scara-sym)"] if ours else []) + ([f"{max(theirs):.1e} (rtb-python)"] if theirs
                                                                    else [])
    if within:
        text += ("; ik: the pose error (masked [p* - p; log(R* R^T)]) of every converged solution within "
                 + ", ".join(within))
    return [text + "."]
