#!/usr/bin/env python3
"""Writes the simulated rig's models from one table of dimensions.

Outputs (all committed; rerun after editing the table):
  resources/hand/seedumi_hand.urdf   20-DoF hand for the 3D view (primitives)
  resources/hand/seedumi_exo.urdf    the exoskeleton's outer links, same joints
  resources/hand/meshes/exo_*.stl    binary STL, one per exo link
  resources/sim/scene.xml            MuJoCo scene template: table, the hand on a
                                     mocap mount, position servos, the exo layer,
                                     the fisheye_mount site, and the place the
                                     objects of resources/sim/objects/*.json go

Standard library only. Hand frame: palm centre at the origin, fingers along
+x, thumb toward +y (a right hand), dorsal side +z, palm facing -z. Flexion is
positive about +y, so it curls the fingers toward the palm. Joint names and
limits are those of core/hand/hand_layout.cpp (Wuji vendor URDF).
"""
import math
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)

# --- the table --------------------------------------------------------------
LIMITS = {
    "cmc_flex": (-1.187, 1.291), "cmc_abd": (-1.484, 0.698), "mcp": (-1.047, 1.57), "ip": (-1.047, 1.57),
    "mcp_flex": (-1.047, 1.57), "mcp_abd": (-0.698, 0.698), "pip": (-1.047, 2.094), "dip": (-1.047, 1.57),
}
PALM_HALF = (0.045, 0.042, 0.011)  # m
# Fingers: knuckle (x, y), abduction-to-flexion offset, phalanx lengths (m)
# (proximal + offset = the vendor's 52 mm for the index), capsule radius.
FINGERS = [
    ("index", (0.045, 0.027), 0.008, (0.044, 0.0295, 0.025), 0.0085),
    ("middle", (0.047, 0.009), 0.008, (0.048, 0.0320, 0.0265), 0.0088),
    ("ring", (0.045, -0.009), 0.008, (0.044, 0.0300, 0.025), 0.0083),
    ("little", (0.039, -0.027), 0.008, (0.034, 0.0230, 0.021), 0.0075),
]
# Thumb: base on the thenar side of the palm, yawed toward the fingers and
# pitched below the palm; metacarpal, proximal, distal lengths; radius.
THUMB_BASE = (-0.012, 0.034, -0.012)
THUMB_YAW_DEG = 50.0
THUMB_PITCH_DEG = 25.0
THUMB_LENGTHS = (0.045, 0.034, 0.027)
THUMB_RADIUS = 0.0095
LINK_MASS = {"proximal": 0.022, "middle": 0.012, "distal": 0.009, "knuckle": 0.004}
# Servo and joint defaults (robot side; the human side is re-parameterised at
# load time, see drivers/sim/sim_params.cpp). kp N m/rad, force N m.
SERVO = {
    "mcp_flex": (8.0, 0.90), "mcp_abd": (6.0, 0.50), "pip": (8.0, 0.70), "dip": (5.0, 0.45),
    "cmc_flex": (8.0, 0.90), "cmc_abd": (8.0, 0.80), "mcp": (8.0, 0.70), "ip": (5.0, 0.45),
}
JOINT_DAMPING, JOINT_FRICTION, JOINT_ARMATURE = 0.12, 0.010, 0.001
# The calibration objects are data: resources/sim/objects/<name>.json (shape,
# size, pose, softness, grasp types), put into scene.xml where the
# seedumi:objects comment is when the scene loads (drivers/sim/object_catalog.cpp).
OBJECTS_MARKER = "<!-- seedumi:objects -->"
# Where the mount starts: the rigid block's grasp (block at (0.45, 0, 0.02),
# its centre (0.070, 0.024, -0.046) in the palm frame).
HOME_MOUNT = (0.45 - 0.070, 0.0 - 0.024, 0.02 + 0.046)
TABLE_HEIGHT_M = 0.75  # table top (z = 0) above the floor of the task scenes
FREE_SITE = (0.30, -0.35, 0.25)  # free-space gestures: nothing within reach


def fmt(*v):
    return " ".join(f"{x + 0.0:.6g}" for x in v)


# --- task scenes (resources/sim/task-<name>.xml) ----------------------------
# Each task scene is the rig scene with the task's bodies in place of the five
# fixed objects; resources/sim/tasks/<name>.json says how the operator works
# it, how its start is randomised and how success is judged. Free bodies carry
# a freejoint; fixed props that are randomised (basket, wipe region) are mocap
# bodies, so their pose lives in mjData like the free bodies'. Positions here
# are the centres of the randomisation ranges.
TASK_COMMENT = ('<!-- Task scene "{}": {} The hand, table and servos are those of\n'
                '     scene.xml; resources/sim/tasks/ holds the task data file. -->\n')
