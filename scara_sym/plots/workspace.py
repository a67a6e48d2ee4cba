"""The reachable tool positions as a point cloud with the exact workspace boundary drawn; the
membership test is scara_sym.workspace's (`WorkspaceBounds.contains`)."""
from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from ..errors import InputError
from ..workspace import WorkspaceBounds
from .geometry import equal_limits
from .primitives import new_figure, points3, save

__all__ = ["plot_workspace"]


_BOUND_KEYS = ("r_min", "r_max", "z_min", "z_max")
_BOUND_OPTIONAL = ("phi_min", "phi_max", "center")


def _bounds(fname: str, bounds) -> dict:
    """The workspace bounds as floats: r_min, r_max, z_min, z_max, phi_min, phi_max, cx, cy, full."""
    if isinstance(bounds, Mapping):
        unknown = sorted(set(bounds) - set(_BOUND_KEYS) - set(_BOUND_OPTIONAL))
        if unknown:
            raise InputError(f"{fname}: unknown key(s) {', '.join(map(repr, unknown))} in 'bounds'; the keys are "
                             f"{', '.join(_BOUND_KEYS)} and optionally {', '.join(_BOUND_OPTIONAL)}")
        get = bounds.get
    else:  # an object with those attributes, e.g. a dataclass
        def get(key, default=None):
            return getattr(bounds, key, default)
    missing = [k for k in _BOUND_KEYS if get(k) is None]
    if missing:
        raise InputError(f"{fname}: 'bounds' lacks {', '.join(map(repr, missing))} (needs {', '.join(_BOUND_KEYS)})")
    out = {}
    for k in _BOUND_KEYS + ("phi_min", "phi_max"):
        v = get(k)
        if v is None:
            continue
        try:
            out[k] = float(v)
        except (TypeError, ValueError):
            raise InputError(f"{fname}: bounds[{k!r}] must be a number, got {v!r}") from None
        if not math.isfinite(out[k]):
            raise InputError(f"{fname}: bounds[{k!r}] must be finite, got {out[k]!r}")
    if not 0 <= out["r_min"] <= out["r_max"]:
        raise InputError(f"{fname}: bounds need 0 <= r_min <= r_max, got r_min = {out['r_min']!r}, "
                         f"r_max = {out['r_max']!r}")
    if not out["z_min"] <= out["z_max"]:
        raise InputError(f"{fname}: bounds need z_min <= z_max, got z_min = {out['z_min']!r}, z_max = {out['z_max']!r}")
    if ("phi_min" in out) != ("phi_max" in out):
        raise InputError(f"{fname}: bounds give only one of 'phi_min' and 'phi_max'; give both or neither")
    if "phi_min" in out and not out["phi_min"] < out["phi_max"]:
        raise InputError(f"{fname}: bounds need phi_min < phi_max [rad], got phi_min = {out['phi_min']!r}, "
                         f"phi_max = {out['phi_max']!r}")
    c = get("center")
    c = (0.0, 0.0) if c is None else c
    c_arr = np.asarray(c, dtype=float) if np.size(c) == 2 else None
    if c_arr is None or not np.isfinite(c_arr).all():
        raise InputError(f"{fname}: bounds['center'] must be (x, y) [m], got {c!r}")
    out["cx"], out["cy"] = (float(x) for x in c_arr.ravel())
    full = "phi_min" not in out or out["phi_max"] - out["phi_min"] >= 2 * math.pi - 1e-12
    out["full"] = full
    if full:
        out["phi_min"], out["phi_max"] = -math.pi, math.pi
    return out


def _inside(points: np.ndarray, b: dict) -> np.ndarray:
    """Per point: inside the bounds, up to round-off (1e-9 of the workspace size; 1e-9 rad on both
    edges of a sector), by scara_sym.workspace's membership test."""
    tol = 1e-9 * (1 + b["r_max"] + abs(b["z_max"]) + abs(b["z_min"]))
    # contains() pads a sector's upper edge by 1e-9 rad; starting the sector 1e-9 rad early pads
    # its lower edge alike, so a point at phi_min up to round-off counts as inside
    phi_min, phi_max = (None, None) if b["full"] else (b["phi_min"] - 1e-9, b["phi_max"])
    exact = WorkspaceBounds(r_min=b["r_min"], r_max=b["r_max"], z_min=b["z_min"], z_max=b["z_max"],
                            center=(b["cx"], b["cy"]), phi_min=phi_min, phi_max=phi_max, tool_offset=0.0)
    return exact.contains(points, tol=tol)


