//! Elastic gear body (annulus) under the root tractions of its teeth: the
//! self and cross fillet-foundation compliances of the coupled model.

use std::f64::consts::{PI, TAU};

use serde::Serialize;

use crate::error::{Error, Result};
use crate::geometry::Material;

/// Influence of the root tractions of one tooth on the root of another,
/// through the gear body: the generalized displacements of the root arc of
/// a tooth at angle `delta` from a loaded tooth, per unit generalized force
/// of that loaded tooth, per unit face width (plane strain) [m^2/N, m/N, 1/N].
///
/// The tractions act along the tooth's own axes (`e_y` its centre line,
/// `e_x` normal to it, pointing along `+theta`), so that they are
/// statically equivalent to the tooth's root force and moment, torque about
/// the gear centre included. Index 0: the force along the centre line
/// (traction `e_y / S` on the root arc); 1: the force across it (`e_x / S`);
/// 2: the moment about the root centre (`12 s / S^3 e_y`); `s` the arc
/// length from the centre line along `+theta`, `S = 2 r_f theta_f`. The
/// generalized displacements are the work-conjugate averages
/// `q_b = int t_b . u ds` (a rigid rotation `omega` of the body gives
/// `q = (0, omega r_f, -omega)`).
pub type Influence = [[f64; 3]; 3];

/// The gear body as an elastic annulus `r_int <= r <= r_f` in plane strain,
/// clamped at the bore (a rigid hub), loaded on its outer circle over the
/// root arc of each tooth (`|theta - theta_j| < theta_f`) by the tractions
/// that carry the tooth's root force and moment: a uniform radial and a
/// uniform tangential traction (the resultants) and a linear radial one
/// (the moment), as in the bidimensional model of Sainsot, Velex and
/// Duverger (2004) built on Muskhelishvili's theory. Both the self term
/// (the loaded tooth itself) and the cross terms (its neighbours) come from
/// the same solution, so they are consistent with each other and the
/// matrix of all of them is symmetric (Maxwell-Betti).
///
/// Solution: Kolosov-Muskhelishvili complex potentials `phi(z) = A log z +
/// sum a_n z^n`, `psi(z) = -kappa conj(A) log z + sum b_n z^n` (the log
/// terms carry the net force with single-valued displacements), with
/// `sigma_rr - i sigma_rtheta = 2 Re phi' - e^{2 i theta} (conj(z) phi'' + psi')`
/// and `2 mu (u_r + i u_theta) = e^{-i theta} (kappa phi - z conj(phi') - conj(psi))`,
/// `kappa = 3 - 4 nu` (Muskhelishvili 1953, sec. 41 and 55; Barber,
/// Elasticity, ch. 19). Each Fourier harmonic `e^{i k theta}` of the
/// traction on `r = r_f` and the zero displacement on `r = r_int` gives a
/// 4x4 real system for `a_{k+1}, conj(a_{1-k}), b_{k-1}, conj(b_{-k-1})`
/// (`k >= 2`); `k = 0` is Lame's torsion and mean pressure, `k = 1` the net
/// force. The root-arc integrals of the displacement follow in closed form
/// from the harmonics (sums to `harmonics`).
///
/// Assumptions: linear elasticity, plane strain, a solid annular body with a
/// rigid, fixed hub (as the FE check's rigid bore); the teeth act on the
/// body only through the tractions on their root arcs (their own
/// deformation is the beam model's); the spaces between teeth are free.
///
/// # References
/// P. Sainsot, P. Velex, O. Duverger, Contribution of gear body to tooth
/// deflections - a new bidimensional analytical formula, J. Mech. Design 126
/// (2004) 748-752. N. I. Muskhelishvili, Some basic problems of the
/// mathematical theory of elasticity, Noordhoff 1953.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GearBody {
    /// Root radius r_f \[m\].
    pub root_radius: f64,
    /// Bore radius r_int \[m\].
    pub bore_radius: f64,
    /// Half angle of the root arc under one tooth theta_f \[rad\].
    pub root_half_angle: f64,
    /// Number of teeth (the angular pitch is `2 pi / z`).
    pub teeth: u32,
    /// Influence matrices at `delta = m 2 pi / z`, `m = 0, 1, ...,
    /// neighbours` (the tooth `m` pitches along `+theta` from the loaded
    /// one); at `-delta` the transpose.
    influences: Vec<Influence>,
    /// Harmonics summed.
    pub harmonics: usize,
}

