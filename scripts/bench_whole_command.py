#!/usr/bin/env python3
"""The whole `setback round` command against Open CASCADE, side by side.

For each model, both start from the same polyhedron file (written by the
`write_shape` example) and end with an STL file meshed at the same chordal
deflection:

- setback: `setback round FILE --radius R --tolerance T -o out.stl`, the
  whole command as a user runs it (read, build, seam check, mesh, write),
  timed from outside, best of --repeat runs;
- Open CASCADE: read the same file, build its faces (polygons sewn into a
  solid, coplanar faces unified), fillet every edge at R with
  BRepFilletAPI_MakeFillet, mesh with BRepMesh_IncrementalMesh at T, write
  STL; timed inside Python (the interpreter's start and imports are not
  counted), best of --repeat runs.

Prints a Markdown table with the ratios and their geometric mean.

    python3 -m venv /tmp/occ && /tmp/occ/bin/pip install cadquery-ocp-novtk
    cargo build --release -p setback-cli && cargo build --release -p setback-solid --example write_shape
    /tmp/occ/bin/python scripts/bench_whole_command.py [--radius 0.1] [--tolerance 0.01] [MODEL ...]
"""

import argparse
import math
import os
import subprocess
import sys
import tempfile
import time

try:
    from OCP.BRepBuilderAPI import (BRepBuilderAPI_MakePolygon, BRepBuilderAPI_MakeFace,
                                    BRepBuilderAPI_Sewing, BRepBuilderAPI_MakeSolid)
    from OCP.BRepFilletAPI import BRepFilletAPI_MakeFillet
    from OCP.BRepMesh import BRepMesh_IncrementalMesh
    from OCP.ShapeUpgrade import ShapeUpgrade_UnifySameDomain
    from OCP.StlAPI import StlAPI_Writer
    from OCP.TopAbs import TopAbs_EDGE, TopAbs_SHELL
    from OCP.TopExp import TopExp_Explorer
    from OCP.TopoDS import TopoDS
    from OCP.gp import gp_Pnt
except ImportError:
    sys.exit("Open CASCADE's Python wheel is missing: pip install cadquery-ocp-novtk")

MODELS = ["three_beam", "pyramid:8", "menger:1", "menger:2"]


def read_obj(path):
    vertices, faces = [], []
    with open(path) as f:
        for line in f:
            parts = line.split()
            if not parts:
                continue
            if parts[0] == "v":
                vertices.append(tuple(float(x) for x in parts[1:4]))
            elif parts[0] == "f":
                faces.append([int(p.split("/")[0]) - 1 for p in parts[1:]])
    return vertices, faces


def occ_solid(vertices, faces):
    sew = BRepBuilderAPI_Sewing(1e-7)
    for face in faces:
        poly = BRepBuilderAPI_MakePolygon()
        for i in face:
            poly.Add(gp_Pnt(*vertices[i]))
        poly.Close()
        sew.Add(BRepBuilderAPI_MakeFace(poly.Wire()).Face())
    sew.Perform()
    shell = TopExp_Explorer(sew.SewedShape(), TopAbs_SHELL)
    solid = BRepBuilderAPI_MakeSolid(TopoDS.Shell(shell.Current())).Solid()
    unify = ShapeUpgrade_UnifySameDomain(solid, True, True, True)
    unify.Build()
    return unify.Shape()


def occ_round(obj, radius, tolerance, out):
    """Open CASCADE from file to STL; returns the seconds it took."""
    start = time.perf_counter()
    shape = occ_solid(*read_obj(obj))
    fillet = BRepFilletAPI_MakeFillet(shape)
    edges = TopExp_Explorer(shape, TopAbs_EDGE)
    while edges.More():
        fillet.Add(radius, TopoDS.Edge(edges.Current()))
        edges.Next()
    fillet.Build()
    if not fillet.IsDone():
        return None
    rounded = fillet.Shape()
    BRepMesh_IncrementalMesh(rounded, tolerance, False, 0.5, False)
    StlAPI_Writer().Write(rounded, out)
    return time.perf_counter() - start


def setback_round(binary, obj, radius, tolerance, out):
    start = time.perf_counter()
    run = subprocess.run([binary, "round", obj, "--radius", str(radius), "--tolerance",
                          str(tolerance), "-q", "-o", out], capture_output=True, text=True)
    seconds = time.perf_counter() - start
    if run.returncode != 0:
        sys.exit(f"setback round {obj} failed: {run.stderr.strip()}")
    return seconds


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("models", nargs="*", default=MODELS)
    ap.add_argument("--radius", type=float, default=0.1)
    ap.add_argument("--tolerance", type=float, default=0.01)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--setback", default="target/release/setback")
    ap.add_argument("--write-shape", default="target/release/examples/write_shape")
    args = ap.parse_args()
    for tool in (args.setback, args.write_shape):
        if not os.access(tool, os.X_OK):
            sys.exit(f"{tool} is missing: cargo build --release -p setback-cli && "
                     "cargo build --release -p setback-solid --example write_shape")
    print(f"radius {args.radius}, tolerance {args.tolerance}, best of {args.repeat}\n")
    print("| model | Open CASCADE (s) | setback round (s) | speed-up |")
    print("|---|---:|---:|---:|")
    ratios = []
    with tempfile.TemporaryDirectory() as tmp:
        for model in args.models:
            obj = os.path.join(tmp, model.replace(":", "_") + ".obj")
            subprocess.run([args.write_shape, model, obj], check=True)
            ours = min(setback_round(args.setback, obj, args.radius, args.tolerance,
                                     os.path.join(tmp, "ours.stl")) for _ in range(args.repeat))
            theirs = [occ_round(obj, args.radius, args.tolerance, os.path.join(tmp, "occ.stl"))
                      for _ in range(args.repeat)]
            if None in theirs:
                print(f"| {model} | fillet failed | {ours:.3f} | - |")
                continue
            ratio = min(theirs) / ours
            ratios.append(ratio)
            print(f"| {model} | {min(theirs):.3f} | {ours:.3f} | {ratio:.1f}x |", flush=True)
    if ratios:
        mean = math.exp(sum(math.log(r) for r in ratios) / len(ratios))
        print(f"\ngeometric mean of the speed-ups: {mean:.1f}x")


if __name__ == "__main__":
    main()
