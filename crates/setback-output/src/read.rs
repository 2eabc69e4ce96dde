//! Reading back the mesh files this crate writes that a polygon-soup reader
//! does not take: PLY (ASCII or binary little-endian) and glTF 2.0 (`.glb`,
//! `.gltf` with embedded `data:` buffers).
//!
//! PLY: a `vertex` element with `x y z` (and optionally `nx ny nz`)
//! properties of any scalar type, a `face` element with a list property
//! of vertex indices (polygons are split into fans). glTF: every triangle
//! primitive of every mesh, as stored (node transforms are not applied),
//! turned from glTF's +Y up back into the model's +Z up (the inverse of
//! [`y_up`](crate::gltf::y_up)); a primitive whose `extras.kind` names a
//! [`PatchKind`] becomes a group of that kind. Tests: `read::tests`, which
//! read back what [`write_ply`](crate::write_ply), [`write_glb`](crate::write_glb)
//! and [`write_gltf`](crate::write_gltf) write.

use crate::gltf::{GLB_CHUNK_BIN, GLB_CHUNK_JSON, GLB_MAGIC};
use crate::mesh::{Mesh, MeshGroup, PatchKind};
use base64::Engine as _;
use glam::DVec3;
use serde_json::Value;

/// Why a mesh file could not be read.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ReadMeshError {
    /// The PLY header or body is malformed or uses what this reader lacks.
    #[error("PLY: {0}")]
    Ply(String),
    /// The glTF container, document or buffers are malformed or use what
    /// this reader lacks.
    #[error("glTF: {0}")]
    Gltf(String),
}

fn ply(message: impl Into<String>) -> ReadMeshError {
    ReadMeshError::Ply(message.into())
}

fn gltf(message: impl Into<String>) -> ReadMeshError {
    ReadMeshError::Gltf(message.into())
}

/// A PLY scalar type: its size in bytes and whether it is a float.
fn ply_type(name: &str) -> Option<(usize, char)> {
    Some(match name {
        "char" | "int8" => (1, 'i'),
        "uchar" | "uint8" => (1, 'u'),
        "short" | "int16" => (2, 'i'),
        "ushort" | "uint16" => (2, 'u'),
        "int" | "int32" => (4, 'i'),
        "uint" | "uint32" => (4, 'u'),
        "float" | "float32" => (4, 'f'),
        "double" | "float64" => (8, 'f'),
        _ => return None,
    })
}

/// One property of a PLY element: a scalar, or a list (count type, item type).
#[derive(Clone, Debug)]
struct PlyProperty {
    name: String,
    scalar: (usize, char),
    list_count: Option<(usize, char)>,
}

#[derive(Clone, Debug)]
struct PlyElement {
    name: String,
    count: usize,
    properties: Vec<PlyProperty>,
}

/// Reads the values of a PLY body, ASCII or binary little-endian.
enum PlyBody<'a> {
    Ascii(std::str::SplitAsciiWhitespace<'a>),
    Binary(&'a [u8]),
}

impl PlyBody<'_> {
    fn next(&mut self, (size, kind): (usize, char)) -> Result<f64, ReadMeshError> {
        match self {
            PlyBody::Ascii(words) => words
                .next()
                .ok_or_else(|| ply("the body ends early"))?
                .parse::<f64>()
                .map_err(|_| ply("a value is not a number")),
            PlyBody::Binary(bytes) => {
                if bytes.len() < size {
                    return Err(ply("the body ends early"));
                }
                let (b, rest) = bytes.split_at(size);
                *bytes = rest;
                let mut raw = [0u8; 8];
                raw[..size].copy_from_slice(b);
                let u = u64::from_le_bytes(raw);
                Ok(match (size, kind) {
                    (4, 'f') => f32::from_bits(u as u32) as f64,
                    (8, 'f') => f64::from_bits(u),
                    (1, 'i') => u as u8 as i8 as f64,
                    (2, 'i') => u as u16 as i16 as f64,
                    (4, 'i') => u as u32 as i32 as f64,
                    _ => u as f64,
                })
            }
        }
    }
}

