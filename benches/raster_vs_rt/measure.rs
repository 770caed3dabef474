//! The four renderers timed alike on one frame: each made once (its
//! allocations measured as it is made and warmed up), then frames of all
//! four interleaved round by round, the order rotating each round, so that
//! the shared machine's load falls on all of them alike. Each reports GPU
//! time from timestamp queries around its frame's passes (never the
//! readback), the kernel's safety work (poison clear, unwritten-pixel
//! scan) apart, and wall time with the readback.

use accel::FlatScene;
use accel::layout::Frame;
use image::RgbaImage;
use raster::{Method, RasterError, RasterOptions, RasterRenderer};
use trace::diff::{PARITY_THRESHOLD, diff};

use crate::Bench;

/// The renderers in the order every row lists them.
pub const RENDERERS: [&str; 4] = ["rt", "raster-texture", "raster-stencil", "hybrid"];

/// Frames each renderer draws before any is timed: pipelines built and
/// the drivers' lazily compiled shaders compiled.
const WARM_UP: usize = 2;

/// A median and a 95th percentile (nearest rank), ms.
#[derive(Clone, Copy, Debug)]
pub struct Stats {
    pub median: f64,
    pub p95: f64,
}

impl Stats {
    pub fn of(values: &[f64]) -> Option<Stats> {
        if values.is_empty() {
            return None;
        }
        let mut v = values.to_vec();
        v.sort_by(|a, b| a.total_cmp(b));
        let rank = |q: f64| v[((q * v.len() as f64).ceil() as usize).clamp(1, v.len()) - 1];
        let n = v.len();
        let median = if n % 2 == 1 {
            v[n / 2]
        } else {
            0.5 * (v[n / 2 - 1] + v[n / 2])
        };
        Some(Stats {
            median,
            p95: rank(0.95),
        })
    }
}

/// One renderer's result on one frame.
pub struct Measured {
    /// The frame's passes by GPU timestamps (`None`: the device has none).
    pub gpu: Option<Stats>,
    /// The whole frame, readback included.
    pub wall: Stats,
    /// The kernel's poison clear (GPU) plus its unwritten-pixel scan (host).
    pub safety: Option<Stats>,
    /// Share of pixels more than 2/255 off the reference, and mean FLIP.
    pub off: f64,
    pub flip: f32,
    /// Bytes the renderer allocated on the device, made and warmed up.
    pub bytes: Option<u64>,
    pub views: usize,
}

/// A renderer's row cell: measured, or why it could not draw the frame.
pub type Outcome = Result<Measured, String>;

/// One timed frame.
struct Sample {
    gpu: Option<f64>,
    wall: f64,
    safety: Option<f64>,
    image: RgbaImage,
    views: usize,
}

/// A renderer's timed frames: their times, and the last one's image.
#[derive(Default)]
struct Samples {
    gpu: Vec<f64>,
    wall: Vec<f64>,
    safety: Vec<f64>,
    last: Option<(RgbaImage, usize)>,
}

impl Samples {
    fn push(&mut self, s: Sample) {
        self.gpu.extend(s.gpu);
        self.wall.push(s.wall);
        self.safety.extend(s.safety);
        self.last = Some((s.image, s.views));
    }
}

enum Live {
    Rt(Box<::gpu::Renderer>),
    Raster(Box<RasterRenderer>, RasterOptions),
    Hybrid(Box<raster::HybridRenderer>),
}

/// A raster refusal in a few words: the table cell says why.
fn short(e: RasterError) -> String {
    match e {
        RasterError::TooManyViews { max, .. } => format!("refused: over {max} views"),
        RasterError::TargetMemory { mib, .. } => format!("refused: targets {mib} MiB"),
        RasterError::TooDeep { max, .. } => format!("refused: stencil over {max} deep"),
        e => e.to_string(),
    }
}

/// A frame of the kernel, traced or hybrid: one view, and its safety
/// work (the poison clear and the unwritten-pixel scan) timed apart.
fn kernel_sample(out: ::gpu::RenderOutput) -> Sample {
    Sample {
        gpu: out.gpu_ms,
        wall: out.wall_ms,
        safety: out.poison_gpu_ms.map(|clear| clear + out.check_ms),
        image: out.image,
        views: 1,
    }
}

impl Live {
    fn render(&mut self, scene: &FlatScene, frame: &Frame) -> Result<Sample, String> {
        crate::progress::tick();
        match self {
            Live::Rt(r) => r
                .render(frame)
                .map(kernel_sample)
                .map_err(|e| e.to_string()),
            Live::Raster(r, options) => {
                let out = r.render(scene, frame, *options).map_err(short)?;
                Ok(Sample {
                    gpu: out.gpu_ms,
                    wall: out.wall_ms,
                    safety: None,
                    image: out.image,
                    views: out.views,
                })
            }
            Live::Hybrid(r) => r.render(frame).map(kernel_sample).map_err(short),
        }
    }
}

