//! The flattened scene layout: exactly the bytes the GPU uploads and the CPU
//! reference tracer reads. Every struct here has a WGSL twin in
//! `wgsl/layout.wgsl`; `tests/layout.rs` checks sizes and offsets against
//! naga's reflection, so the two cannot drift.

use bytemuck::{Pod, Zeroable};

/// Entries of a traversal stack. The CPU tracer walks each level with its
/// own stack of this size; the kernel (`const STACK_SIZE` in
/// `wgsl/traverse.wgsl`, which gpu's twin test checks) shares one between
/// the top level and the bottom level in progress, so the builders keep
/// top depth + bottom depth within it.
pub const STACK_SIZE: u32 = 64;

/// `Instance::link` of an instance that is not a portal.
pub const NO_LINK: u32 = u32::MAX;
/// An instance index that names no instance: a miss, nothing to skip, an
/// unused light-path entry (`NO_INSTANCE` in `wgsl/layout.wgsl`).
pub const NO_INSTANCE: u32 = u32::MAX;
/// At most this many point lights: the frame holds a fixed array, and a
/// level loader refuses more (one home: the level's rule).
pub use scene::level::MAX_LIGHTS;

/// The most samples per pixel either tracer takes (`Frame::samples_per_pixel`).
/// 2^16: sample indices and counts stay exact in f32 (below 2^24), the
/// 24-bit radical inverse of the sample set never loses a bit, and it is the
/// largest count the old per-axis setting could express (256 × 256).
pub const MAX_SAMPLES_PER_PIXEL: u32 = 1 << 16;

/// A BVH2 node. Inner nodes (`count == 0`) have children at `first` and
/// `first + 1`; leaves cover `count` primitives from `first`. Indices are
/// global: bottom-level nodes and triangles of all meshes share one array
/// each, and top-level leaves name instances.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct Node {
    pub min: [f32; 3],
    pub first: u32,
    pub max: [f32; 3],
    pub count: u32,
}

/// Relative padding of every node box: a ray that passes exactly through
/// an edge shared by two separately transformed meshes may land a rounding
/// error outside both triangles' exact boxes, and the kernel's edge
/// tolerance can only catch it if the boxes let the ray reach the triangles.
pub const BOX_PADDING: f32 = 1.0 / 32768.0;

impl Node {
    /// A node whose box is `[min, max]` grown by [`BOX_PADDING`] of its
    /// largest extent on every side.
    pub fn padded(min: [f32; 3], max: [f32; 3], first: u32, count: u32) -> Node {
        let extent = (0..3).map(|i| max[i] - min[i]).fold(0.0f32, f32::max);
        let pad = extent * BOX_PADDING;
        Node {
            min: min.map(|v| v - pad - v.abs() * f32::EPSILON),
            first,
            max: max.map(|v| v + pad + v.abs() * f32::EPSILON),
            count,
        }
    }
}

/// A triangle's object-space vertices, stored in the order the
/// bottom-level BVH's leaves refer to them. `v0`'s `w` holds the bits of
/// its [`Triangle::owner`] plus one (zero for none); the other `w`s are
/// unused and zero.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct Triangle {
    pub v0: [f32; 4],
    pub v1: [f32; 4],
    pub v2: [f32; 4],
}

impl Triangle {
    /// The instance a triangle of a merged tree came from, whose record
    /// shades it (`accel::Merge`); `None` for a triangle of a mesh's own
    /// tree, which the hit instance's record shades. WGSL twin:
    /// `source_instance` in layout.wgsl.
    pub fn owner(&self) -> Option<u32> {
        self.v0[3].to_bits().checked_sub(1)
    }

    pub fn with_owner(self, owner: u32) -> Triangle {
        let mut v0 = self.v0;
        v0[3] = f32::from_bits(owner + 1);
        Triangle { v0, ..self }
    }
}

/// Object-space vertex normals of the triangle with the same index.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct TriangleNormals {
    pub n0: [f32; 4],
    pub n1: [f32; 4],
    pub n2: [f32; 4],
}

/// An affine transform as three rows of a 3×4 matrix: `p' = rows · (p, 1)`.
pub type Rows3x4 = [[f32; 4]; 3];

/// One placed mesh.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct Instance {
    pub world_from_object: Rows3x4,
    pub object_from_world: Rows3x4,
    pub albedo: [f32; 3],
    /// Index in the bottom-level node array of this mesh's root.
    pub blas_root: u32,
    /// Index into the link array, or [`NO_LINK`].
    pub link: u32,
    /// Fraction of a ray a hit reflects (0 is no mirror); never on a portal.
    pub mirror: f32,
    /// A portal's rim colour, [`pack_rgb8`]: meaningful where `rim_width`
    /// is above zero.
    pub rim_colour: u32,
    /// Width of a portal quad's rim, level units: the band of the unit
    /// quad `[-0.5, 0.5]²` of the object's XY plane (the gun's portal
    /// model) within this distance of its edge is an opaque surface of
    /// `rim_colour`; the rest passes rays as any portal. 0: no rim.
    pub rim_width: f32,
}

