#!/usr/bin/env python3
"""Loads setback's GLB files with trimesh under a memory limit and checks them.

For every GLB file: trimesh (under an address-space limit, 2000 MB unless
--limit-mb says otherwise, as `ulimit -v` would set) loads as many vertices and
triangles as the file's own accessors state (one primitive per patch kind,
each holding only its own vertices), and once coincident vertices are merged
the surface is winding-consistent (and closed, with --watertight: a single
vertex blend is an open surface, a rounded solid is closed).

With --setback BIN the script first makes its own files with that binary, in a
temporary folder, and checks two things more:
  - `setback round menger:2 --radius 0.1 -o m2.glb`: the triangles loaded are
    the ones setback reports ("mesh: N triangles, M vertices"), and merging
    coincident vertices gives back exactly its M vertices;
  - glTF's +Y is up: a box 1 x 1 x 3 standing on z = 0 (tall along the
    model's +Z), rounded, loads with its height along +Y, y from 0 to 3.

Needs trimesh, which is not a dependency of the repository:
    python3 -m venv /tmp/tmvenv && /tmp/tmvenv/bin/pip install trimesh numpy
    /tmp/tmvenv/bin/python scripts/check_glb.py --setback target/release/setback [--watertight] [FILE.glb ...]

Exit status: 0 every check passes, 1 some check fails, 2 usage or trimesh missing.
"""

import argparse
import json
import os
import re
import resource
import struct
import subprocess
import sys
import tempfile

# One BLAS thread: each thread's buffers would count against the limit.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")


def stated_counts(path):
    """(vertices, triangles) the GLB's primitives state in their accessors."""
    with open(path, "rb") as f:
        data = f.read()
    magic, version, length = struct.unpack_from("<III", data, 0)
    if magic != 0x46546C67 or version != 2 or length != len(data):
        raise ValueError("not a GLB 2.0 file of its stated length")
    json_len, kind = struct.unpack_from("<II", data, 12)
    if kind != 0x4E4F534A:
        raise ValueError("the first chunk is not JSON")
    doc = json.loads(data[20 : 20 + json_len])
    vertices = triangles = 0
    for mesh in doc.get("meshes", []):
        for prim in mesh["primitives"]:
            vertices += doc["accessors"][prim["attributes"]["POSITION"]]["count"]
            triangles += doc["accessors"][prim["indices"]]["count"] // 3
    return vertices, triangles


def load(path, trimesh):
    """The file's triangles as one mesh, vertices as stored (not merged)."""
    return trimesh.load(path, force="mesh", process=False)


def check_file(path, trimesh, watertight, merged_vertices=None, triangles=None):
    """Checks one GLB file; returns (passed, mesh)."""
    problems = []
    try:
        vertices, stated = stated_counts(path)
        mesh = load(path, trimesh)
    except MemoryError:
        print(f"{path}: FAIL: out of memory while loading")
        return False, None
    except Exception as e:  # noqa: BLE001 - report any loader failure
        print(f"{path}: FAIL: cannot load: {e}")
        return False, None
    if len(mesh.vertices) != vertices:
        problems.append(f"{len(mesh.vertices)} vertices loaded, the file states {vertices}")
    if len(mesh.faces) != stated:
        problems.append(f"{len(mesh.faces)} triangles loaded, the file states {stated}")
    if triangles is not None and stated != triangles:
        problems.append(f"the file states {stated} triangles, setback reported {triangles}")
    merged = mesh.copy()
    merged.merge_vertices(merge_norm=True, merge_tex=True)
    if merged_vertices is not None and len(merged.vertices) != merged_vertices:
        problems.append(f"{len(merged.vertices)} vertices after merging, setback reported {merged_vertices}")
    if watertight and not merged.is_watertight:
        problems.append("not watertight after merging")
    if not merged.is_winding_consistent:
        problems.append("winding is not consistent")
    print(
        f"{path}: {len(mesh.faces)} triangles, {len(mesh.vertices)} vertices as stored, "
        f"{len(merged.vertices)} after merging"
        + ("" if not problems else "  FAIL: " + "; ".join(problems))
    )
    return not problems, mesh


def run_setback(binary, folder, args):
    """Runs setback; returns its (triangles, vertices) summary."""
    out = subprocess.run([binary, *args], cwd=folder, capture_output=True, text=True)
    if out.returncode != 0:
        raise RuntimeError(f"setback {' '.join(args)}: {out.stderr.strip()}")
    m = re.search(r"mesh: (\d+) triangles, (\d+) vertices", out.stdout)
    if not m:
        raise RuntimeError(f"setback {' '.join(args)}: no mesh summary in {out.stdout!r}")
    return int(m.group(1)), int(m.group(2))


TALL_BOX_OBJ = """v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
v 0 0 3
v 1 0 3
v 1 1 3
v 0 1 3
f 1 4 3 2
f 5 6 7 8
f 1 2 6 5
f 2 3 7 6
f 3 4 8 7
f 4 1 5 8
"""


def check_built(binary, trimesh):
    """The menger:2 counts and the +Y up check, on files made by `binary`."""
    ok = True
    with tempfile.TemporaryDirectory() as folder:
        triangles, vertices = run_setback(binary, folder, ["round", "menger:2", "--radius", "0.1", "-o", "m2.glb"])
        passed, _ = check_file(os.path.join(folder, "m2.glb"), trimesh, True, vertices, triangles)
        ok &= passed
        with open(os.path.join(folder, "tall.obj"), "w") as f:
            f.write(TALL_BOX_OBJ)
        run_setback(binary, folder, ["round", "tall.obj", "--radius", "0.1", "-o", "tall.glb"])
        passed, mesh = check_file(os.path.join(folder, "tall.glb"), trimesh, True)
        ok &= passed
        if mesh is not None:
            lo, hi = mesh.bounds
            # Model (x, y, z) is written (x, z, -y): x in [0, 1], y in [0, 3], z in [-1, 0].
            expect_lo, expect_hi = (0.0, 0.0, -1.0), (1.0, 3.0, 0.0)
            off = max(abs(a - b) for a, b in zip([*lo, *hi], [*expect_lo, *expect_hi]))
            up = off < 1e-6
            print(
                f"tall.glb: bounds {lo.round(6).tolist()} to {hi.round(6).tolist()}: "
                + ("the model's +Z is +Y" if up else f"FAIL: expected {expect_lo} to {expect_hi}")
            )
            ok &= up
    return ok


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("files", nargs="*", help="GLB files to check")
    parser.add_argument("--setback", help="the setback binary: make and check m2.glb and tall.glb too")
    parser.add_argument("--watertight", action="store_true", help="require the given files to be closed")
    parser.add_argument("--limit-mb", type=int, default=2000, help="address-space limit (default 2000)")
    args = parser.parse_args()
    if not args.files and not args.setback:
        parser.error("give GLB files, --setback BIN, or both")
    limit = args.limit_mb * 1024 * 1024
    resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
    try:
        import trimesh
    except ImportError:
        print("check_glb: trimesh is not installed (pip install trimesh numpy)", file=sys.stderr)
        return 2
    results = [check_file(p, trimesh, args.watertight)[0] for p in args.files]
    if args.setback:
        results.append(check_built(os.path.abspath(args.setback), trimesh))
    failed = results.count(False)
    if failed:
        print(f"check_glb: {failed} of {len(results)} checks fail", file=sys.stderr)
        return 1
    print(f"check_glb: all {len(results)} checks pass (address space limited to {args.limit_mb} MB)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
