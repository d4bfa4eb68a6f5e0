#!/usr/bin/env python3
"""Deterministic generator for the mocap-render demo data (Python 3 stdlib only).

Writes, from hand-authored keyframes:
  skeleton.asf  - a skeleton with the CMU bone names and hierarchy (root + 30 bones)
  run.amc       - a running loop (120 fps)
  throw.amc     - an overarm right-handed throw (120 fps)

Usage:
  python3 data/generator/generate.py [--out DIR]
  python3 data/generator/generate.py [--out DIR] --joints 0,10,20 --clip run|throw

Conventions (see README.md): world y up, the person faces +z, their left is +x.
Rotation order XYZ means R = Rz(z) * Ry(y) * Rx(x) (column vectors, x applied first).
Forward kinematics: G_root = C_r M_r C_r^-1, p_root = position + T;
G_b = G_p C_b M_b C_b^-1, end_b = start_b + G_b (direction_b * length_b).
"""

import argparse
import math
import os
import sys

GEN_NAME = "data/generator/generate.py"
FPS = 120
LENGTH_UNIT = 0.45                 # ASF :units length
M_PER_UNIT = 0.0254 / LENGTH_UNIT  # metres per file length unit
# Planted contact points are put this far above the floor so that rounding to
# 6 significant digits never pushes them below y = 0.
FLOOR_EPS = 0.0001

# ----------------------------------------------------------------------------
# Small 3x3 linear algebra (row-major tuples)
# ----------------------------------------------------------------------------


def rad(d):
    return d * math.pi / 180.0


def deg(r):
    return r * 180.0 / math.pi


def mmul(a, b):
    return (
        (a[0][0] * b[0][0] + a[0][1] * b[1][0] + a[0][2] * b[2][0],
         a[0][0] * b[0][1] + a[0][1] * b[1][1] + a[0][2] * b[2][1],
         a[0][0] * b[0][2] + a[0][1] * b[1][2] + a[0][2] * b[2][2]),
        (a[1][0] * b[0][0] + a[1][1] * b[1][0] + a[1][2] * b[2][0],
         a[1][0] * b[0][1] + a[1][1] * b[1][1] + a[1][2] * b[2][1],
         a[1][0] * b[0][2] + a[1][1] * b[1][2] + a[1][2] * b[2][2]),
        (a[2][0] * b[0][0] + a[2][1] * b[1][0] + a[2][2] * b[2][0],
         a[2][0] * b[0][1] + a[2][1] * b[1][1] + a[2][2] * b[2][1],
         a[2][0] * b[0][2] + a[2][1] * b[1][2] + a[2][2] * b[2][2]))


def mvec(a, v):
    return (a[0][0] * v[0] + a[0][1] * v[1] + a[0][2] * v[2],
            a[1][0] * v[0] + a[1][1] * v[1] + a[1][2] * v[2],
            a[2][0] * v[0] + a[2][1] * v[1] + a[2][2] * v[2])


def mT(a):
    return ((a[0][0], a[1][0], a[2][0]),
            (a[0][1], a[1][1], a[2][1]),
            (a[0][2], a[1][2], a[2][2]))


IDENT = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))


def vadd(a, b):
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


def vsub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def vscale(a, s):
    return (a[0] * s, a[1] * s, a[2] * s)


def vdot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def vlen(a):
    return math.sqrt(vdot(a, a))


def vnorm(a):
    n = vlen(a)
    return (a[0] / n, a[1] / n, a[2] / n)


def rotx(d):
    c, s = math.cos(rad(d)), math.sin(rad(d))
    return ((1.0, 0.0, 0.0), (0.0, c, -s), (0.0, s, c))


def roty(d):
    c, s = math.cos(rad(d)), math.sin(rad(d))
    return ((c, 0.0, s), (0.0, 1.0, 0.0), (-s, 0.0, c))


def rotz(d):
    c, s = math.cos(rad(d)), math.sin(rad(d))
    return ((c, -s, 0.0), (s, c, 0.0), (0.0, 0.0, 1.0))


def euler_xyz(x, y, z):
    """R = Rz(z) Ry(y) Rx(x), degrees."""
    return mmul(rotz(z), mmul(roty(y), rotx(x)))


def rot_axis(axis, d):
    """Rotation by d degrees about a (not necessarily unit) axis."""
    n = vlen(axis)
    if n < 1e-15 or abs(d) < 1e-15:
        return IDENT
    x, y, z = axis[0] / n, axis[1] / n, axis[2] / n
    c, s = math.cos(rad(d)), math.sin(rad(d))
    t = 1.0 - c
    return ((t * x * x + c, t * x * y - s * z, t * x * z + s * y),
            (t * x * y + s * z, t * y * y + c, t * y * z - s * x),
            (t * x * z - s * y, t * y * z + s * x, t * z * z + c))


def rot_log(m):
    """Rotation vector (axis * angle in radians) of a rotation matrix."""
    tr = m[0][0] + m[1][1] + m[2][2]
    c = max(-1.0, min(1.0, (tr - 1.0) * 0.5))
    ang = math.acos(c)
    v = (m[2][1] - m[1][2], m[0][2] - m[2][0], m[1][0] - m[0][1])
    if ang < 1e-9:
        return (v[0] * 0.5, v[1] * 0.5, v[2] * 0.5)
    if math.pi - ang < 1e-6:
        # near 180 degrees: axis from the diagonal
        xx = math.sqrt(max(0.0, (m[0][0] + 1) / 2))
        yy = math.sqrt(max(0.0, (m[1][1] + 1) / 2))
        zz = math.sqrt(max(0.0, (m[2][2] + 1) / 2))
        if xx >= yy and xx >= zz:
            ax = (xx, (m[0][1]) / (2 * xx), (m[0][2]) / (2 * xx))
        elif yy >= zz:
            ax = ((m[0][1]) / (2 * yy), yy, (m[1][2]) / (2 * yy))
        else:
            ax = ((m[0][2]) / (2 * zz), (m[1][2]) / (2 * zz), zz)
        return vscale(vnorm(ax), ang)
    k = ang / (2.0 * math.sin(ang))
    return (v[0] * k, v[1] * k, v[2] * k)


def rot_pow(m, f):
    """m^f for a rotation matrix (same axis, angle scaled by f)."""
    v = rot_log(m)
    a = vlen(v)
    if a < 1e-15:
        return IDENT
    return rot_axis(v, deg(a) * f)


def wrap_near(a, ref):
    while a - ref > 180.0:
        a -= 360.0
    while a - ref < -180.0:
        a += 360.0
    return a


def to_euler_xyz(m, prev=None):
    """Angles (x, y, z) in degrees with m = Rz(z) Ry(y) Rx(x); the solution
    nearest to prev when given."""
    sy = max(-1.0, min(1.0, -m[2][0]))
    y = deg(math.asin(sy))
    if abs(sy) < 0.9999999:
        x = deg(math.atan2(m[2][1], m[2][2]))
        z = deg(math.atan2(m[1][0], m[0][0]))
    else:  # gimbal lock: put everything in x
        z = 0.0 if prev is None else prev[2]
        r = mmul(mT(rotz(z)), m)
        r = mmul(mT(roty(y)), r)
        x = deg(math.atan2(r[2][1], r[1][1]))
    sols = [(x, y, z), (x + 180.0, 180.0 - y, z + 180.0)]
    if prev is None:
        return tuple(wrap_near(a, 0.0) for a in sols[0])
    best = None
    for s in sols:
        s = tuple(wrap_near(a, p) for a, p in zip(s, prev))
        d = sum((a - p) ** 2 for a, p in zip(s, prev))
        if best is None or d < best[0]:
            best = (d, s)
    return best[1]


