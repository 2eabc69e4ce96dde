//! glTF 2.0 files: `.gltf` (JSON with the buffer as a base64 data URI) and
//! `.glb` (the binary container).
//!
//! The document holds one node with one mesh of one triangle primitive per
//! patch kind present (faces, edge blends, vertex blends), each with its own
//! `POSITION` (with exact `min`/`max`), `NORMAL` (`f32`, unit) and `u32`
//! index accessors over only the vertices it uses, so that importers that
//! read primitives separately load each vertex once per kind. The patches
//! are listed in the primitive's `extras.patches` as `name` and
//! `triangles: [first, count]`. One material per kind, coloured with
//! [`kind_colour`]. The single buffer holds every primitive's positions,
//! then normals, then indices, in three buffer views (the vertex views
//! with a `byteStride` of 12).
//!
//! glTF's up axis is +Y: the model's +Z is written as +Y, every position and
//! normal `(x, y, z)` as `(x, z, -y)` ([`y_up`], a rotation, so triangles
//! keep their winding), and `asset.generator` names this crate.
//!
//! Both forms pass the Khronos glTF validator (npm `gltf-validator`,
//! `scripts/validate-gltf.mjs`) with no errors or warnings.

use crate::colour::{kind_colour, srgb_to_linear};
use crate::mesh::{Mesh, PatchKind};
use base64::Engine as _;
use glam::Vec3;
use serde_json::{json, Value};
use std::io::{self, Write};

const FLOAT: u32 = 5126;
const UNSIGNED_INT: u32 = 5125;
const ARRAY_BUFFER: u32 = 34962;
const ELEMENT_ARRAY_BUFFER: u32 = 34963;
const TRIANGLES: u32 = 4;

/// `glTF` as a little-endian `u32`: the first word of a GLB file.
pub const GLB_MAGIC: u32 = 0x4654_6C67;
/// Chunk type of the JSON chunk (`JSON`).
pub const GLB_CHUNK_JSON: u32 = 0x4E4F_534A;
/// Chunk type of the binary buffer chunk (`BIN\0`).
pub const GLB_CHUNK_BIN: u32 = 0x004E_4942;

/// Writes `mesh` as a self-contained `.gltf` JSON file whose buffer is
/// embedded as a base64 `data:` URI.
///
/// A mesh without triangles gives a valid document with an empty scene.
/// Fails with [`io::ErrorKind::InvalidInput`] if the mesh does not
/// [`validate`](Mesh::validate).
pub fn write_gltf(mesh: &Mesh, mut w: impl Write) -> io::Result<()> {
    let (mut doc, bin) = document(mesh)?;
    if let Some(buffer) = doc.pointer_mut("/buffers/0") {
        let data = base64::engine::general_purpose::STANDARD.encode(&bin);
        buffer["uri"] = json!(format!("data:application/octet-stream;base64,{data}"));
    }
    serde_json::to_writer_pretty(&mut w, &doc)?;
    w.write_all(b"\n")?;
    w.flush()
}

/// Writes `mesh` as a binary `.glb` file: a 12-byte header, a JSON chunk
/// padded with spaces and (unless the mesh has no triangles) a BIN chunk padded
/// with zeros, both to a multiple of four bytes.
///
/// Fails with [`io::ErrorKind::InvalidInput`] if the mesh does not
/// [`validate`](Mesh::validate) or the file would exceed 4 GiB.
pub fn write_glb(mesh: &Mesh, mut w: impl Write) -> io::Result<()> {
    let (doc, bin) = document(mesh)?;
    let json = pad(serde_json::to_vec(&doc)?, b' ');
    let bin = pad(bin, 0);
    let chunk_len = |data: &[u8]| if data.is_empty() { 0 } else { 8 + data.len() };
    let total = u32::try_from(12 + chunk_len(&json) + chunk_len(&bin))
        .map_err(|_| io::Error::new(io::ErrorKind::InvalidInput, "mesh too large for GLB"))?;
    // Header and chunks straight to `w`: the file is not assembled in memory.
    for word in [GLB_MAGIC, 2, total] {
        w.write_all(&word.to_le_bytes())?;
    }
    for (kind, data) in [(GLB_CHUNK_JSON, &json), (GLB_CHUNK_BIN, &bin)] {
        if !data.is_empty() {
            w.write_all(&(data.len() as u32).to_le_bytes())?;
            w.write_all(&kind.to_le_bytes())?;
            w.write_all(data)?;
        }
    }
    w.flush()
}

