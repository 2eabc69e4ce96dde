//! Binary STL files.
//!
//! Layout: an 80-byte header, a little-endian `u32` triangle count, then per
//! triangle twelve little-endian `f32`s (facet normal, three corners) and a
//! zero `u16` attribute. STL has no vertex normals and no groups: the facet
//! normal is the triangle's own geometric normal.

use crate::mesh::Mesh;
use std::io::{self, BufWriter, Write};

/// The header text; the rest of the 80 bytes is zero. It must not start with
/// `solid`, which would make some readers take the file for ASCII STL.
pub const STL_HEADER: &str = "setback binary STL: rounded polyhedron with exact G1 blends";

/// Writes `mesh` as binary STL.
///
/// A degenerate triangle gets the normalised mean of its vertex normals as
/// facet normal, or zero if that vanishes too. Fails with
/// [`io::ErrorKind::InvalidInput`] if the mesh does not [`validate`](Mesh::validate)
/// or has more than `u32::MAX` triangles. An empty mesh gives a valid file
/// with zero triangles.
pub fn write_stl(mesh: &Mesh, w: impl Write) -> io::Result<()> {
    mesh.validate()?;
    let count = u32::try_from(mesh.triangles.len())
        .map_err(|_| io::Error::new(io::ErrorKind::InvalidInput, "too many triangles for STL"))?;
    let mut w = BufWriter::new(w);
    let mut header = [0u8; 80];
    header[..STL_HEADER.len()].copy_from_slice(STL_HEADER.as_bytes());
    w.write_all(&header)?;
    w.write_all(&count.to_le_bytes())?;
    for (t, tri) in mesh.triangles.iter().enumerate() {
        let normal = mesh.triangle_normal(t).unwrap_or_else(|| {
            tri.iter()
                .map(|&i| mesh.normals[i as usize])
                .sum::<glam::DVec3>()
                .normalize_or_zero()
        });
        let mut record = [0u8; 50];
        let corners = tri.map(|i| mesh.positions[i as usize]);
        let floats = [normal, corners[0], corners[1], corners[2]]
            .into_iter()
            .flat_map(|v| v.as_vec3().to_array());
        for (chunk, x) in record.chunks_exact_mut(4).zip(floats) {
            chunk.copy_from_slice(&x.to_le_bytes());
        }
        w.write_all(&record)?; // the last two bytes are the zero attribute
    }
    w.flush()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes;
    use glam::Vec3;

    /// A small binary STL reader: header, facets `(normal, corners)`.
    fn parse(bytes: &[u8]) -> (Vec<u8>, Vec<(Vec3, [Vec3; 3])>) {
        let count = u32::from_le_bytes(bytes[80..84].try_into().unwrap()) as usize;
        assert_eq!(bytes.len(), 84 + 50 * count, "file length");
        let f = |o: usize| f32::from_le_bytes(bytes[o..o + 4].try_into().unwrap());
        let v = |o: usize| Vec3::new(f(o), f(o + 4), f(o + 8));
        let facets = (0..count)
            .map(|t| {
                let o = 84 + 50 * t;
                assert_eq!(&bytes[o + 48..o + 50], &[0, 0], "attribute");
                (v(o), [v(o + 12), v(o + 24), v(o + 36)])
            })
            .collect();
        (bytes[..80].to_vec(), facets)
    }

    #[test]
    fn round_trip_sphere() {
        let mesh = shapes::sphere(3);
        let mut bytes = Vec::new();
        write_stl(&mesh, &mut bytes).unwrap();
        let (header, facets) = parse(&bytes);
        assert!(header.starts_with(STL_HEADER.as_bytes()));
        assert!(header[STL_HEADER.len()..].iter().all(|&b| b == 0));
        assert!(!header.starts_with(b"solid"));
        assert_eq!(facets.len(), mesh.triangles.len());
        for (t, (normal, corners)) in facets.iter().enumerate() {
            let expect = mesh.triangles[t].map(|i| mesh.positions[i as usize].as_vec3());
            assert_eq!(*corners, expect, "triangle {t}");
            let geometric = (corners[1] - corners[0])
                .cross(corners[2] - corners[0])
                .normalize();
            assert!((normal.length() - 1.0).abs() < 1e-6);
            assert!(normal.dot(geometric) > 0.9999, "triangle {t}");
        }
    }

    #[test]
    fn empty_mesh_has_zero_facets() {
        let mut bytes = Vec::new();
        write_stl(&Mesh::default(), &mut bytes).unwrap();
        assert_eq!(bytes.len(), 84);
        assert!(parse(&bytes).1.is_empty());
    }

    #[test]
    fn degenerate_triangle_uses_vertex_normals() {
        let mut mesh = shapes::tetrahedron();
        mesh.triangles.push([0, 0, 1]);
        let mut bytes = Vec::new();
        write_stl(&mesh, &mut bytes).unwrap();
        let (_, facets) = parse(&bytes);
        let expect = (mesh.normals[0] * 2.0 + mesh.normals[1])
            .normalize()
            .as_vec3();
        assert!((facets[4].0 - expect).length() < 1e-6);
    }

    #[test]
    fn invalid_mesh_is_an_error() {
        let mut mesh = shapes::tetrahedron();
        mesh.triangles[0][0] = 99;
        let err = write_stl(&mesh, Vec::new()).unwrap_err();
        assert_eq!(err.kind(), io::ErrorKind::InvalidInput);
    }
}
