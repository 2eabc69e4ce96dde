//! Stanford PLY files.
//!
//! One `vertex` element with `float` properties `x y z nx ny nz` and one `face`
//! element with a `list uchar uint vertex_indices` property, in either binary
//! little-endian or ASCII encoding. PLY has no groups; patch names are not kept.

use crate::mesh::Mesh;
use std::io::{self, BufWriter, Write};

/// How the body of a PLY file is encoded.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum PlyEncoding {
    /// `binary_little_endian 1.0`: compact and exact to `f32`.
    #[default]
    BinaryLittleEndian,
    /// `ascii 1.0`: human-readable; numbers print as the shortest text that
    /// reads back to the same `f32`.
    Ascii,
}

impl PlyEncoding {
    fn header_name(self) -> &'static str {
        match self {
            PlyEncoding::BinaryLittleEndian => "binary_little_endian",
            PlyEncoding::Ascii => "ascii",
        }
    }
}

/// Writes `mesh` as PLY with the given body encoding.
///
/// Fails with [`io::ErrorKind::InvalidInput`] if the mesh does not
/// [`validate`](Mesh::validate). An empty mesh gives a valid file with empty elements.
pub fn write_ply(mesh: &Mesh, encoding: PlyEncoding, w: impl Write) -> io::Result<()> {
    mesh.validate()?;
    let mut w = BufWriter::new(w);
    write!(
        w,
        "ply\n\
         format {} 1.0\n\
         comment setback: rounded polyhedron with exact G1 blends\n\
         element vertex {}\n\
         property float x\nproperty float y\nproperty float z\n\
         property float nx\nproperty float ny\nproperty float nz\n\
         element face {}\n\
         property list uchar uint vertex_indices\n\
         end_header\n",
        encoding.header_name(),
        mesh.positions.len(),
        mesh.triangles.len()
    )?;
    let vertices = mesh.positions.iter().zip(&mesh.normals).map(|(p, n)| {
        let (p, n) = (p.as_vec3(), n.as_vec3());
        [p.x, p.y, p.z, n.x, n.y, n.z]
    });
    match encoding {
        PlyEncoding::BinaryLittleEndian => {
            for vertex in vertices {
                for x in vertex {
                    w.write_all(&x.to_le_bytes())?;
                }
            }
            for t in &mesh.triangles {
                w.write_all(&[3])?;
                for i in t {
                    w.write_all(&i.to_le_bytes())?;
                }
            }
        }
        PlyEncoding::Ascii => {
            for [x, y, z, nx, ny, nz] in vertices {
                writeln!(w, "{x} {y} {z} {nx} {ny} {nz}")?;
            }
            for [a, b, c] in &mesh.triangles {
                writeln!(w, "3 {a} {b} {c}")?;
            }
        }
    }
    w.flush()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes;

    /// Reads back a file `write_ply` wrote: (header lines, vertices, faces).
    #[allow(clippy::type_complexity)]
    fn parse(bytes: &[u8]) -> (Vec<String>, Vec<[f32; 6]>, Vec<[u32; 3]>) {
        let end = b"end_header\n";
        let body_start = bytes.windows(end.len()).position(|w| w == end).unwrap() + end.len();
        let header: Vec<String> = std::str::from_utf8(&bytes[..body_start])
            .unwrap()
            .lines()
            .map(str::to_owned)
            .collect();
        let count = |element: &str| -> usize {
            let prefix = format!("element {element} ");
            let line = header.iter().find(|l| l.starts_with(&prefix)).unwrap();
            line[prefix.len()..].parse().unwrap()
        };
        let (nv, nf) = (count("vertex"), count("face"));
        let body = &bytes[body_start..];
        let (mut vertices, mut faces) = (Vec::new(), Vec::new());
        if header[1] == "format ascii 1.0" {
            let mut lines = std::str::from_utf8(body).unwrap().lines();
            for _ in 0..nv {
                let x: Vec<f32> = lines
                    .next()
                    .unwrap()
                    .split(' ')
                    .map(|s| s.parse().unwrap())
                    .collect();
                vertices.push(x.try_into().unwrap());
            }
            for _ in 0..nf {
                let x: Vec<u32> = lines
                    .next()
                    .unwrap()
                    .split(' ')
                    .map(|s| s.parse().unwrap())
                    .collect();
                assert_eq!(x[0], 3);
                faces.push([x[1], x[2], x[3]]);
            }
            assert!(lines.next().is_none());
        } else {
            assert_eq!(header[1], "format binary_little_endian 1.0");
            assert_eq!(body.len(), nv * 24 + nf * 13);
            let word = |o: usize| <[u8; 4]>::try_from(&body[o..o + 4]).unwrap();
            for v in 0..nv {
                vertices.push(std::array::from_fn(|k| {
                    f32::from_le_bytes(word(24 * v + 4 * k))
                }));
            }
            for f in 0..nf {
                let o = 24 * nv + 13 * f;
                assert_eq!(body[o], 3);
                faces.push(std::array::from_fn(|k| {
                    u32::from_le_bytes(word(o + 1 + 4 * k))
                }));
            }
        }
        (header, vertices, faces)
    }

    fn check_round_trip(encoding: PlyEncoding) {
        let mesh = shapes::sphere(3);
        let mut bytes = Vec::new();
        write_ply(&mesh, encoding, &mut bytes).unwrap();
        let (header, vertices, faces) = parse(&bytes);
        assert_eq!(header[0], "ply");
        let props: Vec<&str> = header
            .iter()
            .filter_map(|l| l.strip_prefix("property "))
            .collect();
        assert_eq!(
            props,
            [
                "float x",
                "float y",
                "float z",
                "float nx",
                "float ny",
                "float nz",
                "list uchar uint vertex_indices"
            ]
        );
        assert_eq!(vertices.len(), mesh.positions.len());
        for (v, (p, n)) in vertices
            .iter()
            .zip(mesh.positions.iter().zip(&mesh.normals))
        {
            let (p, n) = (p.as_vec3(), n.as_vec3());
            assert_eq!(*v, [p.x, p.y, p.z, n.x, n.y, n.z]);
        }
        assert_eq!(faces, mesh.triangles);
    }

    #[test]
    fn binary_round_trip() {
        check_round_trip(PlyEncoding::BinaryLittleEndian);
    }

    #[test]
    fn ascii_round_trip() {
        check_round_trip(PlyEncoding::Ascii);
    }

    #[test]
    fn empty_mesh() {
        for encoding in [PlyEncoding::Ascii, PlyEncoding::BinaryLittleEndian] {
            let mut bytes = Vec::new();
            write_ply(&Mesh::default(), encoding, &mut bytes).unwrap();
            let (_, v, f) = parse(&bytes);
            assert!(v.is_empty() && f.is_empty());
        }
    }
}