def plot_workspace(points, path=None, bounds=None, title: str | None = None, max_points: int = 20000):
    """The reachable tool positions as a 3-D point cloud, a top view (x-y) and a side view (r-z),
    with the exact boundary when `bounds` is given.

    The boundary of a SCARA-like workspace is an annular sector extruded in z:
    r_min <= |(x, y) - center| <= r_max, z_min <= z <= z_max and (when given)
    phi_min <= atan2(y - cy, x - cx) <= phi_max; it is drawn as wireframe circles (arcs) and
    lines in 3-D, a shaded annulus (sector) from above and a rectangle from the side. Points
    outside it are drawn red and counted in the title.

    points: (N, 3) tool positions [m]; bounds: a mapping (or an object with these attributes)
    with r_min, r_max, z_min, z_max [m] and optionally phi_min, phi_max [rad], center (x, y) [m];
    max_points: at most this many points are drawn (a fixed random subset; the count of points
    outside the bounds is over all of them). path: PNG file to write, or None. Returns the Figure.
    """
    fname = "plot_workspace"
    P = points3(fname, "points", points)
    if not (isinstance(max_points, (int, np.integer)) and max_points >= 1):
        raise InputError(f"{fname}: argument 'max_points' must be a positive integer, got {max_points!r}")
    b = _bounds(fname, bounds) if bounds is not None else None
    inside = _inside(P, b) if b is not None else np.ones(len(P), bool)
    n_out = int((~inside).sum())
    shown = np.arange(len(P))
    if len(P) > max_points:
        shown = np.sort(np.random.default_rng(0).choice(len(P), max_points, replace=False))
    S, S_in = P[shown], inside[shown]
    cx, cy = (b["cx"], b["cy"]) if b is not None else (0.0, 0.0)

    fig = new_figure(14.0, 4.8)
    grid = fig.add_gridspec(1, 3, width_ratios=(1.3, 1.0, 1.0))
    ax3 = fig.add_subplot(grid[0], projection="3d")
    ax_top = fig.add_subplot(grid[1])
    ax_side = fig.add_subplot(grid[2])
    ms = 2.0 if len(S) > 2000 else 6.0
    r_all = np.hypot(S[:, 0] - cx, S[:, 1] - cy)
    for mask, color, label in ((S_in, "C0", "reached"), (~S_in, "#d00000", "outside the bounds")):
        if mask.any():
            ax3.scatter(*S[mask].T, s=ms, color=color, alpha=0.35, depthshade=False, linewidths=0)
            ax_top.scatter(S[mask, 0], S[mask, 1], s=ms, color=color, alpha=0.35, linewidths=0, label=label)
            ax_side.scatter(r_all[mask], S[mask, 2], s=ms, color=color, alpha=0.35, linewidths=0, label=label)
    drawn = [S]
    if b is not None:
        from matplotlib.patches import Rectangle, Wedge

        phi = np.linspace(b["phi_min"], b["phi_max"], 121)
        edge = dict(color="k", lw=1.0)
        for r in {b["r_min"], b["r_max"]}:
            if r == 0:
                continue
            for z in (b["z_min"], b["z_max"]):
                ax3.plot(cx + r * np.cos(phi), cy + r * np.sin(phi), np.full_like(phi, z), **edge)
        verticals = np.linspace(b["phi_min"], b["phi_max"], 9)[:-1] if b["full"] else np.array([b["phi_min"], b["phi_max"]])
        for ph in verticals:
            for r in {b["r_min"], b["r_max"]}:
                ax3.plot([cx + r * np.cos(ph)] * 2, [cy + r * np.sin(ph)] * 2, [b["z_min"], b["z_max"]],
                         color="k", lw=0.6, alpha=0.7)
        if not b["full"]:
            for ph in (b["phi_min"], b["phi_max"]):
                for z in (b["z_min"], b["z_max"]):
                    ax3.plot(cx + np.array([b["r_min"], b["r_max"]]) * np.cos(ph),
                             cy + np.array([b["r_min"], b["r_max"]]) * np.sin(ph), [z, z], **edge)
        ring = np.stack([cx + b["r_max"] * np.cos(phi), cy + b["r_max"] * np.sin(phi), np.full_like(phi, b["z_min"])], 1)
        drawn.append(ring)
        drawn.append(ring + [0, 0, b["z_max"] - b["z_min"]])
        width = b["r_max"] - b["r_min"]
        wedge = Wedge((cx, cy), b["r_max"], math.degrees(b["phi_min"]), math.degrees(b["phi_max"]),
                      width=width if width > 0 else None, facecolor="#f3c98b", alpha=0.35, edgecolor="k", lw=1.0,
                      label="exact bounds", zorder=0)
        ax_top.add_patch(wedge)
        ax_side.add_patch(Rectangle((b["r_min"], b["z_min"]), width, b["z_max"] - b["z_min"], facecolor="#f3c98b",
                                    alpha=0.35, edgecolor="k", lw=1.0, label="exact bounds", zorder=0))
        ax_top.plot(cx, cy, "+", color="k", ms=8)
        sector = "" if b["full"] else (f", phi in [{math.degrees(b['phi_min']):.1f}, "
                                       f"{math.degrees(b['phi_max']):.1f}] deg")
        ax_top.set_title(f"top view: r in [{b['r_min']:.4g}, {b['r_max']:.4g}] m{sector}", fontsize=9)
        ax_side.set_title(f"side view: z in [{b['z_min']:.4g}, {b['z_max']:.4g}] m", fontsize=9)
    else:
        ax_top.set_title("top view", fontsize=9)
        ax_side.set_title("side view", fontsize=9)
    equal_limits(ax3, np.vstack(drawn), None, fname)
    ax_top.set_aspect("equal", adjustable="datalim")
    ax_top.set_xlabel("x [m]")
    ax_top.set_ylabel("y [m]")
    ax_side.set_xlabel("r = |(x, y) - center| [m]" if b is not None else "r = |(x, y)| [m]")
    ax_side.set_ylabel("z [m]")
    for a in (ax_top, ax_side):
        a.grid(True, alpha=0.4)
        a.legend(fontsize=7, loc="upper right", markerscale=3)
    shown_txt = f"{len(S)} of {len(P)} points shown" if len(S) < len(P) else f"{len(P)} points"
    out_txt = "" if b is None else ("; all inside the bounds" if n_out == 0 else f"; {n_out} OUTSIDE the bounds")
    head = title if title is not None else "Workspace: tool positions"
    fig.suptitle(f"{head} ({shown_txt}{out_txt})", fontsize=11, color="#b00000" if n_out else "black")
    if path is not None:
        save(fig, path)
    return fig
