"""The identification's picture: measured against predicted torques, per joint, on each log."""
from __future__ import annotations

from pathlib import Path

from .primitives import joint_unit, new_figure, save

__all__ = ["plot_identification"]


def _label(text: str) -> str:
    """A file name as literal matplotlib text (no mathtext)."""
    return Path(str(text)).name.replace("$", r"\$")


def plot_identification(ident, path) -> Path:
    """One row per joint, one column per log (identification, validation): the measured torque, the
    consistent estimate's prediction and the robot file's (nominal), with their relative RMS errors.
    `ident`: a scara_sym.identify.Identification. Saves a PNG at `path`; returns the path."""
    robot = ident.robot
    n = robot.n
    keys = list(ident.logs)
    fig = new_figure(6.0 * len(keys), 2.4 * n + 0.8)
    axes = fig.subplots(n, len(keys), squeeze=False, sharex="col")
    for c, key in enumerate(keys):
        log = ident.logs[key]
        pred = ident.predictions[key]
        errs = ident.errors[key]
        for j in range(n):
            ax = axes[j][c]
            unit = joint_unit(robot, j, "effort")
            ax.plot(log.t, log.tau[:, j], color="0.6", lw=0.8, label="measured")
            ax.plot(log.t, pred["nominal"][:, j], color="C1", lw=1.0, ls="--",
                    label=f"robot file ({100 * errs['nominal'][1][j]:.3g} % RMS)")
            ax.plot(log.t, pred["consistent"][:, j], color="C0", lw=1.2,
                    label=f"identified ({100 * errs['consistent'][1][j]:.3g} % RMS)")
            ax.set_ylabel(f"joint {j + 1} [{unit}]")
            ax.grid(True, alpha=0.4)
            ax.legend(fontsize=7, loc="upper right")
            if j == 0:
                ax.set_title(f"{key} log: {_label(log.source)}", fontsize=10)
        axes[-1][c].set_xlabel("t [s]")
    fig.suptitle(f"{robot.name}: measured and predicted joint torques", fontsize=11)
    return save(fig, path)
