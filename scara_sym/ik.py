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

import casadi as ca
import numpy as np

from .errors import InputError, ScaraSymError, UnreachableError

#: |cos B| within this of 1 is the elbow singularity (the two branches coincide)
SINGULAR_TOL = 1e-9
#: a tool axis tilted by more than this (rad) is not a SCARA pose
TILT_TOL = 1e-9
#: joint-limit tolerance (rad or m): a solution this close outside a limit is accepted (clipped)
LIMIT_TOL = 1e-10

_ND = np.ndarray
_F64 = np.dtype(np.float64)
_TWO_PI = 2 * math.pi
_atan2, _acos, _sqrt, _isfinite = math.atan2, math.acos, math.sqrt, math.isfinite
_ORTHO = 1e-6  # |R R^T - I| allowed in a pose's rotation part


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


def pose_ik_function(ik: ca.Function, solver: "ScaraIK") -> ca.Function:
    """pose_ik(T) -> (q, ok): the generated closed form `ik` of a 4x4 pose T (its 16 entries row by
    row) behind the checks of ScaraIK's one-pose path, as one CasADi Function: q is the first elbow
    branch (column 0 of ik's q at (x, y, z, atan2(R10, R00))), ok is 1 exactly when the pose is a
    SCARA's (a rotation about z, R R^T = I within 1e-6, the tool axis as the robot's), z within the
    stroke, the wrist within reach, and that branch within the joint limits without a 2 pi shift,
    i.e. when q is what ScaraIK.ik gives without q_ref (the first of ik_all); 0: ask ScaraIK.ik's
    other paths, which explain failures."""
    T = ca.SX.sym("T", 16)
    r00, r01, r02, x, r10, r11, r12, y, r20, r21, r22, z = ca.vertsplit(T[:12])
    Q, c, _ = ik(ca.vertcat(x, y, z, ca.atan2(r10, r00)))
    q = Q[:, 0]
    zmin, zmax = solver.z_range
    tests = [r02 == 0, r12 == 0, r20 == 0, r21 == 0, r22 == solver._vertical,
             ca.fabs(r00 * r00 + r01 * r01 - 1.0) <= _ORTHO, ca.fabs(r10 * r10 + r11 * r11 - 1.0) <= _ORTHO,
             ca.fabs(r00 * r10 + r01 * r11) <= _ORTHO, z >= zmin - LIMIT_TOL, z <= zmax + LIMIT_TOL,
             c >= -1.0 - SINGULAR_TOL, c <= 1.0 + SINGULAR_TOL]
    for j, (lo, hi) in enumerate(solver.qlim.tolist()):
        tests += [q[j] >= lo, q[j] <= hi]
    ok = tests[0]
    for t in tests[1:]:
        ok = ca.logic_and(ok, t)
    return ca.Function("pose_ik", [T], [q, ok], ["T"], ["q", "ok"])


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
        if np.any(err > _ORTHO):
            bad = int(np.argmax(err > _ORTHO))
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

    def __init__(self, robot, fast_ik, geometry: dict, backend=None):
        """fast_ik: the FastFunction of the generated `ik`; backend: the robot's (scara_sym.compiled), for
        the one-pose call of `pose_ik_function` (compiled backends only)."""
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
        # the single-pose fast path's constants, as plain floats
        self._tilt_sign = -1.0 if g["tool_down"] else 1.0
        self._vertical = self._tilt_sign  # R[2, 2] of a pose whose tool axis is vertical, as the robot's
        self._zmin, self._zmax = self.z_range[0] - LIMIT_TOL, self.z_range[1] + LIMIT_TOL
        (cx, cy), (ux, uy) = g["c0"], g["u3"]
        l1, l2 = float(g["l1"]), float(g["l2"])
        self._consts = (float(cx), float(cy), float(ux), float(uy), float(g["psi0"]), l1, l2,
                        l1 ** 2 + l2 ** 2, 2 * l1 * l2, float(g["b1"]), float(g["b2"]), float(g["z0"]))
        self._order = tuple(zip([*g["arm"], g["prismatic"]], [float(s) for s in g["signs"]]))
        self._joint_limits = tuple((j, lo, hi, lo - LIMIT_TOL, hi + LIMIT_TOL, j in self.revolute)
                                   for j, (lo, hi) in enumerate(self.qlim.tolist()))
        self._limits_flat = tuple(self.qlim.ravel().tolist())  # a SCARA-family chain has four joints
        # revolute joints whose range is (about) a turn or more: v +- 2 pi may fit too, when v is near a
        # limit (1e-9 of slack around the exact test that follows)
        self._full_turn = tuple((j, hi + LIMIT_TOL - _TWO_PI + 1e-9, lo - LIMIT_TOL + _TWO_PI - 1e-9)
                                for j, lo, hi, _, _, revolute in self._joint_limits
                                if revolute and hi - lo + 2 * LIMIT_TOL >= _TWO_PI - 1e-9)
        # every revolute range at most one turn: at most one 2 pi shift fits (the fast paths' case)
        self.narrow_limits = not np.any(np.diff(self.qlim[self.revolute], axis=1) > 2 * math.pi + LIMIT_TOL)
        # one 4x4 pose, no q_ref: the generated `ik` behind the pose's checks, one compiled call
        self._pose_ik = None
        if backend is not None and getattr(backend, "kind", "") == "compiled" and self.narrow_limits:
            from ._calls import FastFunction

            self._pose_ik = FastFunction(pose_ik_function(fast_ik.f, self), backend)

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
        """(x, y, z, yaw, tilt) of ONE well-formed pose (a 4-vector or a 4x4 matrix with finite entries
        and an orthonormal rotation, as poses_to_xyzyaw checks it) in plain floats; None for anything
        else (a batch, a bad shape or value: the general path handles and explains those)."""
        t = type(pose)
        if t is _ND and pose.dtype is _F64:
            P = pose
        elif (t is tuple or t is list) and len(pose) == 4 and all(type(v) is float or type(v) is int for v in pose):
            x, y, z, yaw = [float(v) for v in pose]
            return (x, y, z, yaw, 0.0) if math.isfinite(x + y + z + yaw) else None
        else:
            try:
                P = np.asarray(pose, dtype=float)
            except (TypeError, ValueError):
                return None
        shape = P.shape
        if shape == (4,):
            x, y, z, yaw = P.tolist()
            return (x, y, z, yaw, 0.0) if math.isfinite(x + y + z + yaw) else None
        if shape != (4, 4):
            return None
        r00, r01, r02, x, r10, r11, r12, y, r20, r21, r22, z, b0, b1, b2, b3 = P.ravel().tolist()
        # R R^T = I within _ORTHO (a NaN or inf in R fails a comparison); the rest finite
        if r02 == r12 == r20 == r21 == 0.0 and (r22 == 1.0 or r22 == -1.0):
            # a rotation about z, as a SCARA's are: the other entries of R R^T - I are exactly 0
            ok = (-_ORTHO <= r00 * r00 + r01 * r01 - 1.0 <= _ORTHO and -_ORTHO <= r10 * r10 + r11 * r11 - 1.0 <= _ORTHO
                  and -_ORTHO <= r00 * r10 + r01 * r11 <= _ORTHO)
        else:
            ok = (-_ORTHO <= r00 * r00 + r01 * r01 + r02 * r02 - 1.0 <= _ORTHO
                  and -_ORTHO <= r10 * r10 + r11 * r11 + r12 * r12 - 1.0 <= _ORTHO
                  and -_ORTHO <= r20 * r20 + r21 * r21 + r22 * r22 - 1.0 <= _ORTHO
                  and -_ORTHO <= r00 * r10 + r01 * r11 + r02 * r12 <= _ORTHO
                  and -_ORTHO <= r00 * r20 + r01 * r21 + r02 * r22 <= _ORTHO
                  and -_ORTHO <= r10 * r20 + r11 * r21 + r12 * r22 <= _ORTHO)
        if not (ok and math.isfinite(x + y + z + b0 + b1 + b2 + b3)):
            return None
        c = self._tilt_sign * r22
        tilt = math.acos(1.0 if c > 1.0 else -1.0 if c < -1.0 else c)
        return x, y, z, math.atan2(r10, r00), tilt

    def _fast_single(self, pose, q_ref):
        """ik() of one reachable pose in plain floats (about a microsecond): the closed form of
        derive/inverse_kinematics.py (the generated `ik`, whose batch path agrees with this to
        round-off), branch e = +1 then e = -1. None: use the general path (which explains a failure)."""
        if type(pose) is _ND and pose.dtype is _F64 and pose.shape == (4, 4):
            # the common case, a SCARA's pose: a rotation about z with the tool axis vertical (tilt
            # exactly 0: TILT_TOL is below acos of the first double under 1), where R R^T = I
            # within _ORTHO has three entries to check (NaN or inf fails a comparison); anything
            # else goes through _single_pose
            r00, r01, r02, x, r10, r11, r12, y, r20, r21, r22, z, b0, b1, b2, b3 = pose.ravel().tolist()
            if (r02 == r12 == r20 == r21 == 0.0 and r22 == self._vertical
                    and -_ORTHO <= r00 * r00 + r01 * r01 - 1.0 <= _ORTHO
                    and -_ORTHO <= r10 * r10 + r11 * r11 - 1.0 <= _ORTHO
                    and -_ORTHO <= r00 * r10 + r01 * r11 <= _ORTHO and _isfinite(x + y + z + b0 + b1 + b2 + b3)):
                yaw = _atan2(r10, r00)
            else:
                got = self._single_pose(pose)
                if got is None or got[4] > TILT_TOL:
                    return None
                x, y, z, yaw, _ = got
        else:
            got = self._single_pose(pose)
            if got is None or got[4] > TILT_TOL:
                return None
            x, y, z, yaw, _ = got
        if not self._zmin <= z <= self._zmax:
            return None
        cx, cy, ux, uy, psi0, l1, l2, lsq, two_l1l2, b1, b2, z0 = self._consts
        theta = yaw - psi0
        wx, wy = x - cx, y - cy
        if ux or uy:
            ct, st = math.cos(theta), math.sin(theta)
            wx -= ct * ux - st * uy
            wy -= st * ux + ct * uy
        c = (wx * wx + wy * wy - lsq) / two_l1l2  # cos B: |c| > 1 is out of reach
        if not -1.0 - SINGULAR_TOL <= c <= 1.0 + SINGULAR_TOL:
            return None
        c = 1.0 if c > 1.0 else -1.0 if c < -1.0 else c
        sB, cB, B, phi = l2 * _sqrt(1.0 - c * c), l1 + c * l2, _acos(c), _atan2(wy, wx)
        (i1, s1), (i2, s2), (i3, s3), (ip, sp) = self._order
        qp = sp * (z - z0)
        if q_ref is None:
            ref = None
        else:
            if type(q_ref) is _ND and q_ref.dtype is _F64:
                ref = q_ref.tolist()
            else:
                try:
                    ref = np.asarray(q_ref, dtype=float).tolist()
                except (TypeError, ValueError):
                    return None
            if type(ref) is not list or len(ref) != self.n:
                return None
        lo0, hi0, lo1, hi1, lo2, hi2, lo3, hi3 = self._limits_flat
        full_turn = self._full_turn
        best, best_d = None, math.inf
        for e in (1.0, -1.0):
            t1 = phi - _atan2(e * sB, cB) - b1
            t2 = e * B - b2 + b1
            q = [0.0, 0.0, 0.0, 0.0]
            q[i1], q[i2], q[i3], q[ip] = s1 * t1, s2 * t2, s3 * (theta - t1 - t2), qp
            # within the limits (the common case): nothing to shift or clip, and with q_ref, no joint
            # with a full turn of room near a limit (where -pi and pi would both fit)
            inside = lo0 <= q[0] <= hi0 and lo1 <= q[1] <= hi1 and lo2 <= q[2] <= hi2 and lo3 <= q[3] <= hi3
            if inside and ref is not None:
                for j, near_lo, near_hi in full_turn:
                    if not near_lo < q[j] < near_hi:
                        inside = False
                        break
            if not inside:
                q = self._within(q, ref)
                if q is None:
                    continue
            if ref is None:
                return np.array(q)
            d = math.dist(q, ref)
            if d < best_d:
                best, best_d = q, d
        return None if best is None else np.array(best)

    def _within(self, q, ref):
        """One branch's q (a list, changed in place) brought into the limits as _within_limits does
        (a revolute angle outside shifted by 2 pi; within LIMIT_TOL clipped), with each revolute joint
        that has a full turn of room at the representative nearer ref; None if a joint does not fit."""
        two_pi = _TWO_PI
        for j, lo, hi, lo_t, hi_t, revolute in self._joint_limits:
            v = q[j]
            if revolute and not lo_t <= v <= hi_t:
                v += two_pi * math.ceil((lo_t - v) / two_pi)
            if not lo_t <= v <= hi_t:
                return None
            v = lo if v < lo else hi if v > hi else v
            if revolute and ref is not None:
                # a full turn of room (limits [-pi, pi]): -pi and pi both fit; the one nearer q_ref
                r = ref[j]
                for alt in (v + two_pi, v - two_pi):
                    if lo_t <= alt <= hi_t and abs(alt - r) < abs(v - r):
                        v = lo if alt < lo else hi if alt > hi else alt
            q[j] = v
        return q

    def ik(self, pose, q_ref=None):
        if self._pose_ik is not None and q_ref is None and type(pose) is _ND and pose.shape == (4, 4):
            try:
                q, ok = self._pose_ik.call(pose.reshape(16))
            except InputError:  # not finite: the paths below say what is wrong, in their words
                ok = 0.0
            if ok:
                return q
            if self._pose_ik.native is None:  # no native call path: the Python floats below are faster
                self._pose_ik = None
        if self.narrow_limits:
            single = self._fast_single(pose, q_ref)
            if single is not None:
                return single
        fast = self._fast_ik(pose, q_ref)
        if fast is not None:
            out, batch = fast
            return out if batch else out[0]
        return self.per_pose_ik(pose, q_ref)

    def per_pose_ik(self, pose, q_ref=None):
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
