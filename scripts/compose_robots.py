#!/usr/bin/env python3
"""Composes tetherplan's public test robots from PyPI's `example-robot-data` (run by
scripts/fetch-robots.sh, which unpacks the wheel first; nothing written here is committed
except the scenes, which come out the same on every run).

    compose_robots.py ROBOTS OUT SCENES

ROBOTS is the unpacked `example-robot-data` folder, OUT the folder to write the composed
robots in (beside ROBOTS, so that their `package://example-robot-data/...` meshes resolve),
SCENES the repository's assets/scenes folder. It writes:

- OUT/dual_panda/dual_panda.urdf: two copies of `panda.urdf` (arm and hand), names
  prefixed `left_` and `right_`, on a common stand link `base`, 0.70 m apart, facing +x;
  each hand gets a TCP frame `PREFIX_tcp` (tetherplan's convention: z the approach axis,
  x the fingers' closing direction, at the fingertips' centre).
- OUT/dual_panda/dual_panda_arms.srdf: each arm's `disable_collisions` from `panda.srdf`
  (prefixed), the stand against each arm's first link (Adjacent), the groups, and an
  `open`/`close` state of each hand. The pairs between the two arms are added by the
  `srdf_pairs` example (sampling, as MoveIt's setup assistant does), giving
  dual_panda.srdf.
- OUT/baxter/baxter.urdf: `baxter.urdf` as shipped plus one fixed TCP frame per arm
  (`left_tcp`, `right_tcp`, on `left_gripper`/`right_gripper`, turned as above).
- SCENES/dual_panda.toml, SCENES/baxter.toml and SCENES/baxter_handover.toml.

Only the Python standard library is used.
"""

import math
import os
import sys
import xml.etree.ElementTree as ET

# The stand's half spacing of the two Pandas (m) and their mounting height (m).
PANDA_HALF_SPACING = 0.35
PANDA_MOUNT_Z = 0.76
# panda_hand_tcp: the fingertips' centre, 0.1034 m along the hand's z.
PANDA_TCP_Z = 0.1034
# The Panda's "ready" pose (panda_moveit_config), degrees.
PANDA_HOME_DEG = [0.0, -45.0, 0.0, -135.0, 0.0, 90.0, 45.0]
# Baxter's untucked "neutral" arm pose (Baxter SDK), degrees: s0, s1, e0, e1, w0, w1, w2.
BAXTER_HOME_DEG = {
    "left": [0.0, -31.5, 0.0, 43.0, 0.0, 72.0, 0.0],
    "right": [0.0, -31.5, 0.0, 43.0, 0.0, 72.0, 0.0],
}


def prefixed_panda(panda_root, prefix):
    """The links and joints of panda.urdf with every link and joint name prefixed."""
    elements = []
    for element in panda_root:
        if element.tag not in ("link", "joint"):
            continue
        element = ET.fromstring(ET.tostring(element))
        element.set("name", prefix + element.get("name"))
        for tag in ("parent", "child"):
            child = element.find(tag)
            if child is not None:
                child.set("link", prefix + child.get("link"))
        mimic = element.find("mimic")
        if mimic is not None:
            mimic.set("joint", prefix + mimic.get("joint"))
        elements.append(element)
    return elements


def fixed_joint(name, parent, child, xyz, rpy):
    joint = ET.Element("joint", name=name, type="fixed")
    ET.SubElement(joint, "origin", xyz=" ".join(map(repr, xyz)), rpy=" ".join(map(repr, rpy)))
    ET.SubElement(joint, "parent", link=parent)
    ET.SubElement(joint, "child", link=child)
    return joint


def write_xml(root, path):
    ET.indent(root, space="  ")
    os.makedirs(os.path.dirname(path), exist_ok=True)
    tmp = path + ".tmp"
    ET.ElementTree(root).write(tmp, encoding="unicode", xml_declaration=True)
    os.replace(tmp, path)