impl GearBody {
    /// Solves the body of a gear with `teeth` teeth for the influences up to
    /// `neighbours` pitches away, with `harmonics` Fourier harmonics.
    ///
    /// # Errors
    /// [`Error::InvalidInput`] for a bore not inside the root circle, a root
    /// half angle outside `(0, pi / z]` or fewer than 16 harmonics.
    pub fn new(
        root_radius: f64,
        bore_radius: f64,
        root_half_angle: f64,
        teeth: u32,
        material: &Material,
        neighbours: usize,
        harmonics: usize,
    ) -> Result<GearBody> {
        if !(bore_radius > 0.0 && bore_radius < root_radius) {
            return Err(Error::invalid(
                "bore_radius",
                bore_radius,
                "must be positive and below the root radius",
            ));
        }
        let pitch = TAU / teeth.max(1) as f64;
        if !(root_half_angle > 0.0 && root_half_angle <= 0.5 * pitch * (1.0 + 1e-9)) {
            return Err(Error::invalid(
                "root_half_angle",
                root_half_angle,
                format!("must be in (0, {}]", 0.5 * pitch),
            ));
        }
        if harmonics < 16 {
            return Err(Error::invalid(
                "stiffness.body_harmonics",
                harmonics,
                "must be at least 16",
            ));
        }
        let deltas: Vec<f64> = (0..=neighbours).map(|m| m as f64 * pitch).collect();
        let influences = solve(
            root_radius,
            bore_radius,
            root_half_angle,
            material,
            &deltas,
            harmonics,
        );
        Ok(GearBody {
            root_radius,
            bore_radius,
            root_half_angle,
            teeth,
            influences,
            harmonics,
        })
    }

    /// Influence at `m` pitches (`m` negative: the transpose of `-m`), or
    /// `None` beyond the neighbours solved.
    pub fn influence(&self, m: i64) -> Option<Influence> {
        let g = *self.influences.get(m.unsigned_abs() as usize)?;
        if m >= 0 {
            Some(g)
        } else {
            let mut t = [[0.0; 3]; 3];
            for (i, row) in t.iter_mut().enumerate() {
                for (j, v) in row.iter_mut().enumerate() {
                    *v = g[j][i];
                }
            }
            Some(t)
        }
    }

    /// The self term: the influence of a tooth's load on the body under
    /// that tooth (`influence(0)`, always solved).
    pub fn self_influence(&self) -> Influence {
        self.influences[0]
    }

    /// Largest number of pitches solved.
    pub fn neighbours(&self) -> usize {
        self.influences.len() - 1
    }

    /// Root arc under one tooth `S = 2 r_f theta_f` \[m\].
    pub fn root_arc(&self) -> f64 {
        2.0 * self.root_radius * self.root_half_angle
    }

    /// The self term in Sainsot's form: `(L*, M*, P*, Q*)` such that the
    /// body compliance per unit width of a unit load at angle `alpha`
    /// whose line crosses the centre line `u_f` above the root circle is
    /// `cos^2(alpha)/E [L* (u_f/S)^2 + M* (u_f/S) + P* (1 + Q* tan^2 alpha)]`
    /// (`L* = E G_22 S^2`, `M* = -2 E G_12 S`, `P* = E G_11`, `Q* = G_00 / G_11`).
    pub fn sainsot_coefficients(&self, material: &Material) -> [f64; 4] {
        let g = self.self_influence();
        let e = material.youngs_modulus;
        let s = self.root_arc();
        [
            e * g[2][2] * s * s,
            -2.0 * e * g[1][2] * s,
            e * g[1][1],
            g[0][0] / g[1][1],
        ]
    }
}

/// Generalized force of a unit contact load on a tooth, in the basis of
/// [`Influence`]: `(F_r, F_theta, M) = (-sin alpha, cos alpha, -u_f cos alpha)`
/// for a load at angle `alpha` to the normal of the centre line pushing the
/// tooth along `+theta` and compressing it, whose line crosses the centre
/// line `u_f` above the root circle (`M = int s t_r ds`, the moment about
/// the root centre of the load moved along its line to the centre line).
#[inline]
pub fn root_load(alpha: f64, uf: f64) -> [f64; 3] {
    let (s, c) = alpha.sin_cos();
    [-s, c, -uf * c]
}

