//! The Jacobian matrix itself: its type (6 × n, rows `[v; ω]`, linear first), its row labels,
//! and the block row rotations every change of axes uses. Both the twist Jacobians
//! (`jacobian.rs`) and the analytical ones (`analytical.rs`) build on this.

use nalgebra::{Matrix3, Matrix6xX, Vector3};

/// A 6×n Jacobian; rows are `[v; ω]` (or `[ḋ; α̇]` for the analytical kinds).
pub type Jacobian = Matrix6xX<f64>;

/// Row labels of every twist Jacobian, linear first.
pub const TWIST_ROWS: [&str; 6] = ["vx", "vy", "vz", "wx", "wy", "wz"];

/// Re-expresses every column in other axes: `[v; ω] ↦ [R v; R ω]` with `R = new_from_old`
/// (the block-diagonal rotation of the seed note).
pub fn rotate_rows(j: &mut Jacobian, new_from_old: &Matrix3<f64>) {
    rotate_rows_block(j, new_from_old, new_from_old);
}

/// Multiplies every column by `diag(linear, angular)`: `[v; ω] ↦ [A v; B ω]`.
pub fn rotate_rows_block(j: &mut Jacobian, linear: &Matrix3<f64>, angular: &Matrix3<f64>) {
    for mut col in j.column_iter_mut() {
        let v = linear * Vector3::new(col[0], col[1], col[2]);
        let w = angular * Vector3::new(col[3], col[4], col[5]);
        col.copy_from_slice(&[v.x, v.y, v.z, w.x, w.y, w.z]);
    }
}
