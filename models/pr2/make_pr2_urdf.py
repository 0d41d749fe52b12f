#!/usr/bin/env python3
"""Generates models/pr2/pr2.urdf from the reference PR2 description.

Usage: python3 make_pr2_urdf.py REFERENCE_URDF OUTPUT_URDF

Keeps the links listed in KEPT_LINKS and the joints between them with their numbers copied
verbatim as text (origins, axes, limits, dynamics, masses, inertias), drops everything else
(sensor sub-frames, transmissions, gazebo tags, calibration/safety tags) and replaces every
visual and collision geometry by the primitive of SHAPES (link frame, metres, radians).
Deterministic: the same reference gives the same bytes.
"""
import sys
import xml.etree.ElementTree as ET

ARM_LINKS = [
    "shoulder_pan_link", "shoulder_lift_link", "upper_arm_roll_link", "upper_arm_link",
    "elbow_flex_link", "forearm_roll_link", "forearm_link", "wrist_flex_link",
    "wrist_roll_link", "gripper_palm_link", "gripper_tool_frame", "gripper_l_finger_link",
    "gripper_r_finger_link", "gripper_l_finger_tip_link", "gripper_r_finger_tip_link",
]
KEPT_LINKS = (
    ["base_footprint", "base_link", "base_bellow_link"]
    + [c + "_caster_" + p for c in ("fl", "fr", "bl", "br")
       for p in ("rotation_link", "l_wheel_link", "r_wheel_link")]
    + ["torso_lift_link", "head_pan_link", "head_tilt_link", "head_plate_frame",
       "sensor_mount_link", "double_stereo_link", "wide_stereo_link",
       "wide_stereo_optical_frame", "laser_tilt_mount_link"]
    + [s + "_" + l for s in ("l", "r") for l in ARM_LINKS]
)

HALF_PI = "1.5707963267948966"
ALONG_X = "0 " + HALF_PI + " 0"   # rpy turning a cylinder's z axis onto x
ALONG_Y = HALF_PI + " 0 0"        # rpy turning a cylinder's z axis onto y

# link suffix -> (geometry tag, attributes, origin xyz, origin rpy, material)
SHAPES = {
    "base_footprint": ("box", {"size": "0.01 0.01 0.01"}, "0 0 0", "0 0 0", "pr2_grey"),
    "base_link": ("box", {"size": "0.65 0.65 0.23"}, "0 0 0.125", "0 0 0", "pr2_white"),
    "base_bellow_link": ("box", {"size": "0.05 0.37 0.3"}, "0 0 0", "0 0 0", "pr2_black"),
    "caster_rotation_link": ("box", {"size": "0.09 0.09 0.05"}, "0 0 0.05", "0 0 0", "pr2_grey"),
    "wheel_link": ("cylinder", {"radius": "0.074", "length": "0.034"}, "0 0 0", ALONG_Y,
                   "pr2_black"),
    "torso_lift_link": ("box", {"size": "0.30 0.30 0.80"}, "-0.10 0 -0.05", "0 0 0",
                        "pr2_white"),
    "head_pan_link": ("cylinder", {"radius": "0.08", "length": "0.08"}, "0 0 0.02", "0 0 0",
                      "pr2_white"),
    "head_tilt_link": ("box", {"size": "0.14 0.30 0.11"}, "0.02 0 0.02", "0 0 0", "pr2_grey"),
    "head_plate_frame": ("box", {"size": "0.01 0.01 0.01"}, "0 0 0", "0 0 0", "pr2_grey"),
    "sensor_mount_link": ("box", {"size": "0.01 0.01 0.01"}, "0 0 0", "0 0 0", "pr2_grey"),
    "double_stereo_link": ("box", {"size": "0.02 0.12 0.05"}, "0 0 0", "0 0 0", "pr2_black"),
    "wide_stereo_link": ("cylinder", {"radius": "0.012", "length": "0.02"}, "0 0 0", ALONG_X,
                         "pr2_black"),
    "wide_stereo_optical_frame": None,
    "laser_tilt_mount_link": ("box", {"size": "0.05 0.08 0.05"}, "0 0 0.02", "0 0 0",
                              "pr2_black"),
    "shoulder_pan_link": ("cylinder", {"radius": "0.10", "length": "0.40"}, "0 0 -0.05",
                          "0 0 0", "pr2_white"),
    "shoulder_lift_link": ("cylinder", {"radius": "0.08", "length": "0.16"}, "0 0 0", ALONG_Y,
                           "pr2_grey"),
    "upper_arm_roll_link": ("cylinder", {"radius": "0.06", "length": "0.08"}, "0.08 0 0",
                            ALONG_X, "pr2_grey"),
    "upper_arm_link": ("cylinder", {"radius": "0.06", "length": "0.22"}, "0.25 0 0", ALONG_X,
                       "pr2_green"),
    "elbow_flex_link": ("cylinder", {"radius": "0.055", "length": "0.11"}, "0 0 0", ALONG_Y,
                        "pr2_grey"),
    "forearm_roll_link": ("cylinder", {"radius": "0.05", "length": "0.06"}, "0.06 0 0",
                          ALONG_X, "pr2_grey"),
    "forearm_link": ("cylinder", {"radius": "0.045", "length": "0.18"}, "0.19 0 0", ALONG_X,
                     "pr2_white"),
    "wrist_flex_link": ("cylinder", {"radius": "0.035", "length": "0.07"}, "0 0 0", ALONG_Y,
                        "pr2_grey"),
    "wrist_roll_link": ("cylinder", {"radius": "0.03", "length": "0.02"}, "0.02 0 0", ALONG_X,
                        "pr2_grey"),
    "gripper_palm_link": ("box", {"size": "0.09 0.07 0.05"}, "0.07 0 0", "0 0 0", "pr2_red"),
    "gripper_tool_frame": None,
    "finger_link": ("box", {"size": "0.09 0.016 0.02"}, "0.045 0 0", "0 0 0", "pr2_grey"),
    "finger_tip_link": ("box", {"size": "0.03 0.008 0.02"}, "0.015 0 0", "0 0 0",
                        "pr2_black"),
}
MATERIALS = {
    "pr2_white": "0.9 0.9 0.9 1", "pr2_grey": "0.5 0.5 0.5 1", "pr2_black": "0.15 0.15 0.15 1",
    "pr2_green": "0.3 0.6 0.3 1", "pr2_red": "0.7 0.2 0.2 1",
}


