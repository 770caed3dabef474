//! The binary side of an export: each distinct mesh's positions, normals
//! and indices once, as buffer views and accessors of one buffer.

use serde_json::{Value, json};

use crate::mesh::Mesh;

const ARRAY_BUFFER: u32 = 34962;
const ELEMENT_ARRAY_BUFFER: u32 = 34963;

/// The buffer being written and the views and accessors over it.
#[derive(Default)]
pub(super) struct Binary {
    pub bytes: Vec<u8>,
    pub views: Vec<Value>,
    pub accessors: Vec<Value>,
}

/// Accessor indices of one mesh's data.
#[derive(Clone, Copy)]
pub(super) struct MeshAccessors {
    pub position: usize,
    pub normal: usize,
    pub indices: usize,
}

impl Binary {
    fn view(&mut self, data: &[u8], target: u32) -> usize {
        while !self.bytes.len().is_multiple_of(4) {
            self.bytes.push(0);
        }
        self.views.push(json!({
            "buffer": 0,
            "byteOffset": self.bytes.len(),
            "byteLength": data.len(),
            "target": target,
        }));
        self.bytes.extend_from_slice(data);
        self.views.len() - 1
    }

    fn accessor(&mut self, accessor: Value) -> usize {
        self.accessors.push(accessor);
        self.accessors.len() - 1
    }

    pub fn mesh(&mut self, mesh: &Mesh) -> MeshAccessors {
        let floats = |v: &[glam::Vec3]| -> Vec<u8> {
            v.iter()
                .flat_map(|p| p.to_array())
                .flat_map(f32::to_le_bytes)
                .collect()
        };
        let (lo, hi) = mesh.positions.iter().fold(
            (glam::Vec3::splat(f32::MAX), glam::Vec3::splat(f32::MIN)),
            |(lo, hi), &p| (lo.min(p), hi.max(p)),
        );
        let view = self.view(&floats(&mesh.positions), ARRAY_BUFFER);
        let position = self.accessor(json!({
            "bufferView": view,
            "componentType": 5126,
            "count": mesh.positions.len(),
            "type": "VEC3",
            "min": lo.to_array(),
            "max": hi.to_array(),
        }));
        let view = self.view(&floats(&mesh.normals), ARRAY_BUFFER);
        let normal = self.accessor(json!({
            "bufferView": view,
            "componentType": 5126,
            "count": mesh.normals.len(),
            "type": "VEC3",
        }));
        let index_bytes: Vec<u8> = mesh
            .triangles
            .iter()
            .flatten()
            .flat_map(|i| i.to_le_bytes())
            .collect();
        let view = self.view(&index_bytes, ELEMENT_ARRAY_BUFFER);
        let indices = self.accessor(json!({
            "bufferView": view,
            "componentType": 5125,
            "count": mesh.triangles.len() * 3,
            "type": "SCALAR",
        }));
        MeshAccessors {
            position,
            normal,
            indices,
        }
    }
}
