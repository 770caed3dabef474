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

/// Widens layout rows back to an f64 affine transform.
pub fn rows_to_affine(r: &Rows3x4) -> DAffine3 {
    let col = |j: usize| DVec3::new(r[0][j] as f64, r[1][j] as f64, r[2][j] as f64);
    DAffine3 {
        matrix3: DMat3::from_cols(col(0), col(1), col(2)),
        translation: col(3),
    }
}