def shape_for(link):
    name = link[2:] if link[:2] in ("l_", "r_") else link
    for suffix in sorted(SHAPES, key=len, reverse=True):
        if name.endswith(suffix):
            return SHAPES[suffix]
    raise SystemExit("no primitive shape chosen for link " + link)


def copy_attrs(src, dst_parent, tag, keys):
    if src is None:
        return
    attrs = {k: src.get(k) for k in keys if src.get(k) is not None}
    ET.SubElement(dst_parent, tag, attrs)


def main(reference, output):
    root = ET.parse(reference).getroot()
    links = {l.get("name"): l for l in root.findall("link")}
    missing = [l for l in KEPT_LINKS if l not in links]
    if missing:
        raise SystemExit("reference lacks links: " + ", ".join(missing))
    out = ET.Element("robot", {"name": "pr2"})
    for name, rgba in MATERIALS.items():
        ET.SubElement(ET.SubElement(out, "material", {"name": name}), "color", {"rgba": rgba})
    for name in KEPT_LINKS:
        src = links[name]
        link = ET.SubElement(out, "link", {"name": name})
        inertial = src.find("inertial")
        if inertial is not None:
            dst = ET.SubElement(link, "inertial")
            copy_attrs(inertial.find("origin"), dst, "origin", ["xyz", "rpy"])
            copy_attrs(inertial.find("mass"), dst, "mass", ["value"])
            copy_attrs(inertial.find("inertia"), dst, "inertia",
                       ["ixx", "ixy", "ixz", "iyy", "iyz", "izz"])
        shape = shape_for(name)
        if shape is None:
            continue
        tag, attrs, xyz, rpy, material = shape
        for kind in ("visual", "collision"):
            element = ET.SubElement(link, kind)
            ET.SubElement(element, "origin", {"xyz": xyz, "rpy": rpy})
            ET.SubElement(ET.SubElement(element, "geometry"), tag, attrs)
            if kind == "visual":
                ET.SubElement(element, "material", {"name": material})
    kept = set(KEPT_LINKS)
    for joint in root.findall("joint"):
        parent = joint.find("parent").get("link")
        child = joint.find("child").get("link")
        if parent not in kept or child not in kept:
            continue
        dst = ET.SubElement(out, "joint", {"name": joint.get("name"), "type": joint.get("type")})
        copy_attrs(joint.find("origin"), dst, "origin", ["xyz", "rpy"])
        copy_attrs(joint.find("axis"), dst, "axis", ["xyz"])
        ET.SubElement(dst, "parent", {"link": parent})
        ET.SubElement(dst, "child", {"link": child})
        copy_attrs(joint.find("limit"), dst, "limit", ["effort", "lower", "upper", "velocity"])
        copy_attrs(joint.find("dynamics"), dst, "dynamics", ["damping", "friction"])
        copy_attrs(joint.find("mimic"), dst, "mimic", ["joint", "multiplier", "offset"])
    ET.indent(out, space="  ")
    header = ("<?xml version=\"1.0\"?>\n<!-- Generated by models/pr2/make_pr2_urdf.py from the "
              "reference PR2 description; do not edit. See models/pr2/README.md. -->\n")
    with open(output, "w", encoding="utf-8") as f:
        f.write(header + ET.tostring(out, encoding="unicode") + "\n")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        raise SystemExit(__doc__)
    main(sys.argv[1], sys.argv[2])
