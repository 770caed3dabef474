//! The texel decoders (`load_frame` in main.wgsl; `instance_at`, `link_at`,
//! `light_path_at` in layout.wgsl) restate each struct's field order by
//! hand. The reflection test holds the WGSL structs to the Rust ones; this
//! holds the decoders to them: records with a distinct value in every
//! field are uploaded as the kernel uploads them (`gpu::texels`), decoded
//! on the GPU, stored as the WGSL struct, read back through
//! `gpu::readback`, and must be the Rust records byte for byte. A decoder
//! that swapped two fields would not be.

use std::time::Duration;

use accel::layout::{Frame, Instance, LightPath, LightPathsHeader, Link};
use gpu::wgpu;

/// An appended entry point: each decoder's result stored as its struct.
const DECODE: &str = "
@group(1) @binding(0) var<storage, read_write> out_frame: Frame;
@group(1) @binding(1) var<storage, read_write> out_instances: array<Instance, 2>;
@group(1) @binding(2) var<storage, read_write> out_links: array<Link, 2>;
@group(1) @binding(3) var<storage, read_write> out_paths: array<LightPath, 2>;

@compute @workgroup_size(1)
fn decode() {
    out_frame = load_frame();
    for (var i = 0u; i < 2u; i += 1u) {
        out_instances[i] = instance_at(i);
        out_links[i] = link_at(i);
        out_paths[i] = light_path_at(i);
    }
}
";

/// A record of `T` whose every 4-byte word is distinct (and a normal f32
/// where it is read as one): word `k` holds `seed + k` as f32 bits.
fn distinct<T: bytemuck::Pod>(seed: u32) -> T {
    let mut value = T::zeroed();
    for (k, word) in bytemuck::cast_slice_mut::<T, u32>(std::slice::from_mut(&mut value))
        .iter_mut()
        .enumerate()
    {
        *word = (seed as f32 + k as f32 + 1.0).to_bits();
    }
    value
}

fn storage(device: &wgpu::Device, size: usize) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("decoded"),
        size: size as u64,
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
        mapped_at_creation: false,
    })
}

#[test]
fn every_decoder_gives_back_the_records_byte_for_byte() {
    let ctx = gpu::GpuContext::new(None)
        .unwrap_or_else(|e| panic!("the decoder test needs an adapter: {e}"));
    let (device, queue) = (&ctx.device, &ctx.queue);
    let frame: Frame = distinct(1000);
    let instances: [Instance; 2] = [distinct(2000), distinct(3000)];
    let links: [Link; 2] = [distinct(4000), distinct(5000)];
    let paths: [LightPath; 2] = [distinct(6000), distinct(7000)];
    let header = LightPathsHeader {
        count: 2,
        _pad: [0; 3],
    };
    let mut path_bytes = bytemuck::bytes_of(&header).to_vec();
    path_bytes.extend_from_slice(bytemuck::cast_slice(&paths));

    let upload = |name, bytes: &[u8]| {
        gpu::texels::TexelArray::upload(device, queue, name, bytes)
            .unwrap_or_else(|e| panic!("{e}"))
    };
    let frame_texels = upload("frame", bytemuck::bytes_of(&frame));
    let instance_texels = upload("instances", bytemuck::cast_slice(&instances));
    let link_texels = upload("links", bytemuck::cast_slice(&links));
    let path_texels = upload("light paths", &path_bytes);

    let source = gpu::shader::kernel_source() + DECODE;
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("decoders"),
        source: wgpu::ShaderSource::Wgsl(source.into()),
    });
    let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
        label: Some("decoders"),
        layout: None,
        module: &module,
        entry_point: Some("decode"),
        compilation_options: Default::default(),
        cache: None,
    });
    let sizes = [
        size_of::<Frame>(),
        size_of_val(&instances),
        size_of_val(&links),
        size_of_val(&paths),
    ];
    let outputs: Vec<wgpu::Buffer> = sizes.iter().map(|&s| storage(device, s)).collect();
    let textures = [
        (0, &frame_texels),
        (2, &path_texels),
        (5, &instance_texels),
        (6, &link_texels),
    ];
    let scene_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("decoder inputs"),
        layout: &pipeline.get_bind_group_layout(0),
        entries: &textures.map(|(binding, t)| wgpu::BindGroupEntry {
            binding,
            resource: wgpu::BindingResource::TextureView(t.view()),
        }),
    });
    let out_entries: Vec<wgpu::BindGroupEntry> = outputs
        .iter()
        .enumerate()
        .map(|(i, b)| wgpu::BindGroupEntry {
            binding: i as u32,
            resource: b.as_entire_binding(),
        })
        .collect();
    let out_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("decoder outputs"),
        layout: &pipeline.get_bind_group_layout(1),
        entries: &out_entries,
    });
    let readbacks: Vec<wgpu::Buffer> = sizes
        .iter()
        .map(|&s| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("decoded readback"),
                size: s as u64,
                usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            })
        })
        .collect();
    let mut encoder = device.create_command_encoder(&Default::default());
    {
        let mut pass = encoder.begin_compute_pass(&Default::default());
        pass.set_pipeline(&pipeline);
        pass.set_bind_group(0, &scene_group, &[]);
        pass.set_bind_group(1, &out_group, &[]);
        pass.dispatch_workgroups(1, 1, 1);
    }
    for ((out, back), &size) in outputs.iter().zip(&readbacks).zip(&sizes) {
        encoder.copy_buffer_to_buffer(out, 0, back, 0, size as u64);
    }
    let submission = queue.submit([encoder.finish()]);
    let read = |i: usize| -> Vec<u8> {
        let at = (&readbacks[i], Some(submission.clone()));
        gpu::readback::map_read(
            device,
            ctx.loss(),
            at,
            Duration::from_secs(60),
            <[u8]>::to_vec,
        )
        .unwrap_or_else(|e| panic!("{e}"))
    };
    let expected: [(&str, &[u8]); 4] = [
        ("load_frame", bytemuck::bytes_of(&frame)),
        ("instance_at", bytemuck::cast_slice(&instances)),
        ("link_at", bytemuck::cast_slice(&links)),
        ("light_path_at", bytemuck::cast_slice(&paths)),
    ];
    for (i, (decoder, bytes)) in expected.iter().enumerate() {
        let got = read(i);
        let words = |b: &[u8]| bytemuck::cast_slice::<u8, u32>(b).to_vec();
        let wrong: Vec<usize> = words(&got)
            .iter()
            .zip(words(bytes))
            .enumerate()
            .filter(|(_, (a, b))| **a != *b)
            .map(|(k, _)| k)
            .collect();
        assert!(
            wrong.is_empty(),
            "{decoder} gives back wrong words at {wrong:?}"
        );
    }
}
