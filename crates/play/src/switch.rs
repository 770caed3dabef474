//! The renderer switch: `--renderer`, the R key and the script's `renderer
//! NAME` pick the ray tracer, a raster method (crates/raster) or the hybrid
//! for the window. The raster renderer is made on first use, on the
//! window's own device and queue, and kept (updated after edits) once made;
//! the hybrid rasterises with it into a visibility buffer that the window's
//! own kernel binds. The blit shows whichever output the current renderer
//! drew.

use accel::layout::Frame;
use gpu::wgpu;
use raster::{Method, RasterOptions, RasterRenderer, RendererKind, VisibilityPass};
use world::{Camera, World};

use super::blit::Source;
use super::frames::FrameSource;
use super::gfx::Gfx;

/// Why the hybrid cannot draw in a window that traces on the CPU.
const HYBRID_NEEDS_KERNEL: &str = "hybrid rasterises for the GPU kernel, and this window traces on the CPU (play --gpu uses the kernel)";

/// Why `kind` cannot draw on `device` at `max_hops` in a window whose
/// tracer is `tracer`, or `None` when it can.
pub fn unavailable(
    kind: RendererKind,
    (device, tracer): (&wgpu::Device, &FrameSource),
    max_hops: u32,
) -> Option<String> {
    if kind == RendererKind::Hybrid && !tracer.is_kernel() {
        return Some(HYBRID_NEEDS_KERNEL.to_owned());
    }
    if kind != RendererKind::Raster(Method::Stencil) {
        return None;
    }
    if !device
        .features()
        .contains(wgpu::Features::DEPTH32FLOAT_STENCIL8)
    {
        return Some(
            "raster-stencil needs the adapter feature DEPTH32FLOAT_STENCIL8, which this adapter lacks"
                .to_owned(),
        );
    }
    (max_hops > raster::MAX_STENCIL_HOPS).then(|| {
        format!(
            "raster-stencil goes at most {} portals deep (max hops {max_hops})",
            raster::MAX_STENCIL_HOPS
        )
    })
}

/// What the window does about lighting a raster renderer leaves out.
pub const RASTER_REMEDY: &str = "the window leaves it out until R selects rt";

/// The renderer drawing the window's frames, and the one that drew the
/// last.
pub struct Switch {
    kind: RendererKind,
    drawn: Option<RendererKind>,
}

impl Switch {
    /// Starts with `kind` (`--renderer`), checked by [`Switch::set`] once
    /// the window's device is up.
    pub fn new(kind: RendererKind) -> Switch {
        Switch { kind, drawn: None }
    }

    pub fn kind(&self) -> RendererKind {
        self.kind
    }

    /// Whether the ray tracer draws (the image refines, the kernel's
    /// figures are current).
    pub fn ray_traced(&self) -> bool {
        self.kind == RendererKind::RayTraced
    }

    /// R: the next renderer this window can draw with, skipping (with a
    /// HUD message) one it cannot.
    pub fn cycle(&mut self, gfx: &mut Gfx, max_hops: u32) {
        let mut next = self.kind.next();
        while let Some(why) = unavailable(next, (&gfx.ctx.device, &gfx.tracer), max_hops) {
            gfx.hud.message(format!("{why}: skipped"));
            next = next.next();
        }
        self.kind = next;
        eprintln!("raygate play: renderer {}", next.name());
    }

    /// The script's `renderer NAME` (and `--renderer`): an error where this
    /// window (`gfx`, once up) cannot draw with it.
    pub fn set(
        &mut self,
        kind: RendererKind,
        gfx: Option<&Gfx>,
        max_hops: u32,
    ) -> anyhow::Result<()> {
        if let Some(gfx) = gfx
            && let Some(why) = unavailable(kind, (&gfx.ctx.device, &gfx.tracer), max_hops)
        {
            anyhow::bail!("renderer {}: {why}: use rt or raster-texture", kind.name());
        }
        self.kind = kind;
        // Scripts and their tests read which renderer drew what.
        eprintln!("raygate play: renderer {}", kind.name());
        Ok(())
    }

    /// A frame was drawn by the current renderer, `line` naming it.
    pub fn drew(&mut self, line: &str) {
        if self.drawn != Some(self.kind) {
            // Scripts and their tests read which renderer drew from when.
            eprintln!("raygate play: drawn by {line}");
            self.drawn = Some(self.kind);
        }
    }
}

/// The warnings `--renderer` gives at start, for a script's switch to
/// the raster renderer `kind` in the world and view as they are now.
pub fn warn_raster(kind: RendererKind, world: &World, camera: &Camera) {
    let settings = trace::RenderSettings::default();
    let origin = world.origin();
    let frame = world::frame(world.level(), camera, &settings, origin);
    let world = (world.level(), world.flat());
    crate::warnings::raster_image(kind, world, &frame, RASTER_REMEDY);
}