def compose_dual_panda(robots, out):
    panda = ET.parse(os.path.join(robots, "robots/panda_description/urdf/panda.urdf")).getroot()
    robot = ET.Element("robot", name="dual_panda")
    robot.append(
        ET.Comment(
            " Composed by tetherplan's scripts/compose_robots.py from example-robot-data's "
            "panda.urdf: two arms with their hands on a common stand. "
        )
    )
    base = ET.SubElement(robot, "link", name="base")
    collision = ET.SubElement(base, "collision")
    ET.SubElement(collision, "origin", xyz=f"0 0 {PANDA_MOUNT_Z / 2!r}", rpy="0 0 0")
    geometry = ET.SubElement(collision, "geometry")
    ET.SubElement(geometry, "box", size=f"0.3 {2 * PANDA_HALF_SPACING + 0.3!r} {PANDA_MOUNT_Z!r}")
    for prefix, y in (("left_", PANDA_HALF_SPACING), ("right_", -PANDA_HALF_SPACING)):
        robot.append(fixed_joint(prefix + "mount", "base", prefix + "panda_link0",
                                 [0.0, y, PANDA_MOUNT_Z], [0.0, 0.0, 0.0]))
        robot.extend(prefixed_panda(panda, prefix))
        ET.SubElement(robot, "link", name=prefix + "tcp")
        # The fingers close along the hand's y: the TCP's x.
        robot.append(fixed_joint(prefix + "tcp_joint", prefix + "panda_hand", prefix + "tcp",
                                 [0.0, 0.0, PANDA_TCP_Z], [0.0, 0.0, math.pi / 2]))
    write_xml(robot, os.path.join(out, "dual_panda/dual_panda.urdf"))

    srdf = ET.parse(os.path.join(robots, "robots/panda_description/srdf/panda.srdf")).getroot()
    doc = ET.Element("robot", name="dual_panda")
    doc.append(
        ET.Comment(
            " Each arm's pairs from example-robot-data's panda.srdf, prefixed; the pairs "
            "between the arms are sampled by the srdf_pairs example. "
        )
    )
    for side in ("left", "right"):
        prefix = side + "_"
        group = ET.SubElement(doc, "group", name=f"{side}_arm")
        ET.SubElement(group, "chain", base_link=prefix + "panda_link0", tip_link=prefix + "tcp")
        hand = ET.SubElement(doc, "group", name=f"{side}_hand")
        ET.SubElement(hand, "joint", name=prefix + "panda_finger_joint1")
        ET.SubElement(hand, "joint", name=prefix + "panda_finger_joint2")
        for state, value in (("open", 0.04), ("close", 0.0)):
            s = ET.SubElement(doc, "group_state", name=state, group=f"{side}_hand")
            ET.SubElement(s, "joint", name=prefix + "panda_finger_joint1", value=repr(value))
        ET.SubElement(doc, "end_effector", name=f"{side}_hand", parent_link=prefix + "panda_link8",
                      group=f"{side}_hand", parent_group=f"{side}_arm")
        for pair in srdf.iter("disable_collisions"):
            ET.SubElement(doc, "disable_collisions", link1=prefix + pair.get("link1"),
                          link2=prefix + pair.get("link2"), reason=pair.get("reason"))
        ET.SubElement(doc, "disable_collisions", link1="base", link2=prefix + "panda_link0",
                      reason="Adjacent")
    write_xml(doc, os.path.join(out, "dual_panda/dual_panda_arms.srdf"))


def compose_baxter(robots, out):
    baxter = ET.parse(os.path.join(robots, "robots/baxter_description/urdf/baxter.urdf")).getroot()
    for side in ("left", "right"):
        ET.SubElement(baxter, "link", name=f"{side}_tcp")
        # The electric gripper's fingers close along its y: the TCP's x.
        baxter.append(fixed_joint(f"{side}_tcp_joint", f"{side}_gripper", f"{side}_tcp",
                                  [0.0, 0.0, 0.0], [0.0, 0.0, math.pi / 2]))
    write_xml(baxter, os.path.join(out, "baxter/baxter.urdf"))


SCREWDRIVER = """[tool]
name = "screwdriver"                   # the paper's: a handle and a shaft
mass_kg = 0.3
center_of_mass = [0.0, 0.0, -0.03]
connection_point = [0.0, 0.0, 0.075]   # t_b, tool frame: back of the handle

[[tool.shapes]]                        # handle
type = "cylinder"
radius = 0.016
length = 0.15
pose = {{ xyz = [0.0, 0.0, 0.0] }}

[[tool.shapes]]                        # shaft
type = "cylinder"
radius = 0.004
length = 0.10
pose = {{ xyz = [0.0, 0.0, -0.125] }}

[tool.start]                           # hanging under the balancer
xyz = {start}
rpy_deg = [0.0, 0.0, 0.0]

[balancer]
anchor = {anchor}           # straight above the start
reference = "world_z"
threshold_deg = 95.0
tension_n = 3.0
cable_radius = 0.004
grasp_clearance = 0.04
"""

TASK = """[task]
arm = "{arm}"
mode = "constrained"
approach_distance = 0.08

[task.goal]
xyz = {goal}
rpy_deg = [0.0, 0.0, 0.0]

[[task.grasps]]
name = "front"                         # approach along the tool's +x, fingers across the handle
pose = {{ xyz = [0.0, 0.0, 0.0], rpy_deg = [90.0, 0.0, 90.0] }}

[[task.grasps]]
name = "front_low"
pose = {{ xyz = [0.0, 0.0, -0.04], rpy_deg = [90.0, 0.0, 90.0] }}

[[task.grasps]]
name = "from_left"
pose = {{ xyz = [0.0, 0.0, 0.0], rpy_deg = [90.0, 0.0, 0.0] }}

[[task.grasps]]
name = "from_right"
pose = {{ xyz = [0.0, 0.0, 0.0], rpy_deg = [-90.0, 0.0, 0.0] }}

[planner]
name = "RRTConnect"
time_limit_s = 1.0
simplify = true
resolution = 0.005
seed = 1
max_iterations = 2000
straight_first = true

[planner.params]
range = 0.5

[certify]
max_joint_step_deg = 0.5
"""


