//! The light paths of a frame: every way a light reaches shading points,
//! straight or through a chain of directed portal links, enumerated once
//! per frame on the host and read by both tracers (the CPU's
//! `trace::light`, the kernel's `wgsl/light.wgsl` through its light-path
//! buffer). They depend only on the links and the lights, not on the
//! shading point.
//!
//! For a chain `l1 … lk` with maps `M = M_k ⋯ M_1` (each
//! `exit_from_entry`), the light at `P` has a virtual image at `V = M⁻¹ ·
//! P`; `trace::light` says why that is exact for any mesh and mapping.
//! Scaled links: with `s` the length scale the chain applies (`|det
//! M|^(1/3)`, exact for uniform scale), the virtual light has radius `r /
//! s` and the light's own colour.
//!
//! With `L` lights, `P` portal pairs (`D = 2P` directed links) and `N`
//! light hops there are `L · (1 + Σ_{k=1..N} D (D − 1)^(k−1))` paths, capped
//! at [`MAX_LIGHT_PATHS`] (the shortest chains first).

use glam::DAffine3;

use crate::layout::{
    Frame, LightPath, Link, MAX_LIGHT_HOPS, MAX_LIGHT_PATHS, NO_INSTANCE, NO_LINK,
};
use crate::{FlatScene, affine_to_rows, rows_to_affine};

/// The portal links light can follow: each directed link with the
/// instance it is entered through. What a renderer keeps of a scene to
/// enumerate a frame's light paths without the scene at hand.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LightLinks {
    links: Vec<(u32, Link)>,
}

impl LightLinks {
    /// The links of `scene` that some instance enters.
    pub fn of(scene: &FlatScene) -> LightLinks {
        let mut entry_of = vec![NO_INSTANCE; scene.links.len()];
        for (i, inst) in scene.instances.iter().enumerate() {
            if inst.link != NO_LINK {
                entry_of[inst.link as usize] = i as u32;
            }
        }
        LightLinks {
            links: entry_of
                .into_iter()
                .zip(&scene.links)
                .filter(|(entry, _)| *entry != NO_INSTANCE)
                .map(|(entry, link)| (entry, *link))
                .collect(),
        }
    }
}

/// Every light path of a frame.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LightPaths {
    pub paths: Vec<LightPath>,
}

/// A path while chains grow: its map kept in f64 so that long chains
/// compose without rounding at every link.
#[derive(Clone, Copy)]
struct Growing {
    path: LightPath,
    light_from_virtual: DAffine3,
}

impl LightPaths {
    /// [`LightPaths::enumerate`] over the links of `scene`.
    pub fn new(scene: &FlatScene, frame: &Frame) -> LightPaths {
        LightPaths::enumerate(&LightLinks::of(scene), frame)
    }

    /// The frame's lights directly and, when shadows are on, through every
    /// chain of up to `frame.light_hops` links, breadth first (every chain
    /// of k links before any of k + 1), at most [`MAX_LIGHT_PATHS`] in all.
    pub fn enumerate(links: &LightLinks, frame: &Frame) -> LightPaths {
        let lights = &frame.lights[..(frame.light_count as usize).min(frame.lights.len())];
        let direct: Vec<Growing> = lights
            .iter()
            .take(MAX_LIGHT_PATHS)
            .map(|l| Growing {
                path: LightPath {
                    position: l.position,
                    radius: l.radius,
                    colour: l.colour,
                    hops: 0,
                    entries: [NO_INSTANCE; MAX_LIGHT_HOPS],
                    light_from_virtual: affine_to_rows(&DAffine3::IDENTITY),
                },
                light_from_virtual: DAffine3::IDENTITY,
            })
            .collect();
        let mut paths: Vec<LightPath> = direct.iter().map(|g| g.path).collect();
        if frame.shadows == 0 {
            return LightPaths { paths };
        }
        let hops = frame.light_hops.min(MAX_LIGHT_HOPS as u32);
        let mut frontier = direct;
        for _ in 0..hops {
            let mut next = Vec::new();
            'grow: for grown in &frontier {
                for (entry, link) in &links.links {
                    // Links are prepended: the new one is entered first,
                    // and its continued ray ignores its exit portal, so
                    // that exit cannot be the next portal entered.
                    let path = &grown.path;
                    if path.hops > 0 && path.entries[0] == link.exit_instance {
                        continue;
                    }
                    if paths.len() + next.len() >= MAX_LIGHT_PATHS {
                        break 'grow;
                    }
                    next.push(extend(grown, link, *entry));
                }
            }
            paths.extend(next.iter().map(|g| g.path));
            frontier = next;
        }
        LightPaths { paths }
    }
}

/// `grown` with one more link at its start: the shadow ray enters `entry`
/// first, and the virtual image moves back through `link`.
fn extend(grown: &Growing, link: &Link, entry: u32) -> Growing {
    let path = &grown.path;
    let light_from_virtual = grown.light_from_virtual * rows_to_affine(&link.exit_from_entry);
    let scale = light_from_virtual.matrix3.determinant().abs().cbrt();
    let shrink = grown.light_from_virtual.matrix3.determinant().abs().cbrt();
    let light = grown
        .light_from_virtual
        .transform_point3(glam::Vec3::from(path.position).as_dvec3());
    let position = light_from_virtual.inverse().transform_point3(light);
    let mut entries = [NO_INSTANCE; MAX_LIGHT_HOPS];
    entries[0] = entry;
    let hops = path.hops as usize;
    entries[1..=hops].copy_from_slice(&path.entries[..hops]);
    Growing {
        path: LightPath {
            position: position.as_vec3().to_array(),
            radius: (f64::from(path.radius) * shrink / scale) as f32,
            colour: path.colour,
            hops: path.hops + 1,
            entries,
            light_from_virtual: affine_to_rows(&light_from_virtual),
        },
        light_from_virtual,
    }
}
