#!/usr/bin/env python3
"""Writes resources/robots/j2n6s200/ (URDF + OBJ meshes) from the classic DH table of the
Kinova Jaco2 6-DoF 2-finger arm in DESIGN.md. Simple shapes: a cylinder per link, a hand
cylinder and two box fingers. Re-run after changing a number: python3 tools/make_j2n6s200.py"""
import math, os

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "resources", "robots", "j2n6s200")
PI = math.pi
# (alpha, a, d, theta offset, sign of q): theta_i = sign * q_i + offset.
DH = [(PI / 2, 0.0, 0.2755, 0.0, -1), (PI, 0.41, 0.0, -PI / 2, 1), (PI / 2, 0.0, -0.0098, PI / 2, 1),
      (PI / 3, 0.0, -0.25008, 0.0, 1), (PI / 3, 0.0, -0.08556, -PI, 1), (PI, 0.0, -0.20278, PI / 2, 1)]
LIMITS = [None, (math.radians(47), math.radians(313)), (math.radians(19), math.radians(341)), None, None, None]
VEL = [math.radians(36)] * 3 + [math.radians(48)] * 3
MASS = [0.7477, 0.99, 0.6763, 0.426, 0.426, 0.5]   # links 1..6 (approximate, Kinova data sheet order)
RADIUS = [0.045, 0.04, 0.035, 0.03, 0.03, 0.03]
BASE_MASS = 0.46
HAND_MASS, FINGER_MASS = 0.6, 0.05
FINGER_HINGE_Z, FINGER_HINGE_Y, FINGER_LEN = -0.07, 0.05, 0.07


