#!/usr/bin/env python3
"""Loads STL and OBJ files (also PLY, GLB, glTF) with trimesh and checks them.

For every file: the face count trimesh loads equals the count the file itself
states (the binary STL header, the OBJ `f` lines split into triangles), and
the faces are winding-consistent once coincident vertices are merged.
Watertightness is reported; with --watertight it is required too (a single
vertex blend is an open surface, a rounded solid is closed).

Needs trimesh, which is not a dependency of the repository:
    python3 -m venv /tmp/tmvenv && /tmp/tmvenv/bin/pip install trimesh numpy
    /tmp/tmvenv/bin/python scripts/check_meshes.py setback-demo/meshes/*.stl setback-demo/meshes/*.obj

Exit status: 0 every file passes, 1 some file fails, 2 usage or trimesh missing.
"""

import argparse
import struct
import sys
from collections import Counter


def stated_faces(path):
    """Triangles the file says it has, or None when the format does not say."""
    lower = path.lower()
    with open(path, "rb") as f:
        data = f.read()
    if lower.endswith(".stl") and not data[:5].lower() == b"solid":
        (count,) = struct.unpack_from("<I", data, 80)
        if len(data) != 84 + 50 * count:
            raise ValueError(f"binary STL of {len(data)} bytes cannot hold {count} triangles")
        return count
    if lower.endswith(".obj"):
        count = 0
        for line in data.decode("utf-8", "replace").splitlines():
            parts = line.split()
            if parts and parts[0] == "f":
                count += len(parts) - 3
        return count
    return None


def boundary_edges(mesh):
    """Undirected edges used by exactly one face."""
    uses = Counter(tuple(sorted(e)) for e in mesh.edges.tolist())
    return sum(1 for n in uses.values() if n == 1)


def check(path, trimesh, watertight):
    problems = []
    try:
        expected = stated_faces(path)
        mesh = trimesh.load(path, force="mesh", process=True)
        # Merge coincident vertices by position alone, so that winding and
        # watertightness can be judged: STL stores no shared vertices, and
        # trimesh splits OBJ and glTF files by material, keeping separate
        # copies of the seam vertices between patches. Faces are kept.
        mesh.merge_vertices(merge_norm=True, merge_tex=True)
    except Exception as e:  # noqa: BLE001 - report any loader failure
        print(f"{path}: cannot load: {e}")
        return False
    faces = len(mesh.faces)
    if expected is not None and faces != expected:
        problems.append(f"{faces} faces loaded, the file states {expected}")
    if faces == 0:
        problems.append("no faces")
    consistent = mesh.is_winding_consistent
    if not consistent:
        problems.append("winding is not consistent")
    closed = mesh.is_watertight
    if watertight and not closed:
        problems.append("not watertight")
    state = "watertight" if closed else f"open ({boundary_edges(mesh)} boundary edges)"
    print(
        f"{path}: {faces} faces"
        + (" (as stated)" if expected == faces else "")
        + f", {len(mesh.vertices)} vertices after merging, "
        + ("winding consistent" if consistent else "WINDING INCONSISTENT")
        + f", {state}, area {mesh.area:.6g}"
        + ("" if not problems else "  FAIL: " + "; ".join(problems))
    )
    return not problems


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("files", nargs="+", help="mesh files (.stl, .obj, .ply, .glb, .gltf)")
    parser.add_argument("--watertight", action="store_true", help="require closed surfaces")
    args = parser.parse_args()
    try:
        import trimesh
    except ImportError:
        print("check_meshes: trimesh is not installed (pip install trimesh numpy)", file=sys.stderr)
        return 2
    results = [check(p, trimesh, args.watertight) for p in args.files]
    failed = results.count(False)
    if failed:
        print(f"check_meshes: {failed} of {len(results)} files fail", file=sys.stderr)
        return 1
    print(f"check_meshes: all {len(results)} files pass")
    return 0


if __name__ == "__main__":
    sys.exit(main())