# ----------------------------------------------------------------------------
# Number formatting
# ----------------------------------------------------------------------------


def fmt(v):
    if abs(v) < 1e-9:
        v = 0.0
    s = "%.6g" % v
    if s == "-0":
        s = "0"
    return s


# ----------------------------------------------------------------------------
# Skeleton authoring (metres, degrees).  Left side given; right side mirrored
# in x (axis angles (a, b, c) mirror to (a, -b, -c); limits of ry/rz mirror).
# ----------------------------------------------------------------------------

def _dirlen(d, length):
    return (vnorm(d), length)


S3, C3 = math.sin(rad(3.0)), math.cos(rad(3.0))
S4, C4 = math.sin(rad(4.0)), math.cos(rad(4.0))
S32, C32 = math.sin(rad(32.0)), math.cos(rad(32.0))

# name, parent, (direction, length m), axis deg, dofs, limits (deg)
LEFT_LEG = [
    ("lhipjoint", "root", _dirlen((0.10, -0.075, 0.02), vlen((0.10, -0.075, 0.02))),
     (0.0, 0.0, 0.0), [], []),
    ("lfemur", "lhipjoint", _dirlen((-S3, -C3, 0.0), 0.43), (0.0, 0.0, -3.0),
     ["rx", "ry", "rz"], [(-160, 40), (-70, 60), (-40, 70)]),
    ("ltibia", "lfemur", _dirlen((-S3, -C3, 0.0), 0.42), (0.0, 0.0, -3.0),
     ["rx"], [(-5, 170)]),
    ("lfoot", "ltibia", _dirlen((0.0, -S32, C32), 0.15), (32.0, 0.0, 0.0),
     ["rx", "rz"], [(-50, 70), (-40, 40)]),
    ("ltoes", "lfoot", _dirlen((0.0, 0.0, 1.0), 0.06), (0.0, 0.0, 0.0),
     ["rx"], [(-90, 45)]),
]
SPINE = [
    ("lowerback", "root", _dirlen((0.0, 0.12, -0.01), vlen((0.0, 0.12, -0.01))),
     (0.0, 0.0, 0.0), ["rx", "ry", "rz"], [(-30, 60), (-40, 40), (-40, 40)]),
    ("upperback", "lowerback", _dirlen((0.0, 0.13, 0.0), 0.13), (0.0, 0.0, 0.0),
     ["rx", "ry", "rz"], [(-30, 60), (-40, 40), (-40, 40)]),
    ("thorax", "upperback", _dirlen((0.0, 0.15, 0.015), vlen((0.0, 0.15, 0.015))),
     (0.0, 0.0, 0.0), ["rx", "ry", "rz"], [(-30, 60), (-40, 40), (-40, 40)]),
    ("lowerneck", "thorax", _dirlen((0.0, 0.085, 0.02), vlen((0.0, 0.085, 0.02))),
     (0.0, 0.0, 0.0), ["rx", "ry", "rz"], [(-40, 60), (-50, 50), (-40, 40)]),
    ("upperneck", "lowerneck", _dirlen((0.0, 0.08, 0.012), vlen((0.0, 0.08, 0.012))),
     (0.0, 0.0, 0.0), ["rx", "ry", "rz"], [(-40, 60), (-50, 50), (-40, 40)]),
    ("head", "upperneck", _dirlen((0.0, 0.175, 0.0), 0.175), (0.0, 0.0, 0.0),
     ["rx", "ry", "rz"], [(-40, 60), (-50, 50), (-40, 40)]),
]
HAND_AXIS = (0.0, 90.0, 4.0)
LEFT_ARM = [
    ("lclavicle", "thorax", _dirlen((0.17, 0.035, -0.03), vlen((0.17, 0.035, -0.03))),
     (0.0, 0.0, 0.0), ["ry", "rz"], [(-30, 30), (-20, 40)]),
    ("lhumerus", "lclavicle", _dirlen((S4, -C4, 0.0), 0.30), (0.0, 90.0, 4.0),
     ["rx", "ry", "rz"], [(-180, 180), (-180, 180), (-180, 180)]),
    ("lradius", "lhumerus", _dirlen((S4, -C4, 0.0), 0.26), (0.0, 0.0, 4.0),
     ["rx"], [(-160, 5)]),
    ("lwrist", "lradius", _dirlen((S4, -C4, 0.0), 0.05), HAND_AXIS,
     ["ry"], [(-90, 90)]),
    ("lhand", "lwrist", _dirlen((S4, -C4, 0.0), 0.08), HAND_AXIS,
     ["rx", "rz"], [(-80, 90), (-40, 40)]),
    ("lfingers", "lhand", _dirlen((S4, -C4, 0.0), 0.07), HAND_AXIS,
     ["rx"], [(-30, 100)]),
    ("lthumb", "lwrist", _dirlen((-0.012, -0.035, 0.035), vlen((-0.012, -0.035, 0.035))),
     HAND_AXIS, ["rx", "rz"], [(-45, 45), (-45, 45)]),
]


def _mirror(spec):
    out = []
    for name, parent, (d, length), axis, dofs, limits in spec:
        name = "r" + name[1:]
        if parent[0] == "l":
            parent = "r" + parent[1:]
        d = (-d[0], d[1], d[2])
        axis = (axis[0], -axis[1], -axis[2])
        lim = []
        for dof, (lo, hi) in zip(dofs, limits):
            lim.append((lo, hi) if dof == "rx" else (-hi, -lo))
        out.append((name, parent, (d, length), axis, dofs, lim))
    return out


# Depth-first order: lhipjoint.., rhipjoint.., lowerback, upperback, thorax,
# lowerneck, upperneck, head, lclavicle.. (thumb after fingers), rclavicle..
BONE_SPEC = LEFT_LEG + _mirror(LEFT_LEG) + SPINE + LEFT_ARM + _mirror(LEFT_ARM)

HIERARCHY_ORDER = [b[0] for b in BONE_SPEC]


def asf_text():
    out = []
    out.append(":version 1.10")
    out.append(":name mocap-render-demo")
    out.append(":units")
    out.append("  mass 1.0")
    out.append("  length %s" % fmt(LENGTH_UNIT))
    out.append("  angle deg")
    out.append(":documentation")
    out.append("  generated by %s" % GEN_NAME)
    out.append(":root")
    out.append("   order TX TY TZ RX RY RZ")
    out.append("   axis XYZ")
    out.append("   position 0 0 0")
    out.append("   orientation 0 0 0")
    out.append(":bonedata")
    for i, (name, parent, (d, length), axis, dofs, limits) in enumerate(BONE_SPEC):
        out.append("  begin")
        out.append("     id %d" % (i + 1))
        out.append("     name %s" % name)
        out.append("     direction %s %s %s" % tuple(fmt(c) for c in d))
        out.append("     length %s" % fmt(length / M_PER_UNIT))
        out.append("     axis %s %s %s  XYZ" % tuple(fmt(c) for c in axis))
        if dofs:
            out.append("    dof %s" % " ".join(dofs))
            for j, (lo, hi) in enumerate(limits):
                out.append("    %s (%s %s)" % ("limits" if j == 0 else "      ", fmt(lo), fmt(hi)))
        out.append("  end")
    out.append(":hierarchy")
    out.append("  begin")
    children = {}
    for name, parent, *_ in BONE_SPEC:
        children.setdefault(parent, []).append(name)
    for p in ["root"] + [b[0] for b in BONE_SPEC]:
        if p in children:
            out.append("    %s %s" % (p, " ".join(children[p])))
    out.append("  end")
    return "\n".join(out) + "\n"


