//! Wavefront OBJ files.
//!
//! Positions (`v`) and normals (`vn`) are written in full `f64` precision: Rust's
//! `Display` for `f64` prints the shortest text that reads back to the same
//! number. Each patch becomes a group `g <name>` with `usemtl <kind>` (see
//! [`PatchKind::name`](crate::PatchKind::name)), and each triangle a face
//! `f a//a b//b c//c` whose normal index equals its vertex index (1-based).
//! No material library is written; readers fall back to a default material.

use crate::mesh::Mesh;
use std::io::{self, BufWriter, Write};

/// Writes `mesh` as Wavefront OBJ.
///
/// Triangles outside every group go into a group `ungrouped` (see
/// [`Mesh::covering_groups`]). Whitespace in group names, which OBJ cannot
/// hold, becomes `_`. Fails with [`io::ErrorKind::InvalidInput`] if the mesh
/// does not [`validate`](Mesh::validate).
pub fn write_obj(mesh: &Mesh, w: impl Write) -> io::Result<()> {
    mesh.validate()?;
    let mut w = BufWriter::new(w);
    writeln!(
        w,
        "# setback: {} vertices, {} triangles, {} patches",
        mesh.positions.len(),
        mesh.triangles.len(),
        mesh.groups.len()
    )?;
    for p in &mesh.positions {
        writeln!(w, "v {} {} {}", p.x, p.y, p.z)?;
    }
    for n in &mesh.normals {
        writeln!(w, "vn {} {} {}", n.x, n.y, n.z)?;
    }
    for group in mesh.covering_groups() {
        writeln!(w, "g {}", obj_name(&group.name))?;
        writeln!(w, "usemtl {}", group.kind.name())?;
        for t in &mesh.triangles[group.triangles] {
            let [a, b, c] = t.map(|i| u64::from(i) + 1);
            writeln!(w, "f {a}//{a} {b}//{b} {c}//{c}")?;
        }
    }
    w.flush()
}

/// A group name OBJ can hold: one non-empty word.
fn obj_name(name: &str) -> String {
    let word: String = name
        .chars()
        .map(|c| if c.is_whitespace() { '_' } else { c })
        .collect();
    if word.is_empty() {
        "unnamed".to_owned()
    } else {
        word
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes;
    use crate::{MeshGroup, PatchKind};
    use glam::DVec3;

    /// Reads back what `write_obj` writes: positions, normals, groups
    /// `(name, material, triangles)`.
    #[allow(clippy::type_complexity)]
    fn parse(text: &str) -> (Vec<DVec3>, Vec<DVec3>, Vec<(String, String, Vec<[u32; 3]>)>) {
        let (mut v, mut vn, mut groups) = (Vec::new(), Vec::new(), Vec::new());
        for line in text.lines() {
            let mut words = line.split(' ');
            let tag = words.next().unwrap();
            let rest: Vec<&str> = words.collect();
            let vec3 = |r: &[&str]| {
                let x: Vec<f64> = r.iter().map(|s| s.parse().unwrap()).collect();
                DVec3::new(x[0], x[1], x[2])
            };
            match tag {
                "#" => {}
                "v" => v.push(vec3(&rest)),
                "vn" => vn.push(vec3(&rest)),
                "g" => groups.push((rest[0].to_owned(), String::new(), Vec::new())),
                "usemtl" => groups.last_mut().unwrap().1 = rest[0].to_owned(),
                "f" => {
                    let corner = |s: &str| {
                        let (a, b) = s.split_once("//").unwrap();
                        assert_eq!(a, b, "normal index equals vertex index");
                        a.parse::<u32>().unwrap() - 1
                    };
                    let f = [corner(rest[0]), corner(rest[1]), corner(rest[2])];
                    groups.last_mut().unwrap().2.push(f);
                }
                other => panic!("unexpected line tag {other:?}"),
            }
        }
        (v, vn, groups)
    }

    #[test]
    fn round_trip_is_exact() {
        let mut mesh = shapes::sphere(4);
        mesh.positions[0] += DVec3::new(1e-17, 0.1 + 0.2, -1.0 / 3.0);
        let mut bytes = Vec::new();
        write_obj(&mesh, &mut bytes).unwrap();
        let (v, vn, groups) = parse(std::str::from_utf8(&bytes).unwrap());
        assert_eq!(v, mesh.positions, "bit-exact positions");
        assert_eq!(vn, mesh.normals, "bit-exact normals");
        assert_eq!(groups.len(), mesh.groups.len());
        for (g, (name, material, faces)) in mesh.groups.iter().zip(&groups) {
            assert_eq!(name, &g.name);
            assert_eq!(material, g.kind.name());
            assert_eq!(faces.as_slice(), &mesh.triangles[g.triangles.clone()]);
        }
    }

    #[test]
    fn ungrouped_triangles_and_odd_names() {
        let mut mesh = shapes::cube();
        mesh.groups = vec![MeshGroup {
            name: "edge blend 1".into(),
            kind: PatchKind::EdgeBlend,
            triangles: 4..6,
        }];
        let mut bytes = Vec::new();
        write_obj(&mesh, &mut bytes).unwrap();
        let (_, _, groups) = parse(std::str::from_utf8(&bytes).unwrap());
        let summary: Vec<_> = groups
            .iter()
            .map(|(n, m, f)| (n.as_str(), m.as_str(), f.len()))
            .collect();
        assert_eq!(
            summary,
            [
                ("ungrouped", "face", 4),
                ("edge_blend_1", "edge_blend", 2),
                ("ungrouped", "face", 6)
            ]
        );
    }

    #[test]
    fn empty_mesh_is_just_a_comment() {
        let mut bytes = Vec::new();
        write_obj(&Mesh::default(), &mut bytes).unwrap();
        let text = String::from_utf8(bytes).unwrap();
        assert_eq!(text.lines().count(), 1);
        assert!(text.starts_with("# setback"));
    }
}
