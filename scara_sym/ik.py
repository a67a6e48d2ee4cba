"""Inverse kinematics of the SCARA family from the derived closed form, with exact reasons for failure.

The closed form (derive/inverse_kinematics.py, Function `ik`) gives both elbow branches of a
pose (x, y, z, yaw) in one call for a whole batch; this module turns them into the solutions a
user can use: revolute angles shifted by 2 pi into their limits where that brings them in,
branches outside the limits dropped, the elbow singularity (arm stretched or folded) reported
with its single solution, and an UnreachableError that says which constraint failed and by how
much when nothing is left.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .errors import InputError, ScaraSymError, UnreachableError

#: |cos B| within this of 1 is the elbow singularity (the two branches coincide)
SINGULAR_TOL = 1e-9
#: a tool axis tilted by more than this (rad) is not a SCARA pose
TILT_TOL = 1e-9
#: joint-limit tolerance (rad or m): a solution this close outside a limit is accepted (clipped)
LIMIT_TOL = 1e-10


@dataclass(frozen=True)
class IKSolutions:
    """Every closed-form solution of one pose within the joint limits.

    q: (k, n) joint vectors; branch: per row, "elbow +" or "elbow -" (the sign of the elbow
    angle B of the planar arm); singular: "" or "arm stretched" / "arm folded" (one solution);
    pose: the (x, y, z, yaw) solved for; rejected: why branches were dropped (joint limits).
    """

    q: np.ndarray
    branch: tuple[str, ...]
    singular: str
    pose: tuple[float, float, float, float]
    rejected: tuple[str, ...] = ()


def _deg(x):
    return math.degrees(x)


def _mm(x: float) -> str:
    """Millimetres, with more digits when the figure is small (a margin of 0.0 mm says nothing)."""
    v = x * 1000
    return f"{v:.1f}" if abs(v) >= 1 or v == 0 else f"{v:.4f}"


def poses_to_xyzyaw(pose, tool_down: bool) -> tuple[np.ndarray, np.ndarray, bool]:
    """(N, 4) [x, y, z, yaw], tool-axis tilt (N,) in rad, and whether the input was a batch.

    A pose is a 4x4 homogeneous matrix or (x, y, z, yaw); a batch adds a leading axis.
    """
    P = np.asarray(pose, dtype=float)
    if P.shape[-2:] == (4, 4) and P.ndim in (2, 3):
        batch = P.ndim == 3
        T = P.reshape(-1, 4, 4)
        if not np.all(np.isfinite(T)):
            bad = int(np.argmin(np.isfinite(T).reshape(len(T), -1).all(axis=1)))
            raise InputError(f"ik: pose {'sample ' + str(bad) + ' ' if batch else ''}has non-finite entries")
        R = T[:, :3, :3]
        err = np.abs(R @ np.transpose(R, (0, 2, 1)) - np.eye(3)).max(axis=(1, 2))
        if np.any(err > 1e-6):
            bad = int(np.argmax(err > 1e-6))
            raise InputError(f"ik: pose {'sample ' + str(bad) + ' ' if batch else ''}has a rotation part that is "
                             f"not orthonormal (R R^T differs from I by {err[bad]:.3g})")
        sign = -1.0 if tool_down else 1.0
        tilt = np.arccos(np.clip(sign * R[:, 2, 2], -1.0, 1.0))
        yaw = np.arctan2(R[:, 1, 0], R[:, 0, 0])
        return np.column_stack([T[:, 0, 3], T[:, 1, 3], T[:, 2, 3], yaw]), tilt, batch
    if P.shape[-1:] == (4,) and P.ndim in (1, 2):
        batch = P.ndim == 2
        X = P.reshape(-1, 4)
        if not np.all(np.isfinite(X)):
            bad = int(np.argwhere(~np.isfinite(X))[0][0])
            raise InputError(f"ik: pose (x, y, z, yaw) {'sample ' + str(bad) + ' ' if batch else ''}is not finite")
        return X.copy(), np.zeros(len(X)), batch
    raise InputError(f"ik: a pose is a 4x4 matrix or (x, y, z, yaw), or a batch of either; got shape {P.shape}")


class ScaraIK:
    """The closed-form IK of one Robot (built by Robot; needs the generated `ik` Function)."""

    def __init__(self, robot, fast_ik, geometry: dict):
        self.robot = robot
        self.fast = fast_ik
        self.g = geometry
        self.n = robot.n
        self.qlim = robot.qlim
        self.revolute = [j for j in range(self.n) if robot.joint_types[j] == "R"]
        g = geometry
        self.l1, self.l2 = g["l1"], g["l2"]
        lo, hi = self.qlim[g["prismatic"]]
        zs = sorted([g["z0"] + g["signs"][3] * lo, g["z0"] + g["signs"][3] * hi])
        self.z_range = (zs[0], zs[1])
        self.r_range = self._radius_range()
        self.qlim_list = self.qlim.tolist()
        self.revolute_set = set(self.revolute)
        # every revolute range at most one turn: at most one 2 pi shift fits (the fast paths' case)
        self.narrow_limits = not np.any(np.diff(self.qlim[self.revolute], axis=1) > 2 * math.pi + LIMIT_TOL)

    def _radius_range(self) -> tuple[float, float]:
        """Exact wrist-radius range in the plane given joint r2's limits: r(B)^2 = l1^2 + l2^2 + 2 l1 l2 cos B,
        B = s2 q_r2 + b2 - b1 over the limit interval."""
        g = self.g
        lo, hi = self.qlim[g["arm"][1]]
        s2 = g["signs"][1]
        off = g["b2"] - g["b1"]
        Bs = sorted([s2 * lo + off, s2 * hi + off])
        cands = list(Bs)
        for k in range(math.floor(Bs[0] / math.pi) - 1, math.ceil(Bs[1] / math.pi) + 2):
            if Bs[0] <= k * math.pi <= Bs[1]:
                cands.append(k * math.pi)
        r = [math.sqrt(max(0.0, self.l1 ** 2 + self.l2 ** 2 + 2 * self.l1 * self.l2 * math.cos(B))) for B in cands]
        return min(r), max(r)

    # -------------------------------------------------------------------------------------------
    def solve(self, pose, free=()) -> tuple[list[IKSolutions | UnreachableError], bool]:
        """Solutions (or the reason there are none) for each pose, and whether the input was a batch."""
        X, tilt, batch = poses_to_xyzyaw(pose, self.g["tool_down"])
        Q, C, R = self.fast.batch(np.ascontiguousarray(X))
        out = []
        for i in range(len(X)):
            out.append(self._one(X[i], tilt[i], Q[i], float(C[i]), float(R[i]), i if batch else None, free))
        return out, batch

    def _fail(self, sample, pose, reasons) -> UnreachableError:
        where = f"sample {sample}: " if sample is not None else ""
        x, y, z, yaw = pose
        err = UnreachableError(f"{self.robot.name}: {where}pose (x, y, z, yaw) = ({x:.4f} m, {y:.4f} m, {z:.4f} m, "
                               f"{_deg(yaw):.2f} deg) is unreachable: " + "; ".join(reasons))
        err.reasons = tuple(reasons)
        err.sample = sample
        return err

    def _one(self, pose, tilt, Qb, c, r, sample, free=()):
        g, reasons = self.g, []
        if tilt > TILT_TOL:
            reasons.append(f"the tool axis is tilted {_deg(tilt):.4g} deg from vertical; a SCARA keeps it vertical")
        zlo, zhi = self.z_range
        z = pose[2]
        if z < zlo - LIMIT_TOL or z > zhi + LIMIT_TOL:
            by = (zlo - z) if z < zlo else (z - zhi)
            side = "below" if z < zlo else "above"
            jp = g["prismatic"]
            zs = f"{z * 1000:.4f}" if by < 1e-3 else _mm(z)
            reasons.append(f"height z = {zs} mm is outside the stroke of joint {jp + 1} "
                           f"({self.robot.spec.joints[jp].name}): reachable z in [{_mm(zlo)}, {_mm(zhi)}] mm, "
                           f"{_mm(by)} mm {side}")
        rmin_geo, rmax_geo = abs(self.l1 - self.l2), self.l1 + self.l2
        if c > 1 + SINGULAR_TOL:
            reasons.append(f"horizontal radius r = {_mm(r)} mm of the wrist axis exceeds r_max = {_mm(rmax_geo)} mm "
                           f"by {_mm(r - rmax_geo)} mm (reachable r in [{_mm(self.r_range[0])}, {_mm(self.r_range[1])}] mm)")
        elif c < -1 - SINGULAR_TOL:
            reasons.append(f"horizontal radius r = {_mm(r)} mm of the wrist axis is below r_min = {_mm(rmin_geo)} mm "
                           f"by {_mm(rmin_geo - r)} mm (reachable r in [{_mm(self.r_range[0])}, {_mm(self.r_range[1])}] mm)")
        if reasons:
            return self._fail(sample, pose, reasons)
        singular = ""
        branches = [(0, "elbow +"), (1, "elbow -")]
        if abs(c) >= 1 - SINGULAR_TOL:
            singular = "arm stretched" if c > 0 else "arm folded"
            branches = [(0, "elbow 0")]
        sols, names, rejected = [], [], []
        for col, name in branches:
            cands, why = self._within_limits(Qb[:, col], free)
            if why:
                rejected.append(f"{name}: {why}")
            for qc in cands:
                sols.append(qc)
                names.append(name)
        if not sols:
            return self._fail(sample, pose, rejected)
        return IKSolutions(q=np.array(sols), branch=tuple(names), singular=singular,
                           pose=tuple(float(v) for v in pose), rejected=tuple(rejected))

    def _within_limits(self, q, free=()):
        """Every 2 pi shift of the revolute angles that lies within the limits, or why none does.
        Joints in `free` are not checked (reachable() leaves the yaw free)."""
        options = []
        for j in range(self.n):
            lo, hi = self.qlim[j]
            if j in free:
                options.append([float(q[j])])
                continue
            v = float(q[j])
            if j in self.revolute:
                ks = range(math.floor((lo - v) / (2 * math.pi)) - 1, math.ceil((hi - v) / (2 * math.pi)) + 2)
                vals = [v + 2 * math.pi * k for k in ks]
            else:
                vals = [v]
            ok = [min(max(x, lo), hi) for x in vals if lo - LIMIT_TOL <= x <= hi + LIMIT_TOL]
            if not ok:
                jt = self.robot.spec.joints[j]
                if j in self.revolute:
                    best = min(vals, key=lambda x: max(lo - x, x - hi))
                    by = max(lo - best, best - hi)
                    return [], (f"joint {j + 1} ({jt.name}) would be {_deg(best):.2f} deg, outside its limits "
                                f"[{_deg(lo):.2f}, {_deg(hi):.2f}] deg by {_deg(by):.2f} deg")
                by = max(lo - v, v - hi)
                return [], (f"joint {j + 1} ({jt.name}) would be {_mm(v)} mm, outside its limits "
                            f"[{_mm(lo)}, {_mm(hi)}] mm by {_mm(by)} mm")
            options.append(sorted(set(ok), key=lambda x: (abs(x - v), x)))
        combos = [[]]
        for vals in options:
            combos = [c + [x] for c in combos for x in vals]
        return [np.array(c) for c in combos], ""

    # -------------------------------------------------------------------------------------------
    def ik_all(self, pose):
        results, batch = self.solve(pose)
        for res in results:
            if isinstance(res, ScaraSymError):
                raise res
        qs = [res.q for res in results]
        return qs if batch else qs[0]

    def _fast_ik(self, pose, q_ref):
        """The vectorised common case of ik(): every pose reachable with limits at most 2 pi wide.
        Returns (q, batch) or None when a pose needs the per-pose path (a failure to explain, or
        joint limits wider than a turn where several 2 pi shifts fit)."""
        if not self.narrow_limits:
            return None
        X, tilt, batch = poses_to_xyzyaw(pose, self.g["tool_down"])
        N = len(X)
        ref = None if q_ref is None else np.asarray(q_ref, dtype=float)
        if ref is not None and not (ref.shape == (self.n,) or ref.shape == (N, self.n)):
            raise InputError(f"ik: q_ref must have shape ({self.n},) or ({N}, {self.n}), got {ref.shape}")
        Q, C, _ = self.fast.batch(np.ascontiguousarray(X))
        z = X[:, 2]
        if (np.any(tilt > TILT_TOL) or np.any(np.abs(C) > 1 + SINGULAR_TOL)
                or np.any(z < self.z_range[0] - LIMIT_TOL) or np.any(z > self.z_range[1] + LIMIT_TOL)):
            return None
        lo, hi = self.qlim[:, 0], self.qlim[:, 1]
        cands = np.transpose(Q, (2, 0, 1)).copy()  # (2 branches, N, n)
        rev = np.array(self.revolute)
        v = cands[..., rev]
        inside = (v >= lo[rev] - LIMIT_TOL) & (v <= hi[rev] + LIMIT_TOL)
        shifted = v + 2 * math.pi * np.ceil((lo[rev] - LIMIT_TOL - v) / (2 * math.pi))
        cands[..., rev] = np.where(inside, v, shifted)
        ok = np.all((cands >= lo - LIMIT_TOL) & (cands <= hi + LIMIT_TOL), axis=2)  # (2, N)
        if not np.all(ok.any(axis=0)):
            return None
        cands = np.clip(cands, lo, hi)
        if ref is None:
            pick = np.where(ok[0], 0, 1)
        else:
            # a revolute joint with a full turn of room (limits [-pi, pi]) has two representatives of
            # one angle (-pi and pi): per joint, the one nearer q_ref (the distance adds over joints)
            r = np.broadcast_to(ref, (N, self.n))[:, rev]
            v = cands[..., rev]
            lo_r, hi_r = lo[rev], hi[rev]
            for step in (2 * math.pi, -2 * math.pi):
                alt = v + step
                nearer = (alt >= lo_r - LIMIT_TOL) & (alt <= hi_r + LIMIT_TOL) & (np.abs(alt - r) < np.abs(v - r))
                v = np.where(nearer, np.clip(alt, lo_r, hi_r), v)
            cands[..., rev] = v
            d = np.linalg.norm(cands - ref, axis=2)
            d[~ok] = np.inf
            pick = np.argmin(d, axis=0)
        return cands[pick, np.arange(N)], batch

    def _single_pose(self, pose):
        """(x, y, z, yaw), tilt for ONE pose given as a 4-vector or a 4x4 matrix, in plain floats; None
        for anything else (a batch, a bad shape: the general path handles and explains those)."""
        if isinstance(pose, np.ndarray) and pose.dtype == np.float64:
            P = pose
        else:
            try:
                P = np.asarray(pose, dtype=float)
            except (TypeError, ValueError):
                return None
        if P.shape == (4,):
            x, y, z, yaw = P.tolist()
            if not all(map(math.isfinite, (x, y, z, yaw))):
                return None
            return (x, y, z, yaw), 0.0
        if P.shape != (4, 4):
            return None
        (r00, r01, r02, px), (r10, r11, r12, py), (r20, r21, r22, pz), _ = P.tolist()
        cols = ((r00, r10, r20), (r01, r11, r21), (r02, r12, r22))
        err = max(abs(sum(a * b for a, b in zip(ci, cj)) - (1.0 if i == j else 0.0))
                  for i, ci in enumerate(cols) for j, cj in enumerate(cols))
        if not math.isfinite(err) or err > 1e-6 or not all(map(math.isfinite, (px, py, pz))):
            return None
        sign = -1.0 if self.g["tool_down"] else 1.0
        tilt = math.acos(max(-1.0, min(1.0, sign * r22)))
        return (px, py, pz, math.atan2(r10, r00)), tilt

    def _fast_single(self, pose, q_ref):
        """ik() of one reachable pose with Python floats (a few microseconds); None: use the general path."""
        got = self._single_pose(pose)
        if got is None:
            return None
        X, tilt = got
        if tilt > TILT_TOL or not (self.z_range[0] - LIMIT_TOL <= X[2] <= self.z_range[1] + LIMIT_TOL):
            return None
        Q, c, _ = self.fast(np.array(X))
        if abs(c) > 1 + SINGULAR_TOL:
            return None
        best, best_d = None, math.inf
        ref = None if q_ref is None else np.asarray(q_ref, dtype=float).tolist()
        if ref is not None and len(ref) != self.n:
            return None
        two_pi = 2 * math.pi
        for col in (0, 1):
            q = []
            for j, v in enumerate(Q[:, col].tolist()):
                lo, hi = self.qlim_list[j]
                revolute = j in self.revolute_set
                if revolute and not (lo - LIMIT_TOL <= v <= hi + LIMIT_TOL):
                    v += two_pi * math.ceil((lo - LIMIT_TOL - v) / two_pi)
                if not (lo - LIMIT_TOL <= v <= hi + LIMIT_TOL):
                    break
                v = min(max(v, lo), hi)
                if revolute and ref is not None:
                    # a full turn of room (limits [-pi, pi]): -pi and pi both fit; the one nearer q_ref
                    for alt in (v + two_pi, v - two_pi):
                        if lo - LIMIT_TOL <= alt <= hi + LIMIT_TOL and abs(alt - ref[j]) < abs(v - ref[j]):
                            v = min(max(alt, lo), hi)
                q.append(v)
            else:
                if ref is None:
                    return np.array(q)
                d = math.dist(q, ref)
                if d < best_d:
                    best, best_d = q, d
        return None if best is None else np.array(best)

    def ik(self, pose, q_ref=None):
        if self.narrow_limits:
            single = self._fast_single(pose, q_ref)
            if single is not None:
                return single
        fast = self._fast_ik(pose, q_ref)
        if fast is not None:
            out, batch = fast
            return out if batch else out[0]
        return self._per_pose_ik(pose, q_ref)

    def _per_pose_ik(self, pose, q_ref=None):
        """ik() through solve(): every 2 pi shift within the limits of every branch, the nearest to q_ref
        (the general path: joint limits wider than a turn, and the poses whose failure needs explaining)."""
        results, batch = self.solve(pose)
        N = len(results)
        ref = None if q_ref is None else np.asarray(q_ref, dtype=float)
        if ref is not None and not (ref.shape == (self.n,) or ref.shape == (N, self.n)):
            raise InputError(f"ik: q_ref must have shape ({self.n},) or ({N}, {self.n}), got {ref.shape}")
        out = np.empty((N, self.n))
        for i, res in enumerate(results):
            if isinstance(res, ScaraSymError):
                raise res
            if ref is None:
                out[i] = res.q[0]
            else:
                r = ref if ref.ndim == 1 else ref[i]
                out[i] = res.q[int(np.argmin(np.linalg.norm(res.q - r, axis=1)))]
        return out if batch else out[0]

    def reachable(self, points) -> np.ndarray:
        """True for each (x, y, z) point some configuration within the limits puts the tool at (any yaw)."""
        P = np.asarray(points, dtype=float)
        single = P.ndim == 1
        P = P.reshape(-1, 3) if P.shape[-1:] == (3,) else None
        if P is None:
            raise InputError(f"reachable: points must have shape (3,) or (N, 3), got {np.shape(points)}")
        u3 = np.array(self.g["u3"])
        # with the tool point on the yaw axis, the yaw joint does not move it: leave it free;
        # otherwise try yaws every half degree (the tool point then sweeps a circle)
        if np.allclose(u3, 0):
            yaws, free = [0.0], (self.g["arm"][2],)
        else:
            yaws, free = list(np.linspace(-math.pi, math.pi, 721)), ()
        ok = np.zeros(len(P), dtype=bool)
        for yaw in yaws:
            X = np.column_stack([P, np.full(len(P), yaw)])
            res, _ = self.solve(X, free)
            ok |= np.array([not isinstance(r, ScaraSymError) for r in res])
        return ok[0] if single else ok