/// An RGB colour in 0..1 as 8 bits a channel, red in the lowest byte
/// (WGSL's `unpack4x8unorm` reads it back).
pub fn pack_rgb8(c: [f32; 3]) -> u32 {
    let byte = |v: f32| (v.clamp(0.0, 1.0) * 255.0).round() as u32;
    byte(c[0]) | byte(c[1]) << 8 | byte(c[2]) << 16
}

/// [`pack_rgb8`]'s colour, as `unpack4x8unorm` gives it.
pub fn unpack_rgb8(packed: u32) -> [f32; 3] {
    [0, 8, 16].map(|shift| ((packed >> shift) & 0xff) as f32 / 255.0)
}

/// One direction of a portal pair: where a ray entering the owning instance
/// continues. `exit_from_entry` is `M = X_exit · R_link · X_entry⁻¹`,
/// composed in f64 and rounded once.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct Link {
    pub exit_from_entry: Rows3x4,
    pub exit_instance: u32,
    /// Figure 13's diffuse tint of the entry portal, 0..1.
    pub tint: f32,
    pub _pad: [u32; 2],
}

#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct Light {
    pub position: [f32; 3],
    /// Radius of a spherical area light; 0 is a point light.
    pub radius: f32,
    pub colour: [f32; 3],
    pub _pad1: u32,
}

/// One way a light reaches shading points: straight (`hops == 0`, the
/// light itself) or through a chain of portals (its virtual image); built
/// once per frame by [`crate::LightPaths::new`], read by both tracers.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct LightPath {
    /// Where a shadow ray aims: the light, or its virtual image.
    pub position: [f32; 3],
    /// The radius of what it aims at (the light's over the chain's scale).
    pub radius: f32,
    /// The light's colour (kept along the chain: see `trace::light`).
    pub colour: [f32; 3],
    /// Portals the shadow ray passes, the first `hops` of `entries`.
    pub hops: u32,
    /// The instances the shadow ray must enter, in order.
    pub entries: [u32; MAX_LIGHT_HOPS],
    /// `M`: from the virtual image's frame to the light's.
    pub light_from_virtual: Rows3x4,
}

/// The most portals a light path passes (`scene::limits::MAX_LIGHT_HOPS`;
/// `const MAX_LIGHT_HOPS` in `wgsl/layout.wgsl` is checked against it).
pub const MAX_LIGHT_HOPS: usize = scene::limits::MAX_LIGHT_HOPS as usize;

/// The most light paths of a frame (`scene::limits::MAX_LIGHT_PATHS`): the
/// kernel's light-path buffer holds this many after its header.
pub const MAX_LIGHT_PATHS: usize = scene::limits::MAX_LIGHT_PATHS as usize;

/// What precedes the light paths in the kernel's buffer.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct LightPathsHeader {
    pub count: u32,
    pub _pad: [u32; 3],
}

/// Per-frame parameters: the GPU's uniform and the CPU tracer's input.
///
/// Primary ray for pixel (x, y), y = 0 at the top, sample k of
/// n = `samples_per_pixel`: the pixel offset `(sx, sy)` is a Hammersley
/// set shifted by half a cell, `sx = (k + 0.5) / n`,
/// `sy = radical_inverse_2(k) + 0.5 / n` wrapped into [0, 1), where
/// `radical_inverse_2(k) = reverse_bits(k) >> 8` as f32 times 2^-24 (exact
/// in f32 for k below 2^24). For a power-of-two n every one of n equal
/// strips along x and along y holds exactly one sample; n = 1 is the pixel
/// centre. Then `u = 2 (x + sx) / width − 1`, `v = 1 − 2 (y + sy) / height`,
/// `dir = normalize(forward + u · right + v · up)` where `right` and `up` are
/// pre-scaled by `tan(fov / 2)` (and the aspect ratio for `right`). A
/// pixel's colour is the f32 sum of its samples in order k = 0, 1, …
/// divided by n.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct Frame {
    pub eye: [f32; 3],
    pub max_hops: u32,
    pub forward: [f32; 3],
    pub width: u32,
    pub right: [f32; 3],
    pub height: u32,
    pub up: [f32; 3],
    pub light_count: u32,
    pub fog_colour: [f32; 3],
    /// Fraction of the remaining view replaced by fog at each hop.
    pub fog_per_hop: f32,
    pub terminal_colour: [f32; 3],
    pub ambient: f32,
    /// A continued ray starts at `t_min = t_min_absolute + t_min_relative ·
    /// max_abs_component(origin)`, so the offset scales with the coordinates.
    pub t_min_relative: f32,
    pub t_min_absolute: f32,
    /// Samples per pixel, 1 to [`MAX_SAMPLES_PER_PIXEL`].
    pub samples_per_pixel: u32,
    /// Möller–Trumbore accepts barycentrics down to `-edge_tolerance` (and
    /// `u + v` up to `1 + edge_tolerance`) so rays through shared edges of
    /// separately transformed meshes cannot slip between them. 0 is exact.
    pub edge_tolerance: f32,
    /// 1: lights cast shadows; 0: the seed's unshadowed shading.
    pub shadows: u32,
    /// Most portals a light path passes (0: no light through portals).
    pub light_hops: u32,
    /// Diffuse bounces per path (0: direct light only).
    pub bounces: u32,
    pub _pad: u32,
    pub lights: [Light; MAX_LIGHTS],
}
