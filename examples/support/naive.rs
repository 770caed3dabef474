//! The host of the naive kernel (`examples/naive/`): obvhs' BVH2 over
//! world-space triangles (or that tree made wide), uploaded once; one
//! dispatch per frame.

use accel::layout::Frame;
use bytemuck::{Pod, Zeroable};
use glam::{Vec3, Vec3A};
use gpu::bindings::TEXEL_ROW;
use gpu::texels::TexelArray;
use gpu::wgpu;
use wgpu::util::DeviceExt;

const WORKGROUP: u32 = 8;

/// How the naive kernel walks its tree: obvhs' BVH2 (the yardstick), the
/// BVH2 collapsed into a BVH4, or obvhs' compressed wide BVH8.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Tree {
    #[default]
    Bvh2,
    Bvh4,
    CwBvh,
}

impl Tree {
    pub fn name(self) -> &'static str {
        match self {
            Tree::Bvh2 => "BVH2",
            Tree::Bvh4 => "BVH4",
            Tree::CwBvh => "CWBVH",
        }
    }
}

/// The naive kernel's source for `variant`, put together from its modules:
/// the constants it takes from the host, the common part, one storage
/// module and one tree module. Every module states in its header what it
/// takes from the others.
pub fn source(variant: Variant) -> String {
    let storage = match variant.textures {
        true => include_str!("../naive/texels.wgsl"),
        false => include_str!("../naive/buffers.wgsl"),
    };
    let tree = match variant.tree {
        Tree::Bvh2 => include_str!("../naive/bvh2.wgsl"),
        Tree::Bvh4 => include_str!("../naive/bvh4.wgsl"),
        Tree::CwBvh => include_str!("../naive/cwbvh.wgsl"),
    };
    let host = format!(
        "const TEXTURE_WIDTH: u32 = {TEXEL_ROW}u;\nconst LEAF_SHIFT: u32 = {}u;\n",
        super::wide::LEAF_SHIFT
    );
    [
        host.as_str(),
        include_str!("../naive/common.wgsl"),
        storage,
        tree,
    ]
    .join("\n")
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct ViewParams {
    eye: [f32; 3],
    width: u32,
    forward: [f32; 3],
    height: u32,
    right: [f32; 3],
    edge_tolerance: f32,
    up: [f32; 3],
    _pad: u32,
}

/// obvhs' `Bvh2Node` in its 32-byte (`small_bvh2_node`) layout.
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
pub struct Node {
    pub min: [f32; 3],
    pub prim_count: u32,
    pub max: [f32; 3],
    pub first_index: u32,
}

pub struct NaiveKernel {
    ctx: gpu::GpuContext,
    pipeline: wgpu::ComputePipeline,
    bind_group: wgpu::BindGroup,
    texture: wgpu::Texture,
    readback: wgpu::Buffer,
    timestamps: Option<(wgpu::QuerySet, wgpu::Buffer, wgpu::Buffer)>,
    width: u32,
    height: u32,
    padded_row: u32,
    /// Nodes as stored: BVH2, BVH4 or CWBVH nodes, by the variant's tree.
    pub nodes: usize,
}

/// obvhs' BVH2 (its medium preset) over `triangles`, and the triangles in
/// its leaf order.
pub fn build(triangles: &[[Vec3; 3]]) -> (Vec<Node>, Vec<[[f32; 4]; 3]>) {
    let tris: Vec<obvhs::triangle::Triangle> = triangles
        .iter()
        .map(|t| obvhs::triangle::Triangle {
            v0: Vec3A::from(t[0]),
            v1: Vec3A::from(t[1]),
            v2: Vec3A::from(t[2]),
        })
        .collect();
    let bvh = obvhs::bvh2::builder::build_bvh2_from_tris(
        &tris,
        obvhs::BvhBuildParams::medium_build(),
        &mut Default::default(),
    );
    let nodes = bvh
        .nodes
        .iter()
        .map(|n| Node {
            min: n.aabb.min.into(),
            prim_count: n.prim_count,
            max: n.aabb.max.into(),
            first_index: n.first_index,
        })
        .collect();
    let ordered = bvh
        .primitive_indices
        .iter()
        .map(|&i| triangles[i as usize].map(|v| v.extend(0.0).to_array()))
        .collect();
    (nodes, ordered)
}

/// The nodes and the triangles, as storage buffers or as texels.
enum Arrays {
    Buffers([wgpu::Buffer; 2]),
    Texels(Box<[TexelArray; 2]>),
}

impl Arrays {
    fn resource(&self, k: usize) -> wgpu::BindingResource<'_> {
        match self {
            Arrays::Buffers(b) => b[k].as_entire_binding(),
            Arrays::Texels(t) => wgpu::BindingResource::TextureView(t[k].view()),
        }
    }
}