/// Parses a PLY header: the elements and where the body starts.
fn ply_header(bytes: &[u8]) -> Result<(bool, Vec<PlyElement>, usize), ReadMeshError> {
    let end = b"end_header";
    let at = bytes
        .windows(end.len())
        .position(|w| w == end)
        .ok_or_else(|| ply("no end_header"))?;
    let mut body = at + end.len();
    body += bytes[body..]
        .iter()
        .position(|&b| b == b'\n')
        .map_or(bytes.len() - body, |k| k + 1);
    let text = std::str::from_utf8(&bytes[..at]).map_err(|_| ply("the header is not text"))?;
    let mut lines = text.lines();
    if lines.next().map(str::trim) != Some("ply") {
        return Err(ply("the file does not start with `ply`"));
    }
    let mut ascii = None;
    let mut elements: Vec<PlyElement> = Vec::new();
    for (n, line) in lines.enumerate() {
        let words: Vec<&str> = line.split_whitespace().collect();
        let bad = || ply(format!("header line {}: cannot read {line:?}", n + 2));
        match words.as_slice() {
            ["format", "ascii", _] => ascii = Some(true),
            ["format", "binary_little_endian", _] => ascii = Some(false),
            ["format", other, _] => return Err(ply(format!("format {other} is not read"))),
            ["element", name, count] => elements.push(PlyElement {
                name: name.to_string(),
                count: count.parse().map_err(|_| bad())?,
                properties: Vec::new(),
            }),
            ["property", "list", count, item, name] => {
                let e = elements.last_mut().ok_or_else(bad)?;
                e.properties.push(PlyProperty {
                    name: name.to_string(),
                    scalar: ply_type(item).ok_or_else(bad)?,
                    list_count: Some(ply_type(count).ok_or_else(bad)?),
                });
            }
            ["property", kind, name] => {
                let e = elements.last_mut().ok_or_else(bad)?;
                e.properties.push(PlyProperty {
                    name: name.to_string(),
                    scalar: ply_type(kind).ok_or_else(bad)?,
                    list_count: None,
                });
            }
            ["comment", ..] | ["obj_info", ..] | [] => {}
            _ => return Err(bad()),
        }
    }
    let ascii = ascii.ok_or_else(|| ply("no format line"))?;
    Ok((ascii, elements, body))
}

/// Reads a PLY file (see the module docs); vertex normals are the file's
/// if it has `nx ny nz`, else the area-weighted facet normals.
pub fn read_ply(bytes: &[u8]) -> Result<Mesh, ReadMeshError> {
    let (ascii, elements, start) = ply_header(bytes)?;
    let body = &bytes[start..];
    let mut reader = if ascii {
        let text = std::str::from_utf8(body).map_err(|_| ply("the body is not text"))?;
        PlyBody::Ascii(text.split_ascii_whitespace())
    } else {
        PlyBody::Binary(body)
    };
    let mut mesh = Mesh::default();
    let mut has_normals = false;
    for e in &elements {
        let slot = |name: &str| e.properties.iter().position(|p| p.name == name);
        let xyz = [slot("x"), slot("y"), slot("z")];
        let nxyz = [slot("nx"), slot("ny"), slot("nz")];
        let list = e.properties.iter().position(|p| p.list_count.is_some());
        if e.name == "vertex" && xyz.iter().any(Option::is_none) {
            return Err(ply("the vertex element lacks x, y or z"));
        }
        has_normals |= e.name == "vertex" && nxyz.iter().all(Option::is_some);
        for row in 0..e.count {
            let mut scalars = vec![0.0; e.properties.len()];
            let mut polygon = Vec::new();
            for (k, p) in e.properties.iter().enumerate() {
                match p.list_count {
                    Some(count_type) => {
                        let n = reader.next(count_type)? as usize;
                        let items = (0..n)
                            .map(|_| reader.next(p.scalar))
                            .collect::<Result<Vec<_>, _>>()?;
                        if Some(k) == list {
                            polygon = items;
                        }
                    }
                    None => scalars[k] = reader.next(p.scalar)?,
                }
            }
            let get = |s: [Option<usize>; 3]| s.map(|k| k.map_or(0.0, |k| scalars[k]));
            match e.name.as_str() {
                "vertex" => {
                    mesh.positions.push(DVec3::from_array(get(xyz)));
                    mesh.normals.push(DVec3::from_array(get(nxyz)));
                }
                "face" => {
                    if polygon.len() < 3 {
                        return Err(ply(format!("face {row} has {} vertices", polygon.len())));
                    }
                    let ids: Vec<u32> = polygon.iter().map(|&i| i as u32).collect();
                    for k in 1..ids.len() - 1 {
                        mesh.triangles.push([ids[0], ids[k], ids[k + 1]]);
                    }
                }
                _ => {}
            }
        }
    }
    finish(mesh, has_normals, Some((PatchKind::Face, "model".into()))).map_err(ply)
}