/// Pads `data` with `byte` to a multiple of four bytes.
fn pad(mut data: Vec<u8>, byte: u8) -> Vec<u8> {
    data.resize(data.len().next_multiple_of(4), byte);
    data
}

/// The model's axes in glTF's: +Z up becomes +Y up, `(x, y, z)` to
/// `(x, z, -y)` (a rotation of -90 degrees about X, so windings are kept).
pub fn y_up(v: Vec3) -> Vec3 {
    Vec3::new(v.x, v.z, -v.y)
}

/// The triangles of one patch kind with their own vertices: the mesh's
/// vertices they use, renumbered in first use, and each patch's range of
/// triangles.
struct KindPart {
    kind: PatchKind,
    positions: Vec<Vec3>,
    normals: Vec<Vec3>,
    indices: Vec<u32>,
    patches: Vec<(String, std::ops::Range<usize>)>,
}

/// One [`KindPart`] per patch kind present, in [`PatchKind::ALL`] order.
fn kind_parts(mesh: &Mesh) -> Vec<KindPart> {
    let groups = mesh.covering_groups();
    let normals = unit_normals(mesh);
    PatchKind::ALL
        .into_iter()
        .filter_map(|kind| {
            let mut part = KindPart {
                kind,
                positions: Vec::new(),
                normals: Vec::new(),
                indices: Vec::new(),
                patches: Vec::new(),
            };
            let mut local = vec![u32::MAX; mesh.positions.len()];
            for g in groups.iter().filter(|g| g.kind == kind) {
                let first = part.indices.len() / 3;
                for &i in mesh.triangles[g.triangles.clone()].iter().flatten() {
                    let slot = &mut local[i as usize];
                    if *slot == u32::MAX {
                        *slot = part.positions.len() as u32;
                        part.positions
                            .push(y_up(mesh.positions[i as usize].as_vec3()));
                        part.normals.push(y_up(normals[i as usize]));
                    }
                    part.indices.push(*slot);
                }
                part.patches
                    .push((g.name.clone(), first..part.indices.len() / 3));
            }
            (!part.indices.is_empty()).then_some(part)
        })
        .collect()
}

