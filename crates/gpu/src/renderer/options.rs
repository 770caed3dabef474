//! Which optional kernel features a pipeline carries.

use accel::FlatScene;

/// The kernel's pipeline-overridable feature switches. A scene that does
/// not need a feature gets a pipeline without it (less code, fewer
/// registers); the images are identical either way.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct KernelOptions {
    /// `PORTALS`: any link exists.
    pub portals: bool,
    /// `FOG`: per-hop fog is non-zero.
    pub fog: bool,
    /// `TINT`: some link has a tint above zero.
    pub tint: bool,
    /// `SMOOTH_NORMALS`: some triangle's vertex normals differ from its
    /// face normal (without it the kernel shades with the face normal and
    /// never reads the normal array).
    pub smooth_normals: bool,
    /// `SHADOWS`: the frame has shadows on and a light (a frame's choice,
    /// added when a frame is rendered).
    pub shadows: bool,
    /// `LIGHT_HOPS`: shadow rays follow light through portal chains (the
    /// frame has shadows and light hops, and the scene has portals).
    pub light_hops: bool,
    /// `MIRRORS`: some instance has `mirror` above zero.
    pub mirrors: bool,
    /// `RIMS`: some portal has a rim (`rim_width` above zero); without it
    /// shading never tests a hit against a rim.
    pub rims: bool,
    /// `BOUNCES`: the frame asks for diffuse bounces (a frame's choice).
    pub bounces: bool,
    /// `MERGED`: some triangle is in a merged tree and names the instance
    /// that shades it (`accel::layout::Triangle::owner`); without it the
    /// kernel shades with the hit instance's record and never reads the
    /// owner.
    pub merged: bool,
    /// `HYBRID`: the first hits come from a rasterised visibility buffer
    /// (a renderer's choice: [`crate::Renderer::set_visibility`]).
    pub hybrid: bool,
}

impl KernelOptions {
    /// Every feature on: right for any scene and frame.
    pub const ALL: KernelOptions = KernelOptions {
        portals: true,
        fog: true,
        tint: true,
        smooth_normals: true,
        shadows: true,
        light_hops: true,
        mirrors: true,
        rims: true,
        bounces: true,
        merged: true,
        hybrid: false,
    };

    /// Nothing on: what a frame adds to its scene's needs.
    pub const NONE: KernelOptions = KernelOptions {
        portals: false,
        fog: false,
        tint: false,
        smooth_normals: false,
        shadows: false,
        light_hops: false,
        mirrors: false,
        rims: false,
        bounces: false,
        merged: false,
        hybrid: false,
    };

    /// What `scene` rendered with `fog_per_hop` needs: its records' needs
    /// and its triangles'.
    pub fn for_scene(scene: &FlatScene, fog_per_hop: f32) -> KernelOptions {
        Self::for_records(scene, fog_per_hop).union(Self::for_triangles(scene))
    }

    /// What `scene`'s instance and link records need (with `fog_per_hop`):
    /// what an edit of the records can change.
    pub fn for_records(scene: &FlatScene, fog_per_hop: f32) -> KernelOptions {
        KernelOptions {
            portals: !scene.links.is_empty(),
            fog: fog_per_hop != 0.0,
            tint: scene.links.iter().any(|l| l.tint > 0.0),
            mirrors: scene.instances.iter().any(|i| i.mirror > 0.0),
            rims: scene.instances.iter().any(|i| i.rim_width > 0.0),
            ..KernelOptions::NONE
        }
    }

    /// What `scene`'s triangles need: fixed once they are uploaded (record
    /// edits leave the bottom-level arrays on the GPU as they are).
    fn for_triangles(scene: &FlatScene) -> KernelOptions {
        KernelOptions {
            smooth_normals: has_smooth_normals(scene),
            // Merged trees follow the meshes' own: look from the end.
            merged: scene.triangles.iter().rev().any(|t| t.owner().is_some()),
            ..KernelOptions::NONE
        }
    }

