//! Which flat arrays an update changed: what a GPU copy must rewrite.

/// The [`crate::FlatScene`] arrays an edit or a change of origin touched.
/// Bottom levels (nodes, triangles, normals) never change after a build,
/// so they have no flag.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Dirty {
    pub instances: bool,
    pub links: bool,
    pub tlas: bool,
}

impl Dirty {
    pub const NONE: Dirty = Dirty {
        instances: false,
        links: false,
        tlas: false,
    };

    /// Everything that can change after a build.
    pub const ALL: Dirty = Dirty {
        instances: true,
        links: true,
        tlas: true,
    };

    pub fn union(self, other: Dirty) -> Dirty {
        Dirty {
            instances: self.instances || other.instances,
            links: self.links || other.links,
            tlas: self.tlas || other.tlas,
        }
    }

    pub fn is_empty(self) -> bool {
        self == Dirty::NONE
    }
}