/// The glTF JSON (buffer without `uri`) and the binary buffer it describes:
/// one triangle primitive per patch kind, whose accessors hold only its own
/// vertices (seam vertices are repeated in each kind that uses them), and
/// whose `extras.patches` name each patch's triangles (`[first, count]`).
fn document(mesh: &Mesh) -> io::Result<(Value, Vec<u8>)> {
    mesh.validate()?;
    let asset = json!({
        "version": "2.0",
        "generator": concat!("setback-output ", env!("CARGO_PKG_VERSION")),
        "extras": { "up": "+Y; the model's (x, y, z) is written as (x, z, -y)" },
    });
    if mesh.triangles.is_empty() {
        let doc = json!({ "asset": asset, "scene": 0, "scenes": [{ "name": "setback" }] });
        return Ok((doc, Vec::new()));
    }
    let parts = kind_parts(mesh);
    // Three buffer views: every part's positions, normals, indices.
    let mut views: [Vec<u8>; 3] = Default::default();
    let mut accessors = Vec::with_capacity(3 * parts.len());
    let mut primitives = Vec::with_capacity(parts.len());
    for (material, part) in parts.iter().enumerate() {
        let (lo, hi) = part
            .positions
            .iter()
            .fold((part.positions[0], part.positions[0]), |(lo, hi), &p| {
                (lo.min(p), hi.max(p))
            });
        let base = accessors.len();
        accessors.push(json!({ "bufferView": 0, "byteOffset": views[0].len(),
            "componentType": FLOAT, "count": part.positions.len(), "type": "VEC3",
            "min": lo.to_array(), "max": hi.to_array() }));
        accessors.push(json!({ "bufferView": 1, "byteOffset": views[1].len(),
            "componentType": FLOAT, "count": part.normals.len(), "type": "VEC3" }));
        accessors.push(json!({ "bufferView": 2, "byteOffset": views[2].len(),
            "componentType": UNSIGNED_INT, "count": part.indices.len(), "type": "SCALAR" }));
        for (view, v) in [(0, &part.positions), (1, &part.normals)] {
            for x in v.iter().flat_map(|p| p.to_array()) {
                views[view].extend_from_slice(&x.to_le_bytes());
            }
        }
        for i in &part.indices {
            views[2].extend_from_slice(&i.to_le_bytes());
        }
        let patches: Vec<Value> = part
            .patches
            .iter()
            .map(|(name, r)| json!({ "name": name, "triangles": [r.start, r.len()] }))
            .collect();
        primitives.push(json!({
            "attributes": { "POSITION": base, "NORMAL": base + 1 },
            "indices": base + 2,
            "material": material,
            "mode": TRIANGLES,
            "extras": { "kind": part.kind.name(), "patches": patches },
        }));
    }
    let mut bin = Vec::with_capacity(views.iter().map(Vec::len).sum());
    let mut buffer_views = Vec::with_capacity(3);
    for (k, view) in views.iter().enumerate() {
        let mut v = json!({ "buffer": 0, "byteOffset": bin.len(), "byteLength": view.len() });
        // Vertex views are shared by the primitives' accessors: the stride
        // must be given then.
        if k < 2 {
            v["byteStride"] = json!(12);
            v["target"] = json!(ARRAY_BUFFER);
        } else {
            v["target"] = json!(ELEMENT_ARRAY_BUFFER);
        }
        buffer_views.push(v);
        bin.extend_from_slice(view);
    }
    let materials: Vec<Value> = parts.iter().map(|p| material(p.kind)).collect();
    let doc = json!({
        "asset": asset,
        "scene": 0,
        "scenes": [{ "name": "setback", "nodes": [0] }],
        "nodes": [{ "name": "setback", "mesh": 0 }],
        "meshes": [{ "name": "setback", "primitives": primitives }],
        "materials": materials,
        "accessors": accessors,
        "bufferViews": buffer_views,
        "buffers": [{ "byteLength": bin.len() }],
    });
    Ok((doc, bin))
}

/// A metal-free PBR material in the kind's colour.
fn material(kind: PatchKind) -> Value {
    let [r, g, b] = kind_colour(kind).map(srgb_to_linear);
    json!({
        "name": kind.name(),
        "pbrMetallicRoughness": {
            "baseColorFactor": [r, g, b, 1.0],
            "metallicFactor": 0.0,
            "roughnessFactor": 0.5,
        },
    })
}

