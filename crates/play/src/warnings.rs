//! What a run does not refuse but a person must be told, said the same way
//! wherever it arises: never a silently different image. The level
//! loaders' own warnings come through the `log` facade ([`install`]).

use accel::FlatScene;
use accel::layout::Frame;
use scene::Level;

/// Warns of every model whose triangles were all degenerate: its
/// instances draw nothing (a level of such models renders black).
pub fn empty_models(level: &Level) {
    for (name, mesh) in level.mesh_names.iter().zip(&level.meshes) {
        if mesh.triangles.is_empty() {
            eprintln!(
                "warning: model {name:?} has no triangle that is not degenerate: its instances draw nothing"
            );
        }
    }
}

/// Everything a raster `renderer` draws otherwise than the tracer in
/// `frame` of `scene`: the lighting it leaves out and the curved portals it
/// cannot clip. `remedy` says how to get it traced. `render`, the window's
/// start and a script's switch all warn through here.
pub fn raster_image(
    renderer: raster::RendererKind,
    (level, scene): (&Level, &FlatScene),
    frame: &Frame,
    remedy: &str,
) {
    if !matches!(renderer, raster::RendererKind::Raster(_)) {
        return;
    }
    let missing = trace::light::features_beyond_the_seed(scene, frame);
    raster_lighting(renderer, &missing, remedy);
    curved_portals(renderer, level, scene, frame);
}

/// Warns that `renderer` (a raster one) leaves out `missing`: the raster
/// renderers shade with the seed's lighting.
fn raster_lighting(renderer: raster::RendererKind, missing: &[&str], remedy: &str) {
    if !missing.is_empty() {
        eprintln!(
            "warning: the {} does not trace {}: {remedy}",
            renderer.name(),
            missing.join(", ")
        );
    }
}

/// Warns, for a raster `renderer`, of each curved portal (one whose mesh
/// has no single plane) the camera sees, with the share of the image its
/// pixels cover: no near plane can clip at a curved exit, so what stands
/// between the virtual camera and the exit shows in the portal. The share
/// is counted from the tracer's primary rays on a grid of at most 160×90.
fn curved_portals(renderer: raster::RendererKind, level: &Level, scene: &FlatScene, frame: &Frame) {
    let curved: Vec<u32> = raster::meshes::draw_list(scene)
        .into_iter()
        .filter(|d| d.portal && d.plane.is_none())
        .map(|d| d.instance)
        .collect();
    if curved.is_empty() {
        return;
    }
    let step = (frame.width.div_ceil(160))
        .max(frame.height.div_ceil(90))
        .max(1);
    let (mut counts, mut samples) = (vec![0u64; curved.len()], 0u64);
    for y in (0..frame.height).step_by(step as usize) {
        for x in (0..frame.width).step_by(step as usize) {
            samples += 1;
            let ray = trace::primary_ray(frame, x, y, 0);
            let Some(hit) =
                trace::closest_hit(scene, &ray, trace::NO_INSTANCE, frame.edge_tolerance)
            else {
                continue;
            };
            if let Some(i) = curved.iter().position(|&c| c == hit.instance) {
                counts[i] += 1;
            }
        }
    }
    let names = trace::query::InstanceNames::from_level(level);
    for (instance, count) in curved.iter().zip(counts) {
        if count == 0 {
            continue;
        }
        let i = *instance as usize;
        let name = match names.names.get(i).cloned().flatten() {
            Some(n) => format!("{n:?}"),
            None => format!("{} (instance {i})", names.models.get(i).map_or("?", |m| m)),
        };
        eprintln!(
            "warning: curved portal {name} covers {:.1}% of this image, and the {} cannot clip its view at a curved exit: \
             what stands between the virtual camera and the exit shows in it; rt and hybrid trace it",
            100.0 * count as f64 / samples as f64,
            renderer.name()
        );
    }
}

/// The level loaders' warnings (a glTF texture, spot light or point
/// primitive refused; degenerate triangles dropped) reach stderr through
/// this logger. Only the `scene` crate's records are shown: the GPU
/// libraries log their own chatter through the same facade.
struct Stderr;

impl log::Log for Stderr {
    fn enabled(&self, metadata: &log::Metadata) -> bool {
        metadata.level() <= log::Level::Warn && metadata.target().starts_with("scene")
    }

    fn log(&self, record: &log::Record) {
        if self.enabled(record.metadata()) {
            eprintln!("warning: {}", record.args());
        }
    }

    fn flush(&self) {}
}

static STDERR: Stderr = Stderr;

/// Installs the stderr logger once; a second call does nothing.
pub fn install() {
    if log::set_logger(&STDERR).is_ok() {
        log::set_max_level(log::LevelFilter::Warn);
    }
}