/// `w_i^T G w_j`: the displacement along the load of tooth `i` per unit
/// load on tooth `j` through the body [m^2/N per unit width].
#[inline]
pub fn body_compliance(wi: &[f64; 3], g: &Influence, wj: &[f64; 3]) -> f64 {
    let mut c = 0.0;
    for a in 0..3 {
        for b in 0..3 {
            c += wi[a] * g[a][b] * wj[b];
        }
    }
    c
}

/// Complex number helpers (no dependency: a handful of operations).
#[derive(Debug, Clone, Copy, PartialEq)]
struct C(f64, f64);

impl C {
    fn conj(self) -> C {
        C(self.0, -self.1)
    }
    fn scale(self, s: f64) -> C {
        C(self.0 * s, self.1 * s)
    }
    fn add(self, o: C) -> C {
        C(self.0 + o.0, self.1 + o.1)
    }
    fn sub(self, o: C) -> C {
        C(self.0 - o.0, self.1 - o.1)
    }
    fn mul(self, o: C) -> C {
        C(self.0 * o.0 - self.1 * o.1, self.0 * o.1 + self.1 * o.0)
    }
    fn expi(x: f64) -> C {
        let (s, c) = x.sin_cos();
        C(c, s)
    }
}

/// Fourier coefficients `T_k = (1/2pi) int (t_r - i t_theta) e^{-ik theta}`
/// of the three unit traction shapes on the arc `|theta| < tf` of the
/// circle of radius `r` (lengths in units of `r`, so `S = 2 tf`).
fn traction_coefficients(k: i64, tf: f64) -> [C; 3] {
    let s = 2.0 * tf;
    let kf = k as f64;
    // int_{-tf}^{tf} e^{-ik t} dt and int t e^{-ik t} dt.
    let (a, b) = if k == 0 {
        (2.0 * tf, C(0.0, 0.0))
    } else {
        let (sn, cs) = (kf * tf).sin_cos();
        (
            2.0 * sn / kf,
            C(0.0, -2.0 * (sn / (kf * kf) - tf * cs / kf)),
        )
    };
    let f = 1.0 / (TAU * s);
    [
        C(a * f, 0.0),
        C(0.0, -a * f),
        b.scale(12.0 / (TAU * s * s * s)),
    ]
}

/// `int_{-tf}^{tf} e^{ik t} dt` (real) and `int t e^{ik t} dt` (imaginary).
fn arc_moments(k: i64, tf: f64) -> (f64, C) {
    if k == 0 {
        (2.0 * tf, C(0.0, 0.0))
    } else {
        let kf = k as f64;
        let (sn, cs) = (kf * tf).sin_cos();
        (2.0 * sn / kf, C(0.0, 2.0 * (sn / (kf * kf) - tf * cs / kf)))
    }
}

/// Solves the 4x4 real system `m x = rhs` by Gaussian elimination with
/// partial pivoting (two right-hand sides: real and imaginary parts).
fn solve4(mut m: [[f64; 4]; 4], mut rhs: [C; 4]) -> [C; 4] {
    for col in 0..4 {
        let p = (col..4)
            .max_by(|&i, &j| m[i][col].abs().total_cmp(&m[j][col].abs()))
            .unwrap_or(col);
        m.swap(col, p);
        rhs.swap(col, p);
        let d = m[col][col];
        let pivot = m[col];
        for r in col + 1..4 {
            let f = m[r][col] / d;
            if f != 0.0 {
                for (v, pv) in m[r].iter_mut().zip(pivot).skip(col) {
                    *v -= f * pv;
                }
                rhs[r] = rhs[r].sub(rhs[col].scale(f));
            }
        }
    }
    let mut x = [C(0.0, 0.0); 4];
    for r in (0..4).rev() {
        let mut acc = rhs[r];
        for (xc, mc) in x.iter().zip(m[r]).skip(r + 1) {
            acc = acc.sub(xc.scale(mc));
        }
        x[r] = acc.scale(1.0 / m[r][r]);
    }
    x
}