# ----------------------------------------------------------------------------
# ASF / AMC parsing and forward kinematics (used on the written files)
# ----------------------------------------------------------------------------


class Bone(object):
    __slots__ = ("name", "parent", "direction", "length", "axis", "dofs", "C", "Ci", "vec")


class Skeleton(object):
    def __init__(self):
        self.bones = []
        self.by_name = {}
        self.length_unit = 1.0
        self.m_per_unit = 0.0254
        self.position = (0.0, 0.0, 0.0)
        self.orientation = (0.0, 0.0, 0.0)
        self.root_order = ["TX", "TY", "TZ", "RX", "RY", "RZ"]
        self.Cr = IDENT


def parse_asf(text):
    sk = Skeleton()
    section = None
    cur = None
    parents = {}
    lines = text.replace("\r", "").split("\n")
    for raw in lines:
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        if line.startswith(":"):
            toks = line.split()
            section = toks[0][1:].lower()
            continue
        toks = line.split()
        key = toks[0].lower()
        if section == "units":
            if key == "length":
                sk.length_unit = float(toks[1])
                sk.m_per_unit = 0.0254 / sk.length_unit
        elif section == "root":
            if key == "order":
                sk.root_order = [t.upper() for t in toks[1:]]
            elif key == "position":
                sk.position = tuple(float(t) for t in toks[1:4])
            elif key == "orientation":
                sk.orientation = tuple(float(t) for t in toks[1:4])
        elif section == "bonedata":
            if key == "begin":
                cur = Bone()
                cur.dofs = []
                cur.axis = (0.0, 0.0, 0.0)
            elif key == "end":
                sk.bones.append(cur)
                sk.by_name[cur.name] = cur
                cur = None
            elif key == "name":
                cur.name = toks[1]
            elif key == "direction":
                cur.direction = tuple(float(t) for t in toks[1:4])
            elif key == "length":
                cur.length = float(toks[1])
            elif key == "axis":
                cur.axis = tuple(float(t) for t in toks[1:4])
                if len(toks) > 4 and toks[4].upper() != "XYZ":
                    raise ValueError("only axis order XYZ is supported")
            elif key == "dof":
                cur.dofs = [t.lower() for t in toks[1:]]
        elif section == "hierarchy":
            if key in ("begin", "end"):
                continue
            for c in toks[1:]:
                parents[c] = toks[0]
    for b in sk.bones:
        b.parent = parents[b.name]
        b.C = euler_xyz(*b.axis)
        b.Ci = mT(b.C)
        L = b.length * sk.m_per_unit
        b.vec = (b.direction[0] * L, b.direction[1] * L, b.direction[2] * L)
    sk.Cr = euler_xyz(*sk.orientation)
    # bones must be in an order where parents come first (ours are DFS)
    seen = {"root"}
    for b in sk.bones:
        if b.parent not in seen:
            raise ValueError("bone %s listed before its parent" % b.name)
        seen.add(b.name)
    return sk


def parse_amc(text, sk):
    """Returns a list of frames; each frame a dict name -> list of floats
    (root translations converted to metres, angles in degrees)."""
    frames = []
    cur = None
    radians = False
    for raw in text.replace("\r", "").split("\n"):
        line = raw.strip()
        if not line or line.startswith("#"):
            continue
        if line.startswith(":"):
            if line.upper().startswith(":RADIANS"):
                radians = True
            continue
        toks = line.split()
        if len(toks) == 1 and toks[0].isdigit():
            if int(toks[0]) != len(frames) + 1:
                raise ValueError("frame number out of sequence")
            cur = {}
            frames.append(cur)
            continue
        name = toks[0]
        vals = [float(t) for t in toks[1:]]
        if name == "root":
            d = dict(zip(sk.root_order, vals))
            t = [d.get("TX", 0.0) * sk.m_per_unit, d.get("TY", 0.0) * sk.m_per_unit,
                 d.get("TZ", 0.0) * sk.m_per_unit]
            r = [d.get("RX", 0.0), d.get("RY", 0.0), d.get("RZ", 0.0)]
            if radians:
                r = [deg(a) for a in r]
            cur["root"] = t + r
        else:
            b = sk.by_name[name]
            if len(vals) != len(b.dofs):
                raise ValueError("wrong value count for %s" % name)
            if radians:
                vals = [deg(v) if dof[0] == "r" else v for v, dof in zip(vals, b.dofs)]
            cur[name] = vals
    return frames


def bone_M(b, vals):
    x = y = z = 0.0
    if vals:
        for dof, v in zip(b.dofs, vals):
            if dof == "rx":
                x = v
            elif dof == "ry":
                y = v
            elif dof == "rz":
                z = v
    return euler_xyz(x, y, z)


def bone_local(b, vals):
    """C M C^-1 for a bone."""
    return mmul(b.C, mmul(bone_M(b, vals), b.Ci))


def fk(sk, pose):
    """World rotations and end positions (metres).  pose: dict name -> values;
    root -> [tx, ty, tz (m), rx, ry, rz (deg)]."""
    r = pose.get("root", [0.0] * 6)
    Mr = euler_xyz(r[3], r[4], r[5])
    G = {"root": mmul(sk.Cr, mmul(Mr, mT(sk.Cr)))}
    pos = sk.position
    P = {"root": (pos[0] * sk.m_per_unit + r[0], pos[1] * sk.m_per_unit + r[1],
                  pos[2] * sk.m_per_unit + r[2])}
    for b in sk.bones:
        g = mmul(G[b.parent], bone_local(b, pose.get(b.name)))
        G[b.name] = g
        P[b.name] = vadd(P[b.parent], mvec(g, b.vec))
    return G, P


def local_from_world(sk, b, G_parent, G_world, prev=None):
    """Euler channel values (in b.dofs order) that give bone b the world
    rotation G_world under a parent with world rotation G_parent."""
    R = mmul(mT(G_parent), G_world)
    M = mmul(b.Ci, mmul(R, b.C))
    pv = None
    if prev is not None:
        d = dict(zip(b.dofs, prev))
        pv = (d.get("rx", 0.0), d.get("ry", 0.0), d.get("rz", 0.0))
    x, y, z = to_euler_xyz(M, pv)
    d = {"rx": x, "ry": y, "rz": z}
    return [d[k] for k in b.dofs]


# ----------------------------------------------------------------------------
# Keyframe curves
# ----------------------------------------------------------------------------


def hermite(p0, m0, p1, m1, u):
    u2 = u * u
    u3 = u2 * u
    return ((2 * u3 - 3 * u2 + 1) * p0 + (u3 - 2 * u2 + u) * m0
            + (-2 * u3 + 3 * u2) * p1 + (u3 - u2) * m1)


