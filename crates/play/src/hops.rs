//! The HUD's hops histogram. The kernel keeps no per-hop counts, so the
//! window probes: a sparse grid of the frame's primary rays is followed on
//! the CPU by the tracer's own hop loop (`trace::portal::follow`, the rules
//! every renderer is held to) and the portals each passed are binned.

use accel::FlatScene;
use accel::layout::{Frame, Link};
use trace::portal::{PathVisitor, follow};
use trace::{Hit, NO_INSTANCE, Ray, primary_ray};

/// Probe rays across and down the frame.
pub const PROBE_GRID: (u32, u32) = (32, 18);

/// Probe rays per frame binned: by portals (and mirrors) passed, and those
/// stopped by the hop limit.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Histogram {
    /// `passed[n]`: rays that ended on a surface or left the scene after
    /// `n` hops (`0..=max_hops`).
    pub passed: Vec<u32>,
    /// Rays that met a portal with no hops left (the terminal colour).
    pub hop_limit: u32,
}

impl Histogram {
    /// Rays binned.
    pub fn rays(&self) -> u32 {
        self.passed.iter().sum::<u32>() + self.hop_limit
    }
}

/// How one probe ray ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum End {
    /// On a surface or out of the scene, after this many hops.
    Passed(u32),
    HopLimit,
}

/// Bins `ends` for a hop limit of `max_hops` (a count beyond it, which the
/// hop loop never gives, lands in the last bin).
pub fn bin(ends: impl IntoIterator<Item = End>, max_hops: u32) -> Histogram {
    let mut h = Histogram {
        passed: vec![0; max_hops as usize + 1],
        hop_limit: 0,
    };
    for end in ends {
        match end {
            End::Passed(n) => h.passed[n.min(max_hops) as usize] += 1,
            End::HopLimit => h.hop_limit += 1,
        }
    }
    h
}

/// The probe of `frame`: [`PROBE_GRID`] primary rays at the centres of
/// its cells, followed as the frame's `max_hops` allows.
pub fn probe(scene: &FlatScene, frame: &Frame) -> Histogram {
    let max_hops = trace::limits::bounded_hops(frame.max_hops);
    let (gw, gh) = PROBE_GRID;
    let (w, h) = (frame.width.max(1), frame.height.max(1));
    let ends = (0..gh).flat_map(|j| {
        (0..gw).map(move |i| {
            let x = ((2 * i + 1) * w / (2 * gw)).min(w - 1);
            let y = ((2 * j + 1) * h / (2 * gh)).min(h - 1);
            let ray = primary_ray(frame, x, y, 0);
            let (limited, stats) = follow(scene, frame, ray, NO_INSTANCE, max_hops, &mut Ends);
            if limited {
                End::HopLimit
            } else {
                End::Passed(stats.hops)
            }
        })
    });
    bin(ends, max_hops)
}

/// A visitor that only says whether the hop limit stopped the ray; the
/// loop's stats count the hops. Mirrors are followed, as the renderers do.
struct Ends;

impl PathVisitor for Ends {
    type Out = bool;

    fn miss(&mut self, _ray: &Ray) -> bool {
        false
    }

    fn surface(&mut self, _ray: &Ray, _hit: &Hit) -> bool {
        false
    }

    fn hop_limit(&mut self, _ray: &Ray, _hit: &Hit) -> bool {
        true
    }

    fn portal(&mut self, _ray: &Ray, _hit: &Hit, _link: &Link, next: Ray) -> Ray {
        next
    }

    fn mirror(&mut self, _ray: &Ray, _hit: &Hit, _mirror: f32, next: Ray) -> Option<Ray> {
        Some(next)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn start_probe(level: &str) -> Histogram {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../..")
            .join(level);
        let mut world = world::World::new(scene::Level::load(&path).expect("the level"));
        let camera = world.camera();
        let settings = trace::RenderSettings {
            width: 160,
            height: 90,
            ..Default::default()
        };
        let frame = world.frame(&camera, &settings).expect("a frame");
        probe(world.flat(), &frame)
    }

    #[test]
    fn bins_hops_and_the_hop_limit() {
        let ends = [
            End::Passed(0),
            End::Passed(2),
            End::Passed(2),
            End::HopLimit,
        ];
        let h = bin(ends, 3);
        assert_eq!(h.passed, vec![1, 0, 2, 0]);
        assert_eq!((h.hop_limit, h.rays()), (1, 4));
        assert_eq!(bin([End::Passed(9)], 2).passed, vec![0, 0, 1]);
    }

    #[test]
    fn the_corridor_start_view_sees_through_portals() {
        let h = start_probe("levels/corridor.txt");
        let (w, g) = PROBE_GRID;
        assert_eq!(h.rays(), w * g);
        let through: u32 = h.passed[1..].iter().sum::<u32>() + h.hop_limit;
        assert!(through > 0, "{h:?}");
        assert!(h.passed[0] > 0, "{h:?}");
    }

    #[test]
    fn a_portal_free_view_has_no_hops() {
        let h = start_probe("levels/scene0.txt");
        assert_eq!(h.passed[0], h.rays(), "{h:?}");
        assert_eq!(h.hop_limit, 0);
    }
}