/// How the naive kernel stores and walks its tree.
#[derive(Clone, Copy, Debug, Default)]
pub struct Variant {
    /// Nodes and triangles as textures of their bytes (`gpu::texels`, as
    /// the shipped kernel binds them), fetched with textureLoad instead of
    /// storage-buffer loads.
    pub textures: bool,
    pub tree: Tree,
}

impl Variant {
    /// `RAYGATE_NAIVE_TEXTURES=1`, `RAYGATE_NAIVE_WIDE=4` (BVH4) or `8`
    /// (CWBVH).
    pub fn from_env() -> Variant {
        let wide = std::env::var("RAYGATE_NAIVE_WIDE");
        Variant {
            textures: std::env::var("RAYGATE_NAIVE_TEXTURES").as_deref() == Ok("1"),
            tree: match wide.as_deref() {
                Ok("4") => Tree::Bvh4,
                Ok("8") => Tree::CwBvh,
                _ => Tree::Bvh2,
            },
        }
    }
}

/// A tree as the kernel reads it: its nodes' bytes and count, and the
/// triangles in the order its leaves name them.
fn tree_arrays(
    nodes: &[Node],
    ordered: &[[[f32; 4]; 3]],
    tree: Tree,
) -> (Vec<u8>, usize, Vec<[[f32; 4]; 3]>) {
    match tree {
        Tree::Bvh2 => (
            bytemuck::cast_slice(nodes).to_vec(),
            nodes.len(),
            ordered.to_vec(),
        ),
        Tree::Bvh4 => {
            let wide = super::wide::collapse(nodes);
            (
                bytemuck::cast_slice(&wide).to_vec(),
                wide.len(),
                ordered.to_vec(),
            )
        }
        Tree::CwBvh => {
            let (wide, triangles) = super::wide::cwbvh(ordered);
            (bytemuck::cast_slice(&wide).to_vec(), wide.len(), triangles)
        }
    }
}

impl NaiveKernel {
    pub fn new(ctx: &gpu::GpuContext, triangles: &[[Vec3; 3]], frame: &Frame) -> NaiveKernel {
        let (nodes, ordered) = build(triangles);
        Self::with_tree(ctx, &nodes, &ordered, frame, Variant::from_env())
    }