class EasedSpline(object):
    """Monotone (Fritsch-Carlson) cubic Hermite spline through (time, value)
    keys: eases in and out of every local extremum and of the end keys, never
    overshoots.  Constant outside the keys.  A key (time, value, slope) sets
    its slope explicitly (used for the whip of the throw)."""

    def __init__(self, keys):
        ks = sorted(keys)
        self.t = [k[0] for k in ks]
        self.v = [k[1] for k in ks]
        n = len(ks)
        sec = [(self.v[i + 1] - self.v[i]) / (self.t[i + 1] - self.t[i]) for i in range(n - 1)]
        m = [0.0] * n
        for i in range(1, n - 1):
            a, b = sec[i - 1], sec[i]
            if len(ks[i]) > 2 and ks[i][2] is not None:
                m[i] = ks[i][2]      # explicit slope (value per unit time)
            elif a * b <= 0.0:
                m[i] = 0.0
            else:
                h0 = self.t[i] - self.t[i - 1]
                h1 = self.t[i + 1] - self.t[i]
                w1 = 2 * h1 + h0
                w2 = h1 + 2 * h0
                m[i] = (w1 + w2) / (w1 / a + w2 / b)
        self.m = m

    def __call__(self, t):
        if t <= self.t[0]:
            return self.v[0]
        if t >= self.t[-1]:
            return self.v[-1]
        lo, hi = 0, len(self.t) - 1
        while hi - lo > 1:
            mid = (lo + hi) // 2
            if self.t[mid] <= t:
                lo = mid
            else:
                hi = mid
        h = self.t[hi] - self.t[lo]
        u = (t - self.t[lo]) / h
        return hermite(self.v[lo], self.m[lo] * h, self.v[hi], self.m[hi] * h, u)


def smoothstep(a, b, x):
    if x <= a:
        return 0.0
    if x >= b:
        return 1.0
    u = (x - a) / (b - a)
    return u * u * (3 - 2 * u)


# ----------------------------------------------------------------------------
# Posing helpers
# ----------------------------------------------------------------------------


def solve6(A, b):
    """Solve a small dense linear system (Gaussian elimination, partial pivoting)."""
    n = len(b)
    M = [list(A[i]) + [b[i]] for i in range(n)]
    for c in range(n):
        p = max(range(c, n), key=lambda r: abs(M[r][c]))
        M[c], M[p] = M[p], M[c]
        piv = M[c][c]
        if abs(piv) < 1e-300:
            piv = 1e-300
        for r in range(c + 1, n):
            f = M[r][c] / piv
            if f != 0.0:
                for k in range(c, n + 1):
                    M[r][k] -= f * M[c][k]
    x = [0.0] * n
    for r in range(n - 1, -1, -1):
        s = M[r][n] - sum(M[r][k] * x[k] for k in range(r + 1, n))
        x[r] = s / (M[r][r] if abs(M[r][r]) > 1e-300 else 1e-300)
    return x


def leg_chain(sk, side, G_root, p_root, q):
    """Ankle position and foot world rotation for leg channels
    q = [femur rx, ry, rz, tibia rx, foot rx, rz]."""
    hip = sk.by_name[side + "hipjoint"]
    fem = sk.by_name[side + "femur"]
    tib = sk.by_name[side + "tibia"]
    foot = sk.by_name[side + "foot"]
    g = mmul(G_root, bone_local(hip, None))
    p = vadd(p_root, mvec(g, hip.vec))
    g = mmul(g, bone_local(fem, q[0:3]))
    p = vadd(p, mvec(g, fem.vec))
    g = mmul(g, bone_local(tib, q[3:4]))
    p = vadd(p, mvec(g, tib.vec))
    g = mmul(g, bone_local(foot, q[4:6]))
    return p, g


ROT_W = 0.15  # metres per radian when weighting orientation errors


def lm_solve(fun, q0, free, iters=60, min_knee=0.5):
    """Damped Gauss-Newton on the channels q[free] minimising |fun(q)|.
    q[3] is a knee and is kept >= min_knee.  Returns (q, |residual|)."""
    q = list(q0)
    r = fun(q)
    err = math.sqrt(sum(x * x for x in r))
    n = len(free)
    for _ in range(iters):
        if err < 1e-11:
            break
        h = 1e-5
        J = []
        for j in free:
            qq = list(q)
            qq[j] += h
            rj = fun(qq)
            J.append([(rj[i] - r[i]) / h for i in range(len(r))])
        A = [[sum(J[a][i] * J[b][i] for i in range(len(r))) + (1e-9 if a == b else 0.0)
              for b in range(n)] for a in range(n)]
        g = [-sum(J[a][i] * r[i] for i in range(len(r))) for a in range(n)]
        dq = solve6(A, g)
        step = 1.0
        while True:
            qn = list(q)
            for k, j in enumerate(free):
                qn[j] += step * dq[k]
            if qn[3] < min_knee:
                qn[3] = min_knee
            rn = fun(qn)
            en = math.sqrt(sum(x * x for x in rn))
            if en < err or step < 1e-3:
                break
            step *= 0.5
        if en >= err:
            break
        q, r, err = qn, rn, en
    return q, err


def leg_ik(sk, side, G_root, p_root, ankle_t, Gf_t, q0):
    """All six leg channels: ankle at ankle_t, foot world rotation Gf_t."""
    def fun(q):
        p, g = leg_chain(sk, side, G_root, p_root, q)
        e = vsub(p, ankle_t)
        w = rot_log(mmul(Gf_t, mT(g)))
        return [e[0], e[1], e[2], w[0] * ROT_W, w[1] * ROT_W, w[2] * ROT_W]
    return lm_solve(fun, q0, range(6))


def leg_ik_ball(sk, side, G_root, p_root, ball_t, q0):
    """Femur rx, rz and knee so that the ball of the foot reaches ball_t; the
    femur twist and the foot channels stay as given in q0."""
    vec = sk.by_name[side + "foot"].vec

    def fun(q):
        p, g = leg_chain(sk, side, G_root, p_root, q)
        b = vadd(p, mvec(g, vec))
        return list(vsub(b, ball_t))
    return lm_solve(fun, q0, (0, 2, 3))


def set_neck(sk, pose, G_thorax, H_world):
    """Spread the rotation from the thorax to a wanted head world rotation
    evenly over lowerneck, upperneck and head."""
    R = mmul(mT(G_thorax), H_world)
    P = rot_pow(R, 1.0 / 3.0)
    g = G_thorax
    for name in ("lowerneck", "upperneck", "head"):
        b = sk.by_name[name]
        gw = mmul(g, P)
        pose[name] = local_from_world(sk, b, g, gw, None)
        g = mmul(g, bone_local(b, pose[name]))


def arm_swing_twist(side, plane, elev, ext_rot):
    """Upper-arm rotation relative to the thorax from anatomical angles:
    plane of elevation (0 = sideways, 90 = forward, <0 behind), elevation
    (0 = hanging, 90 = horizontal) and external (+) / internal (-) rotation."""
    p = rad(plane)
    if side == "r":
        u = (-math.sin(rad(elev)) * math.cos(p), -math.cos(rad(elev)), math.sin(rad(elev)) * math.sin(p))
        S = rot_axis((-math.sin(p), 0.0, -math.cos(p)), elev)
        return mmul(rot_axis(u, ext_rot), S)
    u = (math.sin(rad(elev)) * math.cos(p), -math.cos(rad(elev)), math.sin(rad(elev)) * math.sin(p))
    S = rot_axis((math.sin(p), 0.0, -math.cos(p)), -elev)
    return mmul(rot_axis(u, -ext_rot), S)


def set_arm(sk, pose, side, G_thorax, R_rel, elbow_flex, prev=None):
    """Set the humerus so that its world rotation is G_thorax * R_rel (the
    clavicle only moves the shoulder), and the elbow flexion (+ = bent)."""
    clav = sk.by_name[side + "clavicle"]
    hum = sk.by_name[side + "humerus"]
    G_clav = mmul(G_thorax, bone_local(clav, pose[clav.name]))
    pv = None if prev is None else prev.get(hum.name)
    pose[hum.name] = local_from_world(sk, hum, G_clav, mmul(G_thorax, R_rel), pv)
    pose[side + "radius"] = [-elbow_flex]


def copy_pose(p):
    return {k: list(v) for k, v in p.items()}