TASK_DEFAULTS = (
    '    <default class="task"><geom contype="1" conaffinity="3" condim="4" friction="0.9 0.01 0.0005" '
    'solmix="1" solref="0.02 1" solimp="0.6 0.8 0.002 0.5 2" group="0"/></default>\n'
    '    <default class="task_surface"><geom contype="1" conaffinity="1" condim="3" friction="0.5 0.005 0.0001" '
    'group="0"/></default>\n'
    '    <default class="prop"><geom contype="1" conaffinity="1" condim="3" friction="0.6 0.005 0.0001" '
    'group="0"/></default>\n')


# The ball (a tennis ball: 65 mm, 55 g) waits on a low ring, as on a tee: a
# sphere on a flat table has no rolling resistance in MuJoCo (condim 4), so
# the first finger to touch it rolled it out of the others' reach. The ring
# is a mocap body the engine puts under the ball's drawn start; its segments
# collide with the ball (contype / conaffinity 1), not with the hand (bit 2),
# whose fingers must reach below the ball's equator.
TEE_RING_R = 0.020
TEE_HEIGHT = 0.008
TEE_SEGMENTS = 8
BALL_ON_TEE_Z = TEE_HEIGHT + math.sqrt(0.0325 ** 2 - TEE_RING_R ** 2)


def ball_tee():
    half_len = TEE_RING_R * math.tan(math.pi / TEE_SEGMENTS)
    out = ['    <body name="ball_tee" mocap="true" pos="0.40 0.12 0">\n']
    for i in range(TEE_SEGMENTS):
        a = 2 * math.pi * i / TEE_SEGMENTS
        out.append(f'      <geom name="ball_tee_{i}" type="box" size="0.002 {half_len:.4f} {TEE_HEIGHT / 2:.4f}" '
                   f'pos="{TEE_RING_R * math.cos(a):.4f} {TEE_RING_R * math.sin(a):.4f} {TEE_HEIGHT / 2:.4f}" '
                   f'euler="0 0 {a:.4f}" contype="1" conaffinity="1" condim="4" friction="1.0 0.02 0.001" '
                   'rgba="0.9 0.9 0.9 1"/>\n')
    out.append('    </body>\n')
    return ''.join(out)


def basket_walls(inner, height, wall):
    x, y = inner
    g = [f'<geom class="prop" type="box" pos="0 0 {wall / 2:.4g}" size="{x + wall:.4g} {y + wall:.4g} {wall / 2:.4g}" '
         'rgba="0.45 0.30 0.18 1"/>']
    for sx in (-1, 1):
        g.append(f'<geom class="prop" type="box" pos="{sx * (x + wall / 2):.4g} 0 {height / 2:.4g}" '
                 f'size="{wall / 2:.4g} {y + wall:.4g} {height / 2:.4g}" rgba="0.55 0.38 0.22 1"/>')
    for sy in (-1, 1):
        g.append(f'<geom class="prop" type="box" pos="0 {sy * (y + wall / 2):.4g} {height / 2:.4g}" '
                 f'size="{x:.4g} {wall / 2:.4g} {height / 2:.4g}" rgba="0.55 0.38 0.22 1"/>')
    return "".join("      " + e + "\n" for e in g)


# The spray can stands upright; its actuator is a spring-loaded button on the
# can's side where the thumb pad lands in the task's power grasp (traced with
# no button: azimuth 127-131 degrees, 18-20 mm above the can's centre),
# sliding toward the can's axis. Its face stands 5 mm proud so the thumb
# loads it before the can's wall; 4000 N/m with a 4 N preload (16 N at the
# detector's 3 mm): the holding grip alone leaves it short of 3 mm, a
# deliberate thumb press pushes it past.
SPRAY_BUTTON_AZ_DEG = 128.0
SPRAY_BUTTON_DIR = (round(math.cos(math.radians(SPRAY_BUTTON_AZ_DEG)), 4),
                    round(math.sin(math.radians(SPRAY_BUTTON_AZ_DEG)), 4))