/// The vertex normals as `f32` vectors of unit length in `f32` arithmetic, as
/// glTF requires. A zero normal is replaced by the area-weighted mean of the
/// facet normals around the vertex, or `+Z` if that vanishes too.
fn unit_normals(mesh: &Mesh) -> Vec<Vec3> {
    let mut normals: Vec<Vec3> = mesh
        .normals
        .iter()
        .map(|n| n.normalize_or_zero().as_vec3().normalize_or_zero())
        .collect();
    if normals.contains(&Vec3::ZERO) {
        let mut facet_sum = vec![glam::DVec3::ZERO; normals.len()];
        for (t, tri) in mesh.triangles.iter().enumerate() {
            let [a, b, c] = mesh.triangle_positions(t).expect("validated");
            for &i in tri {
                facet_sum[i as usize] += (b - a).cross(c - a);
            }
        }
        for (n, s) in normals.iter_mut().zip(facet_sum) {
            if *n == Vec3::ZERO {
                *n = s.as_vec3().try_normalize().unwrap_or(Vec3::Z);
            }
        }
    }
    normals
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes;

    /// Splits a GLB file into its JSON document and BIN chunk, checking the container.
    fn parse_glb(bytes: &[u8]) -> (Value, Vec<u8>) {
        let word = |o: usize| u32::from_le_bytes(bytes[o..o + 4].try_into().unwrap());
        assert_eq!(word(0), GLB_MAGIC);
        assert_eq!(&bytes[..4], b"glTF");
        assert_eq!(word(4), 2, "version");
        assert_eq!(word(8) as usize, bytes.len(), "total length");
        let mut chunks = Vec::new();
        let mut o = 12;
        while o < bytes.len() {
            let (len, kind) = (word(o) as usize, word(o + 4));
            assert_eq!(len % 4, 0, "chunk length aligned");
            chunks.push((kind, bytes[o + 8..o + 8 + len].to_vec()));
            o += 8 + len;
        }
        assert_eq!(o, bytes.len());
        assert_eq!(chunks[0].0, GLB_CHUNK_JSON);
        let json = &chunks[0].1;
        let close = json.iter().rposition(|&b| b == b'}').unwrap();
        assert!(
            json[close + 1..].iter().all(|&b| b == b' '),
            "JSON padded with spaces"
        );
        let doc: Value = serde_json::from_slice(json).unwrap();
        let bin = match chunks.get(1) {
            Some((kind, data)) => {
                assert_eq!(*kind, GLB_CHUNK_BIN);
                data.clone()
            }
            None => Vec::new(),
        };
        (doc, bin)
    }

    fn f32s(bin: &[u8], offset: usize, count: usize) -> Vec<f32> {
        (0..count)
            .map(|k| {
                f32::from_le_bytes(bin[offset + 4 * k..offset + 4 * k + 4].try_into().unwrap())
            })
            .collect()
    }

    fn u64_at(doc: &Value, pointer: &str) -> usize {
        doc.pointer(pointer).and_then(Value::as_u64).unwrap() as usize
    }

    fn u32s(bin: &[u8], offset: usize, count: usize) -> Vec<u32> {
        (0..count)
            .map(|k| {
                u32::from_le_bytes(bin[offset + 4 * k..offset + 4 * k + 4].try_into().unwrap())
            })
            .collect()
    }

    /// Where accessor `a`'s data starts in `bin`, and its count.
    fn accessor(doc: &Value, a: usize) -> (usize, usize) {
        let acc = &doc["accessors"][a];
        let view = acc["bufferView"].as_u64().unwrap() as usize;
        let start = u64_at(doc, &format!("/bufferViews/{view}/byteOffset"))
            + acc["byteOffset"].as_u64().unwrap_or(0) as usize;
        (start, acc["count"].as_u64().unwrap() as usize)
    }

    /// Checks the accessors against the buffer and the source mesh: per
    /// kind, the triangles (as rotated positions) are the mesh's, the
    /// vertices are exactly those the kind uses, min/max are the data's.
    fn check_document(mesh: &Mesh, doc: &Value, bin: &[u8]) {
        assert_eq!(doc["asset"]["version"], "2.0");
        assert!(doc["asset"]["generator"]
            .as_str()
            .unwrap()
            .starts_with("setback"));
        assert!(u64_at(doc, "/buffers/0/byteLength") <= bin.len());
        let primitives = doc["meshes"][0]["primitives"].as_array().unwrap();
        let kinds: Vec<PatchKind> = PatchKind::ALL
            .into_iter()
            .filter(|k| mesh.groups.iter().any(|g| g.kind == *k))
            .collect();
        assert_eq!(primitives.len(), kinds.len());
        for (prim, &kind) in primitives.iter().zip(&kinds) {
            assert_eq!(prim["extras"]["kind"], kind.name());
            let material = prim["material"].as_u64().unwrap() as usize;
            assert_eq!(doc["materials"][material]["name"], kind.name());
            let pa = prim["attributes"]["POSITION"].as_u64().unwrap() as usize;
            let na = prim["attributes"]["NORMAL"].as_u64().unwrap() as usize;
            let (p_at, n) = accessor(doc, pa);
            let pos = f32s(bin, p_at, 3 * n);
            for k in 0..3 {
                let column = pos.iter().skip(k).step_by(3);
                let lo = column.clone().copied().fold(f32::INFINITY, f32::min);
                let hi = column.copied().fold(f32::NEG_INFINITY, f32::max);
                assert_eq!(doc["accessors"][pa]["min"][k].as_f64().unwrap() as f32, lo);
                assert_eq!(doc["accessors"][pa]["max"][k].as_f64().unwrap() as f32, hi);
            }
            let (n_at, nn) = accessor(doc, na);
            assert_eq!(nn, n);
            for v in f32s(bin, n_at, 3 * n).chunks(3) {
                assert!((Vec3::from_slice(v).length() - 1.0).abs() < 1e-6);
            }
            let (i_at, ni) = accessor(doc, prim["indices"].as_u64().unwrap() as usize);
            let indices = u32s(bin, i_at, ni);
            let groups: Vec<_> = mesh.groups.iter().filter(|g| g.kind == kind).collect();
            let expect: Vec<u32> = groups
                .iter()
                .flat_map(|g| mesh.triangles[g.triangles.clone()].iter().flatten())
                .copied()
                .collect();
            assert_eq!(indices.len(), expect.len());
            let used: std::collections::HashSet<u32> = expect.iter().copied().collect();
            assert_eq!(n, used.len(), "{kind}: only its own vertices");
            for (&i, &j) in indices.iter().zip(&expect) {
                let p = &pos[3 * i as usize..3 * i as usize + 3];
                assert_eq!(p, y_up(mesh.positions[j as usize].as_vec3()).to_array());
            }
            let patches = prim["extras"]["patches"].as_array().unwrap();
            assert_eq!(patches.len(), groups.len());
            let mut first = 0;
            for (p, g) in patches.iter().zip(&groups) {
                assert_eq!(p["name"], g.name.as_str());
                assert_eq!(p["triangles"][0].as_u64().unwrap() as usize, first);
                assert_eq!(
                    p["triangles"][1].as_u64().unwrap() as usize,
                    g.triangles.len()
                );
                first += g.triangles.len();
            }
        }
    }

    #[test]
    fn y_up_is_a_rotation_taking_z_to_y() {
        assert_eq!(y_up(Vec3::Z), Vec3::Y);
        assert_eq!(y_up(Vec3::Y), -Vec3::Z);
        assert_eq!(y_up(Vec3::X), Vec3::X);
        // Right-handed: X x Y = Z is kept.
        assert_eq!(y_up(Vec3::X).cross(y_up(Vec3::Y)), y_up(Vec3::Z));
    }

    #[test]
    fn glb_structure() {
        let mesh = shapes::sphere(5);
        let mut bytes = Vec::new();
        write_glb(&mesh, &mut bytes).unwrap();
        assert_eq!(bytes.len() % 4, 0);
        let (doc, bin) = parse_glb(&bytes);
        assert!(doc["buffers"][0].get("uri").is_none());
        check_document(&mesh, &doc, &bin);
        assert_eq!(doc["materials"].as_array().unwrap().len(), 3);
    }

    #[test]
    fn gltf_embeds_the_same_buffer() {
        let mesh = shapes::sphere(3);
        let mut text = Vec::new();
        write_gltf(&mesh, &mut text).unwrap();
        let doc: Value = serde_json::from_slice(&text).unwrap();
        let uri = doc["buffers"][0]["uri"].as_str().unwrap();
        let data = uri
            .strip_prefix("data:application/octet-stream;base64,")
            .unwrap();
        let bin = base64::engine::general_purpose::STANDARD
            .decode(data)
            .unwrap();
        assert_eq!(bin.len(), u64_at(&doc, "/buffers/0/byteLength"));
        check_document(&mesh, &doc, &bin);
        let mut glb = Vec::new();
        write_glb(&mesh, &mut glb).unwrap();
        assert_eq!(parse_glb(&glb).1, bin);
    }

    #[test]
    fn empty_mesh_is_an_empty_scene() {
        let mut glb = Vec::new();
        write_glb(&Mesh::default(), &mut glb).unwrap();
        let (doc, bin) = parse_glb(&glb);
        assert!(bin.is_empty());
        assert!(doc.get("meshes").is_none() && doc.get("buffers").is_none());
        let mut text = Vec::new();
        write_gltf(&Mesh::default(), &mut text).unwrap();
        let doc: Value = serde_json::from_slice(&text).unwrap();
        assert_eq!(doc["scenes"].as_array().unwrap().len(), 1);
    }

    #[test]
    fn zero_normals_are_repaired() {
        let mut mesh = shapes::cube();
        mesh.normals[0] = glam::DVec3::ZERO;
        mesh.normals[1] = glam::DVec3::new(1e-30, 0.0, 0.0);
        let n = unit_normals(&mesh);
        assert!(n.iter().all(|v| (v.length() - 1.0).abs() < 1e-6));
        assert!(n[0].dot(Vec3::new(-1.0, -1.0, -1.0)) > 0.0);
        assert_eq!(n[1], Vec3::X);
    }
}