/// Bytes the device's allocator holds once everything submitted is done
/// and what was dropped is freed; `None` where the backend keeps no report.
fn allocated(device: &wgpu::Device) -> Option<u64> {
    let _ = device.poll(wgpu::PollType::wait_indefinitely());
    device
        .generate_allocator_report()
        .map(|r| r.total_allocated_bytes)
}

/// What one row times: the frame, and samples per pixel (MSAA for raster).
pub struct Job<'a> {
    pub scene: &'a FlatScene,
    pub frame: &'a Frame,
    pub samples: u32,
}

impl Bench {
    fn make(&self, which: usize, job: &Job) -> Result<Live, String> {
        let (scene, frame) = (job.scene, job.frame);
        let (w, h) = (frame.width, frame.height);
        let options = ::gpu::KernelOptions::for_scene(scene, frame.fog_per_hop);
        let raster = |method| {
            let r = RasterRenderer::new(self.on.clone(), self.ctx.adapter_description(), scene)
                .map_err(short)?;
            let options = RasterOptions {
                samples: job.samples,
                ..RasterOptions::new(method)
            };
            Ok(Live::Raster(Box::new(r), options))
        };
        match which {
            0 => ::gpu::Renderer::new(&self.ctx, scene, options, w, h)
                .map(|r| Live::Rt(Box::new(r)))
                .map_err(|e| e.to_string()),
            1 => raster(Method::Texture),
            2 => raster(Method::Stencil),
            _ if job.samples != 1 => Err("1 sample per pixel only".into()),
            _ => raster::HybridRenderer::new(&self.ctx, scene, options, w, h)
                .map(|r| Live::Hybrid(Box::new(r)))
                .map_err(short),
        }
    }

    /// Makes renderer `which`, warms it up, and measures what it allocated.
    fn start(&self, which: usize, job: &Job) -> Result<(Live, Option<u64>), String> {
        let device = match which {
            1 | 2 => &self.on.device,
            _ => &self.ctx.device,
        };
        let before = allocated(device);
        let mut live = self.make(which, job)?;
        for _ in 0..WARM_UP {
            live.render(job.scene, job.frame)?;
        }
        let after = allocated(device);
        Ok((live, before.zip(after).map(|(b, a)| a.saturating_sub(b))))
    }

    /// The four renderers on `job`'s frame (seed-lit, as the raster
    /// renderers draw), against `reference`.
    pub fn measure(&self, job: &Job, reference: &RgbaImage) -> [Outcome; 4] {
        let frame = &Frame {
            samples_per_pixel: job.samples,
            ..trace::light::seed_lighting(job.frame)
        };
        let job = &Job { frame, ..*job };
        let mut live: Vec<Result<(Live, Option<u64>), String>> =
            (0..4).map(|i| self.start(i, job)).collect();
        let mut samples: Vec<Samples> = (0..4).map(|_| Samples::default()).collect();
        for round in 0..self.runs {
            for k in 0..4 {
                let i = (k + round) % 4;
                if let Ok((r, _)) = &mut live[i] {
                    match r.render(job.scene, job.frame) {
                        Ok(s) => samples[i].push(s),
                        Err(e) => live[i] = Err(e),
                    }
                }
            }
        }
        let mut cells = live.into_iter().zip(samples);
        std::array::from_fn(|_| {
            let (live, samples) = cells.next().expect("four");
            let (_, bytes) = live?;
            summarise(samples, bytes, reference)
        })
    }
}

fn summarise(samples: Samples, bytes: Option<u64>, reference: &RgbaImage) -> Outcome {
    let (image, views) = samples.last.as_ref().ok_or("no frame timed")?;
    Ok(Measured {
        gpu: Stats::of(&samples.gpu),
        wall: Stats::of(&samples.wall).expect("frames"),
        safety: Stats::of(&samples.safety),
        off: diff(image, reference, PARITY_THRESHOLD).differing_fraction(),
        flip: crate::flip_mean(reference, image),
        bytes,
        views: *views,
    })
}

/// Bytes the CPU tracer reads (the flattened acceleration data and scene
/// arrays) plus its image: what it allocates to draw a frame.
pub fn cpu_bytes(scene: &FlatScene, frame: &Frame) -> u64 {
    let arrays = size_of_val(scene.tlas_nodes.as_slice())
        + size_of_val(scene.blas_nodes.as_slice())
        + size_of_val(scene.triangles.as_slice())
        + size_of_val(scene.normals.as_slice())
        + size_of_val(scene.instances.as_slice())
        + size_of_val(scene.links.as_slice());
    arrays as u64 + 4 * u64::from(frame.width) * u64::from(frame.height)
}
