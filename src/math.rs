//! Scalars and vectors, and the one place that converts to and from parry's glam types.
//!
//! Everything inside endonav is SI and `f64`. Our vectors are nalgebra's
//! [`Vector3<f64>`](nalgebra::Vector3); parry3d-f64 0.31 and rapier3d-f64 0.36 use glam's
//! `DVec3`. Only this module touches both, so the conversion can never drift between
//! call sites.

/// The scalar type used everywhere (f64: micrometre indentations in a 0.5 m vessel).
pub type Real = f64;

/// A 3-vector in metres, metres per second, newtons, … as the field's doc says.
pub type Vec3 = nalgebra::Vector3<f64>;

/// A 3×3 matrix, e.g. a field gradient g_ij = ∂B_i/∂x_j \[T/m\] (unit in the field's doc).
pub type Mat3 = nalgebra::Matrix3<f64>;

/// Guard for denominators (like MuJoCo's `mjMINVAL`): below this a length is treated as zero.
pub const MIN_VAL: Real = 1e-15;

/// Our vector → parry's vector.
#[inline]
pub fn to_parry(v: &Vec3) -> parry3d_f64::math::Vector {
    parry3d_f64::math::Vector::new(v.x, v.y, v.z)
}

/// Parry's vector → our vector.
#[inline]
pub fn from_parry(v: parry3d_f64::math::Vector) -> Vec3 {
    Vec3::new(v.x, v.y, v.z)
}

/// The rotation taking the unit vector `from` to the unit vector `to`, as rapier's
/// axis-angle vector (axis × angle \[rad\]).
#[inline]
pub fn rotation_arc(from: &Vec3, to: &Vec3) -> parry3d_f64::math::AngVector {
    parry3d_f64::math::Rotation::from_rotation_arc(to_parry(from), to_parry(to)).to_scaled_axis()
}

/// `q` applied to `v`.
#[inline]
pub fn rotate(q: &parry3d_f64::math::Rotation, v: &Vec3) -> Vec3 {
    from_parry(*q * to_parry(v))
}

/// The upper triangle of a symmetric matrix, diagonal first: (xx, yy, zz, xy, xz, yz).
#[inline(always)]
pub fn upper_triangle(m: &Mat3) -> [Real; 6] {
    [
        m[(0, 0)],
        m[(1, 1)],
        m[(2, 2)],
        m[(0, 1)],
        m[(0, 2)],
        m[(1, 2)],
    ]
}

/// A vector with every component finite.
#[inline]
pub fn is_finite(v: &Vec3) -> bool {
    v.x.is_finite() && v.y.is_finite() && v.z.is_finite()
}

/// A unit vector perpendicular to the unit vector `t` (the z axis made orthogonal to `t`, or
/// the x axis when `t` is nearly along z).
#[inline]
pub fn perpendicular(t: &Vec3) -> Vec3 {
    let a = if t.z.abs() < 0.9 {
        Vec3::z()
    } else {
        Vec3::x()
    };
    let n = a - t * a.dot(t);
    n / n.norm().max(MIN_VAL)
}

/// Squared distance from `p` to the segment `a`–`b` \[m²\] (a degenerate segment is its point).
#[inline]
pub fn point_segment_d2(p: &Vec3, a: &Vec3, b: &Vec3) -> Real {
    let ab = b - a;
    let len2 = ab.norm_squared();
    let u = if len2 > 0.0 {
        ((p - a).dot(&ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p - (a + ab * u)).norm_squared()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parry_round_trip_is_exact() {
        let v = Vec3::new(0.1, -2.5e-7, 1.5e-3);
        assert_eq!(from_parry(to_parry(&v)), v);
    }
}