SPRAY_BUTTON_Z = 0.019
SPRAY_BUTTON_R = 0.030  # centre of the 10 mm thick button from the can's axis
# Stiff contacts on the can and its button (the task class's soft solref
# 0.02 let the thumb servo sink 20-28 mm into the can and tunnel through the
# button, pushing it outward from behind).
SPRAY_CONTACT = 'solref="0.004 1" solimp="0.95 0.99 0.001 0.5 2"'
TASKS = {
    "spray": ("grasp a spray can and press its spring-loaded actuator with the thumb against the\n"
              "     fingers' support.",
              '    <body name="spray_can" pos="0.45 0 0.0855">\n'
              '      <freejoint name="spray_can"/>\n'
              f'      <geom name="spray_can" class="task" {SPRAY_CONTACT} type="cylinder" size="0.03 0.085" mass="0.40" '
              'friction="1.2 0.02 0.001" rgba="0.85 0.87 0.92 1"/>\n'
              '      <geom class="task" type="cylinder" size="0.02 0.008" pos="0 0 0.093" mass="0.005" '
              'rgba="0.20 0.60 0.30 1"/>\n'
              f'      <body name="spray_button" pos="{fmt(SPRAY_BUTTON_R * SPRAY_BUTTON_DIR[0], SPRAY_BUTTON_R * SPRAY_BUTTON_DIR[1], SPRAY_BUTTON_Z)}">\n'
              f'        <joint name="spray_actuator" type="slide" axis="{fmt(-SPRAY_BUTTON_DIR[0], -SPRAY_BUTTON_DIR[1], 0)}" '
              'range="0 0.006" solreflimit="0.004 1" stiffness="4000" springref="-0.001" damping="0.6" armature="0.001"/>\n'
              f'        <geom name="spray_button" class="task" {SPRAY_CONTACT} type="box" size="0.005 0.011 0.013" '
              f'quat="{fmt(math.cos(math.atan2(SPRAY_BUTTON_DIR[1], SPRAY_BUTTON_DIR[0]) / 2), 0, 0, math.sin(math.atan2(SPRAY_BUTTON_DIR[1], SPRAY_BUTTON_DIR[0]) / 2))}" '
              'mass="0.003" rgba="0.85 0.15 0.15 1"/>\n'
              '      </body>\n    </body>\n'),
    "ball": ("grasp a ball, lift it and release it into the basket.",
             ball_tee() +
             f'    <body name="ball" pos="0.40 0.12 {BALL_ON_TEE_Z:.4f}">\n'
             '      <freejoint name="ball"/>\n'
             '      <geom name="ball" class="task" type="sphere" size="0.0325" mass="0.055" solref="0.03 1" friction="1.0 0.02 0.001" '
             'solimp="0.5 0.7 0.004 0.5 2" rgba="0.85 0.20 0.15 1"/>\n    </body>\n'
             '    <body name="basket" mocap="true" pos="0.50 -0.12 0">\n'
             + basket_walls((0.075, 0.075), 0.07, 0.006) +
             '    </body>\n'),
    "wipe": ("press a soft pad flat on the table with the palm and drag it over the marked region.",
             '    <body name="wipe_region" mocap="true" pos="0.45 0 0">\n'
             '      <geom name="wipe_region" class="scenery" type="box" size="0.09 0.07 0.0005" '
             'rgba="0.30 0.45 0.75 1"/>\n    </body>\n'
             '    <body name="wipe_pad" pos="0.40 -0.16 0.02">\n'
             '      <freejoint name="wipe_pad"/>\n'
             '      <geom name="wipe_pad" class="task" type="box" size="0.03 0.045 0.02" mass="0.12" '
             'solref="0.02 1" solimp="0.3 0.5 0.012 0.5 2" friction="0.3 0.01 0.0005" rgba="0.95 0.80 0.25 1"/>\n'
             '    </body>\n'),
}


# Contact overrides of a task scene. The wiping pad slides on the table with
# less friction (0.3: felt on laminate) than the palm grips it (0.9), so the
# pressing hand drags it; the explicit pairs replace the pad's contacts with
# the table and the palm. The palm pair is stiffer in its impedance than the
# pad's own soft default (which lets a sliding palm creep over the pad).
# The ball on the table and the floor: stiff contacts (the class's soft ball
# contact, mixed with the table's, is a spring of a few hundred N/m on a 55 g
# body: a palm pressed down onto the ball sank it 33 mm into the 20 mm table,
# its centre level with the table top, short of falling through). Friction
# and condim are what the two geoms' mix gave.
BALL_SURFACE = ('condim="4" friction="1 1 0.02 0.001 0.001" solref="0.004 1" '
                'solimp="0.95 0.99 0.001 0.5 2"')