def mat_mul(A, B):
    return [[sum(A[i][k] * B[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def rz(t):
    c, s = math.cos(t), math.sin(t)
    return [[c, -s, 0], [s, c, 0], [0, 0, 1]]


def rx(t):
    c, s = math.cos(t), math.sin(t)
    return [[1, 0, 0], [0, c, -s], [0, s, c]]


def rpy(R):
    # URDF: R = Rz(yaw) Ry(pitch) Rx(roll)
    pitch = math.asin(max(-1.0, min(1.0, -R[2][0])))
    if abs(math.cos(pitch)) > 1e-9:
        roll = math.atan2(R[2][1], R[2][2])
        yaw = math.atan2(R[1][0], R[0][0])
    else:
        roll, yaw = math.atan2(-R[1][2], R[1][1]), 0.0
    return roll, pitch, yaw


def clean(v):
    return 0.0 if abs(v) < 1e-12 else v


def fmt(v):
    return " ".join("%.15g" % clean(x) for x in v)


def cylinder_obj(p0, p1, r, n=16):
    import itertools
    d = [p1[i] - p0[i] for i in range(3)]
    L = math.sqrt(sum(x * x for x in d))
    z = [x / L for x in d]
    a = [1, 0, 0] if abs(z[0]) < 0.9 else [0, 1, 0]
    x = [a[1] * z[2] - a[2] * z[1], a[2] * z[0] - a[0] * z[2], a[0] * z[1] - a[1] * z[0]]
    nx = math.sqrt(sum(c * c for c in x)); x = [c / nx for c in x]
    y = [z[1] * x[2] - z[2] * x[1], z[2] * x[0] - z[0] * x[2], z[0] * x[1] - z[1] * x[0]]
    vs = []
    for p in (p0, p1):
        for k in range(n):
            t = 2 * PI * k / n
            vs.append([p[i] + r * (math.cos(t) * x[i] + math.sin(t) * y[i]) for i in range(3)])
    fs = []
    for k in range(n):
        k1 = (k + 1) % n
        fs.append((k, k1, n + k1)); fs.append((k, n + k1, n + k))
    for k in range(1, n - 1):
        fs.append((0, k + 1, k)); fs.append((n, n + k, n + k + 1))
    return vs, fs


def box_obj(lo, hi):
    vs = [[(hi if (k >> i) & 1 else lo)[i] for i in range(3)] for k in range(8)]
    q = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
    fs = []
    for a, b, c, d in q:
        fs.append((a, b, c)); fs.append((a, c, d))
    return vs, fs


def write_obj(name, vs, fs):
    with open(os.path.join(ROOT, "meshes", name), "w") as f:
        f.write("# InkStudio j2n6s200 simple mesh (tools/make_j2n6s200.py)\n")
        for v in vs:
            f.write("v %s\n" % fmt(v))
        for a, b, c in fs:
            f.write("f %d %d %d\n" % (a + 1, b + 1, c + 1))


def inertial(m, r, L):
    ixx = m * (3 * r * r + L * L) / 12
    return ('    <inertial><mass value="%.4g"/><origin xyz="0 0 0"/>'
            '<inertia ixx="%.3g" ixy="0" ixz="0" iyy="%.3g" iyz="0" izz="%.3g"/></inertial>\n'
            % (m, ixx, ixx, m * r * r / 2))


def link(name, mesh, m, r, L, color):
    s = '  <link name="%s">\n' % name
    s += inertial(m, r, L)
    s += ('    <visual><geometry><mesh filename="meshes/%s"/></geometry>'
          '<material name="%s"><color rgba="%s"/></material></visual>\n' % (mesh, color[0], color[1]))
    s += '    <collision><geometry><mesh filename="meshes/%s"/></geometry></collision>\n' % mesh
    return s + "  </link>\n"


def main():
    os.makedirs(os.path.join(ROOT, "meshes"), exist_ok=True)
    out = ['<?xml version="1.0"?>\n',
           '<!-- Kinova Jaco2 6-DoF, 2-finger gripper (j2n6s200), authored for InkStudio from the\n'
           '     classic DH table in DESIGN.md by tools/make_j2n6s200.py. Link frame k is DH frame\n'
           '     k-1 rotated by joint k; j2n6s200_end_effector is DH frame 6 (between the fingertips,\n'
           '     z = approach direction, fingers close along y). Masses are approximate. -->\n',
           '<robot name="j2n6s200">\n']
    grey, dark = ("carbon", "0.25 0.25 0.28 1"), ("ring", "0.6 0.6 0.65 1")
    vs, fs = cylinder_obj([0, 0, 0], [0, 0, 0.12], 0.05); write_obj("base.obj", vs, fs)
    out.append(link("j2n6s200_link_base", "base.obj", BASE_MASS, 0.05, 0.12, dark))
    parent = "j2n6s200_link_base"
    origin_xyz, origin_rpy = [0, 0, 0], [0, 0, 0]
    for k in range(6):
        alpha, a, d, off, sign = DH[k]
        R = mat_mul(rz(off), rx(alpha))
        t = [a * math.cos(off), a * math.sin(off), d]
        name = "j2n6s200_link_%d" % (k + 1)
        if k == 5:
            p0, p1 = [0, 0, 0], [0, 0, -0.05]
        elif k == 0:
            p0, p1 = [0, 0, 0.12], t
        else:
            p0, p1 = [0, 0, 0], t
        if math.dist(p0, p1) < 0.03:  # joint 3's 9.8 mm offset: a short stub around the joint
            p0, p1 = [0, 0, 0.03], [0, 0, -0.03]
        vs, fs = cylinder_obj(p0, p1, RADIUS[k]); write_obj("link_%d.obj" % (k + 1), vs, fs)
        out.append(link(name, "link_%d.obj" % (k + 1), MASS[k], RADIUS[k], math.dist(p0, p1),
                        grey if k % 2 == 0 else dark))
        lim = LIMITS[k]
        jtype = "revolute" if lim else "continuous"
        j = '  <joint name="j2n6s200_joint_%d" type="%s">\n' % (k + 1, jtype)
        j += '    <parent link="%s"/><child link="%s"/>\n' % (parent, name)
        j += '    <origin xyz="%s" rpy="%s"/>\n' % (fmt(origin_xyz), fmt(origin_rpy))
        j += '    <axis xyz="0 0 %d"/>\n' % sign
        if lim:
            j += '    <limit lower="%.15g" upper="%.15g" effort="40" velocity="%.15g"/>\n' % (lim[0], lim[1], VEL[k])
        else:
            j += '    <limit effort="40" velocity="%.15g"/>\n' % VEL[k]
        out.append(j + "  </joint>\n")
        parent = name
        origin_xyz, origin_rpy = t, rpy(R)
    # Tool frame (DH frame 6) with the hand body.
    vs, fs = cylinder_obj([0, 0, -0.19], [0, 0, FINGER_HINGE_Z], 0.035); write_obj("hand.obj", vs, fs)
    out.append(link("j2n6s200_end_effector", "hand.obj", HAND_MASS, 0.035, 0.12, dark))
    out.append('  <joint name="j2n6s200_joint_end_effector" type="fixed">\n'
               '    <parent link="j2n6s200_link_6"/><child link="j2n6s200_end_effector"/>\n'
               '    <origin xyz="%s" rpy="%s"/>\n  </joint>\n' % (fmt(origin_xyz), fmt(origin_rpy)))
    vs, fs = box_obj([-0.01, -0.006, 0], [0.01, 0.006, FINGER_LEN]); write_obj("finger.obj", vs, fs)
    for k, (side, axis) in enumerate(((1, 1), (-1, -1))):
        name = "j2n6s200_link_finger_%d" % (k + 1)
        out.append(link(name, "finger.obj", FINGER_MASS, 0.01, FINGER_LEN, grey))
        out.append('  <joint name="j2n6s200_joint_finger_%d" type="revolute">\n'
                   '    <parent link="j2n6s200_end_effector"/><child link="%s"/>\n'
                   '    <origin xyz="0 %.15g %.15g" rpy="0 0 0"/>\n    <axis xyz="%d 0 0"/>\n'
                   '    <limit lower="0" upper="1.4" effort="2" velocity="1.0"/>\n  </joint>\n'
                   % (k + 1, name, side * FINGER_HINGE_Y, FINGER_HINGE_Z, axis))
    out.append("</robot>\n")
    with open(os.path.join(ROOT, "j2n6s200.urdf"), "w") as f:
        f.write("".join(out))


if __name__ == "__main__":
    main()