# ----------------------------------------------------------------------------
# AMC writing
# ----------------------------------------------------------------------------


def amc_text(sk, frames, comments=()):
    out = ["# generated by %s" % GEN_NAME]
    for c in comments:
        out.append("# " + c)
    out.append(":FULLY-SPECIFIED")
    out.append(":DEGREES")
    for i, f in enumerate(frames):
        out.append("%d" % (i + 1))
        r = f["root"]
        vals = [r[0] / M_PER_UNIT, r[1] / M_PER_UNIT, r[2] / M_PER_UNIT, r[3], r[4], r[5]]
        out.append("root " + " ".join(fmt(v) for v in vals))
        for b in sk.bones:
            if b.dofs:
                out.append(b.name + " " + " ".join(fmt(v) for v in f[b.name]))
    return "\n".join(out) + "\n"


# ----------------------------------------------------------------------------
# Foot contact helpers
# ----------------------------------------------------------------------------

def foot_pitch(sk, G, side):
    """Heel-up angle of a foot in degrees (0 = flat, like the rest pose)."""
    d = mvec(G[side + "foot"], sk.by_name[side + "foot"].direction)
    rest = sk.by_name[side + "foot"].direction
    return deg(math.atan2(-d[1], math.hypot(d[0], d[2]))) - deg(math.atan2(-rest[1], math.hypot(rest[0], rest[2])))


# ----------------------------------------------------------------------------
# Shared clip helpers
# ----------------------------------------------------------------------------


class HermiteKeys(object):
    """Cubic Hermite spline through (t, value) keys with Catmull-Rom interior
    tangents and given end slopes (value per unit t)."""

    def __init__(self, keys, slope0=0.0, slope1=0.0):
        ks = sorted(keys)
        self.t = [k[0] for k in ks]
        self.v = [k[1] for k in ks]
        n = len(ks)
        m = [0.0] * n
        m[0], m[-1] = slope0, slope1
        for i in range(1, n - 1):
            m[i] = (self.v[i + 1] - self.v[i - 1]) / (self.t[i + 1] - self.t[i - 1])
        self.m = m

    def __call__(self, t):
        if t <= self.t[0]:
            return self.v[0] + self.m[0] * (t - self.t[0])
        if t >= self.t[-1]:
            return self.v[-1] + self.m[-1] * (t - self.t[-1])
        i = 0
        while self.t[i + 1] < t:
            i += 1
        h = self.t[i + 1] - self.t[i]
        return hermite(self.v[i], self.m[i] * h, self.v[i + 1], self.m[i + 1] * h,
                       (t - self.t[i]) / h)


def pose_fill(sk, pose):
    """Complete a partial pose with zeros for missing bones."""
    out = dict(pose)
    for b in sk.bones:
        if b.dofs and b.name not in out:
            out[b.name] = [0.0] * len(b.dofs)
    return out


def foot_target(sk, side, ball, yaw, pitch):
    """Ankle position and foot world rotation that put the ball of the foot
    (the foot bone's end) at `ball`, turned by yaw (+ = toes towards +x) and
    with the heel raised by pitch degrees (0 = flat)."""
    Gf = mmul(roty(yaw), rotx(pitch))
    ankle = vsub(ball, mvec(Gf, sk.by_name[side + "foot"].vec))
    return ankle, Gf


def solve_legs(sk, pose, targets, state):
    """Leg IK for both legs.  targets: side -> dict with
      ankle, Gf      full target (stance), used with weight w_full
      ball, free_q   ball target and [femur ry, foot rx, foot rz] (swing)
      w_full         blend weight of the full solution (1 = stance)
      toes           toes rx
    state keeps warm starts between frames."""
    r = pose["root"]
    G_root = euler_xyz(r[3], r[4], r[5])
    p_root = (r[0], r[1], r[2])
    worst = 0.0
    for side in ("l", "r"):
        t = targets[side]
        w = t["w_full"]
        qf = qs = None
        if w > 0.0:
            q0 = state.get(side + "full", [-10.0, 0.0, 0.0, 20.0, -10.0, 0.0])
            qf, err = leg_ik(sk, side, G_root, p_root, t["ankle"], t["Gf"], q0)
            state[side + "full"] = qf
            if w >= 1.0:
                worst = max(worst, err)
        if w < 1.0:
            q0 = list(state.get(side + "swing", [-10.0, 0.0, 0.0, 40.0, 0.0, 0.0]))
            q0[1], q0[4], q0[5] = t["free_q"]
            qs, err = leg_ik_ball(sk, side, G_root, p_root, t["ball"], q0)
            state[side + "swing"] = qs
            worst = max(worst, err)
        if qf is None:
            q = qs
        elif qs is None:
            q = qf
        else:
            q = [a * (1.0 - w) + b * w for a, b in zip(qs, qf)]
        pose[side + "femur"] = q[0:3]
        pose[side + "tibia"] = q[3:4]
        pose[side + "foot"] = q[4:6]
        pose[side + "toes"] = [t["toes"]]
    return worst


def toes_for_tip_height(sk, side, G, P, height):
    """Toes rx that puts the toe tip at `height` (bisection; larger rx points
    the toes further down)."""
    tb = sk.by_name[side + "toes"]
    lo, hi = -90.0, 45.0
    for _ in range(50):
        mid = 0.5 * (lo + hi)
        g = mmul(G[side + "foot"], bone_local(tb, [mid]))
        y = P[side + "foot"][1] + mvec(g, tb.vec)[1]
        if y > height:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


# ----------------------------------------------------------------------------
# The run: a periodic gait cycle.  The root moves forward at constant speed
# with a periodic bounce and sway; each foot's ball is fixed on the floor
# during stance and follows a keyed arc during swing; legs by IK; trunk, arms
# and head from periodic keyframe curves.
# ----------------------------------------------------------------------------

RUN_PERIOD = 80            # frames per gait cycle (two steps): 0.667 s, 180 steps/min
RUN_CYCLES = 6             # 480 frames = 4 s
RUN_STANCE = 25            # frames of ground contact per step (0.208 s)
RUN_SPEED = 3.3            # m/s
RUN_TD_Z = 0.32            # ball of the foot ahead of the root at touchdown (m)
RUN_FOOT_X = 0.07          # stance ball of foot |x| (m)
RUN_YAW = 5.0              # toe-out (deg)
RUN_PELVIS_TILT = 4.0
# root height: lowest at mid-stance, highest in mid-flight (period = one step)
RUN_Y_MEAN, RUN_Y_AMP = 0.945, 0.025
# heel-up angle (deg) of a stance foot over its stance, frame 0 = touchdown
RUN_PITCH = EasedSpline([(0, -4), (4, 0), (10, 0), (15, 6), (19, 20), (24, 50)])
RUN_TIP = 3                # last contact frames pivot over the toe tip ...
RUN_TIP_ANGLE = 30.0       # ... lifting the ball of the foot by this angle
# Swing keys of the left leg (frames after its touchdown), between the IK
# solutions at toe-off and touchdown: femur rx (-hip flexion), tibia rx
# (knee flexion), foot rx (+ plantarflexion).
RUN_SW_FEMUR_RX = [(30, 3), (38, -10), (46, -27), (54, -41), (62, -47), (71, -40)]
RUN_SW_KNEE = [(30, 62), (38, 92), (46, 110), (54, 106), (62, 78), (70, 30)]
RUN_SW_ANKLE = [(30, 20), (40, 12), (52, 0), (64, -6), (72, -4)]