TASK_CONTACTS = {
    "ball": ('  <contact>\n'
             '    <exclude body1="world" body2="ball"/>\n'
             f'    <pair geom1="ball" geom2="table" {BALL_SURFACE}/>\n'
             f'    <pair geom1="ball" geom2="floor" {BALL_SURFACE}/>\n'
             '  </contact>\n'),
    "wipe": ('  <contact>\n'
             '    <exclude body1="world" body2="wipe_pad"/>\n'
             '    <exclude body1="palm" body2="wipe_pad"/>\n'
             '    <pair geom1="wipe_pad" geom2="table" condim="3" friction="0.3 0.3 0.005 0.0001 0.0001"/>\n'
             '    <pair geom1="wipe_pad" geom2="floor" condim="3" friction="0.3 0.3 0.005 0.0001 0.0001"/>\n'
             '    <pair geom1="wipe_pad" geom2="palm" condim="3" friction="0.9 0.9 0.005 0.0001 0.0001" '
             'solref="0.01 1" solimp="0.9 0.99 0.012 0.5 2"/>\n'
             '  </contact>\n'),
}


def joint_names(finger):
    if finger == "thumb":
        return ["thumb_cmc_flex", "thumb_cmc_abd", "thumb_mcp", "thumb_ip"]
    return [f"{finger}_mcp_flex", f"{finger}_mcp_abd", f"{finger}_pip", f"{finger}_dip"]


def kind(name):
    return name.split("_", 1)[1]


def quat_mul(a, b):
    w1, x1, y1, z1 = a
    w2, x2, y2, z2 = b
    return (w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2, w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
            w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2, w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2)


def axis_quat(axis, deg):
    h = math.radians(deg) / 2
    return (math.cos(h),) + tuple(math.sin(h) * a for a in axis)


def thumb_quat():
    return quat_mul(axis_quat((0, 0, 1), THUMB_YAW_DEG), axis_quat((0, 1, 0), THUMB_PITCH_DEG))


def quat_to_rpy(q):
    w, x, y, z = q
    roll = math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch = math.asin(max(-1.0, min(1.0, 2 * (w * y - z * x))))
    yaw = math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    return roll, pitch, yaw


# --- the kinematic tree, shared by every output -----------------------------
def chains():
    """Yields (finger, [(body, parent, pos, quat, joint, axis, length, radius, mass)])."""
    out = []
    for name, (kx, ky), offset, (lp, lm, ld), r in FINGERS:
        j = joint_names(name)
        out.append((name, [
            (f"{name}_knuckle", "palm", (kx, ky, 0.0), (1, 0, 0, 0), j[1], (0, 0, 1), offset, r, LINK_MASS["knuckle"]),
            (f"{name}_proximal", f"{name}_knuckle", (offset, 0, 0), (1, 0, 0, 0), j[0], (0, 1, 0), lp, r,
             LINK_MASS["proximal"]),
            (f"{name}_middle", f"{name}_proximal", (lp, 0, 0), (1, 0, 0, 0), j[2], (0, 1, 0), lm, r * 0.95,
             LINK_MASS["middle"]),
            (f"{name}_distal", f"{name}_middle", (lm, 0, 0), (1, 0, 0, 0), j[3], (0, 1, 0), ld, r * 0.9,
             LINK_MASS["distal"]),
        ]))
    lm_, lp_, ld_ = THUMB_LENGTHS
    r = THUMB_RADIUS
    j = joint_names("thumb")
    # cmc_flex swings the thumb across the palm; cmc_abd tips it below the palm
    # (negative = palmar abduction); mcp and ip curl it toward the fingers.
    out.insert(0, ("thumb", [
        ("thumb_cmc", "palm", THUMB_BASE, thumb_quat(), j[0], (0, 0, -1), 0.0, r, LINK_MASS["knuckle"]),
        ("thumb_metacarpal", "thumb_cmc", (0, 0, 0), (1, 0, 0, 0), j[1], (0, -1, 0), lm_, r, LINK_MASS["proximal"]),
        ("thumb_proximal", "thumb_metacarpal", (lm_, 0, 0), (1, 0, 0, 0), j[2], (0, 0, -1), lp_, r * 0.95,
         LINK_MASS["middle"]),
        ("thumb_distal", "thumb_proximal", (lp_, 0, 0), (1, 0, 0, 0), j[3], (0, 0, -1), ld_, r * 0.9,
         LINK_MASS["distal"]),
    ]))
    return out


