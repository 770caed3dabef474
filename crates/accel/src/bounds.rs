//! Axis-aligned boxes for the builder.

use glam::Vec3A;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds {
    pub min: Vec3A,
    pub max: Vec3A,
}

impl Bounds {
    /// Contains nothing; the identity of [`Bounds::union`].
    pub const EMPTY: Bounds = Bounds {
        min: Vec3A::splat(f32::INFINITY),
        max: Vec3A::splat(f32::NEG_INFINITY),
    };

    pub fn new(min: Vec3A, max: Vec3A) -> Bounds {
        Bounds { min, max }
    }

    pub fn union(self, other: Bounds) -> Bounds {
        Bounds {
            min: self.min.min(other.min),
            max: self.max.max(other.max),
        }
    }

    pub fn grow(self, p: Vec3A) -> Bounds {
        Bounds {
            min: self.min.min(p),
            max: self.max.max(p),
        }
    }

    /// Half the surface area: the SAH's probability weight (a ray that
    /// hits the parent hits this box with probability area / parent area).
    pub fn half_area(&self) -> f32 {
        let d = (self.max - self.min).max(Vec3A::ZERO);
        d.x * d.y + d.y * d.z + d.z * d.x
    }

    /// The centre, computed without overflowing for boxes near f32::MAX.
    pub fn centre(&self) -> Vec3A {
        self.min * 0.5 + self.max * 0.5
    }

    pub fn extent(&self) -> Vec3A {
        self.max - self.min
    }
}