def _run_root(k):
    """Root x, y (m) at cycle frame k (frame 0 = left touchdown)."""
    ph = k / float(RUN_PERIOD)
    mid = (RUN_STANCE - 1) / 2.0 / RUN_PERIOD
    y = RUN_Y_MEAN - RUN_Y_AMP * math.cos(4 * math.pi * (ph - mid))
    x = 0.012 * math.sin(2 * math.pi * (ph - mid + 0.25))
    return x, y


def _run_upper(sk, k, prev):
    """Root rotation, trunk, head and arms for cycle frame k."""
    ph = k / float(RUN_PERIOD)
    c = math.cos(2 * math.pi * ph)
    pose = {}
    root_x, root_y = _run_root(k)
    root_yaw = -6.0 * c
    root_roll = 4.0 * math.sin(2 * math.pi * (ph + 0.05))
    pose["root"] = [root_x, root_y, 0.0, RUN_PELVIS_TILT, root_yaw, root_roll]
    twist = 4.0 * c
    pose["lowerback"] = [5.0, twist, -0.27 * root_roll]
    pose["upperback"] = [3.0, twist, -0.27 * root_roll]
    pose["thorax"] = [0.0, twist, -0.27 * root_roll]
    pose["lclavicle"] = [4.0 * c, 2.0]
    pose["rclavicle"] = [4.0 * c, -2.0]
    for side in ("l", "r"):
        sg = 1.0 if side == "l" else -1.0
        pose[side + "wrist"] = [0.0]
        pose[side + "hand"] = [10.0, 0.0]
        pose[side + "fingers"] = [55.0]
        pose[side + "thumb"] = [10.0, sg * 10.0]
    G, _ = fk(sk, pose_fill(sk, pose))
    set_neck(sk, pose, G["thorax"], rotx(4.0))
    for side, sgn, off in (("l", 1.0, 0.0), ("r", -1.0, 0.5)):
        p = ph + off
        flex = 2.0 - 29.0 * math.cos(2 * math.pi * (p - 0.03))
        elbow = 84.0 - 10.0 * math.cos(2 * math.pi * (p - 0.05))
        R = mmul(rotz(sgn * 10.0), mmul(roty(-sgn * 12.0), rotx(-flex)))
        set_arm(sk, pose, side, G["thorax"], R, elbow, prev)
    return pose