# --- binary STL --------------------------------------------------------------
def write_stl(path, triangles):
    with open(path, "wb") as f:
        f.write(b"seedumi exo link, generated by scripts/gen_hand_model.py".ljust(80, b" "))
        f.write(struct.pack("<I", len(triangles)))
        for a, b, c in triangles:
            u = [b[i] - a[i] for i in range(3)]
            v = [c[i] - a[i] for i in range(3)]
            n = (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])
            ln = math.sqrt(sum(x * x for x in n)) or 1.0
            f.write(struct.pack("<12fH", *(x / ln for x in n), *a, *b, *c, 0))


def prism(outline, z0, z1):
    """Closed prism over a convex counter-clockwise outline in the x-y plane."""
    tris = []
    n = len(outline)
    cx = sum(p[0] for p in outline) / n
    cy = sum(p[1] for p in outline) / n
    for i in range(n):
        (x0, y0), (x1, y1) = outline[i], outline[(i + 1) % n]
        tris.append(((cx, cy, z1), (x0, y0, z1), (x1, y1, z1)))
        tris.append(((cx, cy, z0), (x1, y1, z0), (x0, y0, z0)))
        tris.append(((x0, y0, z0), (x1, y1, z0), (x1, y1, z1)))
        tris.append(((x0, y0, z0), (x1, y1, z1), (x0, y0, z1)))
    return tris


def exo_link_mesh(length, width, z0, thickness, encoder):
    """A dorsal plate with rounded ends along x, plus an encoder housing over the proximal pivot."""
    seg = 8
    w = width / 2
    outline = []
    for i in range(seg + 1):  # far end
        a = -math.pi / 2 + math.pi * i / seg
        outline.append((max(length - w, w) + w * math.cos(a), w * math.sin(a)))
    for i in range(seg + 1):  # near end
        a = math.pi / 2 + math.pi * i / seg
        outline.append((w + w * math.cos(a), w * math.sin(a)))
    tris = prism(outline, z0, z0 + thickness)
    if encoder:
        ring = [(0.005 * math.cos(2 * math.pi * i / 12) + 0.003, 0.005 * math.sin(2 * math.pi * i / 12))
                for i in range(12)]
        tris += prism(ring, z0 + thickness, z0 + thickness + 0.004)
    return tris


# --- URDF --------------------------------------------------------------------
def urdf_inertial(mass, length, r):
    ixx = 0.5 * mass * r * r
    iyy = mass * (3 * r * r + length * length) / 12 + 1e-9
    return (f'    <inertial><origin xyz="{fmt(length / 2, 0, 0)}"/><mass value="{mass:.6g}"/>'
            f'<inertia ixx="{ixx:.3e}" ixy="0" ixz="0" iyy="{iyy:.3e}" iyz="0" izz="{iyy:.3e}"/></inertial>\n')


def urdf_joint(jname, parent, child, pos, quat, axis):
    lo, hi = LIMITS[kind(jname)]
    kp, effort = SERVO[kind(jname)]
    return (f'  <joint name="{jname}" type="revolute">\n    <parent link="{parent}"/><child link="{child}"/>\n'
            f'    <origin xyz="{fmt(*pos)}" rpy="{fmt(*quat_to_rpy(quat))}"/><axis xyz="{fmt(*axis)}"/>\n'
            f'    <limit lower="{lo}" upper="{hi}" effort="{effort}" velocity="8.0"/>\n'
            f'    <dynamics damping="{JOINT_DAMPING}" friction="{JOINT_FRICTION}"/>\n  </joint>\n')


