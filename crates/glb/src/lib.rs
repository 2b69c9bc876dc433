//! Binary glTF 2.0 (`.glb`) writer: one mesh of triangle primitives sharing one set of vertex
//! attributes (positions, normals, linear vertex colours, optional custom scalars), each
//! primitive with its own metallic-roughness PBR material. Enough for viewers, Blender and
//! game engines to show a per-vertex saliency map with per-cluster materials.
//!
//! The scene is neutral data ([`Scene`]); [`write_glb`] only serializes it. Layout follows the
//! glTF 2.0 specification: a 12-byte header, a JSON chunk padded with spaces and a BIN chunk
//! padded with zeros, both to 4 bytes; every buffer view starts on a 4-byte boundary; positions
//! carry min and max; normals are unit length; `COLOR_0` is linear RGBA stored as normalized
//! unsigned shorts (8-bit would band in the darks once converted to linear); custom attributes
//! are named with a leading underscore, as the specification asks of application data.

use serde_json::{Value, json};
use std::io::{self, Write};

/// One metallic-roughness material.
#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    pub name: String,
    /// Linear RGBA multiplied with the vertex colours (white keeps them as they are).
    pub base_color: [f32; 4],
    pub metallic: f32,
    pub roughness: f32,
    pub double_sided: bool,
    /// Application data stored in the material's `extras` (JSON object or null).
    pub extras: Value,
}

/// Triangles drawn with one material: indices into the scene's vertices, three per triangle.
#[derive(Clone, Debug, PartialEq)]
pub struct Primitive {
    pub indices: Vec<u32>,
    pub material: usize,
}

/// A named per-vertex float attribute, written as `_NAME` (upper case).
#[derive(Clone, Debug, PartialEq)]
pub struct Scalar {
    pub name: String,
    pub values: Vec<f32>,
}

/// Everything in the file. Positions are in metres (glTF's unit).
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Scene {
    pub name: String,
    pub generator: String,
    pub positions: Vec<[f32; 3]>,
    /// Unit normals per vertex (zero vectors are replaced by +Z, as glTF requires unit length).
    pub normals: Option<Vec<[f32; 3]>>,
    /// Linear RGBA per vertex, each channel in [0, 1].
    pub colors: Option<Vec<[f32; 4]>>,
    pub scalars: Vec<Scalar>,
    pub primitives: Vec<Primitive>,
    pub materials: Vec<Material>,
    /// Scene-level application data (`extras` of the node).
    pub extras: Value,
}

const ARRAY_BUFFER: u32 = 34962;
const ELEMENT_ARRAY_BUFFER: u32 = 34963;
const FLOAT: u32 = 5126;
const UNSIGNED_SHORT: u32 = 5123;
const UNSIGNED_INT: u32 = 5125;

struct Bin {
    data: Vec<u8>,
    views: Vec<Value>,
    accessors: Vec<Value>,
}

impl Bin {
    fn view(&mut self, bytes: &[u8], target: u32) -> usize {
        while !self.data.len().is_multiple_of(4) {
            self.data.push(0);
        }
        let offset = self.data.len();
        self.data.extend_from_slice(bytes);
        self.views.push(json!({
            "buffer": 0,
            "byteOffset": offset,
            "byteLength": bytes.len(),
            "target": target,
        }));
        self.views.len() - 1
    }

    fn accessor(&mut self, mut a: Value) -> usize {
        a["byteOffset"] = json!(0);
        self.accessors.push(a);
        self.accessors.len() - 1
    }
}

fn f32_bytes<const N: usize>(v: &[[f32; N]]) -> Vec<u8> {
    v.iter()
        .flat_map(|a| a.iter().flat_map(|x| x.to_le_bytes()))
        .collect()
}

/// Why a scene cannot be written.
fn invalid(msg: String) -> io::Error {
    io::Error::new(io::ErrorKind::InvalidInput, msg)
}

fn check(scene: &Scene) -> io::Result<()> {
    let n = scene.positions.len();
    if n == 0 {
        return Err(invalid("a glTF mesh needs at least one vertex".into()));
    }
    if scene.positions.iter().flatten().any(|x| !x.is_finite()) {
        return Err(invalid("a vertex position is not finite".into()));
    }
    if scene.normals.as_ref().is_some_and(|v| v.len() != n)
        || scene.colors.as_ref().is_some_and(|v| v.len() != n)
        || scene.scalars.iter().any(|s| s.values.len() != n)
    {
        return Err(invalid(
            "every vertex attribute needs one entry per vertex".into(),
        ));
    }
    for (i, p) in scene.primitives.iter().enumerate() {
        if !p.indices.len().is_multiple_of(3) || p.indices.is_empty() {
            return Err(invalid(format!(
                "primitive {i}: indices must be whole, non-empty triangles"
            )));
        }
        if p.indices.iter().any(|&v| v as usize >= n) {
            return Err(invalid(format!(
                "primitive {i}: an index is past the last vertex"
            )));
        }
        if p.material >= scene.materials.len() {
            return Err(invalid(format!(
                "primitive {i}: material {} does not exist",
                p.material
            )));
        }
    }
    Ok(())
}