    /// The naive kernel over a given world-space tree (root at 0) and its
    /// triangles in leaf order.
    pub fn with_tree(
        ctx: &gpu::GpuContext,
        nodes: &[Node],
        ordered: &[[[f32; 4]; 3]],
        frame: &Frame,
        variant: Variant,
    ) -> NaiveKernel {
        let device = &ctx.device;
        // A kernel the device refuses is a failed run, never an image.
        let scopes = gpu::scope::ErrorScopes::push(device);
        let params = ViewParams {
            eye: frame.eye,
            width: frame.width,
            forward: frame.forward,
            height: frame.height,
            right: frame.right,
            edge_tolerance: frame.edge_tolerance,
            up: frame.up,
            _pad: 0,
        };
        let storage = |label, bytes: &[u8]| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents: bytes,
                usage: wgpu::BufferUsages::STORAGE,
            })
        };
        let view_buffer = storage("naive view", bytemuck::bytes_of(&params));
        let (node_bytes, node_count, triangles) = tree_arrays(nodes, ordered, variant.tree);
        let (node_bytes, tri_bytes) = (node_bytes.as_slice(), bytemuck::cast_slice(&triangles));
        let arrays = if variant.textures {
            let texels = |name, bytes| {
                TexelArray::upload(device, &ctx.queue, name, bytes)
                    .unwrap_or_else(|e| panic!("{e}"))
            };
            Arrays::Texels(Box::new([
                texels("naive node texels", node_bytes),
                texels("naive triangle texels", tri_bytes),
            ]))
        } else {
            Arrays::Buffers([
                storage("naive nodes", node_bytes),
                storage("naive triangles", tri_bytes),
            ])
        };
        let (width, height) = (frame.width, frame.height);
        let texture = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("naive output"),
            size: wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: gpu::OUTPUT_FORMAT,
            usage: wgpu::TextureUsages::STORAGE_BINDING | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        });
        let padded_row = (width * 4).next_multiple_of(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT);
        let readback = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("naive readback"),
            size: u64::from(padded_row) * u64::from(height),
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("naive kernel"),
            source: wgpu::ShaderSource::Wgsl(source(variant).into()),
        });
        let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some("naive kernel"),
            layout: None,
            module: &module,
            entry_point: Some("main"),
            compilation_options: Default::default(),
            cache: None,
        });
        let view = texture.create_view(&Default::default());
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("naive bindings"),
            layout: &pipeline.get_bind_group_layout(0),
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: view_buffer.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: arrays.resource(0),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: arrays.resource(1),
                },
                wgpu::BindGroupEntry {
                    binding: 3,
                    resource: wgpu::BindingResource::TextureView(&view),
                },
            ],
        });
        let timestamps = ctx.has_timestamps().then(|| {
            let set = device.create_query_set(&wgpu::QuerySetDescriptor {
                label: Some("naive timestamps"),
                ty: wgpu::QueryType::Timestamp,
                count: 2,
            });
            let resolve = device.create_buffer(&wgpu::BufferDescriptor {
                label: None,
                size: 16,
                usage: wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
                mapped_at_creation: false,
            });
            let read = device.create_buffer(&wgpu::BufferDescriptor {
                label: None,
                size: 16,
                usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            });
            (set, resolve, read)
        });
        if let Some(e) = scopes.pop() {
            panic!("the naive kernel ({variant:?}) failed to build: {e}");
        }
        NaiveKernel {
            ctx: ctx.clone(),
            pipeline,
            bind_group,
            texture,
            readback,
            timestamps,
            width,
            height,
            padded_row,
            nodes: node_count,
        }
    }

    /// One frame: its dispatch time in ms (see [`super::pick_ms`]) and the
    /// image.
    pub fn render(&self) -> (f64, image::RgbaImage) {
        let device = &self.ctx.device;
        let mut encoder = device.create_command_encoder(&Default::default());
        {
            let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("naive kernel"),
                timestamp_writes: self.timestamps.as_ref().map(|(set, _, _)| {
                    wgpu::ComputePassTimestampWrites {
                        query_set: set,
                        beginning_of_pass_write_index: Some(0),
                        end_of_pass_write_index: Some(1),
                    }
                }),
            });
            pass.set_pipeline(&self.pipeline);
            pass.set_bind_group(0, &self.bind_group, &[]);
            pass.dispatch_workgroups(
                self.width.div_ceil(WORKGROUP),
                self.height.div_ceil(WORKGROUP),
                1,
            );
        }
        if let Some((set, resolve, read)) = &self.timestamps {
            encoder.resolve_query_set(set, 0..2, resolve, 0);
            encoder.copy_buffer_to_buffer(resolve, 0, read, 0, 16);
        }
        let start = std::time::Instant::now();
        self.ctx.queue.submit([encoder.finish()]);
        device.poll(wgpu::PollType::wait_indefinitely()).unwrap();
        let wall_ms = start.elapsed().as_secs_f64() * 1e3;
        let gpu_ms = self.timestamps.as_ref().map(|(_, _, read)| {
            let ticks = map(device, read, |b| {
                let t: &[u64] = bytemuck::cast_slice(b);
                t[1].saturating_sub(t[0])
            });
            ticks as f64 * f64::from(self.ctx.queue.get_timestamp_period()) / 1e6
        });
        (
            super::pick_ms(&self.ctx, gpu_ms, wall_ms),
            self.read_image(),
        )
    }

    fn read_image(&self) -> image::RgbaImage {
        let device = &self.ctx.device;
        let mut encoder = device.create_command_encoder(&Default::default());
        encoder.copy_texture_to_buffer(
            self.texture.as_image_copy(),
            wgpu::TexelCopyBufferInfo {
                buffer: &self.readback,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(self.padded_row),
                    rows_per_image: Some(self.height),
                },
            },
            wgpu::Extent3d {
                width: self.width,
                height: self.height,
                depth_or_array_layers: 1,
            },
        );
        self.ctx.queue.submit([encoder.finish()]);
        let (w, h, row) = (self.width, self.height, self.padded_row as usize);
        map(device, &self.readback, |b| {
            let mut pixels = Vec::with_capacity((w * h * 4) as usize);
            for y in 0..h as usize {
                pixels.extend_from_slice(&b[y * row..y * row + w as usize * 4]);
            }
            image::RgbaImage::from_raw(w, h, pixels).expect("sized")
        })
    }
}

fn map<T>(device: &wgpu::Device, buffer: &wgpu::Buffer, read: impl FnOnce(&[u8]) -> T) -> T {
    let slice = buffer.slice(..);
    slice.map_async(wgpu::MapMode::Read, |r| r.expect("map"));
    device.poll(wgpu::PollType::wait_indefinitely()).unwrap();
    let out = read(&slice.get_mapped_range().expect("mapped"));
    buffer.unmap();
    out
}

/// Pixels that are not black: rays that hit (the naive kernel shades
/// every hit at least 0.1 grey).
pub fn hits(image: &image::RgbaImage) -> usize {
    image.pixels().filter(|p| p[0] != 0).count()
}
