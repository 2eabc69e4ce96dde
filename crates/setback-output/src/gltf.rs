//! glTF 2.0 files: `.gltf` (JSON with the buffer as a base64 data URI) and
//! `.glb` (the binary container).
//!
//! The document holds one node with one mesh; each patch is one triangle
//! primitive (its name in `extras.name`) sharing the mesh-wide `POSITION` and
//! `NORMAL` accessors (`f32`, unit normals) and having its own `u32` index
//! accessor. There is one material per patch kind present, coloured with
//! [`kind_colour`]. The single buffer holds positions, then normals, then all
//! indices, each in its own buffer view.
//!
//! Both forms of the test sphere ([`shapes::sphere`](crate::shapes::sphere))
//! pass the Khronos glTF validator (npm `gltf-validator` 2.0.0-dev.3.10,
//! `validateBytes`) with no errors, warnings, infos or hints.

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
    let mut out = Vec::with_capacity(total as usize);
    for word in [GLB_MAGIC, 2, total] {
        out.extend_from_slice(&word.to_le_bytes());
    }
    for (kind, data) in [(GLB_CHUNK_JSON, &json), (GLB_CHUNK_BIN, &bin)] {
        if !data.is_empty() {
            out.extend_from_slice(&(data.len() as u32).to_le_bytes());
            out.extend_from_slice(&kind.to_le_bytes());
            out.extend_from_slice(data);
        }
    }
    w.write_all(&out)?;
    w.flush()
}

/// Pads `data` with `byte` to a multiple of four bytes.
fn pad(mut data: Vec<u8>, byte: u8) -> Vec<u8> {
    data.resize(data.len().next_multiple_of(4), byte);
    data
}

/// The glTF JSON (buffer without `uri`) and the binary buffer it describes.
fn document(mesh: &Mesh) -> io::Result<(Value, Vec<u8>)> {
    mesh.validate()?;
    let asset = json!({
        "version": "2.0",
        "generator": concat!("setback-output ", env!("CARGO_PKG_VERSION")),
    });
    if mesh.triangles.is_empty() {
        let doc = json!({ "asset": asset, "scene": 0, "scenes": [{ "name": "setback" }] });
        return Ok((doc, Vec::new()));
    }

    let positions: Vec<Vec3> = mesh.positions.iter().map(|p| p.as_vec3()).collect();
    let normals = unit_normals(mesh);
    let (lo, hi) = positions
        .iter()
        .fold((positions[0], positions[0]), |(lo, hi), &p| {
            (lo.min(p), hi.max(p))
        });

    let mut bin = Vec::with_capacity(24 * positions.len() + 12 * mesh.triangles.len());
    for v in positions.iter().chain(&normals) {
        for x in v.to_array() {
            bin.extend_from_slice(&x.to_le_bytes());
        }
    }
    let index_start = bin.len();
    for i in mesh.triangles.iter().flatten() {
        bin.extend_from_slice(&i.to_le_bytes());
    }
    let vertex_bytes = 12 * positions.len();
    let buffer_views = json!([
        { "buffer": 0, "byteOffset": 0, "byteLength": vertex_bytes, "target": ARRAY_BUFFER },
        { "buffer": 0, "byteOffset": vertex_bytes, "byteLength": vertex_bytes, "target": ARRAY_BUFFER },
        { "buffer": 0, "byteOffset": index_start, "byteLength": bin.len() - index_start,
          "target": ELEMENT_ARRAY_BUFFER },
    ]);

    let groups = mesh.covering_groups();
    let kinds: Vec<PatchKind> = PatchKind::ALL
        .into_iter()
        .filter(|k| groups.iter().any(|g| g.kind == *k))
        .collect();
    let materials: Vec<Value> = kinds.iter().map(|&k| material(k)).collect();

    let mut accessors = vec![
        json!({ "bufferView": 0, "componentType": FLOAT, "count": positions.len(), "type": "VEC3",
                "min": lo.to_array(), "max": hi.to_array() }),
        json!({ "bufferView": 1, "componentType": FLOAT, "count": normals.len(), "type": "VEC3" }),
    ];
    let mut primitives = Vec::with_capacity(groups.len());
    for g in &groups {
        primitives.push(json!({
            "attributes": { "POSITION": 0, "NORMAL": 1 },
            "indices": accessors.len(),
            "material": kinds.iter().position(|&k| k == g.kind),
            "mode": TRIANGLES,
            "extras": { "name": g.name, "kind": g.kind.name() },
        }));
        accessors.push(json!({
            "bufferView": 2,
            "byteOffset": 12 * g.triangles.start,
            "componentType": UNSIGNED_INT,
            "count": 3 * g.triangles.len(),
            "type": "SCALAR",
        }));
    }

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

    /// Checks accessors against the buffer and the source mesh.
    fn check_document(mesh: &Mesh, doc: &Value, bin: &[u8]) {
        assert_eq!(doc["asset"]["version"], "2.0");
        assert!(u64_at(doc, "/buffers/0/byteLength") <= bin.len());
        let n = mesh.positions.len();
        assert_eq!(u64_at(doc, "/accessors/0/count"), n);
        assert_eq!(u64_at(doc, "/accessors/1/count"), n);
        // POSITION bounds are exactly the f32 data's bounds.
        let pos_offset = u64_at(doc, "/bufferViews/0/byteOffset");
        let pos = f32s(bin, pos_offset, 3 * n);
        for k in 0..3 {
            let column = pos.iter().skip(k).step_by(3);
            let lo = column.clone().copied().fold(f32::INFINITY, f32::min);
            let hi = column.copied().fold(f32::NEG_INFINITY, f32::max);
            assert_eq!(doc["accessors"][0]["min"][k].as_f64().unwrap() as f32, lo);
            assert_eq!(doc["accessors"][0]["max"][k].as_f64().unwrap() as f32, hi);
        }
        for (p, q) in pos.chunks(3).zip(&mesh.positions) {
            assert_eq!(p, q.as_vec3().to_array());
        }
        let nrm_offset = u64_at(doc, "/bufferViews/1/byteOffset");
        for v in f32s(bin, nrm_offset, 3 * n).chunks(3) {
            assert!((Vec3::from_slice(v).length() - 1.0).abs() < 1e-6);
        }
        // One primitive per group; its indices are the group's triangles.
        let primitives = doc["meshes"][0]["primitives"].as_array().unwrap();
        assert_eq!(primitives.len(), mesh.groups.len());
        let index_view = u64_at(doc, "/bufferViews/2/byteOffset");
        for (prim, g) in primitives.iter().zip(&mesh.groups) {
            assert_eq!(prim["extras"]["name"], g.name.as_str());
            let material = prim["material"].as_u64().unwrap() as usize;
            assert_eq!(doc["materials"][material]["name"], g.kind.name());
            let acc = &doc["accessors"][prim["indices"].as_u64().unwrap() as usize];
            assert_eq!(acc["componentType"], UNSIGNED_INT);
            let count = acc["count"].as_u64().unwrap() as usize;
            assert_eq!(count, 3 * g.triangles.len());
            let offset = index_view + acc["byteOffset"].as_u64().unwrap() as usize;
            let indices: Vec<u32> = (0..count)
                .map(|k| {
                    u32::from_le_bytes(bin[offset + 4 * k..offset + 4 * k + 4].try_into().unwrap())
                })
                .collect();
            let expect: Vec<u32> = mesh.triangles[g.triangles.clone()]
                .iter()
                .flatten()
                .copied()
                .collect();
            assert_eq!(indices, expect);
        }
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
