#!/usr/bin/env python3
"""Fillet every edge of test solids with Open CASCADE and time it.

The counterpart of `cargo run --release -p setback-output --example
round_bench`: the same solids (cube, regular pyramids, Menger sponges of
unit cells, a grid of boxes) built natively in OCC (primitives and boolean
cuts, coplanar faces merged), every edge filleted with one radius by
BRepFilletAPI_MakeFillet, then meshed by BRepMesh_IncrementalMesh with the
same chordal deflection. Prints a Markdown table.

    python3 -m venv /tmp/occ && /tmp/occ/bin/pip install cadquery-ocp-novtk
    /tmp/occ/bin/python scripts/occ_fillet.py [--radius 0.1] [--tolerance 0.01] [--max-level 2] [--models cube,menger:2]
"""

import argparse
import math
import resource
import sys
import time

from OCP.BRepAlgoAPI import BRepAlgoAPI_Cut, BRepAlgoAPI_Fuse
from OCP.BRepBuilderAPI import (BRepBuilderAPI_MakePolygon, BRepBuilderAPI_MakeFace,
                                BRepBuilderAPI_Sewing, BRepBuilderAPI_MakeSolid)
from OCP.BRepFilletAPI import BRepFilletAPI_MakeFillet
from OCP.BRepGProp import BRepGProp
from OCP.BRepMesh import BRepMesh_IncrementalMesh
from OCP.BRepPrimAPI import BRepPrimAPI_MakeBox
from OCP.BRep import BRep_Tool
from OCP.GProp import GProp_GProps
from OCP.ShapeUpgrade import ShapeUpgrade_UnifySameDomain
from OCP.TopAbs import TopAbs_EDGE, TopAbs_FACE, TopAbs_VERTEX
from OCP.TopExp import TopExp
from OCP.TopLoc import TopLoc_Location
try:  # OCCT 7.x
    from OCP.TopTools import TopTools_IndexedMapOfShape, TopTools_ListOfShape
except ImportError:  # OCCT 8: NCollection templates under OCP.OCP.collections
    from OCP.OCP.collections import (
        IndexedMap_TopoDS_Shape_TopTools_ShapeMapHasher as TopTools_IndexedMapOfShape,
        List_TopoDS_Shape as TopTools_ListOfShape)
from OCP.TopoDS import TopoDS
from OCP.gp import gp_Pnt


def box(x0, y0, z0, x1, y1, z1):
    return BRepPrimAPI_MakeBox(gp_Pnt(x0, y0, z0), gp_Pnt(x1, y1, z1)).Shape()


def unify(shape):
    u = ShapeUpgrade_UnifySameDomain(shape, True, True, True)
    u.Build()
    return u.Shape()


def cut_all(shape, tools):
    """One boolean cut of a list of tool solids."""
    args = TopTools_ListOfShape()
    args.Append(shape)
    tl = TopTools_ListOfShape()
    for t in tools:
        tl.Append(t)
    op = BRepAlgoAPI_Cut()
    op.SetArguments(args)
    op.SetTools(tl)
    op.Build()
    assert op.IsDone()
    return op.Shape()


def fuse_all(shapes):
    args = TopTools_ListOfShape()
    args.Append(shapes[0])
    tl = TopTools_ListOfShape()
    for t in shapes[1:]:
        tl.Append(t)
    op = BRepAlgoAPI_Fuse()
    op.SetArguments(args)
    op.SetTools(tl)
    op.Build()
    assert op.IsDone()
    return op.Shape()


def menger(level):
    """The Menger sponge of unit cells: the cube of side 3^level minus the
    tunnels of every scale."""
    side = 3 ** level
    shape = box(0, 0, 0, side, side, side)
    tools = []
    for l in range(1, level + 1):
        s = 3 ** (level - l)  # tunnel width at this scale
        n = 3 ** (l - 1)      # blocks per axis at this scale
        for i in range(n):
            for j in range(n):
                a0, b0 = (3 * i + 1) * s, (3 * j + 1) * s
                a1, b1 = a0 + s, b0 + s
                e = 1e-3 * 0  # tunnels flush with the faces
                tools.append(box(-1, a0, b0, side + 1, a1, b1))
                tools.append(box(a0, -1, b0, a1, side + 1, b1))
                tools.append(box(a0, b0, -1, a1, b1, side + 1))
    if tools:
        shape = cut_all(shape, tools)
    return unify(shape)


