//! Scalar and vector types shared by the whole core.
//!
//! One source tree serves 2D and 3D (the `salva` approach): everything is written against
//! [`Real`], [`Vector`] and [`DIM`]. Today oilsph is built in 2D; a `dim3` build would switch
//! these aliases to `glam::DVec3` and `DIM = 3` without touching the physics.

/// Floating-point type of every physical quantity (SI units throughout).
pub type Real = f64;

/// Spatial vector (m, m/s, m/s², …) in the simulated dimension.
pub type Vector = glam::DVec2;

/// Second-order tensor (stress, m⊗n, …) in the simulated dimension.
pub type Tensor = glam::DMat2;

/// Number of spatial dimensions.
pub const DIM: usize = 2;

/// A point or vector as a plain array, the form used by case files.
pub type Coords = [Real; DIM];

/// Converts case-file coordinates into a [`Vector`].
#[inline]
pub fn vector(c: Coords) -> Vector {
    Vector::from_array(c)
}

/// Converts a [`Vector`] to three components (z = 0 in 2D), the form VTK wants.
#[inline]
pub fn to_xyz(v: Vector) -> [Real; 3] {
    let mut out = [0.0; 3];
    out[..DIM].copy_from_slice(&v.to_array());
    out
}

/// Component of `v` along the vertical axis (y in 2D, z in 3D), the axis gravity acts on.
#[inline]
pub fn vertical(v: Vector) -> Real {
    v.to_array()[DIM - 1]
}

/// `dx^DIM`, the volume (area in 2D) of one lattice cell of spacing `dx`, in m^DIM.
#[inline]
pub fn cell_volume(dx: Real) -> Real {
    dx.powi(DIM as i32)
}

/// Solves the 3 × 3 system m x = r by Cramer's rule; `None` if it is (nearly) singular.
pub fn solve3(m: [[f64; 3]; 3], r: [f64; 3]) -> Option<[f64; 3]> {
    let det = |a: &[[f64; 3]; 3]| {
        a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1])
            - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
            + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0])
    };
    let d = det(&m);
    let scale = m.iter().flatten().map(|v| v.abs()).fold(0.0, f64::max);
    if d.is_nan() || d.abs() <= 1e-12 * scale.powi(3) {
        return None;
    }
    let mut x = [0.0; 3];
    for (k, xk) in x.iter_mut().enumerate() {
        let mut a = m;
        for row in 0..3 {
            a[row][k] = r[row];
        }
        *xk = det(&a) / d;
    }
    Some(x)
}