/// Checks indices and finite numbers, fills missing normals (area-weighted
/// facet normals) and, if the mesh has no groups, gives it `whole`, a group
/// of every triangle.
fn finish(
    mut mesh: Mesh,
    has_normals: bool,
    whole: Option<(PatchKind, String)>,
) -> Result<Mesh, String> {
    let n = mesh.positions.len();
    if let Some((t, &i)) = mesh
        .triangles
        .iter()
        .enumerate()
        .find_map(|(t, tri)| tri.iter().find(|&&i| i as usize >= n).map(|i| (t, i)))
    {
        return Err(format!("triangle {t} refers to vertex {i} of {n}"));
    }
    if let Some(v) = mesh.positions.iter().position(|p| !p.is_finite()) {
        return Err(format!("vertex {v} is not finite"));
    }
    if !has_normals || mesh.normals.iter().any(|v| !v.is_finite()) {
        mesh.normals = vec![DVec3::ZERO; n];
        for tri in &mesh.triangles {
            let [a, b, c] = tri.map(|i| mesh.positions[i as usize]);
            for &i in tri {
                mesh.normals[i as usize] += (b - a).cross(c - a);
            }
        }
    }
    for v in &mut mesh.normals {
        *v = v.try_normalize().unwrap_or(DVec3::Z);
    }
    if mesh.groups.is_empty() {
        if let Some((kind, name)) = whole {
            mesh.groups.push(MeshGroup {
                name,
                kind,
                triangles: 0..mesh.triangles.len(),
            });
        }
    }
    Ok(mesh)
}

/// The JSON document and binary chunk of a GLB file, or the document of a
/// `.gltf` file (told apart by the GLB magic number).
fn gltf_parts(bytes: &[u8]) -> Result<(Value, Option<Vec<u8>>), ReadMeshError> {
    let word = |o: usize| -> Result<u32, ReadMeshError> {
        bytes
            .get(o..o + 4)
            .map(|b| u32::from_le_bytes(b.try_into().expect("four bytes")))
            .ok_or_else(|| gltf("the GLB container ends early"))
    };
    if bytes.len() < 4 || word(0)? != GLB_MAGIC {
        let doc = serde_json::from_slice(bytes).map_err(|e| gltf(format!("not JSON: {e}")))?;
        return Ok((doc, None));
    }
    let mut doc = None;
    let mut bin = None;
    let mut o = 12;
    while o + 8 <= bytes.len() {
        let (len, kind) = (word(o)? as usize, word(o + 4)?);
        let data = bytes
            .get(o + 8..o + 8 + len)
            .ok_or_else(|| gltf("a GLB chunk runs past the end"))?;
        match kind {
            GLB_CHUNK_JSON => {
                doc = Some(
                    serde_json::from_slice(data).map_err(|e| gltf(format!("JSON chunk: {e}")))?,
                )
            }
            GLB_CHUNK_BIN => bin = Some(data.to_vec()),
            _ => {}
        }
        o += 8 + len;
    }
    Ok((doc.ok_or_else(|| gltf("no JSON chunk"))?, bin))
}

/// The bytes of every buffer: the GLB chunk, or an embedded `data:` URI.
fn gltf_buffers(doc: &Value, mut bin: Option<Vec<u8>>) -> Result<Vec<Vec<u8>>, ReadMeshError> {
    let buffers = doc["buffers"].as_array().cloned().unwrap_or_default();
    buffers
        .iter()
        .enumerate()
        .map(|(k, b)| match b["uri"].as_str() {
            None => bin
                .take()
                .ok_or_else(|| gltf(format!("buffer {k} has no uri and no GLB chunk"))),
            Some(uri) => {
                let data = uri
                    .strip_prefix("data:")
                    .and_then(|rest| rest.split_once(";base64,"))
                    .map(|(_, data)| data)
                    .ok_or_else(|| {
                        gltf(format!("buffer {k}: only embedded data: URIs are read"))
                    })?;
                base64::engine::general_purpose::STANDARD
                    .decode(data)
                    .map_err(|e| gltf(format!("buffer {k}: {e}")))
            }
        })
        .collect()
}