/// Displacement harmonics `2 mu (u_r + i u_theta)` on the outer circle
/// (radius 1) for the traction harmonics `t(k)` and a clamped inner
/// circle of radius `rho`: returns `(U_k, U_{-k})` for `k >= 0` (for
/// `k = 0` the first only).
fn displacement_pair(k: i64, rho: f64, kappa: f64, tk: C, tmk: C) -> (C, C) {
    if k == 0 {
        // T_0 = 2 Re a_1 + b_{-1}, U_0(r) = (kappa - 1) Re a_1 r
        //   + i (kappa + 1) Im a_1 r - conj(b_{-1}) / r.
        // Clamped at rho: (kappa - 1) al rho = Re b / rho, (kappa + 1) be rho = -Im b / rho.
        // Re T_0 = 2 al + Re b, Im T_0 = Im b.
        let im_b = tk.1;
        let be = -im_b / ((kappa + 1.0) * rho * rho);
        // 2 al + (kappa - 1) al rho^2 = Re T_0
        let al = tk.0 / (2.0 + (kappa - 1.0) * rho * rho);
        let re_b = (kappa - 1.0) * al * rho * rho;
        let u0 = C((kappa - 1.0) * al - re_b, (kappa + 1.0) * be + im_b);
        return (u0, C(0.0, 0.0));
    }
    if k == 1 {
        // Log terms: T_1 = (1 + kappa) conj(A) (r = 1), T_{-1} = 2 conj(a_2) + 2 b_{-2} + 2 A.
        let a_bar = tk.scale(1.0 / (1.0 + kappa));
        let a = a_bar.conj();
        // conj(T_{-1}) - 2 conj(A) = 2 a_2 + 2 conj(b_{-2})  (r = 1)
        // U_1(rho) = 0: kappa a_2 rho^2 - conj(b_{-2}) / rho^2 = conj(A)
        let r1 = tmk.conj().sub(a_bar.scale(2.0));
        let r2 = a_bar;
        // [2, 2; kappa rho^2, -1/rho^2] [a_2; cb] = [r1; r2]
        let (m11, m12, m21, m22) = (2.0, 2.0, kappa * rho * rho, -1.0 / (rho * rho));
        let det = m11 * m22 - m12 * m21;
        let a2 = r1.scale(m22).sub(r2.scale(m12)).scale(1.0 / det);
        let cb = r2.scale(m11).sub(r1.scale(m21)).scale(1.0 / det);
        // U_{-1}(rho) = 0: t = kappa a_0 - conj(b_0) = 2 conj(a_2) rho^2 - 2 kappa A ln rho.
        let t = a2
            .conj()
            .scale(2.0 * rho * rho)
            .sub(a.scale(2.0 * kappa * rho.ln()));
        let u1 = a2.scale(kappa).sub(cb).sub(a_bar);
        let um1 = t.sub(a2.conj().scale(2.0));
        return (u1, um1);
    }
    let kf = k as f64;
    // Unknowns X1 = a_{k+1}, X2 = conj(a_{1-k}), X3 = b_{k-1}, X4 = conj(b_{-k-1});
    // outer circle r = 1, inner equations scaled to O(1).
    let p2k = (2.0 * kf * rho.ln()).exp(); // rho^{2k}
    let m = [
        [(kf + 1.0) * (1.0 - kf), 1.0 - kf, -(kf - 1.0), 0.0],
        [1.0 + kf, 1.0 - kf * kf, 0.0, kf + 1.0],
        // U_k(rho) rho^{k+1} = 0
        [kappa * p2k * rho * rho, -(1.0 - kf) * rho * rho, 0.0, -1.0],
        // conj U_{-k}(rho) rho^{k-1} = 0
        [-(1.0 + kf) * p2k, kappa, -p2k / (rho * rho), 0.0],
    ];
    let x = solve4(m, [tk, tmk.conj(), C(0.0, 0.0), C(0.0, 0.0)]);
    let uk = x[0].scale(kappa).sub(x[1].scale(1.0 - kf)).sub(x[3]);
    let umk = x[1].scale(kappa).sub(x[0].scale(1.0 + kf)).sub(x[2]).conj();
    (uk, umk)
}

