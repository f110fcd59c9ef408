"""A URDF file's text as the package reads it: mesh file names relative to the URDF's directory (what a
CAD exporter writes, `meshes/foot.stl`) made absolute. The IK library gets the URDF as text and the
simulation loads a copy of it from a temp directory: neither knows where the file was, so a relative
name would be skipped by the legs' collision check and break pybullet's loading. Over ROS the
`robot_description` parameter has no directory either: there, use package:// or absolute names.
Plain Python (xml)."""
import os
import xml.etree.ElementTree as ET

SCHEMES = ("package://", "file://", "http://", "https://")


def absolute_mesh_paths(root: ET.Element, urdf_dir: str) -> int:
    """Make every relative <mesh filename> under `root` absolute against `urdf_dir`, in place; returns
    how many were changed."""
    changed = 0
    for mesh in root.iter("mesh"):
        name = mesh.get("filename", "")
        if name and not name.startswith(SCHEMES) and not os.path.isabs(name):
            mesh.set("filename", os.path.normpath(os.path.join(urdf_dir, name)))
            changed += 1
    return changed


def read_urdf(path: str) -> str:
    """The URDF's text, its relative mesh file names made absolute against its directory (the text as it
    is when it has none)."""
    with open(path) as fh:
        text = fh.read()
    root = ET.fromstring(text)
    if not absolute_mesh_paths(root, os.path.dirname(os.path.abspath(path))):
        return text
    return ET.tostring(root, encoding="unicode")