/// The numbers of accessor `a`, `width` per element, as `f64`.
fn accessor(
    doc: &Value,
    buffers: &[Vec<u8>],
    a: u64,
    width: usize,
) -> Result<Vec<f64>, ReadMeshError> {
    let acc = &doc["accessors"][a as usize];
    let bad = |what: &str| gltf(format!("accessor {a}: {what}"));
    let count = acc["count"].as_u64().ok_or_else(|| bad("no count"))? as usize;
    let size = match acc["componentType"].as_u64() {
        Some(5121) => 1,
        Some(5123) => 2,
        Some(5125) | Some(5126) => 4,
        _ => return Err(bad("component type not read")),
    };
    let float = acc["componentType"] == 5126;
    let view = &doc["bufferViews"][acc["bufferView"]
        .as_u64()
        .ok_or_else(|| bad("no buffer view"))? as usize];
    let buffer = buffers
        .get(view["buffer"].as_u64().unwrap_or(0) as usize)
        .ok_or_else(|| bad("no such buffer"))?;
    let start = view["byteOffset"].as_u64().unwrap_or(0) as usize
        + acc["byteOffset"].as_u64().unwrap_or(0) as usize;
    let stride = view["byteStride"]
        .as_u64()
        .map_or(size * width, |s| s as usize);
    let mut out = Vec::with_capacity(count * width);
    for i in 0..count {
        for c in 0..width {
            let at = start + i * stride + c * size;
            let b = buffer
                .get(at..at + size)
                .ok_or_else(|| bad("runs past its buffer"))?;
            out.push(match (size, float) {
                (4, true) => f32::from_le_bytes(b.try_into().expect("4 bytes")) as f64,
                (4, false) => u32::from_le_bytes(b.try_into().expect("4 bytes")) as f64,
                (2, _) => u16::from_le_bytes(b.try_into().expect("2 bytes")) as f64,
                _ => b[0] as f64,
            });
        }
    }
    Ok(out)
}

