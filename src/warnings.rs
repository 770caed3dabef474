//! What a run does not refuse but a person must be told, said the same way
//! wherever it arises: never a silently different image.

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

/// Warns that `renderer` (a raster one) leaves out `missing` (from
/// `trace::light::features_beyond_the_seed`): the raster renderers shade
/// with the seed's lighting. `remedy` says how to get it traced.
pub fn raster_lighting(renderer: raster::RendererKind, missing: &[&str], remedy: &str) {
    if matches!(renderer, raster::RendererKind::Raster(_)) && !missing.is_empty() {
        eprintln!(
            "warning: the {} does not trace {}: {remedy}",
            renderer.name(),
            missing.join(", ")
        );
    }
}