/// The influence matrices at the angles `deltas` (see [`GearBody`]).
fn solve(
    rf: f64,
    rint: f64,
    tf: f64,
    material: &Material,
    deltas: &[f64],
    harmonics: usize,
) -> Vec<Influence> {
    let nu = material.poisson_ratio;
    let kappa = 3.0 - 4.0 * nu;
    let mu = material.shear_modulus();
    let rho = rint / rf;
    // Sums of int_arc(delta) w dtheta and int (theta - delta) w dtheta for
    // each traction shape, w = 2 mu (u_r + i u_theta) in units of rf.
    let mut sw = vec![[C(0.0, 0.0); 3]; deltas.len()];
    let mut sm = vec![[C(0.0, 0.0); 3]; deltas.len()];
    for k in 0..=harmonics as i64 {
        // The shapes act along the tooth's own axes (e_r and e_theta at its
        // centre line), so in polar components they carry e^{i theta}:
        // harmonic k of the traction is harmonic k - 1 of the profile, and
        // the work weights pick harmonic k + 1 of the profile.
        let tk = traction_coefficients(k - 1, tf);
        let tmk = traction_coefficients(-k - 1, tf);
        let (ap, bp) = arc_moments(k + 1, tf);
        let (am, bm) = arc_moments(1 - k, tf);
        for shape in 0..3 {
            let (uk, umk) = displacement_pair(k, rho, kappa, tk[shape], tmk[shape]);
            for (d, &delta) in deltas.iter().enumerate() {
                let ep = C::expi(k as f64 * delta);
                sw[d][shape] = sw[d][shape].add(uk.mul(ep).scale(ap));
                sm[d][shape] = sm[d][shape].add(uk.mul(ep).mul(bp));
                if k > 0 {
                    let em = ep.conj();
                    sw[d][shape] = sw[d][shape].add(umk.mul(em).scale(am));
                    sm[d][shape] = sm[d][shape].add(umk.mul(em).mul(bm));
                }
            }
        }
    }
    // Back to SI: tractions per unit generalized force scale as 1/rf (unit
    // resultants) and 1/rf^2 (unit moment); displacements are (traction rf / mu).
    let s = 2.0 * tf; // root arc in units of rf
    deltas
        .iter()
        .enumerate()
        .map(|(d, _)| {
            let mut g = [[0.0; 3]; 3];
            for (b, force_scale) in [1.0 / rf, 1.0 / rf, 1.0 / (rf * rf)]
                .into_iter()
                .enumerate()
            {
                // w = 2 mu u / rf-units: u [m] = (w / (2 mu)) * traction scale * rf.
                let unit = force_scale * rf / (2.0 * mu);
                let int_u = sw[d][b].scale(unit); // int u dtheta (rf-units of arc)
                let int_su = sm[d][b].scale(unit);
                // q_b = int t_b . u ds = Re[c_b int f e^{i theta'} (u_r + i u_theta) ds]
                // with c_b = 1, -i, 1 (ds = rf dtheta, S = rf s).
                g[0][b] = int_u.0 / s;
                g[1][b] = int_u.1 / s;
                // q_2 = (12/S^3) int s' u_r ds = 12 rf^2 / (rf^3 s^3) int theta u_r dtheta
                g[2][b] = 12.0 * int_su.0 / (s * s * s * rf);
            }
            g
        })
        .collect()
}

/// Lame's torsion of the clamped annulus: the rotation of the outer circle
/// per unit torque per unit width, `phi / T = (1/r_int^2 - 1/r_f^2) / (4 pi mu)`
/// (Timoshenko and Goodier, Theory of elasticity, sec. 31); the reference of
/// the `k = 0` harmonic.
pub fn annulus_torsion(rf: f64, rint: f64, material: &Material) -> f64 {
    (1.0 / (rint * rint) - 1.0 / (rf * rf)) / (4.0 * PI * material.shear_modulus())
}

/// The influence matrix of [`GearBody`] at an arbitrary angle `delta` \[rad\]
/// of the displaced tooth from the loaded one (the same Fourier solution;
/// [`GearBody::influence`] serves the multiples of the pitch).
pub fn influence_at(
    root_radius: f64,
    bore_radius: f64,
    root_half_angle: f64,
    material: &Material,
    delta: f64,
    harmonics: usize,
) -> Influence {
    solve(
        root_radius,
        bore_radius,
        root_half_angle,
        material,
        &[delta],
        harmonics,
    )[0]
}