def hand_urdf():
    s = ['<?xml version="1.0"?>\n<!-- Generated by scripts/gen_hand_model.py: do not edit by hand. -->\n',
         '<robot name="seedumi_hand">\n  <mujoco><compiler discardvisual="false"/></mujoco>\n']
    px, py, pz = PALM_HALF
    s.append(f'  <link name="palm">\n    <visual><geometry><box size="{fmt(2 * px, 2 * py, 2 * pz)}"/></geometry>'
             f'<material name="skin"><color rgba="0.85 0.72 0.62 1"/></material></visual>\n'
             f'    <collision><geometry><box size="{fmt(2 * px, 2 * py, 2 * pz)}"/></geometry></collision>\n'
             f'    <inertial><mass value="0.25"/><inertia ixx="2e-4" ixy="0" ixz="0" iyy="2e-4" iyz="0" izz="3e-4"/>'
             f'</inertial>\n  </link>\n')
    for _, links in chains():
        for body, parent, pos, quat, jname, axis, length, r, mass in links:
            s.append(f'  <link name="{body}">\n')
            if length > 0:
                s.append(f'    <visual><origin xyz="{fmt(length / 2, 0, 0)}" rpy="0 1.5707963 0"/>'
                         f'<geometry><cylinder radius="{r:.5g}" length="{length:.5g}"/></geometry>'
                         f'<material name="skin"/></visual>\n')
                s.append(f'    <collision><origin xyz="{fmt(length / 2, 0, 0)}" rpy="0 1.5707963 0"/>'
                         f'<geometry><cylinder radius="{r:.5g}" length="{length:.5g}"/></geometry></collision>\n')
            s.append(f'    <visual><geometry><sphere radius="{r:.5g}"/></geometry><material name="skin"/></visual>\n')
            s.append(urdf_inertial(mass, max(length, 0.004), r))
            s.append('  </link>\n')
            s.append(urdf_joint(jname, parent, body, pos, quat, axis))
    s.append('</robot>\n')
    return "".join(s)


def exo_links():
    """(link, mesh file, length, radius) for every exo link that carries a plate."""
    out = [("palm", "exo_palm.stl", 0.0, 0.0)]
    for _, links in chains():
        for body, _, _, _, _, _, length, r, _ in links:
            if length > 0.01:
                out.append((body, f"exo_{body}.stl", length, r))
    return out


def exo_urdf():
    s = ['<?xml version="1.0"?>\n<!-- Generated by scripts/gen_hand_model.py: do not edit by hand. -->\n',
         '<!-- The exoskeleton outer links: same kinematic tree and joint names as seedumi_hand.urdf. -->\n',
         '<robot name="seedumi_exo">\n  <mujoco><compiler meshdir="meshes/" discardvisual="false"/></mujoco>\n']
    meshes = {b: f for b, f, _, _ in exo_links()}
    def link(body, mass, length, r):
        t = f'  <link name="{body}">\n'
        if body in meshes:
            t += (f'    <visual><geometry><mesh filename="meshes/{meshes[body]}"/></geometry>'
                  f'<material name="exo"><color rgba="0.20 0.22 0.25 1"/></material></visual>\n')
        return t + urdf_inertial(mass, max(length, 0.004), max(r, 0.005)) + '  </link>\n'
    s.append(link("palm", 0.08, 0.05, 0.02))
    for _, links in chains():
        for body, parent, pos, quat, jname, axis, length, r, mass in links:
            s.append(link(body, mass * 0.3, length, r))
            s.append(urdf_joint(jname, parent, body, pos, quat, axis))
    s.append('</robot>\n')
    return "".join(s)


def write_meshes(mesh_dir):
    os.makedirs(mesh_dir, exist_ok=True)
    for body, fname, length, r in exo_links():
        if body == "palm":
            px, py, pz = PALM_HALF
            tris = prism([(-px, -py * 0.8), (px * 0.8, -py * 0.8), (px * 0.8, py * 0.8), (-px, py * 0.8)],
                         pz + 0.001, pz + 0.005)
            tris += prism([(-0.02, -0.012), (0.0, -0.012), (0.0, 0.012), (-0.02, 0.012)], pz + 0.005, pz + 0.017)
        else:
            tris = exo_link_mesh(length * 0.92, r * 1.2, r + 0.0015, 0.003, encoder=True)
        write_stl(os.path.join(mesh_dir, fname), tris)


# --- MJCF --------------------------------------------------------------------
def mjcf_body(links_by_parent, parent, indent):
    s = []
    for body, _, pos, quat, jname, axis, length, r, mass in links_by_parent.get(parent, []):
        pad = " " * indent
        lo, hi = LIMITS[kind(jname)]
        s.append(f'{pad}<body name="{body}" pos="{fmt(*pos)}" quat="{fmt(*quat)}">\n')
        s.append(f'{pad}  <joint name="{jname}" axis="{fmt(*axis)}" range="{lo} {hi}"/>\n')
        if length > 0:
            s.append(f'{pad}  <geom name="{body}" class="phalanx" fromto="0 0 0 {length - 0.6 * r:.5g} 0 0" '
                     f'size="{r:.5g}" mass="{mass}"/>\n')
        else:
            s.append(f'{pad}  <geom name="{body}" class="phalanx" type="sphere" size="{r:.5g}" mass="{mass}"/>\n')
        if length > 0.01:
            s.append(f'{pad}  <geom class="exo" mesh="exo_{body}"/>\n')
        if body.endswith("distal"):
            s.append(f'{pad}  <site name="{body}_tip" pos="{length - 0.6 * r:.5g} 0 {-0.8 * r:.4g}" size="0.002"/>\n')
        s.extend(mjcf_body(links_by_parent, body, indent + 2))
        s.append(f'{pad}</body>\n')
    return s


