//! Small glTF documents built in memory for the glTF tests: a JSON value
//! and one binary buffer, written as `.glb` or as `.gltf` with a data URI.

#![allow(dead_code)]

use base64::Engine as _;
use serde_json::{Value, json};

use scene::gltf::{NoFiles, parse_bytes};
use scene::{Level, LevelError};

pub const QUAD: [[f32; 3]; 4] = [
    [-1.0, -1.0, 0.0],
    [1.0, -1.0, 0.0],
    [1.0, 1.0, 0.0],
    [-1.0, 1.0, 0.0],
];

/// A document being built: accessors appended over one buffer.
pub struct Doc {
    pub json: Value,
    pub bin: Vec<u8>,
}

impl Doc {
    /// An empty glTF 2 document with one scene.
    pub fn new() -> Doc {
        Doc {
            json: json!({
                "asset": { "version": "2.0" },
                "scene": 0,
                "scenes": [{ "nodes": [] }],
                "nodes": [], "meshes": [], "accessors": [], "bufferViews": [],
            }),
            bin: Vec::new(),
        }
    }

    fn push(&mut self, key: &str, v: Value) -> usize {
        let list = self.json[key].as_array_mut().unwrap();
        list.push(v);
        list.len() - 1
    }

    /// An accessor over new bytes: `count` elements of `kind`/`component`.
    pub fn accessor(&mut self, bytes: &[u8], kind: &str, component: u32, count: usize) -> usize {
        while !self.bin.len().is_multiple_of(4) {
            self.bin.push(0);
        }
        let view = self.push(
            "bufferViews",
            json!({ "buffer": 0, "byteOffset": self.bin.len(), "byteLength": bytes.len() }),
        );
        self.bin.extend_from_slice(bytes);
        self.push(
            "accessors",
            json!({ "bufferView": view, "componentType": component, "count": count, "type": kind }),
        )
    }

    pub fn positions(&mut self, p: &[[f32; 3]]) -> usize {
        let bytes: Vec<u8> = p.iter().flatten().flat_map(|v| v.to_le_bytes()).collect();
        self.accessor(&bytes, "VEC3", 5126, p.len())
    }

    pub fn indices(&mut self, i: &[u32]) -> usize {
        let bytes: Vec<u8> = i.iter().flat_map(|v| v.to_le_bytes()).collect();
        self.accessor(&bytes, "SCALAR", 5125, i.len())
    }

    /// A mesh of one primitive; returns the mesh index.
    pub fn mesh(&mut self, primitive: Value) -> usize {
        self.push("meshes", json!({ "primitives": [primitive] }))
    }

    /// The quad as an indexed triangle mesh.
    pub fn quad(&mut self) -> usize {
        let p = self.positions(&QUAD);
        let i = self.indices(&[0, 1, 2, 0, 2, 3]);
        self.mesh(json!({ "attributes": { "POSITION": p }, "indices": i }))
    }

    /// A node; `root` puts it in the scene's node list.
    pub fn node(&mut self, node: Value, root: bool) -> usize {
        let i = self.push("nodes", node);
        if root {
            self.json["scenes"][0]["nodes"]
                .as_array_mut()
                .unwrap()
                .push(json!(i));
        }
        i
    }

    fn with_buffer(&self, uri: Option<String>) -> Value {
        let mut json = self.json.clone();
        if json.get("buffers").is_none() {
            let mut b = json!({ "byteLength": self.bin.len() });
            if let Some(uri) = uri {
                b["uri"] = json!(uri);
            }
            json["buffers"] = json!([b]);
        }
        json
    }

    pub fn glb(&self) -> Vec<u8> {
        let mut text = serde_json::to_vec(&self.with_buffer(None)).unwrap();
        while !text.len().is_multiple_of(4) {
            text.push(b' ');
        }
        let mut bin = self.bin.clone();
        while !bin.len().is_multiple_of(4) {
            bin.push(0);
        }
        let total = 12 + 8 + text.len() + 8 + bin.len();
        let mut out = b"glTF".to_vec();
        for w in [2, total as u32, text.len() as u32, 0x4E4F_534A] {
            out.extend_from_slice(&w.to_le_bytes());
        }
        out.extend_from_slice(&text);
        for w in [bin.len() as u32, 0x004E_4942] {
            out.extend_from_slice(&w.to_le_bytes());
        }
        out.extend_from_slice(&bin);
        out
    }

    pub fn gltf(&self) -> Vec<u8> {
        let data = base64::engine::general_purpose::STANDARD.encode(&self.bin);
        let uri = format!("data:application/octet-stream;base64,{data}");
        serde_json::to_vec(&self.with_buffer(Some(uri))).unwrap()
    }

    pub fn load(&self) -> Result<Level, LevelError> {
        let glb = parse_bytes(&self.glb(), "t.glb", &mut NoFiles);
        let gltf = parse_bytes(&self.gltf(), "t.gltf", &mut NoFiles);
        // Both containers must say the same.
        match (&glb, &gltf) {
            (Ok(a), Ok(b)) => assert_eq!(a.instances.len(), b.instances.len()),
            (Err(a), Err(b)) => assert_eq!(
                a.to_string().replace("t.gltf", "t.glb"),
                b.to_string().replace("t.gltf", "t.glb")
            ),
            _ => panic!("glb and gltf disagree: {glb:?} / {gltf:?}"),
        }
        glb
    }

    /// The document must be refused with a message naming `at` and
    /// containing `needle`.
    pub fn refused(&self, at: &str, needle: &str) {
        let e = self.load().expect_err("the document must be refused");
        let message = e.to_string();
        assert!(message.len() < 1024, "{message}");
        match &e {
            LevelError::Gltf { at: found, .. } => assert_eq!(found, at, "{message}"),
            _ => panic!("not a glTF error: {message}"),
        }
        assert!(message.contains(needle), "{message}");
    }
}
