//! Closed-form 2x2 matrices (row-major `[a, b, c, d]` = [[a, b], [c, d]]); nalgebra's
//! general machinery buys nothing at this size and the hot loops stay allocation-free.

/// A 2x2 matrix, row-major.
pub type Mat2 = [f64; 4];

pub fn det(m: &Mat2) -> f64 {
    m[0] * m[3] - m[1] * m[2]
}

pub fn frobenius_sq(m: &Mat2) -> f64 {
    m[0] * m[0] + m[1] * m[1] + m[2] * m[2] + m[3] * m[3]
}

pub fn sub(a: &Mat2, b: &Mat2) -> Mat2 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2], a[3] - b[3]]
}

/// Inverse, or None when singular.
pub fn inverse(m: &Mat2) -> Option<Mat2> {
    let d = det(m);
    if d == 0.0 || !d.is_finite() {
        return None;
    }
    Some([m[3] / d, -m[1] / d, -m[2] / d, m[0] / d])
}

/// Rotation by `angle` (counter-clockwise).
pub fn rotation(angle: f64) -> Mat2 {
    let (s, c) = angle.sin_cos();
    [c, -s, s, c]
}

/// The rotation closest to `m` in the Frobenius norm (2-D polar decomposition).
pub fn closest_rotation(m: &Mat2) -> Mat2 {
    let angle = (m[2] - m[1]).atan2(m[0] + m[3]);
    rotation(angle)
}