/// The glTF JSON document and its binary buffer.
pub fn to_gltf(scene: &Scene) -> io::Result<(Value, Vec<u8>)> {
    check(scene)?;
    let n = scene.positions.len();
    let mut bin = Bin {
        data: Vec::new(),
        views: Vec::new(),
        accessors: Vec::new(),
    };
    let mut attributes = serde_json::Map::new();

    let (mut lo, mut hi) = ([f32::INFINITY; 3], [f32::NEG_INFINITY; 3]);
    for p in &scene.positions {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    let v = bin.view(&f32_bytes(&scene.positions), ARRAY_BUFFER);
    let a = bin.accessor(json!({
        "bufferView": v, "componentType": FLOAT, "count": n, "type": "VEC3",
        "min": lo, "max": hi,
    }));
    attributes.insert("POSITION".into(), json!(a));

    if let Some(normals) = &scene.normals {
        let unit: Vec<[f32; 3]> = normals
            .iter()
            .map(|m| {
                let l = (m[0] * m[0] + m[1] * m[1] + m[2] * m[2]).sqrt();
                if l > 1e-12 && l.is_finite() {
                    [m[0] / l, m[1] / l, m[2] / l]
                } else {
                    [0.0, 0.0, 1.0]
                }
            })
            .collect();
        let v = bin.view(&f32_bytes(&unit), ARRAY_BUFFER);
        let a = bin.accessor(json!({
            "bufferView": v, "componentType": FLOAT, "count": n, "type": "VEC3",
        }));
        attributes.insert("NORMAL".into(), json!(a));
    }

    if let Some(colors) = &scene.colors {
        let bytes: Vec<u8> = colors
            .iter()
            .flat_map(|c| {
                c.iter().flat_map(|&x| {
                    let q = (x.clamp(0.0, 1.0) * 65535.0 + 0.5) as u16;
                    q.to_le_bytes()
                })
            })
            .collect();
        let v = bin.view(&bytes, ARRAY_BUFFER);
        let a = bin.accessor(json!({
            "bufferView": v, "componentType": UNSIGNED_SHORT, "normalized": true,
            "count": n, "type": "VEC4",
        }));
        attributes.insert("COLOR_0".into(), json!(a));
    }

    for s in &scene.scalars {
        let bytes: Vec<u8> = s.values.iter().flat_map(|x| x.to_le_bytes()).collect();
        let v = bin.view(&bytes, ARRAY_BUFFER);
        let a = bin.accessor(json!({
            "bufferView": v, "componentType": FLOAT, "count": n, "type": "SCALAR",
        }));
        let name: String = s
            .name
            .chars()
            .map(|c| {
                if c.is_ascii_alphanumeric() {
                    c.to_ascii_uppercase()
                } else {
                    '_'
                }
            })
            .collect();
        attributes.insert(format!("_{name}"), json!(a));
    }

    let mut primitives = Vec::new();
    for p in &scene.primitives {
        let bytes: Vec<u8> = p.indices.iter().flat_map(|x| x.to_le_bytes()).collect();
        let v = bin.view(&bytes, ELEMENT_ARRAY_BUFFER);
        let a = bin.accessor(json!({
            "bufferView": v, "componentType": UNSIGNED_INT, "count": p.indices.len(),
            "type": "SCALAR",
        }));
        primitives.push(json!({
            "attributes": attributes,
            "indices": a,
            "material": p.material,
            "mode": 4,
        }));
    }
    while !bin.data.len().is_multiple_of(4) {
        bin.data.push(0);
    }

    let materials: Vec<Value> = scene
        .materials
        .iter()
        .map(|m| {
            let mut v = json!({
                "name": m.name,
                "pbrMetallicRoughness": {
                    "baseColorFactor": m.base_color.map(|x| x.clamp(0.0, 1.0)),
                    "metallicFactor": m.metallic.clamp(0.0, 1.0),
                    "roughnessFactor": m.roughness.clamp(0.0, 1.0),
                },
                "doubleSided": m.double_sided,
            });
            if m.extras.is_object() {
                v["extras"] = m.extras.clone();
            }
            v
        })
        .collect();

    let mut node = json!({ "name": scene.name, "mesh": 0 });
    if scene.extras.is_object() {
        node["extras"] = scene.extras.clone();
    }
    let doc = json!({
        "asset": { "version": "2.0", "generator": scene.generator },
        "scene": 0,
        "scenes": [ { "name": scene.name, "nodes": [0] } ],
        "nodes": [ node ],
        "meshes": [ { "name": scene.name, "primitives": primitives } ],
        "materials": materials,
        "accessors": bin.accessors,
        "bufferViews": bin.views,
        "buffers": [ { "byteLength": bin.data.len() } ],
    });
    Ok((doc, bin.data))
}

/// Writes `scene` as a binary glTF file.
pub fn write_glb(mut w: impl Write, scene: &Scene) -> io::Result<()> {
    let (doc, bin) = to_gltf(scene)?;
    let mut json = serde_json::to_vec(&doc).map_err(io::Error::other)?;
    while !json.len().is_multiple_of(4) {
        json.push(b' ');
    }
    let total = 12 + 8 + json.len() + 8 + bin.len();
    let total = u32::try_from(total).map_err(|_| invalid("the scene is over 4 GiB".into()))?;
    w.write_all(b"glTF")?;
    w.write_all(&2u32.to_le_bytes())?;
    w.write_all(&total.to_le_bytes())?;
    w.write_all(&(json.len() as u32).to_le_bytes())?;
    w.write_all(b"JSON")?;
    w.write_all(&json)?;
    w.write_all(&(bin.len() as u32).to_le_bytes())?;
    w.write_all(b"BIN\0")?;
    w.write_all(&bin)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn quad() -> Scene {
        Scene {
            name: "quad".into(),
            generator: "test".into(),
            positions: vec![
                [0.0, 0.0, 0.0],
                [1.0, 0.0, 0.0],
                [1.0, 1.0, 0.0],
                [0.0, 1.0, 0.0],
            ],
            normals: Some(vec![[0.0, 0.0, 2.0]; 4]),
            colors: Some(vec![[1.0, 0.0, 0.0, 1.0]; 4]),
            scalars: vec![Scalar {
                name: "saliency".into(),
                values: vec![0.0, 0.25, 0.5, 1.0],
            }],
            primitives: vec![
                Primitive {
                    indices: vec![0, 1, 2],
                    material: 0,
                },
                Primitive {
                    indices: vec![0, 2, 3],
                    material: 1,
                },
            ],
            materials: (0..2)
                .map(|i| Material {
                    name: format!("m{i}"),
                    base_color: [1.0; 4],
                    metallic: 0.0,
                    roughness: 0.5,
                    double_sided: false,
                    extras: json!({ "cluster": i }),
                })
                .collect(),
            extras: Value::Null,
        }
    }

    #[test]
    fn layout_is_aligned_and_lengths_add_up() {
        let mut out = Vec::new();
        write_glb(&mut out, &quad()).unwrap();
        assert_eq!(&out[..4], b"glTF");
        assert_eq!(
            u32::from_le_bytes(out[8..12].try_into().unwrap()) as usize,
            out.len()
        );
        let json_len = u32::from_le_bytes(out[12..16].try_into().unwrap()) as usize;
        assert_eq!(json_len % 4, 0);
        assert_eq!(&out[16..20], b"JSON");
        let bin_at = 20 + json_len;
        assert_eq!(&out[bin_at + 4..bin_at + 8], b"BIN\0");
        assert_eq!(out.len() % 4, 0);
        let doc: Value = serde_json::from_slice(&out[20..bin_at]).unwrap();
        for v in doc["bufferViews"].as_array().unwrap() {
            assert_eq!(v["byteOffset"].as_u64().unwrap() % 4, 0);
        }
        assert!(doc["meshes"][0]["primitives"][0]["attributes"]["_SALIENCY"].is_number());
    }

    #[test]
    fn bad_scenes_are_refused() {
        let mut s = quad();
        s.primitives[0].indices = vec![0, 1, 9];
        assert!(write_glb(Vec::new(), &s).is_err());
        let mut s = quad();
        s.primitives[1].material = 5;
        assert!(write_glb(Vec::new(), &s).is_err());
        let mut s = quad();
        s.colors = Some(vec![[1.0; 4]; 3]);
        assert!(write_glb(Vec::new(), &s).is_err());
    }
}
