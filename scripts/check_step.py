#!/usr/bin/env python3
"""Open CASCADE's verdict on STEP files written by setback.

For each file: the reader transfers it; a rounded solid (header says
"setback exact rounded solid") must be as many solids as the header's
"setback solids K" (one per connected piece of the rounded solid; a void
stays in its solid), valid by
BRepCheck_Analyzer, with no free edges, and its volume (GProp) must agree
with the volume setback computed from its exact patches (the header's
"setback volume V") to --volume-tol relative; a vertex blend (an open
shell) must be one valid shell. Along every edge shared by two faces, the
angle between the faces' unit normals (each face's orientation applied)
is measured at --samples interior points of the edge, the point projected
onto each surface by Open CASCADE; it must be at most --g1-tol radians, or
where setback fitted pieces above its degree cap, the header's
"setback g1 bound B" (twice the largest normal deviation it measured).

Needs the `cadquery-ocp-novtk` wheel (Open CASCADE's Python binding).
Prints one line per file and exits 1 if any file fails.
"""

import argparse
import math
import re
import sys

from OCP.BRep import BRep_Tool
from OCP.BRepAdaptor import BRepAdaptor_Curve
from OCP.BRepCheck import BRepCheck_Analyzer
from OCP.BRepGProp import BRepGProp
from OCP.GeomAPI import GeomAPI_ProjectPointOnSurf
from OCP.GeomLProp import GeomLProp_SLProps
from OCP.GProp import GProp_GProps
from OCP.IFSelect import IFSelect_RetDone
from OCP.STEPControl import STEPControl_Reader
from OCP.TopAbs import TopAbs_EDGE, TopAbs_FACE, TopAbs_REVERSED, TopAbs_SHELL, TopAbs_SOLID
from OCP.TopExp import TopExp_Explorer
from OCP.TopoDS import TopoDS


def count(shape, kind):
    explorer = TopExp_Explorer(shape, kind)
    n = 0
    while explorer.More():
        n += 1
        explorer.Next()
    return n


def header(path):
    """The description strings of the file's header."""
    with open(path, encoding="ascii", errors="replace") as f:
        head = f.read(4096)
    kind = "solid" if "setback exact rounded solid" in head else "blend"
    volume = re.search(r"setback volume ([-+0-9.Ee]+)", head)
    solids = re.search(r"setback solids ([0-9]+)", head)
    bound = re.search(r"setback g1 bound ([-+0-9.Ee]+)", head)
    return (
        kind,
        float(volume.group(1)) if volume else None,
        int(solids.group(1)) if solids else 1,
        float(bound.group(1)) if bound else 0.0,
    )


def unit_normal(face, point):
    """The outward unit normal of `face` at its surface's point nearest `point`."""
    surface = BRep_Tool.Surface_s(face)
    projection = GeomAPI_ProjectPointOnSurf(point, surface)
    u, v = projection.LowerDistanceParameters()
    props = GeomLProp_SLProps(surface, u, v, 1, 1e-12)
    if not props.IsNormalDefined():
        return None
    n = props.Normal()
    if face.Orientation() == TopAbs_REVERSED:
        n.Reverse()
    return n


def edge_faces(shape):
    """Every edge (unoriented) with the faces that use it."""
    buckets = {}
    faces = TopExp_Explorer(shape, TopAbs_FACE)
    while faces.More():
        face = TopoDS.Face(faces.Current())
        edges = TopExp_Explorer(face, TopAbs_EDGE)
        while edges.More():
            edge = TopoDS.Edge(edges.Current())
            bucket = buckets.setdefault(hash(edge), [])
            for entry in bucket:
                if entry[0].IsSame(edge):
                    entry[1].append(face)
                    break
            else:
                bucket.append((edge, [face]))
            edges.Next()
        faces.Next()
    return [entry for bucket in buckets.values() for entry in bucket]


def g1(shape, samples):
    """The largest normal angle over the shared edges, how many shared
    edges, and how many free (used by one face) or over-used edges."""
    worst, shared, free = 0.0, 0, 0
    for edge, faces in edge_faces(shape):
        if len(faces) != 2:
            free += 1
            continue
        shared += 1
        curve = BRepAdaptor_Curve(edge)
        a, b = curve.FirstParameter(), curve.LastParameter()
        f1, f2 = faces
        for k in range(1, samples + 1):
            p = curve.Value(a + (b - a) * k / (samples + 1))
            n1, n2 = unit_normal(f1, p), unit_normal(f2, p)
            if n1 is None or n2 is None:
                worst = math.inf
                continue
            x1, x2 = n1.XYZ(), n2.XYZ()
            cross = x1.Crossed(x2).Modulus()
            worst = max(worst, math.atan2(cross, x1.Dot(x2)))
    return worst, shared, free


def check(path, args):
    kind, expected, expected_solids, bound = header(path)
    g1_tol = max(args.g1_tol, bound)
    reader = STEPControl_Reader()
    if reader.ReadFile(path) != IFSelect_RetDone:
        return False, f"{path}: Open CASCADE cannot read it"
    reader.TransferRoots()
    shape = reader.OneShape()
    solids, shells = count(shape, TopAbs_SOLID), count(shape, TopAbs_SHELL)
    valid = BRepCheck_Analyzer(shape).IsValid()
    angle, shared, free = g1(shape, args.samples)
    ok = valid and angle <= g1_tol
    words = [
        f"{path}: {solids} solid, {shells} shell, {count(shape, TopAbs_FACE)} faces",
        "valid" if valid else "INVALID",
        f"{free} free edges",
        f"G1 max {angle:.1e} rad over {shared} edges (allowed {g1_tol:.1e})",
    ]
    if kind == "solid":
        ok = ok and solids == expected_solids and free == 0
        props = GProp_GProps()
        BRepGProp.VolumeProperties_s(shape, props, args.volume_eps)
        volume = props.Mass()
        if expected is None:
            ok = False
            words.append("no setback volume in the header")
        else:
            rel = abs(volume - expected) / abs(expected)
            ok = ok and rel <= args.volume_tol
            words.append(f"volume {volume:.12g} vs setback {expected:.12g} (rel {rel:.1e})")
    else:
        ok = ok and shells == 1
    words.append("PASS" if ok else "FAIL")
    return ok, ", ".join(words)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("files", nargs="+", help="STEP files written by setback")
    parser.add_argument("--samples", type=int, default=5, help="points per edge [5]")
    parser.add_argument("--g1-tol", type=float, default=1e-9, help="largest normal angle, rad [1e-9]")
    parser.add_argument("--volume-tol", type=float, default=1e-6, help="relative volume error [1e-6]")
    parser.add_argument("--volume-eps", type=float, default=1e-9, help="GProp's adaptive precision [1e-9]")
    args = parser.parse_args()
    failed = 0
    for path in args.files:
        ok, line = check(path, args)
        print(line, flush=True)
        failed += not ok
    print(f"{len(args.files) - failed} of {len(args.files)} STEP files pass")
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