# Task scenes only: MuJoCo's soft friction lets a held or pressed body creep
# at a rate set by the force it transmits (traced on the wipe pad: under a
# 60 N press and 18 N of table drag the palm slid 25-70 mm over it in a
# 0.16 m drag). The noslip pass removes that creep after the main solve, so a
# palm that does not slip by Coulomb's law does not slip at all. scene.xml
# (fixed objects, calibrated grasps) is left as it is.
TASK_NOSLIP = ' noslip_iterations="4"'


def scene_xml(task=None):
    """The calibration scene, or (task given) a task scene: the same hand,
    table and servos with the task's bodies instead of the five fixed objects."""
    px, py, pz = PALM_HALF
    head = (TASK_COMMENT.format(task, TASKS[task][0]) if task else
            '<!-- The simulated rig: a table with the objects of resources/sim/objects/*.json, each fixed at\n'
            '     its nominal pose, and the 20-DoF hand (wearing the exoskeleton) on a mocap mount that the\n'
            '     wrist pose moves. The loader puts the objects\' bodies where the seedumi:objects comment is\n'
            '     (drivers/sim/object_catalog.cpp); each carries a site grasp_<name>: where the palm centre\n'
            '     goes for its grasp. -->\n')
    s = ['<!-- Generated by scripts/gen_hand_model.py: do not edit by hand. -->\n', head,
         f'<mujoco model="{"seedumi_task_" + task if task else "seedumi_rig"}">\n',
         '  <compiler angle="radian" meshdir="../hand/meshes" autolimits="true"/>\n',
         '  <option timestep="0.001" integrator="Euler" cone="pyramidal" solver="Newton" iterations="20" '
         f'tolerance="1e-8"{TASK_NOSLIP if task else ""}/>\n',
         '  <size nconmax="200" njmax="600"/>\n',
         '  <visual><global offwidth="800" offheight="800"/><quality shadowsize="1024"/></visual>\n',
         '  <default>\n',
         f'    <joint damping="{JOINT_DAMPING}" frictionloss="{JOINT_FRICTION}" armature="{JOINT_ARMATURE}" '
         'limited="true"/>\n',
         '    <default class="phalanx"><geom type="capsule" contype="2" conaffinity="0" condim="3" '
         'friction="0.9 0.005 0.0001" solmix="0.001" group="1" rgba="0.85 0.72 0.62 1"/></default>\n',
         '    <default class="exo"><geom type="mesh" contype="0" conaffinity="0" group="2" mass="0.0005" '
         'rgba="0.20 0.22 0.25 1"/></default>\n',
         '    <default class="object"><geom contype="0" conaffinity="2" condim="3" friction="0.9 0.005 0.0001" '
         'solmix="1" group="0"/></default>\n',
         '    <default class="scenery"><geom contype="0" conaffinity="0" group="0"/></default>\n']
    if task:
        s.append(TASK_DEFAULTS)
    s += ['    <position forcelimited="true" ctrllimited="true"/>\n',
         '  </default>\n  <asset>\n',
         '    <texture name="grid" type="2d" builtin="checker" rgb1="0.55 0.55 0.58" rgb2="0.5 0.5 0.53" '
         'width="256" height="256"/>\n',
         '    <material name="table" texture="grid" texrepeat="8 8"/>\n']
    for body, fname, _, _ in exo_links():
        s.append(f'    <mesh name="exo_{body}" file="{fname}"/>\n')
    s.append('  </asset>\n  <worldbody>\n')
    s.append('    <light pos="0.4 0 1.2" dir="0 0 -1" diffuse="0.8 0.8 0.8"/>\n')
    if task:
        # The task's free bodies rest on the table and knock against each other; the hand
        # (contype 2, conaffinity 0) still passes through the table and the scenery.
        s.append('    <geom name="table" class="task_surface" type="box" pos="0.5 0 -0.01" '
                 'size="0.35 0.5 0.01" material="table"/>\n')
        # The room's floor, a table height below: a body that leaves the table (a ball
        # rolling off its edge) lands and stays there instead of falling without end.
        s.append(f'    <geom name="floor" class="task_surface" type="plane" pos="0.5 0 {-TABLE_HEIGHT_M}" '
                 'size="3 3 0.05" rgba="0.35 0.33 0.30 1"/>\n')
        s.append(TASKS[task][1])
        s.append(f'    <site name="grasp_free" pos="{fmt(*FREE_SITE)}" size="0.003"/>\n')
    else:
        s.append('    <geom name="table" class="scenery" type="box" pos="0.5 0 -0.01" size="0.35 0.5 0.01" '
                 'material="table"/>\n')
    if not task:
        s.append(f'    {OBJECTS_MARKER}\n')
    if not task:
        s.append(f'    <site name="grasp_free" pos="{fmt(*FREE_SITE)}" size="0.003"/>\n')
    home = HOME_MOUNT
    if task:
        # In a task scene the palm is a free body that a stiff soft weld holds to
        # the operator's mocap wrist: a mocap body has no velocity, so a palm
        # riding it directly could press on a body but never drag it by friction.
        s.append(f'    <body name="hand_mount" mocap="true" pos="{fmt(*home)}"/>\n')
        s.append(f'    <body name="palm" pos="{fmt(*home)}">\n')
        s.append('      <freejoint name="hand_float"/>\n')
    else:
        s.append(f'    <body name="hand_mount" mocap="true" pos="{fmt(*home)}">\n')
        s.append('      <body name="palm">\n')
    s.append(f'        <geom name="palm" class="phalanx" type="box" size="{fmt(px, py, pz)}" mass="0.25"/>\n')
    s.append('        <geom class="exo" mesh="exo_palm"/>\n')
    # The fisheye looks from the ventral wrist toward the fingertips (camera
    # convention: it looks along its -z, +y up); 150 degree lens, rendered by
    # drivers/sim_camera/.
    s.append(f'        <site name="fisheye_mount" pos="{fmt(-px - 0.004, 0, -pz - 0.012)}" '
             'xyaxes="0 -1 0 0 0 1" size="0.004"/>\n')
    s.append(f'        <camera name="fisheye" pos="{fmt(-px - 0.004, 0, -pz - 0.012)}" '
             'xyaxes="0 -1 0 0 0 1" fovy="120"/>\n')
    by_parent = {}
    for _, links in chains():
        for link in links:
            by_parent.setdefault(link[1], []).append(link)
    s.extend(mjcf_body(by_parent, "palm", 8))
    s.append('    </body>\n  </worldbody>\n' if task else '      </body>\n    </body>\n  </worldbody>\n')
    if task:
        s.append('  <equality>\n    <weld name="hand_wrist" body1="hand_mount" body2="palm" '
                 'solref="0.004 1" solimp="0.95 0.99 0.001"/>\n  </equality>\n')
    if task in TASK_CONTACTS:
        s.append(TASK_CONTACTS[task])
    s.append('  <actuator>\n')
    for finger, _ in chains():
        for jname in joint_names(finger):
            lo, hi = LIMITS[kind(jname)]
            kp, effort = SERVO[kind(jname)]
            s.append(f'    <position name="{jname}" joint="{jname}" kp="{kp}" ctrlrange="{lo} {hi}" '
                     f'forcerange="{-effort} {effort}"/>\n')
    s.append('  </actuator>\n</mujoco>\n')
    return "".join(s)


def main():
    hand_dir = os.path.join(ROOT, "resources", "hand")
    sim_dir = os.path.join(ROOT, "resources", "sim")
    os.makedirs(sim_dir, exist_ok=True)
    write_meshes(os.path.join(hand_dir, "meshes"))
    for path, text in ((os.path.join(hand_dir, "seedumi_hand.urdf"), hand_urdf()),
                       (os.path.join(hand_dir, "seedumi_exo.urdf"), exo_urdf()),
                       (os.path.join(sim_dir, "scene.xml"), scene_xml())) + tuple(
                           (os.path.join(sim_dir, f"task-{t}.xml"), scene_xml(t)) for t in TASKS):
        with open(path, "w") as f:
            f.write(text)
        print("wrote", os.path.relpath(path, ROOT))


if __name__ == "__main__":
    main()