def group(name, base, tip, home):
    home = ", ".join(f"{v:.1f}" for v in home)
    return f"""[[robot.groups]]
name = "{name}"
base_link = "{base}"
tip_link = "{tip}"
ik = "numeric"
home_deg = [{home}]
"""


def vec(v):
    return "[" + ", ".join(f"{x:.2f}" for x in v) + "]"


# The paper's cable length (m) from the balancer down to the tool's start.
PAPER_CABLE = 0.53
# Baxter's handover scene hangs the tool from higher up (m): a cable of the paper's length
# from a start beside the right arm would cross that arm's home and the way to the
# handover poses in front of the torso.
BAXTER_HANDOVER_CABLE = 1.0


def scene(header, robot, start, goal, arm, extra="", cable=PAPER_CABLE):
    anchor = [start[0], start[1], start[2] + cable]
    return (header + "\n" + robot + "\n"
            + SCREWDRIVER.format(start=vec(start), anchor=vec(anchor)) + extra + "\n"
            + TASK.format(arm=arm, goal=vec(goal)))


def write_scenes(scenes):
    fetched = "../robots/fetched"
    panda_robot = (f'[robot]\nurdf = "{fetched}/dual_panda/dual_panda.urdf"\n'
                   f'srdf = "{fetched}/dual_panda/dual_panda.srdf"\n\n'
                   + group("left_arm", "left_panda_link0", "left_tcp", PANDA_HOME_DEG) + "\n"
                   + group("right_arm", "right_panda_link0", "right_tcp", PANDA_HOME_DEG))
    table = """
[[environment]]                        # a table in front of the stand, top at the mount height
name = "table"
type = "box"
size = [0.60, 1.80, 0.04]
pose = { xyz = [0.60, 0.0, 0.74] }
"""
    header = """# Generated by scripts/compose_robots.py (run by scripts/fetch-robots.sh, which fetches the
# robot); edit the script, not this file. Two Pandas from example-robot-data on a common
# stand, 0.70 m apart, with the paper's screwdriver. The tool hangs where only the right
# arm reaches it and the goal is where only the left arm reaches: the task needs a handover.
# Metres, kilograms, newtons, seconds; angles in degrees."""
    files = {
        "dual_panda.toml": scene(header, panda_robot, [0.45, -0.70, 1.05], [0.45, 0.70, 1.10],
                                 "right_arm", table),
    }
    baxter_robot = (f'[robot]\nurdf = "{fetched}/baxter/baxter.urdf"\n'
                    f'srdf = "{fetched}/example-robot-data/robots/baxter_description/srdf/baxter_manipulation.srdf"\n\n'
                    + group("left_arm", "torso", "left_tcp", BAXTER_HOME_DEG["left"]) + "\n"
                    + group("right_arm", "torso", "right_tcp", BAXTER_HOME_DEG["right"]))
    baxter_header = """# Generated by scripts/compose_robots.py (run by scripts/fetch-robots.sh, which fetches the
# robot); edit the script, not this file. Baxter from example-robot-data as shipped
# (baxter.urdf with one fixed TCP frame per arm, baxter_manipulation.srdf); both arms hang
# off the torso, the groups' common base link. The paper's screwdriver. {what}
# Metres, kilograms, newtons, seconds; angles in degrees."""
    files["baxter.toml"] = scene(
        baxter_header.format(what="Start and goal in\n# front of the right arm: no handover needed."),
        baxter_robot, [0.75, -0.35, 0.15], [0.70, -0.20, 0.20], "right_arm")
    # The start is 0.3 m inside the right hand's home (0.65, -0.84, 0.06), not under it.
    files["baxter_handover.toml"] = scene(
        baxter_header.format(what="The tool hangs where\n# only the right arm reaches, beside its home, from a 1 m cable; the goal is where only the\n# left arm reaches."),
        baxter_robot, [0.40, -0.85, 0.15], [0.40, 0.85, 0.20], "right_arm",
        cable=BAXTER_HANDOVER_CABLE)
    for name, text in files.items():
        path = os.path.join(scenes, name)
        with open(path + ".tmp", "w") as f:
            f.write(text)
        os.replace(path + ".tmp", path)


def main():
    if len(sys.argv) != 4:
        sys.exit("usage: compose_robots.py ROBOTS OUT SCENES")
    robots, out, scenes = sys.argv[1:]
    compose_dual_panda(robots, out)
    compose_baxter(robots, out)
    write_scenes(scenes)


if __name__ == "__main__":
    main()
