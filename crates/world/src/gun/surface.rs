//! The surface a shot hits: the connected coplanar triangles of the hit
//! instance around the hit triangle, in level coordinates, and the 2D
//! tests the gun's placement needs on it.

use glam::{DVec2, DVec3};
use scene::{Level, unity};

/// Coplanarity and edge-sharing tolerance, relative to the hit instance's
/// size (its level-space bounding diagonal): model vertices are f32, so
/// faces that are one plane in the model agree to about 1e-7 of the
/// model's size once placed; 1e-5 leaves room for that and for rounding
/// in the placement, while two faces of a real model are never that close.
pub const RELATIVE_TOLERANCE: f64 = 1e-5;

/// Barycentric slack when finding the hit triangle: the tracer's own
/// edge tolerance, so a hit the tracer reports on an edge is found here.
const HIT_SLACK: f64 = 1e-5;

/// A plane patch, level coordinates.
pub struct Surface {
    /// The connected coplanar triangles around the hit one.
    pub triangles: Vec<[DVec3; 3]>,
    /// Unit normal facing the shooter.
    pub normal: DVec3,
    /// A point of the plane: the hit point projected onto it.
    pub point: DVec3,
    /// Absolute tolerance, level units.
    pub tolerance: f64,
}

impl Surface {
    /// The patch of `instance` that the segment from `origin` along the unit
    /// `dir` hits at distance `t`; `None` when no triangle of the instance
    /// is there (a zero-area triangle, or a hit the f64 test misses).
    pub fn hit(level: &Level, instance: usize, origin: DVec3, dir: DVec3, t: f64) -> Option<Self> {
        let inst = &level.instances[instance];
        let mesh = &level.meshes[inst.mesh];
        let place = |i: u32| {
            let p = mesh.positions[i as usize].as_dvec3();
            unity::to_level(inst.world_from_object.transform_point3(p))
        };
        let triangles: Vec<[DVec3; 3]> = mesh.triangles.iter().map(|t| t.map(place)).collect();
        let (lo, hi) = triangles.iter().flatten().fold(
            (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
            |(lo, hi), p| (lo.min(*p), hi.max(*p)),
        );
        let tolerance = RELATIVE_TOLERANCE * (hi - lo).length();
        let (hit, _) = triangles
            .iter()
            .enumerate()
            .filter_map(|(i, tri)| Some((i, (ray_triangle(origin, dir, tri)? - t).abs())))
            .min_by(|a, b| a.1.total_cmp(&b.1))?;
        let [a, b, c] = triangles[hit];
        let normal = (b - a).cross(c - a).try_normalize()?;
        let normal = if normal.dot(dir) > 0.0 {
            -normal
        } else {
            normal
        };
        let on_plane = |p: DVec3| (normal.dot(p - a)).abs() <= tolerance;
        let coplanar: Vec<usize> = (0..triangles.len())
            .filter(|&i| triangles[i].iter().all(|&p| on_plane(p)))
            .filter(|&i| {
                let [a, b, c] = triangles[i];
                (b - a).cross(c - a).length() > tolerance * tolerance
            })
            .collect();
        let connected = flood(&triangles, &coplanar, hit, tolerance);
        let hit_point = origin + dir * t;
        Some(Surface {
            triangles: connected.into_iter().map(|i| triangles[i]).collect(),
            normal,
            point: hit_point - normal * normal.dot(hit_point - a),
            tolerance,
        })
    }

    /// The patch's vertices in the 2D basis (`right`, `up`) about `point`.
    pub fn flat(&self, right: DVec3, up: DVec3) -> Vec<[DVec2; 3]> {
        let to_2d = |p: DVec3| DVec2::new((p - self.point).dot(right), (p - self.point).dot(up));
        self.triangles.iter().map(|t| t.map(to_2d)).collect()
    }
}

/// The triangles of `candidates` connected to `start` through shared
/// edges (two vertices within `tolerance`).
fn flood(
    triangles: &[[DVec3; 3]],
    candidates: &[usize],
    start: usize,
    tolerance: f64,
) -> Vec<usize> {
    let shares_edge = |a: usize, b: usize| {
        let near = |p: &DVec3| triangles[b].iter().any(|q| (*p - *q).length() <= tolerance);
        triangles[a].iter().filter(|p| near(p)).count() >= 2
    };
    let mut inside = vec![start];
    let mut left: Vec<usize> = candidates.iter().copied().filter(|&i| i != start).collect();
    let mut next = 0;
    while next < inside.len() {
        let current = inside[next];
        let (joined, rest): (Vec<usize>, Vec<usize>) =
            left.into_iter().partition(|&i| shares_edge(current, i));
        inside.extend(joined);
        left = rest;
        next += 1;
    }
    inside
}

/// Möller–Trumbore in f64 with the tracer's edge slack: the distance along
/// `dir` to `tri`, either side facing.
fn ray_triangle(origin: DVec3, dir: DVec3, tri: &[DVec3; 3]) -> Option<f64> {
    let [a, b, c] = *tri;
    let (e1, e2) = (b - a, c - a);
    let p = dir.cross(e2);
    let det = e1.dot(p);
    if det.abs() < f64::MIN_POSITIVE {
        return None;
    }
    let s = origin - a;
    let u = s.dot(p) / det;
    let q = s.cross(e1);
    let v = dir.dot(q) / det;
    let inside = u >= -HIT_SLACK && v >= -HIT_SLACK && u + v <= 1.0 + HIT_SLACK;
    inside.then(|| e2.dot(q) / det)
}

/// Whether `q` lies in one of `triangles` (2D), up to `tolerance` outside.
pub fn covered(triangles: &[[DVec2; 3]], q: DVec2, tolerance: f64) -> bool {
    triangles.iter().any(|&[a, b, c]| {
        let orientation = (b - a).perp_dot(c - a).signum();
        [(a, b), (b, c), (c, a)].iter().all(|&(p, r)| {
            let edge = r - p;
            orientation * edge.perp_dot(q - p) / edge.length() >= -tolerance
        })
    })
}

/// Whether two convex quads (corners in order) overlap by more than
/// `tolerance`: no separating axis among their edge normals.
pub fn overlap(a: &[DVec2; 4], b: &[DVec2; 4], tolerance: f64) -> bool {
    let axes = |q: &[DVec2; 4]| [(q[1] - q[0]).perp(), (q[2] - q[1]).perp()];
    axes(a).into_iter().chain(axes(b)).all(|axis| {
        let Some(axis) = axis.try_normalize() else {
            return true;
        };
        let span = |q: &[DVec2; 4]| {
            q.iter()
                .map(|p| p.dot(axis))
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), d| {
                    (lo.min(d), hi.max(d))
                })
        };
        let ((alo, ahi), (blo, bhi)) = (span(a), span(b));
        ahi.min(bhi) - alo.max(blo) > tolerance
    })
}