/// Reads a `.glb` or `.gltf` file (see the module docs).
pub fn read_gltf(bytes: &[u8]) -> Result<Mesh, ReadMeshError> {
    let (doc, bin) = gltf_parts(bytes)?;
    let buffers = gltf_buffers(&doc, bin)?;
    let z_up = |v: &[f64]| DVec3::new(v[0], -v[2], v[1]);
    let mut mesh = Mesh::default();
    let mut has_normals = true;
    for (m, gm) in doc["meshes"].as_array().into_iter().flatten().enumerate() {
        for (p, prim) in gm["primitives"]
            .as_array()
            .into_iter()
            .flatten()
            .enumerate()
        {
            if prim["mode"].as_u64().unwrap_or(4) != 4 {
                return Err(gltf(format!(
                    "mesh {m} primitive {p}: only triangles are read"
                )));
            }
            let position = prim["attributes"]["POSITION"]
                .as_u64()
                .ok_or_else(|| gltf(format!("mesh {m} primitive {p}: no POSITION")))?;
            let base = mesh.positions.len() as u32;
            let points = accessor(&doc, &buffers, position, 3)?;
            mesh.positions.extend(points.chunks(3).map(z_up));
            match prim["attributes"]["NORMAL"].as_u64() {
                Some(n) => {
                    let normals = accessor(&doc, &buffers, n, 3)?;
                    if normals.len() != points.len() {
                        return Err(gltf(format!("mesh {m} primitive {p}: NORMAL count")));
                    }
                    mesh.normals.extend(normals.chunks(3).map(z_up));
                }
                None => {
                    has_normals = false;
                    mesh.normals
                        .extend(std::iter::repeat_n(DVec3::ZERO, points.len() / 3));
                }
            }
            let indices: Vec<u32> = match prim["indices"].as_u64() {
                Some(i) => accessor(&doc, &buffers, i, 1)?
                    .iter()
                    .map(|&i| i as u32)
                    .collect(),
                None => (0..(points.len() / 3) as u32).collect(),
            };
            let start = mesh.triangles.len();
            mesh.triangles.extend(
                indices
                    .chunks_exact(3)
                    .map(|t| [t[0] + base, t[1] + base, t[2] + base]),
            );
            let kind = PatchKind::ALL
                .into_iter()
                .find(|k| prim["extras"]["kind"] == k.name())
                .unwrap_or(PatchKind::Face);
            mesh.groups.push(MeshGroup {
                name: format!("mesh{m}.{p}"),
                kind,
                triangles: start..mesh.triangles.len(),
            });
        }
    }
    finish(mesh, has_normals, None).map_err(gltf)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{shapes, write_glb, write_gltf, write_ply, PlyEncoding};

    /// The same triangles over the same positions (to `f32`), in order.
    fn same_triangles(a: &Mesh, b: &Mesh) {
        assert_eq!(a.triangles.len(), b.triangles.len());
        let corners = |m: &Mesh| -> Vec<[f32; 3]> {
            m.triangles
                .iter()
                .flatten()
                .map(|&i| m.positions[i as usize].as_vec3().to_array())
                .collect()
        };
        let (ca, cb) = (corners(a), corners(b));
        for (p, q) in ca.iter().zip(&cb) {
            assert_eq!(p, q);
        }
    }

    #[test]
    fn ply_reads_back_in_both_encodings() {
        let mesh = shapes::sphere(4);
        for encoding in [PlyEncoding::BinaryLittleEndian, PlyEncoding::Ascii] {
            let mut bytes = Vec::new();
            write_ply(&mesh, encoding, &mut bytes).unwrap();
            let back = read_ply(&bytes).unwrap();
            same_triangles(&mesh, &back);
            back.validate().unwrap();
            assert!(back.manifold_report().is_closed_manifold());
        }
    }

    #[test]
    fn gltf_reads_back_with_z_up_and_kinds() {
        let mesh = shapes::sphere(4);
        let (mut glb, mut text) = (Vec::new(), Vec::new());
        write_glb(&mesh, &mut glb).unwrap();
        write_gltf(&mesh, &mut text).unwrap();
        for bytes in [glb, text] {
            let back = read_gltf(&bytes).unwrap();
            back.validate().unwrap();
            assert_eq!(back.triangles.len(), mesh.triangles.len());
            // Each kind's triangles over the same positions: the model's axes.
            for kind in PatchKind::ALL {
                let of = |m: &Mesh| -> Vec<[f32; 3]> {
                    let kinds = m.triangle_kinds();
                    let mut v: Vec<[f32; 3]> = (0..m.triangles.len())
                        .filter(|&t| kinds[t] == kind)
                        .flat_map(|t| m.triangles[t])
                        .map(|i| m.positions[i as usize].as_vec3().to_array())
                        .collect();
                    v.sort_by(|a, b| a.partial_cmp(b).unwrap());
                    v
                };
                assert_eq!(of(&mesh), of(&back), "{kind}");
            }
            assert!((back.signed_volume() - mesh.signed_volume()).abs() < 1e-5);
        }
    }

    #[test]
    fn broken_files_are_errors() {
        assert!(matches!(
            read_ply(b"ply\nformat ascii 1.0\n"),
            Err(ReadMeshError::Ply(_))
        ));
        let bad_index = b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n";
        let err = read_ply(bad_index).unwrap_err();
        assert!(err.to_string().contains("vertex 7"), "{err}");
        assert!(read_ply(&bad_index[..bad_index.len() - 4]).is_err());
        assert!(matches!(
            read_gltf(b"glTF\x02\0\0\0"),
            Err(ReadMeshError::Gltf(_))
        ));
        assert!(read_gltf(b"{\"buffers\": [{\"uri\": \"x.bin\"}]}").is_err());
        let empty = read_gltf(b"{\"asset\": {\"version\": \"2.0\"}}").unwrap();
        assert!(empty.triangles.is_empty());
    }
}
