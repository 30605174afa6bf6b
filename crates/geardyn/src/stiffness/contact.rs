//! Load-dependent line contact of two involute flanks (finite depth).

use std::f64::consts::PI;

use crate::geometry::Material;

/// Approach, per unit of the load per unit length, of a point at depth `h`
/// below the centre of a plane-strain Hertzian line contact of half width
/// `b`, relative to the surface point (one body) [m^2/N]:
///
/// `delta / q = 2 (1 - nu^2) / (pi E) [asinh(h/b) - nu/(1 - nu) h / (sqrt(h^2 + b^2) + h)]`
///
/// Derivation: on the axis of symmetry under the Hertz pressure
/// `p_0 = 2 q / (pi b)` the stresses are `sigma_z = -p_0 b / sqrt(b^2 + z^2)`
/// and `sigma_x = -p_0 [(b^2 + 2 z^2) / (b sqrt(b^2 + z^2)) - 2 z / b]`
/// (McEwen 1949; Johnson, Contact Mechanics 1985, eq. 4.75); the plane
/// strain `epsilon_z = (1 - nu^2)/E [sigma_z - nu/(1 - nu) sigma_x]`
/// integrated from 0 to `h` gives the bracket exactly. For `h >> b` it is
/// `ln(2h/b) - nu / (2 (1 - nu))`, the formula of Weber and Banaschek
/// (1953) for the flattening of a gear tooth between its contact point and
/// its centre line. Assumptions: frictionless Hertzian pressure, the body a
/// half plane down to depth `h` (the tooth's own bending and shear are the
/// beam model's).
pub fn depth_approach(h: f64, b: f64, material: &Material) -> f64 {
    let nu = material.poisson_ratio;
    let r = (h * h + b * b).sqrt();
    2.0 * (1.0 - nu * nu) / (PI * material.youngs_modulus)
        * ((h / b).asinh() - nu / (1.0 - nu) * h / (r + h))
}

/// `d/db` of [`depth_approach`] at fixed `h` [m/N].
pub(crate) fn depth_approach_db(h: f64, b: f64, material: &Material) -> f64 {
    let nu = material.poisson_ratio;
    let r = (h * h + b * b).sqrt();
    2.0 * (1.0 - nu * nu) / (PI * material.youngs_modulus)
        * (-h / (b * r) + nu / (1.0 - nu) * h * b / (r * (r + h) * (r + h)))
}

/// Contact of one pair of flanks at one point of the path of contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LineContact {
    /// Equivalent radius of curvature `R = rho_1 rho_2 / (rho_1 + rho_2)` \[m\].
    pub radius: f64,
    /// Distances from the contact point to the centre lines of both teeth,
    /// along the load line \[m\].
    pub depths: [f64; 2],
}

impl LineContact {
    /// Hertz half width `b = sqrt(4 q R / (pi E*))` at the load `q` per unit
    /// length [N/m], `1/E* = 2 (1 - nu^2) / E` for two bodies of one
    /// material (Johnson 1985, eq. 4.43).
    pub fn half_width(&self, q: f64, material: &Material) -> f64 {
        let nu = material.poisson_ratio;
        let e_star = material.youngs_modulus / (2.0 * (1.0 - nu * nu));
        (4.0 * q.max(0.0) * self.radius / (PI * e_star)).sqrt()
    }

    /// Approach of the two centre-line points \[m\] and its derivative with
    /// respect to `q` [m^2/N] at the load `q` per unit length [N/m]: the sum
    /// of [`depth_approach`] over both teeth, each at its own depth, with the
    /// common half width of the load (`delta = q sum_i f(h_i, b(q))`,
    /// `b ~ sqrt(q)`, so `d delta / dq = sum_i [f + b f_b / 2]`).
    pub fn approach(&self, q: f64, material: &Material) -> (f64, f64) {
        if q <= 0.0 {
            return (0.0, f64::INFINITY);
        }
        let b = self.half_width(q, material);
        let mut d = 0.0;
        let mut dd = 0.0;
        for &h in &self.depths {
            let f = depth_approach(h, b, material);
            d += q * f;
            dd += f + 0.5 * b * depth_approach_db(h, b, material);
        }
        (d, dd)
    }
}