    /// `self` with `scene`'s record needs in place of its own, the triangle
    /// needs kept: what the scene needs after an edit of its records.
    pub(super) fn with_records_of(self, scene: &FlatScene) -> KernelOptions {
        KernelOptions {
            smooth_normals: self.smooth_normals,
            merged: self.merged,
            ..Self::for_records(scene, 0.0)
        }
    }

    /// What `frame` needs beyond its scene: per-hop fog, shadows (on, with
    /// a light), light hops (with shadows), bounces. Light hops count only
    /// where the scene has portals: see [`KernelOptions::for_scene_and_frame`].
    pub fn for_frame(frame: &accel::layout::Frame) -> KernelOptions {
        let shadows = frame.shadows != 0 && frame.light_count > 0;
        KernelOptions {
            fog: frame.fog_per_hop != 0.0,
            shadows,
            light_hops: shadows && frame.light_hops > 0,
            bounces: frame.bounces > 0,
            ..KernelOptions::NONE
        }
    }

    /// What a frame of a scene whose needs are `scene` needs: both, with
    /// light hops only where the scene has portals for light to pass.
    pub fn for_scene_and_frame(
        scene: KernelOptions,
        frame: &accel::layout::Frame,
    ) -> KernelOptions {
        let mut needed = scene.union(KernelOptions::for_frame(frame));
        needed.light_hops &= scene.portals;
        needed
    }

    /// Both sets' features.
    pub fn union(self, other: KernelOptions) -> KernelOptions {
        KernelOptions {
            portals: self.portals || other.portals,
            fog: self.fog || other.fog,
            tint: self.tint || other.tint,
            smooth_normals: self.smooth_normals || other.smooth_normals,
            shadows: self.shadows || other.shadows,
            light_hops: self.light_hops || other.light_hops,
            mirrors: self.mirrors || other.mirrors,
            rims: self.rims || other.rims,
            bounces: self.bounces || other.bounces,
            merged: self.merged || other.merged,
            hybrid: self.hybrid || other.hybrid,
        }
    }

    /// Whether a pipeline built with `self` renders everything `needed` uses.
    pub fn covers(self, needed: KernelOptions) -> bool {
        self.union(needed) == self
    }

    pub(super) fn constants(self) -> [(&'static str, f64); 11] {
        let b = |v: bool| if v { 1.0 } else { 0.0 };
        [
            ("PORTALS", b(self.portals)),
            ("FOG", b(self.fog)),
            ("TINT", b(self.tint)),
            ("SMOOTH_NORMALS", b(self.smooth_normals)),
            ("SHADOWS", b(self.shadows)),
            ("LIGHT_HOPS", b(self.light_hops)),
            ("MIRRORS", b(self.mirrors)),
            ("RIMS", b(self.rims)),
            ("BOUNCES", b(self.bounces)),
            ("MERGED", b(self.merged)),
            ("HYBRID", b(self.hybrid)),
        ]
    }
}

/// Whether any triangle's vertex normals differ from its face normal by
/// more than rounding (flat-shaded meshes such as cubes and the seed's
/// planes do not need interpolation).
pub(super) fn has_smooth_normals(scene: &FlatScene) -> bool {
    let v = |a: [f32; 4]| glam::Vec3::new(a[0], a[1], a[2]);
    scene.triangles.iter().zip(&scene.normals).any(|(t, n)| {
        let face = (v(t.v1) - v(t.v0))
            .cross(v(t.v2) - v(t.v0))
            .normalize_or_zero();
        [n.n0, n.n1, n.n2]
            .iter()
            .any(|&c| v(c).normalize_or_zero().dot(face).abs() < 1.0 - 1e-6)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn record_edits_keep_the_triangle_needs_and_take_the_records() {
        let mut scene = FlatScene::default();
        assert_eq!(
            KernelOptions::ALL.with_records_of(&scene),
            KernelOptions {
                smooth_normals: true,
                merged: true,
                ..KernelOptions::NONE
            }
        );
        scene.instances.push(accel::layout::Instance {
            mirror: 0.5,
            ..Default::default()
        });
        let needs = KernelOptions::NONE.with_records_of(&scene);
        assert_eq!(
            needs,
            KernelOptions {
                mirrors: true,
                ..KernelOptions::NONE
            }
        );
    }
}