/// Draws `frame` with `kind`: the tracer's `sample` (none: its output
/// already holds the image) goes into its output before the encoder's
/// blit, as does a raster frame, submitted on the queue at once. Returns
/// what the blit shows and the HUD's renderer line.
pub fn draw<'a>(
    renderers: Renderers<'a>,
    world: &World,
    (kind, sample): (RendererKind, Option<u32>),
    frame: &Frame,
    encoder: &mut wgpu::CommandEncoder,
) -> anyhow::Result<(Source<'a>, String)> {
    let adapter = renderers.ctx.adapter_description();
    let method = match kind {
        RendererKind::Raster(method) => method,
        RendererKind::Hybrid => {
            let Some(kernel) = renderers.tracer.kernel_mut() else {
                anyhow::bail!("{HYBRID_NEEDS_KERNEL}");
            };
            let raster = raster_renderer(renderers.raster, renderers.ctx, world)?;
            let pass = renderers
                .visibility
                .get_or_insert_with(|| VisibilityPass::new(raster));
            pass.draw(raster, kernel, frame)?;
            // Every frame: the hybrid takes one sample a pixel, and redraws.
            kernel.encode_frame(encoder, frame, 0)?;
            let line = format!("hybrid (visibility raster + compute kernel, {adapter})");
            return Ok((Source::kernel(kernel), line));
        }
        RendererKind::RayTraced => {
            if let Some(kernel) = renderers.tracer.kernel_mut()
                && kernel.visibility().is_some()
            {
                kernel.set_visibility(None);
            }
            if let Some(sample) = sample {
                let traced = (world.flat(), frame);
                renderers
                    .tracer
                    .trace(renderers.ctx, encoder, traced, sample)?;
            }
            let line = renderers.tracer.line(&adapter);
            return Ok((renderers.tracer.source(), line));
        }
    };
    let renderer = raster_renderer(renderers.raster, renderers.ctx, world)?;
    let stats = renderer.draw(world.flat(), frame, RasterOptions::new(method))?;
    let view = renderer
        .output_view()
        .ok_or_else(|| anyhow::anyhow!("the raster renderer drew no output"))?;
    let line = format!(
        "{} (render pipelines, {} views, {adapter})",
        kind.name(),
        stats.views
    );
    let size = (frame.width, frame.height);
    let generation = renderer.output_generation();
    Ok((Source::raster(view, generation, size), line))
}

/// Brings the renderers up to the world before a frame of `size`: made
/// anew for a reloaded world (`fresh`; the raster one when next used),
/// else resized and given the edits `dirty` reports.
pub fn prepare(
    gfx: &mut Gfx,
    world: &World,
    dirty: accel::Dirty,
    fresh: bool,
    (width, height): (u32, u32),
) -> anyhow::Result<()> {
    if fresh {
        gfx.tracer.reload(&gfx.ctx, world.flat())?;
        gfx.raster = None;
        gfx.visibility = None;
    }
    gfx.tracer.resize(&gfx.ctx, (width, height))?;
    if fresh {
        return Ok(());
    }
    gfx.tracer.update(world.flat(), dirty)?;
    if let Some(raster) = gfx.raster.as_mut()
        && (dirty.instances || dirty.links)
    {
        raster.update(world.flat())?;
    }
    Ok(())
}

/// The window's renderers, borrowed apart from its blit.
pub struct Renderers<'a> {
    pub tracer: &'a mut FrameSource,
    pub raster: &'a mut Option<RasterRenderer>,
    pub visibility: &'a mut Option<VisibilityPass>,
    pub ctx: &'a gpu::GpuContext,
}

/// The raster renderer, made on first use.
fn raster_renderer<'a>(
    raster: &'a mut Option<RasterRenderer>,
    ctx: &gpu::GpuContext,
    world: &World,
) -> anyhow::Result<&'a mut RasterRenderer> {
    if raster.is_none() {
        let made = RasterRenderer::new(
            raster::RasterDevice::shared(ctx),
            ctx.adapter_description(),
            world.flat(),
        )?;
        *raster = Some(made);
    }
    Ok(raster.as_mut().expect("made above"))
}

/// The image of the frame last shown (without the HUD), at its traced size.
#[cfg(not(target_arch = "wasm32"))]
pub fn shown_image(
    gfx: &mut Gfx,
    world: &World,
    kind: RendererKind,
    frame: Option<&Frame>,
) -> anyhow::Result<image::RgbaImage> {
    match (kind, frame, gfx.raster.as_mut()) {
        (RendererKind::Raster(method), Some(frame), Some(raster)) => {
            let options = RasterOptions::new(method);
            Ok(raster.render(world.flat(), frame, options)?.image)
        }
        _ => gfx.tracer.read_output(),
    }
}