def make_run(sk):
    n = RUN_PERIOD
    S = RUN_STANCE
    v = RUN_SPEED / FPS                      # metres per frame
    uppers = []
    prev = None
    for k in range(n):
        prev = _run_upper(sk, k, prev)
        uppers.append(prev)
    uppers[0] = _run_upper(sk, 0, uppers[-1])
    legs = {}
    worst = 0.0
    for side, sgn, off in (("l", 1.0, 0), ("r", -1.0, n // 2)):
        # stance by IK: ball of the foot planted, heel rising
        q = [None] * n
        toes = [0.0] * n
        q0 = [-30.0, 10.0 * sgn, 0.0, 20.0, 0.0, 0.0]
        for rep in range(2):
            for j in range(S):
                pose = uppers[(j + off) % n]
                r = pose["root"]
                pitch = RUN_PITCH(j)
                jb = S - RUN_TIP - 1     # last frame with the ball of the foot down
                # (root-relative: a planted point moves back at the running speed)
                ball = (sgn * RUN_FOOT_X, FLOOR_EPS, RUN_TD_Z - v * j)
                toes[j] = -max(0.0, pitch)
                if j > jb:
                    # push off over the toe tip: it stays put, the ball rises
                    th = RUN_TIP_ANGLE * (j - jb) / float(RUN_TIP)
                    L = vlen(sk.by_name[side + "toes"].vec)
                    Ry = roty(sgn * RUN_YAW)
                    tip = vadd(ball, mvec(Ry, (0.0, 0.0, L)))
                    ball = vadd(tip, mvec(Ry, (0.0, L * math.sin(rad(th)), -L * math.cos(rad(th)))))
                    toes[j] = th - pitch
                ankle, Gf = foot_target(sk, side, ball, sgn * RUN_YAW, pitch)
                q0, err = leg_ik(sk, side, euler_xyz(r[3], r[4], r[5]), (r[0], r[1], r[2]),
                                 ankle, Gf, q0)
                q[j] = q0
                if rep == 1:
                    worst = max(worst, err)
            q0 = q[0]
        # swing: Hermite from toe-off to touchdown through the keys
        a, b = S - 1, n
        keys = {0: RUN_SW_FEMUR_RX, 3: RUN_SW_KNEE, 4: RUN_SW_ANKLE}
        for ch in range(6):
            mid = [(t, val) for t, val in keys.get(ch, [])]
            if ch in (1, 2, 5):   # twist, abduction, inversion: straight through
                mid = []
            sp = HermiteKeys([(a, q[a][ch])] + mid + [(b, q[0][ch])],
                             q[a][ch] - q[a - 1][ch], q[1][ch] - q[0][ch])
            for j in range(S, n):
                if ch == 0:
                    q[j] = [0.0] * 6
                q[j][ch] = sp(j)
        legs[side] = (q, toes, off)
    # swing toes: stay level with the floor as the foot peels off, then relax
    for side, sgn, off in (("l", 1.0, 0), ("r", -1.0, n // 2)):
        q, toes, off = legs[side]
        for j in range(S, n):
            pose = pose_fill(sk, uppers[(j + off) % n])
            pose[side + "femur"] = q[j][0:3]
            pose[side + "tibia"] = [q[j][3]]
            pose[side + "foot"] = q[j][4:6]
            G, P = fk(sk, pose)
            pitch = foot_pitch(sk, G, side)
            relaxed = 4.0 * smoothstep(S + 4, S + 16, j) * (1.0 - smoothstep(n - 16, n - 4, j))
            # the toes may point down only as far as the ball's height allows
            # (and relax at most 5 degrees per frame)
            need = min(0.5 * P[side + "foot"][1], 0.004 * (j - S + 1)) + FLOOR_EPS
            toes[j] = min(relaxed, toes[j - 1] + 5.0, toes_for_tip_height(sk, side, G, P, need))
    frames = []
    for k in range(RUN_CYCLES * n):
        f = copy_pose(uppers[k % n])
        for side in ("l", "r"):
            q, toes, off = legs[side]
            j = (k - off) % n
            f[side + "femur"] = list(q[j][0:3])
            f[side + "tibia"] = [q[j][3]]
            f[side + "foot"] = list(q[j][4:6])
            f[side + "toes"] = [toes[j]]
        f["root"][2] = RUN_SPEED * k / float(FPS)
        frames.append(f)
    return frames, {"speed": RUN_SPEED, "ik_residual": worst}


# ----------------------------------------------------------------------------
# The throw: an overarm right-handed throw toward +z, authored as eased
# splines through keys (times in seconds).  Stand, wind up (turn right,
# weight on the right foot, left knee up, right arm back), stride onto the
# left foot, rotate hips then trunk, whip the arm through, release, follow
# through, step the right foot up beside the left and stand.
# ----------------------------------------------------------------------------

THROW_FRAMES = 540          # 4.5 s
RELEASE_T = 221 / 120.0     # intended release (source frame 221)


def _tracks(rows):
    """rows: (t, v1, v2, ...) where each v may be a number or (value, slope).
    Returns one EasedSpline per column."""
    ncol = len(rows[0]) - 1
    out = []
    for c in range(ncol):
        keys = []
        for r in rows:
            v = r[c + 1]
            if v is None:
                continue
            if isinstance(v, tuple):
                keys.append((r[0], v[0], v[1]))
            else:
                keys.append((r[0], v))
        out.append(EasedSpline(keys))
    return out


# root: x, y, z (m), tilt rx (+ forward), yaw ry (+ = turned left), roll rz
THROW_ROOT = _tracks([
    (0.00, 0.00, 1.000, 0.00, 0, 0, 0),
    (0.50, 0.00, 1.000, 0.00, 0, 0, 0),
    (0.90, -0.01, 0.975, 0.00, 2, -35, 0),
    (1.25, 0.00, 0.960, 0.03, 0, -50, 0),
    (1.50, -0.01, 0.935, 0.16, -3, -48, 0),
    (1.65, None, None, None, None, -38, None),
    (1.72, -0.02, 0.905, 0.36, -3, None, -2),    # left foot lands
    (1.75, None, None, None, None, -18, None),
    (1.79, 0.00, 0.900, 0.40, 0, None, -3),
    (RELEASE_T, None, None, None, None, 2, None),
    (1.90, 0.02, 0.895, 0.45, 5, None, -3),
    (1.95, None, None, None, None, 16, None),
    (2.20, 0.03, 0.875, 0.53, 10, 25, 0),
    (2.50, 0.00, 0.900, 0.58, 8, 16, 0),
    (2.90, -0.03, 0.950, 0.64, 3, 0, 0),
    (3.40, -0.04, 0.995, 0.65, 0, -8, 0),
    (3.90, -0.04, 1.000, 0.65, 0, -8, 0),
])
# spine total: flexion (+ forward), twist (+ left), side bend (+ right)
THROW_SPINE = _tracks([
    (0.00, 2, 0, 0), (0.50, 2, 0, 0), (0.90, 0, -15, 3), (1.25, -3, -25, 5),
    (1.50, -6, -30, 8), (1.65, -8, -30, 6), (1.75, -3, -18, -4), (RELEASE_T, 8, 4, -16),
    (1.95, 20, 14, -20), (2.10, 32, 16, -15), (2.25, 40, 15, -10), (2.60, 25, 5, -3),
    (3.20, 5, 0, 0), (3.80, 2, 0, 0)])
# head in the world: yaw, pitch (+ looking down)
THROW_HEAD = _tracks([
    (0.00, 0, 3), (0.50, 0, 3), (1.20, -10, -3), (1.72, -5, -5), (2.00, 5, 5),
    (2.30, 10, 20), (3.00, 0, 5), (3.80, 0, 3)])
# clavicles: right ry (+ forward), rz (- up); left ry (+ back), rz (+ up)
THROW_CLAV = _tracks([
    (0.00, 0, 0, 0, 0), (0.50, 0, 0, 0, 0), (1.50, -12, -8, -8, 8), (1.72, -15, -10, -6, 8),
    (1.92, 10, -12, 12, 3), (2.20, 15, -5, 8, 0), (3.20, 0, 0, 0, 0)])
# right arm relative to the thorax: plane, elevation, external rotation, elbow.
# The whip: from maximum external rotation (0.06 s before the release) every
# arm channel speeds up linearly to the release (explicit slopes in deg/s)
# and slows down after it, so the hand is fastest at the release.  The
# release posture and slopes were chosen for a hand velocity of about
# 10.5 m/s, 32 degrees above horizontal, toward +z.
THROW_RARM = _tracks([
    (0.00, 0, 8, 0, 12), (0.50, 0, 8, 0, 12), (0.85, -75, 30, -10, 20),
    (1.15, -45, 65, 20, 50), (1.45, -25, 88, 70, 85), (1.70, -20, 92, 110, 92),
    (RELEASE_T - 0.06, 0.2, 101.6, 151.2, 103.4),
    (RELEASE_T, (0, -7), (105, 113), (130, -705), (85, -613)),
    (RELEASE_T + 0.06, 12, 101, 108.9, 66.6),
    (2.05, 62, 75, 30, 30), (2.30, 100, 55, -30, 35), (2.70, 80, 35, -20, 35),
    (3.30, 10, 8, 0, 12), (3.80, 0, 8, 0, 12)])
# right hand: wrist ry (pronation -), hand rx (+ flexion), hand rz, fingers rx
THROW_RHAND = _tracks([
    (0.00, 0, 5, 0, 35), (0.50, 0, 5, 0, 35), (1.45, 0, -25, 0, 35), (1.83, 0, -40, 0, 35),
    (1.92, -20, 10, 0, 30), (2.05, -50, 35, 0, 25), (2.60, -20, 15, 0, 30),
    (3.40, 0, 5, 0, 30)])
# left arm relative to the thorax: plane, elevation, external rotation, elbow
THROW_LARM = _tracks([
    (0.00, 0, 8, 0, 12), (0.50, 0, 8, 0, 12), (0.90, 40, 40, 0, 30),
    (1.30, 15, 88, 0, 20), (1.72, 20, 90, -10, 25), (1.92, 80, 50, -30, 100),
    (2.20, 60, 30, -20, 90), (3.20, 5, 8, 0, 12), (3.80, 0, 8, 0, 12)])
# feet: ball of the foot x, height, z (m), yaw (+ toes to +x), heel-up pitch
THROW_LFOOT = _tracks([
    (0.00, 0.10, 0.0, 0.13, 7, 0), (0.55, 0.10, 0.0, 0.13, 7, 0),
    (0.85, None, 0.0, None, -10, 15), (1.05, 0.10, 0.0, 0.13, -20, 25),
    (1.30, 0.02, 0.20, 0.10, -35, 35), (1.50, 0.05, 0.14, 0.50, -25, 15),
    (1.60, None, None, None, None, -8), (1.66, 0.06, 0.03, 0.80, -10, None),
    (1.72, 0.06, 0.0, 0.82, -8, 0)])
THROW_RFOOT = _tracks([
    (0.00, -0.10, 0.0, 0.13, -7, 0), (0.60, -0.10, 0.0, 0.13, -7, 0),
    (0.85, None, None, None, None, 12), (1.10, None, None, None, -35, None),
    (1.15, None, None, None, None, 0), (1.75, -0.10, 0.0, 0.13, -35, 0),
    (1.95, None, None, None, None, 35), (2.10, None, None, None, -20, None),
    (2.15, None, None, None, None, 60), (2.30, -0.10, 0.03, 0.20, None, 55),
    (2.55, -0.13, 0.12, 0.50, -15, 25), (2.80, -0.14, 0.03, 0.76, -10, 0),
    (2.90, -0.14, 0.0, 0.78, -10, 0)])
THROW_LFOOT_DOWN = [(0.0, 1.10), (1.72, 99.0)]   # intervals with the ball on the floor
THROW_RFOOT_DOWN = [(0.0, 2.30), (2.90, 99.0)]
# In the air the foot is placed by position only with relaxed angles:
# femur twist (ry), foot rx (+ plantarflexed), foot rz; blended with the full
# foot-orientation solution over THROW_BLEND s after lift-off / before landing.
THROW_LSWING = _tracks([(1.10, 0, 15, 0), (1.40, 5, 20, 0), (1.72, 10, 5, 0)])
THROW_RSWING = _tracks([(2.30, 0, 25, 0), (2.60, 0, 15, 0), (2.90, 0, 0, 0)])
THROW_BLEND = 0.12


def _on_floor(intervals, t):
    return any(a <= t <= b for a, b in intervals)


def _throw_frame(sk, t, state):
    pose = {}
    x, y, z, tilt, yaw, roll = [c(t) for c in THROW_ROOT]
    pose["root"] = [x, y, z, tilt, yaw, roll]
    flex, twist, bend = [c(t) for c in THROW_SPINE]
    for name, w in (("lowerback", 0.35), ("upperback", 0.35), ("thorax", 0.30)):
        pose[name] = [flex * w, twist * w, bend * w]
    rcy, rcz, lcy, lcz = [c(t) for c in THROW_CLAV]
    pose["rclavicle"] = [rcy, rcz]
    pose["lclavicle"] = [lcy, lcz]
    wr, hx, hz, fx = [c(t) for c in THROW_RHAND]
    pose["rwrist"] = [wr]
    pose["rhand"] = [hx, hz]
    pose["rfingers"] = [fx]
    pose["rthumb"] = [-20.0, 15.0]
    pose["lwrist"] = [0.0]
    pose["lhand"] = [10.0, 0.0]
    pose["lfingers"] = [25.0]
    pose["lthumb"] = [10.0, 10.0]
    G, _ = fk(sk, pose_fill(sk, pose))
    hy, hp = [c(t) for c in THROW_HEAD]
    set_neck(sk, pose, G["thorax"], mmul(roty(hy), rotx(hp)))
    prev = state.get("pose")
    p, e, r, el = [c(t) for c in THROW_RARM]
    set_arm(sk, pose, "r", G["thorax"], arm_swing_twist("r", p, e, r), el, prev)
    p, e, r, el = [c(t) for c in THROW_LARM]
    set_arm(sk, pose, "l", G["thorax"], arm_swing_twist("l", p, e, r), el, prev)
    targets = {}
    for side, tr, down, sw in (("l", THROW_LFOOT, THROW_LFOOT_DOWN, THROW_LSWING),
                               ("r", THROW_RFOOT, THROW_RFOOT_DOWN, THROW_RSWING)):
        bx, by, bz, fyaw, fpitch = [c(t) for c in tr]
        ball = (bx, by + FLOOR_EPS, bz)
        ankle, Gf = foot_target(sk, side, ball, fyaw, fpitch)
        if _on_floor(down, t):
            toes = -max(0.0, fpitch)
            w = 1.0
        else:
            toes = None
            a = max(e for s, e in down if e <= t)
            b = min(s for s, e in down if s >= t)
            w = max(1.0 - smoothstep(a, a + THROW_BLEND, t), smoothstep(b - THROW_BLEND, b, t))
        targets[side] = {"ankle": ankle, "Gf": Gf, "ball": ball, "w_full": w,
                         "free_q": [c(t) for c in sw], "toes": 0.0 if toes is None else toes}
        state.setdefault("toes_air", {})[side] = toes is None
    err = solve_legs(sk, pose, targets, state)
    # toes in the air: relaxed but kept above the floor
    G, P = fk(sk, pose)
    for side in ("l", "r"):
        if state["toes_air"][side]:
            prev_t = prev[side + "toes"][0] if prev else 0.0
            pose[side + "toes"] = [min(5.0, prev_t + 5.0, toes_for_tip_height(
                sk, side, G, P, 0.2 * P[side + "foot"][1] + 0.8 * FLOOR_EPS))]
    state["pose"] = pose
    return pose, err


def hand_point(P):
    """The ball: the midpoint of the rfingers bone."""
    return vscale(vadd(P["rhand"], P["rfingers"]), 0.5)


def hand_speeds(sk, frames):
    """Central-difference velocity (m/s) of the rfingers midpoint per frame."""
    pts = [hand_point(fk(sk, f)[1]) for f in frames]
    vel = [None] * len(pts)
    for i in range(1, len(pts) - 1):
        vel[i] = vscale(vsub(pts[i + 1], pts[i - 1]), FPS / 2.0)
    return pts, vel


def make_throw(sk):
    state = {}
    frames = []
    worst = 0.0
    for i in range(THROW_FRAMES):
        pose, err = _throw_frame(sk, i / float(FPS), state)
        frames.append(pose)
        worst = max(worst, err)
    return frames, {"ik_residual": worst}


def find_release(sk, frames):
    """Release = the frame (1-based) of peak rfingers-midpoint speed."""
    _, vel = hand_speeds(sk, frames)
    best = None
    for i, v in enumerate(vel):
        if v is not None and (best is None or vlen(v) > vlen(vel[best])):
            best = i
    v = vel[best]
    return best + 1, vlen(v), deg(math.atan2(v[1], math.hypot(v[0], v[2]))), v


# ----------------------------------------------------------------------------
# Command line
# ----------------------------------------------------------------------------


def write_file(path, text):
    with open(path, "w", newline="\n") as f:
        f.write(text)


def read_file(path):
    with open(path, "r") as f:
        return f.read()


def joints_csv(out_dir, clip, frames_arg):
    sk = parse_asf(read_file(os.path.join(out_dir, "skeleton.asf")))
    frames = parse_amc(read_file(os.path.join(out_dir, clip + ".amc")), sk)
    idx = []
    for tok in frames_arg.split(","):
        tok = tok.strip()
        if not tok:
            continue
        k = int(tok)
        if k < 0 or k >= len(frames):
            raise SystemExit("error: frame %d out of range (clip has %d frames, 0-based)"
                             % (k, len(frames)))
        idx.append(k)
    lines = ["frame,bone,x,y,z"]

    def f9(v):
        s = "%.9f" % v
        return "0.000000000" if s == "-0.000000000" else s
    for k in idx:
        _, P = fk(sk, frames[k])
        for name in ["root"] + [b.name for b in sk.bones]:
            p = P[name]
            lines.append("%d,%s,%s,%s,%s" % (k, name, f9(p[0]), f9(p[1]), f9(p[2])))
    sys.stdout.write("\n".join(lines) + "\n")


def main(argv=None):
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description="Generate the mocap-render demo skeleton and clips.")
    ap.add_argument("--out", default=os.path.dirname(here),
                    help="output folder (default: the data/ folder beside this script)")
    ap.add_argument("--joints", metavar="FRAME[,FRAME...]",
                    help="print world joint positions (metres) of these 0-based frames "
                         "of the written files as CSV instead of generating")
    ap.add_argument("--clip", choices=("run", "throw"), help="clip for --joints")
    args = ap.parse_args(argv)
    if args.joints is not None:
        if not args.clip:
            ap.error("--joints needs --clip run|throw")
        joints_csv(args.out, args.clip, args.joints)
        return 0
    os.makedirs(args.out, exist_ok=True)
    asf = asf_text()
    write_file(os.path.join(args.out, "skeleton.asf"), asf)
    sk = parse_asf(asf)  # work with the numbers exactly as written
    run, run_info = make_run(sk)
    write_file(os.path.join(args.out, "run.amc"), amc_text(sk, run))
    throw, throw_info = make_throw(sk)
    # the release frame is measured on the rounded data, as a reader sees it
    text = amc_text(sk, throw)
    rel, speed, elev, vel = find_release(sk, parse_amc(text, sk))
    comments = ["release at source frame %d (t = %d/120 s)" % (rel - 1, rel - 1),
                "source frames count from 0: source frame N is the AMC frame numbered N+1"]
    write_file(os.path.join(args.out, "throw.amc"), amc_text(sk, throw, comments))
    print("wrote skeleton.asf, run.amc (%d frames), throw.amc (%d frames) to %s"
          % (len(run), len(throw), args.out))
    print("run: %.2f m/s, leg IK residual %.2g m" % (run_info["speed"], run_info["ik_residual"]))
    print("throw: leg IK residual %.2g m; release at source frame %d (0-based), hand %.2f m/s, "
          "%.1f deg above horizontal, velocity (%.2f, %.2f, %.2f) m/s"
          % (throw_info["ik_residual"], rel - 1, speed, elev, vel[0], vel[1], vel[2]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