def pyramid(n, radius=1.0, height=1.5):
    pts = [gp_Pnt(radius * math.cos(2 * math.pi * i / n), radius * math.sin(2 * math.pi * i / n), 0)
           for i in range(n)]
    apex = gp_Pnt(0, 0, height)
    sew = BRepBuilderAPI_Sewing(1e-7)

    def face(ps):
        poly = BRepBuilderAPI_MakePolygon()
        for p in ps:
            poly.Add(p)
        poly.Close()
        return BRepBuilderAPI_MakeFace(poly.Wire()).Face()

    sew.Add(face(list(reversed(pts))))
    for i in range(n):
        sew.Add(face([pts[i], pts[(i + 1) % n], apex]))
    sew.Perform()
    shell = TopoDS.Shell(sew.SewedShape())
    return BRepBuilderAPI_MakeSolid(shell).Solid()


def box_grid(k, size=1.0, gap=0.5):
    boxes = [box(i * (size + gap), j * (size + gap), 0, i * (size + gap) + size, j * (size + gap) + size, size)
             for i in range(k) for j in range(k)]
    return fuse_all(boxes) if len(boxes) > 1 else boxes[0]


def count(shape, kind):
    m = TopTools_IndexedMapOfShape()
    TopExp.MapShapes_s(shape, kind, m)
    return m.Size(), m


def volume(shape):
    p = GProp_GProps()
    BRepGProp.VolumeProperties_s(shape, p)
    return p.Mass()


def triangles(shape):
    total = 0
    nf, faces = count(shape, TopAbs_FACE)
    for i in range(1, nf + 1):
        loc = TopLoc_Location()
        t = BRep_Tool.Triangulation_s(TopoDS.Face(faces.FindKey(i)), loc)
        if t is not None:
            total += t.NbTriangles()
    return total


def run(name, shape, radius, tolerance):
    nv, _ = count(shape, TopAbs_VERTEX)
    ne, edges = count(shape, TopAbs_EDGE)
    nf, _ = count(shape, TopAbs_FACE)
    v0 = volume(shape)
    t = time.perf_counter()
    fillet = BRepFilletAPI_MakeFillet(shape)
    for i in range(1, ne + 1):
        fillet.Add(radius, TopoDS.Edge(edges.FindKey(i)))
    try:
        fillet.Build()
        ok = fillet.IsDone()
    except Exception as e:  # OCC raises Standard_Failure on hard cases
        ok = False
    t_fillet = time.perf_counter() - t
    if not ok:
        return f"| {name} | {nv} | {ne} | {nf} | {radius} | failed after {t_fillet:.2f} s | | | | |"
    out = fillet.Shape()
    t = time.perf_counter()
    BRepMesh_IncrementalMesh(out, tolerance, False, 0.5, True)
    t_mesh = time.perf_counter() - t
    nfo, _ = count(out, TopAbs_FACE)
    return (f"| {name} | {nv} | {ne} | {nf} | {radius} | {t_fillet:.3f} | {t_mesh:.3f} | {nfo} | "
            f"{triangles(out)} | {volume(out):.6f} (input {v0:.6f}) |")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--radius", type=float, default=0.1)
    ap.add_argument("--tolerance", type=float, default=0.01)
    ap.add_argument("--max-level", type=int, default=2)
    ap.add_argument("--models", help="comma-separated names to run (default: all)")
    args = ap.parse_args()
    wanted = set(args.models.split(",")) if args.models else None
    models = [("cube", box(0, 0, 0, 1, 1, 1))]
    models += [(f"pyramid{n}", pyramid(n)) for n in (4, 6, 8, 12)]
    models += [(f"menger:{l}", menger(l)) for l in range(1, args.max_level + 1)]
    models += [("box_grid:10", box_grid(10))]
    print("| model | vertices | edges | faces | radius | fillet (s) | mesh (s) | faces after | triangles | volume |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---|")
    for name, shape in models:
        if wanted is not None and name not in wanted:
            continue
        r = args.radius if not name.startswith("pyramid") else 0.04
        print(run(name, shape, r, args.tolerance), flush=True)
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(f"\npeak RSS of the whole script: {peak:.0f} MiB", file=sys.stderr)


if __name__ == "__main__":
    main()
