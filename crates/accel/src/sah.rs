//! The surface area heuristic over binned primitives: where to split a
//! node along one axis.

use crate::bounds::Bounds;

/// SAH cost of visiting an inner node (both children's boxes tested),
/// relative to testing one primitive. Raising it from 1 to 2 trades steps
/// for triangle tests at about the same instruction count on both tracers
/// (BENCHMARKS.md section 4) and leaves far fewer nodes to fetch.
const TRAVERSAL_COST: f32 = 2.0;

/// The primitives whose centres fall in one slice of a node's centre range.
#[derive(Clone, Copy)]
pub struct Bin {
    pub bounds: Bounds,
    pub count: usize,
}

impl Bin {
    pub const EMPTY: Bin = Bin {
        bounds: Bounds::EMPTY,
        count: 0,
    };
}

/// A split plane: primitives whose bin on `axis` is at most `bin` go left.
#[derive(Clone, Copy, Debug)]
pub struct Split {
    pub axis: usize,
    pub bin: usize,
    /// SAH cost, in primitive tests per ray that enters the node.
    pub cost: f32,
    /// How many primitives go left.
    pub left: usize,
}

impl Split {
    /// Cheaper than `other`, or as cheap and more even.
    fn beats(&self, other: Option<&Split>, n: usize) -> bool {
        let imbalance = |left: usize| left.abs_diff(n - left);
        other.is_none_or(|o| {
            self.cost < o.cost || (self.cost == o.cost && imbalance(self.left) < imbalance(o.left))
        })
    }
}

/// The cheapest plane between `bins` (one axis of a node of `n` primitives
/// whose box has `parent_area`), with `axis` left 0 for the caller to set.
/// `right_areas` is scratch of at least `bins.len()` entries.
pub fn best_plane(
    bins: &[Bin],
    right_areas: &mut [f32],
    n: usize,
    parent_area: f32,
) -> Option<Split> {
    let mut right = Bounds::EMPTY;
    for (bin, area) in bins.iter().zip(right_areas.iter_mut()).skip(1).rev() {
        right = right.union(bin.bounds);
        *area = right.half_area();
    }
    let mut best: Option<Split> = None;
    let (mut left, mut left_count) = (Bounds::EMPTY, 0);
    for (b, bin) in bins[..bins.len() - 1].iter().enumerate() {
        left = left.union(bin.bounds);
        left_count += bin.count;
        let right_count = n - left_count;
        if left_count == 0 || right_count == 0 {
            continue;
        }
        let weighted =
            left.half_area() * left_count as f32 + right_areas[b + 1] * right_count as f32;
        // Degenerate (zero-area) nodes: every split costs the same.
        let ratio = if parent_area > 0.0 {
            weighted / parent_area
        } else {
            n as f32
        };
        let plane = Split {
            axis: 0,
            bin: b,
            cost: TRAVERSAL_COST + ratio,
            left: left_count,
        };
        if plane.beats(best.as_ref(), n) {
            best = Some(plane);
        }
    }
    best
}

/// Bins per unit length along `axis`, or `None` where the centres do not
/// spread along it (or spread too far for f32).
pub fn bin_scale(centres: Bounds, axis: usize, bins: usize) -> Option<f32> {
    let extent = centres.extent()[axis];
    let scale = bins as f32 / extent;
    (extent > 0.0 && scale.is_finite() && scale > 0.0).then_some(scale)
}

pub fn bin_of(c: f32, min: f32, scale: f32, bins: usize) -> usize {
    // `as usize` saturates: below the minimum (never) and NaN give bin 0.
    (((c - min) * scale) as usize).min(bins - 1)
}
