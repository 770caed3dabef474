use glam::{DAffine3, DMat3, DVec3};

use crate::layout::Rows3x4;

/// Rounds an f64 affine transform to the layout's f32 rows.
pub fn affine_to_rows(m: &DAffine3) -> Rows3x4 {
    let c = m.matrix3;
    let t = m.translation;
    std::array::from_fn(|i| {
        [
            c.x_axis[i] as f32,
            c.y_axis[i] as f32,
            c.z_axis[i] as f32,
            t[i] as f32,
        ]
    })
}

/// What makes two instances the same surface: the mesh and the exact
/// transform, bit for bit.
pub(crate) fn placement_key(mesh: usize, m: &DAffine3) -> (usize, [u64; 12]) {
    let cols = [
        m.matrix3.x_axis,
        m.matrix3.y_axis,
        m.matrix3.z_axis,
        m.translation,
    ];
    let mut bits = [0; 12];
    for (k, c) in cols.iter().enumerate() {
        bits[3 * k..3 * k + 3].copy_from_slice(&c.to_array().map(f64::to_bits));
    }
    (mesh, bits)
}

/// Widens layout rows back to an f64 affine transform.
pub fn rows_to_affine(r: &Rows3x4) -> DAffine3 {
    let col = |j: usize| DVec3::new(r[0][j] as f64, r[1][j] as f64, r[2][j] as f64);
    DAffine3 {
        matrix3: DMat3::from_cols(col(0), col(1), col(2)),
        translation: col(3),
    }
}
