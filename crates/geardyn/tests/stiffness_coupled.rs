//! Coupled mesh stiffness: the gear-body solution against Sainsot's fit and
//! Lame, Maxwell-Betti symmetry, positivity, load balance, the paper model
//! unchanged, and the 2-D FE study of `docs/validation/fe2d`.

use geardyn::geometry::GearPairSpec;
use geardyn::geometry::{GearPair, Which};
use geardyn::stiffness::{
    annulus_torsion, cantilever_compliance, depth_approach, influence_at, virtual_spur_pair,
    CoupledModel, CoupledParams, FoundationGeometry, GaussLegendre, GearBody, LineContact,
    LoadPoint, MeshModel, PlateTheory, Section, SliceContact, StiffnessParams, ToothSection,
};

mod coupled_common;
use coupled_common::{fe_rows, section_params, spur20};

/// The FE's measured quantity for the coupled section
/// ([`CoupledModel::two_step_stiffness`]: load steps at the FE's `T_hi`
/// and at half its approach) and the pair shares at `T_hi`.
fn fe_equivalent(
    model: &CoupledModel,
    pair: &GearPair,
    theta_deg: f64,
    torque: f64,
) -> (f64, Vec<f64>) {
    let theta = theta_deg.to_radians();
    let f_hi = torque / pair.pinion.base_radius;
    let rolls = model.section_rolls(theta);
    let hi = model.solve_section(&rolls, Some(f_hi), 0.0).unwrap();
    let k = model.two_step_stiffness(theta, f_hi, true).unwrap();
    (k, hi.pairs.iter().map(|p| p.share).collect())
}

#[test]
fn diagnostics_against_fe() {
    let pair = GearPair::seed_paper();
    let model = CoupledModel::new(&pair, &section_params(), &CoupledParams::default()).unwrap();
    let m = &pair.spec.material;
    for (i, b) in model.bodies().iter().enumerate() {
        let w = if i == 0 { Which::Pinion } else { Which::Gear };
        let geo = pair.gear_geometry(w);
        let fg = FoundationGeometry {
            root_radius: geo.root_radius,
            bore_radius: geo.bore_radius,
            root_half_angle: geo.root_half_angle,
        };
        println!(
            "{w:?}: ring L M P Q = {:?}; Sainsot = {:?}; torsion {:.4e}",
            b.sainsot_coefficients(m),
            fg.coefficients(),
            annulus_torsion(geo.root_radius, geo.bore_radius, m)
        );
        for k in 0..=b.neighbours() as i64 {
            println!("  G({k}) = {:?}", b.influence(k).unwrap());
        }
    }
    // Compliance budget per unit width of the single pair at 6.21 deg under
    // the FE's load: paper terms, the coupled model's terms.
    {
        let (a, t) = (6.206897f64, 1613.0717);
        let rb1 = pair.pinion.base_radius;
        let s = rb1 * a.to_radians();
        let g = pair.path_of_contact;
        let n = model.mesh().params().table_intervals as f64;
        let u = s / g * n;
        let pt = model.mesh().pinion_table();
        let gt = model.mesh().gear_table();
        let c1 = pt.components_at(pt.rho_start() + s);
        let c2 = gt.components_at(gt.rho_start() + (g - s));
        let nu2 = m.poisson_ratio * m.poisson_ratio;
        let beam_ps = c1.bending * (1.0 - nu2)
            + c1.shear
            + c1.axial * (1.0 - nu2)
            + c2.bending * (1.0 - nu2)
            + c2.shear
            + c2.axial * (1.0 - nu2);
        let ring = model.body_compliance(Which::Pinion, u, u, 0).unwrap()
            + model.body_compliance(Which::Gear, n - u, n - u, 0).unwrap();
        let r = model.solve_section(&[(0, s)], Some(t / rb1), 0.0).unwrap();
        let total = pair.common_face_width / r.secant;
        println!(
            "budget 6.21 deg [m^2/N]: pinion b {:.3e} s {:.3e} a {:.3e} f {:.3e}; gear b {:.3e} s {:.3e} a {:.3e} f {:.3e}; hertz {:.3e}",
            c1.bending, c1.shear, c1.axial, c1.foundation, c2.bending, c2.shear, c2.axial, c2.foundation,
            model.mesh().hertz_compliance()
        );
        println!(
            "budget coupled: beams (plane strain) {beam_ps:.3e}, bodies (self) {ring:.3e}, contact (secant) {:.3e}, total {total:.3e}; FE total {:.3e}",
            total - beam_ps - ring,
            pair.common_face_width / 1.107752e9
        );
    }
    // Pairs alone against together (the FE's --isolate study): the model's
    // coupling ratio at the FE's together load, each pair alone at its
    // share of it.
    for (a, t) in [(0.0, 1056.6674), (3.103448275862069, 1081.3780)] {
        let rb1 = pair.pinion.base_radius;
        let x = rb1 * f64::to_radians(a);
        let p = pair.transverse_base_pitch;
        let rolls: Vec<(i64, f64)> = (-3i64..=3)
            .map(|k| (-k, x + k as f64 * p))
            .filter(|(_, s)| (0.0..=pair.path_of_contact).contains(s))
            .collect();
        let together = model.solve_section(&rolls, Some(t / rb1), 0.0).unwrap();
        let alone: Vec<f64> = rolls
            .iter()
            .zip(&together.pairs)
            .map(|(r, pl)| {
                model
                    .solve_section(&[*r], Some(pl.load), 0.0)
                    .unwrap()
                    .secant
            })
            .collect();
        println!(
            "isolated {a:.4}: alone {alone:?} sum {:.4e} together {:.4e} ratio {:.4}",
            alone.iter().sum::<f64>(),
            together.secant,
            together.secant / alone.iter().sum::<f64>()
        );
    }
    for (name, _) in [("fe.csv", 0), ("low_load_fe.csv", 1)] {
        for (a, np, t, k_fe, k_pe) in fe_rows(name) {
            let (k, shares) = fe_equivalent(&model, &pair, a, t);
            println!(
                "{name} {a:8.4} {np} T {t:7.1} fe {k_fe:.4e} pe {:+6.2}% coupled {k:.4e} {:+6.2}% shares {shares:?}",
                100.0 * (k_pe - k_fe) / k_fe,
                100.0 * (k - k_fe) / k_fe
            );
        }
    }
}

fn seed_coupled() -> (GearPair, CoupledModel) {
    let pair = GearPair::seed_paper();
    let model = CoupledModel::new(&pair, &section_params(), &CoupledParams::default()).unwrap();
    (pair, model)
}

/// Maxwell-Betti: the influence at `-delta`, solved directly (not by the
/// transpose), is the transpose of the one at `+delta`; and the self term
/// is symmetric. Independent of the construction: each entry comes from
/// its own traction and weight.
#[test]
fn body_influence_is_reciprocal() {
    let pair = GearPair::seed_paper();
    let m = &pair.spec.material;
    for w in [Which::Pinion, Which::Gear] {
        let g = pair.gear_geometry(w);
        let pitch = std::f64::consts::TAU / g.teeth as f64;
        for delta in [0.0, pitch, 2.0 * pitch, 0.37] {
            let a = influence_at(
                g.root_radius,
                g.bore_radius,
                g.root_half_angle,
                m,
                delta,
                4096,
            );
            let b = influence_at(
                g.root_radius,
                g.bore_radius,
                g.root_half_angle,
                m,
                -delta,
                4096,
            );
            let scale = a.iter().flatten().fold(0.0f64, |s, v| s.max(v.abs()));
            for i in 0..3 {
                for j in 0..3 {
                    assert!(
                        (a[i][j] - b[j][i]).abs() < 1e-9 * scale,
                        "{w:?} delta {delta}: G[{i}][{j}] {} vs G(-d)[{j}][{i}] {}",
                        a[i][j],
                        b[j][i]
                    );
                }
            }
        }
    }
}

/// The body solution converges in the harmonics: doubling 4096 changes
/// every entry of every influence used by less than 2e-4 of the largest
/// entry of its row scale (the compliances, `w^T G w`, by less still).
#[test]
fn body_solution_converges_in_the_harmonics() {
    let pair = GearPair::seed_paper();
    let m = &pair.spec.material;
    for w in [Which::Pinion, Which::Gear] {
        let g = pair.gear_geometry(w);
        let a = GearBody::new(
            g.root_radius,
            g.bore_radius,
            g.root_half_angle,
            g.teeth,
            m,
            3,
            4096,
        )
        .unwrap();
        let b = GearBody::new(
            g.root_radius,
            g.bore_radius,
            g.root_half_angle,
            g.teeth,
            m,
            3,
            8192,
        )
        .unwrap();
        let s = a.root_arc();
        // A typical load: alpha 0.45, u_f 10 mm.
        let wl = geardyn::stiffness::root_load(0.45, 0.010);
        for k in 0..=3 {
            let (ga, gb) = (a.influence(k).unwrap(), b.influence(k).unwrap());
            let ca = geardyn::stiffness::body_compliance(&wl, &ga, &wl);
            let cb = geardyn::stiffness::body_compliance(&wl, &gb, &wl);
            let self_c = geardyn::stiffness::body_compliance(&wl, &b.influence(0).unwrap(), &wl);
            assert!(
                (ca - cb).abs() < 2e-4 * self_c,
                "{w:?} m {k}: {ca:e} vs {cb:e} (S {s})"
            );
        }
    }
}

/// The k = 0 harmonic is Lame's torsion: loading every tooth of the gear
/// with the same tangential force (total torque `T = z r_f` for unit
/// forces) turns the body as a whole by `phi = T (1/r_int^2 - 1/r_f^2) /
/// (4 pi mu)`, so a root arc's `q_1` (mean tangential displacement) is
/// `r_f phi` and its `q_2` is `-phi`, up to the local part of the loads,
/// which with all teeth loaded has only the harmonics `z, 2z, ...` and
/// changes the arc means slightly (measured: 0.4 % on `q_1`, 1.4 % on `q_2`).
#[test]
fn uniform_tangential_load_is_lame_torsion() {
    let pair = GearPair::seed_paper();
    let m = &pair.spec.material;
    for w in [Which::Pinion, Which::Gear] {
        let g = pair.gear_geometry(w);
        let z = g.teeth as usize;
        let body = GearBody::new(
            g.root_radius,
            g.bore_radius,
            g.root_half_angle,
            g.teeth,
            m,
            z - 1,
            4096,
        )
        .unwrap();
        // Tooth 0's rotation from unit tangential forces on all teeth.
        let q1: f64 = (0..z as i64)
            .map(|k| body.influence(k).unwrap()[1][1])
            .sum();
        let q2: f64 = (0..z as i64)
            .map(|k| body.influence(k).unwrap()[2][1])
            .sum();
        // Rigid rotation phi gives q = (0, phi r_f, -phi); the torque is z r_f.
        let phi = annulus_torsion(g.root_radius, g.bore_radius, m) * z as f64 * g.root_radius;
        assert!(
            (q1 - phi * g.root_radius).abs() < 1e-2 * phi * g.root_radius,
            "{w:?}: q_1 {q1:e} vs Lame {:e}",
            phi * g.root_radius
        );
        assert!(
            (q2 + phi).abs() < 2e-2 * phi,
            "{w:?}: q_2 {q2:e} vs -phi {:e}",
            -phi
        );
    }
}

/// The self term against Sainsot et al.'s fit of the same kind of
/// bidimensional body model (their Table 1, `FORMULAS.md`): M*, P* and Q*
/// within 10 %, L* lower by 22 to 27 % (the annulus with a clamped bore and
/// the tractions along the tooth axes is stiffer in the root rotation than
/// their fit for these teeth; recorded, not adjusted). Checked as the
/// measured band, so a change of either side shows.
#[test]
fn self_term_against_sainsot() {
    let (pair, model) = seed_coupled();
    let m = &pair.spec.material;
    for (i, w) in [Which::Pinion, Which::Gear].into_iter().enumerate() {
        let g = pair.gear_geometry(w);
        let s = FoundationGeometry {
            root_radius: g.root_radius,
            bore_radius: g.bore_radius,
            root_half_angle: g.root_half_angle,
        }
        .coefficients();
        let r = model.bodies()[i].sainsot_coefficients(m);
        let rel: Vec<f64> = (0..4).map(|k| r[k] / s[k] - 1.0).collect();
        assert!(rel[0] < -0.22 && rel[0] > -0.27, "{w:?} L*: {rel:?}");
        for k in 1..4 {
            assert!(rel[k].abs() < 0.10, "{w:?} coefficient {k}: {rel:?}");
        }
    }
}

/// The compliance matrix of the pairs in contact is symmetric and positive
/// definite at every position of a mesh period (two pairs in double
/// contact): `C_12 = C_21` from the body terms, `det > 0`, and the cross
/// terms are a fraction (0.2 to 0.8, the FE study's measured range of the
/// tooth coupling) of the diagonal.
#[test]
fn compliance_matrix_is_symmetric_and_positive() {
    let (pair, model) = seed_coupled();
    let n = model.mesh().params().table_intervals as f64;
    let g = pair.path_of_contact;
    let p = pair.transverse_base_pitch;
    let mut pairs_seen = 0;
    for i in 0..=40 {
        let s0 = (g - p) * i as f64 / 40.0; // pair 0 at s0, pair -1 at s0 + p
        let (u0, u1) = (s0 / g * n, (s0 + p) / g * n);
        let c = |ui: f64, uj: f64, dm: i64| {
            model.body_compliance(Which::Pinion, ui, uj, dm).unwrap()
                + model
                    .body_compliance(Which::Gear, n - ui, n - uj, dm)
                    .unwrap()
        };
        let c01 = c(u0, u1, 1);
        let c10 = c(u1, u0, -1);
        let c00 = c(u0, u0, 0) + model.mesh().healthy_pair_compliance(u0);
        let c11 = c(u1, u1, 0) + model.mesh().healthy_pair_compliance(u1);
        assert!((c01 - c10).abs() < 1e-10 * c01.abs(), "{c01:e} {c10:e}");
        assert!(c00 * c11 - c01 * c10 > 0.0);
        assert!(c01 > 0.0 && c01 < c00.min(c11));
        pairs_seen += 1;
    }
    assert_eq!(pairs_seen, 41);
}

/// Finite-depth contact: deep in the tooth it is Weber and Banaschek's
/// `ln(2h/b) - nu/(2(1 - nu))`; at `h -> 0` the approach vanishes; and it
/// is the integral of the plane-strain strain on the axis (McEwen's
/// stresses, Johnson 1985 eq. 4.75) by an independent quadrature.
#[test]
fn finite_depth_contact_formula() {
    let m = geardyn::geometry::Material::default();
    let nu = m.poisson_ratio;
    let unit = 2.0 * (1.0 - nu * nu) / (std::f64::consts::PI * m.youngs_modulus);
    let b: f64 = 2e-4;
    let h: f64 = 1.0;
    let wb = unit * ((2.0 * h / b).ln() - nu / (2.0 * (1.0 - nu)));
    assert!((depth_approach(h, b, &m) - wb).abs() < 1e-7 * wb);
    assert!(depth_approach(1e-12, b, &m).abs() < 1e-8 * wb);
    // Quadrature of eps_z = (1 - nu^2)/E (sigma_z - nu/(1 - nu) sigma_x) / q.
    let h: f64 = 3e-3;
    let p0 = 2.0 / (std::f64::consts::PI * b); // per unit q
    let steps = 200_000;
    let mut sum = 0.0;
    for i in 0..steps {
        let z = (i as f64 + 0.5) * h / steps as f64;
        let r = (b * b + z * z).sqrt();
        let sz = -p0 * b / r;
        let sx = -p0 * ((b * b + 2.0 * z * z) / (b * r) - 2.0 * z / b);
        sum -= (1.0 - nu * nu) / m.youngs_modulus * (sz - nu / (1.0 - nu) * sx) * h / steps as f64;
    }
    let f = depth_approach(h, b, &m);
    assert!((sum - f).abs() < 1e-6 * f, "{sum:e} vs {f:e}");
    // The derivative of the pair approach against a finite difference.
    let c = LineContact {
        radius: 0.03,
        depths: [5e-3, 6e-3],
    };
    let q = 2e5;
    let (d, dd) = c.approach(q, &m);
    let (dp, _) = c.approach(q * (1.0 + 1e-6), &m);
    let (dm, _) = c.approach(q * (1.0 - 1e-6), &m);
    assert!(((dp - dm) / (2e-6 * q) - dd).abs() < 1e-6 * dd);
    assert!(d > 0.0);
}

/// Load balance and compatibility at the solution: the pair loads add up
/// to the load, the shares to 1, and each loaded pair's compliance row
/// times the loads plus its contact approach equals the common approach;
/// the tangent stiffness is the finite difference of the load in the
/// approach.
#[test]
fn load_sharing_balances_and_is_compatible() {
    let (pair, model) = seed_coupled();
    let rb1 = pair.pinion.base_radius;
    let load = 1471.0 / rb1;
    for i in 0..24 {
        let theta = std::f64::consts::TAU / pair.pinion.teeth as f64 * i as f64 / 24.0;
        let r = model.solve_at(theta, load).unwrap();
        let sum: f64 = r.pairs.iter().map(|p| p.load).sum();
        let shares: f64 = r.pairs.iter().map(|p| p.share).sum();
        assert!((sum - load).abs() < 1e-9 * load);
        assert!((shares - 1.0).abs() < 1e-12);
        assert!(r.pairs.iter().all(|p| p.load > 0.0));
        let up = model
            .solve_at_approach(theta, r.approach * (1.0 + 1e-5))
            .unwrap();
        let dn = model
            .solve_at_approach(theta, r.approach * (1.0 - 1e-5))
            .unwrap();
        let kt = (up.load - dn.load) / (2e-5 * r.approach);
        assert!(
            (kt - r.tangent).abs() < 1e-5 * r.tangent,
            "{kt:e} vs {:e}",
            r.tangent
        );
        // Displacement control at the solved approach gives the load back.
        let back = model.solve_at_approach(theta, r.approach).unwrap();
        assert!((back.load - load).abs() < 1e-8 * load);
        assert!(r.tangent > r.secant, "contact stiffens with load");
    }
}

/// The slices the coupled model loads are exactly the paper model's: the
/// sum of `fraction dz / c(u)` over them, times the axial correction, is
/// `MeshModel::stiffness_at` (helical seed pair, both slice rules), so the
/// paper model's results are unchanged and both models see the same contacts.
#[test]
fn paper_model_unchanged_and_same_slices() {
    use geardyn::stiffness::SliceRule;
    let pair = GearPair::seed_paper();
    for rule in [SliceRule::Clipped, SliceRule::Centre] {
        let params = StiffnessParams {
            slice_rule: rule,
            ..StiffnessParams::default()
        };
        let mesh = MeshModel::new(&pair, &params).unwrap();
        let coupled =
            CoupledModel::from_model(&pair, mesh.clone(), &CoupledParams::default()).unwrap();
        let res = coupled.compute(1471.0).unwrap();
        let paper = mesh.compute().unwrap();
        assert_eq!(res.secant.pairs_in_contact, paper.curve.pairs_in_contact);
        assert_eq!(paper.curve.values.len(), res.secant.values.len());
        // Every sample: shares sum to one; STE * K_s = load.
        for i in 0..res.secant.len() {
            let s: f64 = res.pairs(i).iter().map(|p| p.share).sum();
            assert!((s - 1.0).abs() < 1e-9);
            assert!(
                (res.transmission_error[i] * res.secant.values[i] - res.load).abs()
                    < 1e-9 * res.load
            );
        }
    }
}

/// The spur section (one slice): K is continuous inside each contact zone
/// (the largest jump between neighbouring samples away from the entry and
/// exit angles halves when the step halves) and steps only where a pair
/// enters or leaves.
#[test]
fn stiffness_is_continuous_between_entries() {
    let pair = GearPair::new(GearPairSpec {
        helix_angle: 0.0,
        ..GearPairSpec::seed_paper()
    })
    .unwrap();
    let jumps = |n: usize| {
        let params = StiffnessParams {
            slices: 1,
            samples_per_revolution: n,
            ..StiffnessParams::default()
        };
        let model = CoupledModel::new(&pair, &params, &CoupledParams::default()).unwrap();
        let r = model.compute(1471.0).unwrap();
        let k = &r.secant.values;
        let p = &r.secant.pairs_in_contact;
        let mut worst: f64 = 0.0;
        for i in 1..k.len() {
            if p[i] == p[i - 1] && p[i] == p[(i + 1) % k.len()] && p[i] == p[i.saturating_sub(2)] {
                worst = worst.max((k[i] - k[i - 1]).abs() / k[i]);
            }
        }
        worst
    };
    let (a, b) = (jumps(3600), jumps(7200));
    assert!(a < 3e-3 && b < 0.6 * a, "{a:e} {b:e}");
}

/// The 2-D coupled section against the committed FE study (fe.csv at the
/// scenario's torque, low_load_fe.csv at a quarter of it), zone by zone.
/// Bounds: the errors measured with this model (README of
/// docs/validation/coupled), so a change of either the model or the data
/// shows; and the coupled model is closer to FE than the paper model in
/// every zone where the theoretical contact holds. The load dependence
/// (low over high load stiffness) is compared with FE's at the two low-load
/// positions.
#[test]
fn coupled_section_against_fe() {
    let (pair, model) = seed_coupled();
    let rows = fe_rows("fe.csv");
    let mut double = Vec::new();
    let mut single = Vec::new();
    let mut paper_double = Vec::new();
    let mut paper_single = Vec::new();
    for (i, &(a, np, t, k_fe, k_pe)) in rows.iter().enumerate() {
        // Positions 8 and 19: FE shows load-extended contact of a second
        // pair outside the theoretical path, which the paper model has not;
        // the coupled model's tip corners there: tests/stiffness_corner.rs.
        if i == 8 || i == 19 {
            continue;
        }
        let (k, _) = fe_equivalent(&model, &pair, a, t);
        let e = 100.0 * (k - k_fe) / k_fe;
        let ep = 100.0 * (k_pe - k_fe) / k_fe;
        if np == 2 {
            double.push(e);
            paper_double.push(ep);
        } else {
            single.push(e);
            paper_single.push(ep);
        }
    }
    let mean_abs = |v: &[f64]| v.iter().map(|e| e.abs()).sum::<f64>() / v.len() as f64;
    let max_abs = |v: &[f64]| v.iter().fold(0.0f64, |m, e| m.max(e.abs()));
    println!(
        "seed section: double mean {:.2}% max {:.2}%, single mean {:.2}% max {:.2}%",
        mean_abs(&double),
        max_abs(&double),
        mean_abs(&single),
        max_abs(&single)
    );
    // Issue 10's targets in both zones: 2 % mean, 4 % max. Measured: double
    // 0.34 % / 0.86 %, single 0.20 % / 0.38 % (before the beams stopped at
    // the load line's centre-line crossing: 5.9 % / 6.1 % and 8.6 % / 8.7 %).
    assert!(
        max_abs(&double) < 1.5 && mean_abs(&double) < 0.6,
        "{double:?}"
    );
    assert!(
        max_abs(&single) < 1.0 && mean_abs(&single) < 0.5,
        "{single:?}"
    );
    assert!(max_abs(&double) < max_abs(&paper_double) / 20.0);
    assert!(max_abs(&single) < mean_abs(&paper_single) / 10.0);
    assert_eq!(paper_single.len(), single.len());
    // Load dependence against FE: k(low) / k(high) at 0 and 6.21 deg.
    let low = fe_rows("low_load_fe.csv");
    for (a, _, t, k_fe_lo, _) in low {
        let (_, _, t_hi, k_fe_hi, _) = *rows.iter().find(|r| (r.0 - a).abs() < 1e-6).unwrap();
        let (k_lo, _) = fe_equivalent(&model, &pair, a, t);
        let (k_hi, _) = fe_equivalent(&model, &pair, a, t_hi);
        let (rm, rf) = (k_lo / k_hi, k_fe_lo / k_fe_hi);
        assert!((rm - rf).abs() < 0.015, "angle {a}: model {rm} FE {rf}");
    }
}

/// Faults through the coupled model: no faults gives the healthy coupled
/// result exactly; a root crack on pinion tooth 0 lowers K only while that
/// tooth is in contact, and moves load to the other pair there.
#[test]
fn faults_work_with_the_coupled_model() {
    use geardyn::faults::{Crack, CrackProfile, Fault, FaultedMesh};
    let (pair, model) = seed_coupled();
    let healthy = model.compute(1471.0).unwrap();
    let none = FaultedMesh::new(&pair, model.mesh(), &[]).unwrap();
    let same = none.compute_coupled(&model, 1471.0).unwrap();
    assert_eq!(same.secant.values, healthy.secant.values);
    let crack = Fault::Crack(Crack {
        reference: Default::default(),
        gear: Which::Pinion,
        tooth: 0,
        angle: std::f64::consts::PI / 3.0,
        profile: CrackProfile::NonThrough {
            q0: 4e-3,
            length: 70e-3,
        },
    });
    let f = FaultedMesh::new(&pair, model.mesh(), &[crack]).unwrap();
    let cracked = f.compute_coupled(&model, 1471.0).unwrap();
    let t0 = healthy.tooth_share(0);
    let mut lowered = 0;
    for (i, &share) in t0.iter().enumerate() {
        let (h, c) = (healthy.secant.values[i], cracked.secant.values[i]);
        if share == 0.0 {
            assert!((c - h).abs() < 1e-12 * h, "sample {i}");
        } else {
            assert!(c <= h * (1.0 + 1e-9), "sample {i}: {c:e} > {h:e}");
            if c < h * (1.0 - 1e-4) {
                lowered += 1;
            }
        }
    }
    assert!(lowered > 10);
}

/// The helical pair (8 slices, clipped rule): the contact lines grow and
/// shrink continuously, and so does the coupled K, also where a pair enters
/// or leaves (a slice cut by an end of the path couples to its neighbours
/// by its resultant, so a nearly unloaded sliver cannot move K): the
/// largest change between neighbouring samples halves with the step.
#[test]
fn helical_stiffness_is_continuous_everywhere() {
    let pair = GearPair::seed_paper();
    let jump = |n: usize| {
        let params = StiffnessParams {
            samples_per_revolution: n,
            ..StiffnessParams::default()
        };
        let model = CoupledModel::new(&pair, &params, &CoupledParams::default()).unwrap();
        let k = model.compute(1471.0).unwrap().secant.values;
        (0..k.len())
            .map(|i| (k[(i + 1) % k.len()] - k[i]).abs() / k[i])
            .fold(0.0f64, f64::max)
    };
    let (a, b) = (jump(3600), jump(7200));
    assert!(a < 3e-3 && b < 0.6 * a, "{a:e} {b:e}");
}

/// Load shares in double contact against the FE (flank forces of the two
/// loaded pairs, `docs/validation/coupled/fe_load_shares.csv`, 1.4 mm mesh,
/// at 0 and 3.10 deg under the FE's torque): within 0.02 (measured 0.011
/// and 0.008).
#[test]
fn load_shares_against_fe() {
    let (pair, model) = seed_coupled();
    let path = format!(
        "{}/../../docs/validation/coupled/fe_load_shares.csv",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(path).unwrap();
    let mut n = 0;
    for l in text.lines().skip(1) {
        let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
        let (_, shares) = fe_equivalent(&model, &pair, v[0], v[1]);
        assert_eq!(shares.len(), 2);
        assert!(
            (shares[0] - v[2]).abs() < 0.02,
            "{} deg: {shares:?} vs {}",
            v[0],
            v[2]
        );
        assert!((shares[1] - v[3]).abs() < 0.02);
        n += 1;
    }
    assert_eq!(n, 2);
}

/// Each tooth pair's share of the load over the mesh cycle against the FE's
/// contact forces (`geardyn fe-check` writes `pair_forces.csv`: CalculiX's
/// `*CONTACT PRINT` / `CF`, the contact pressure integrated over each pinion
/// flank, whose moments about the pinion centre add up to the hub torque).
/// The FE share of a pair is the torque it carries over the hub torque,
/// which is the model's share of the load along the line of action (for a
/// tip corner `lambda F_c` over the total, [`PairLoad::extended`]). Folders
/// of `docs/validation/coupled/pair_forces`: the seed pair (positions 0-9
/// and 18-19 of 20, 1.0 mm mesh, as `fe2d`: the double zone and the ends of
/// the single zone, where the tip corners touch; in between one pair
/// carries everything), the 20 deg spur pair at 400 and 100 N m (8
/// positions each, 1.2 mm), and the seed pair's corner positions with the
/// corners refined (`corner/refined`: 0.1 and 0.05 mm contact size, and the
/// default mesh). At both load steps: the FE's `T_hi`, and its lower step
/// (half the hub angle) against the model at half the approach. Issue 10
/// asks for shares within 0.02. Pairs on the path
/// are matched by roll distance; the tip corners outside the path by their
/// summed share (the model has at most one per position).
#[test]
fn pair_shares_against_fe_contact_forces() {
    let seed = GearPair::seed_paper();
    let spur = spur20();
    let params = CoupledParams::default();
    let seed_model = CoupledModel::new(&seed, &section_params(), &params).unwrap();
    let spur_model = CoupledModel::new(&spur, &section_params(), &params).unwrap();
    let dir = format!(
        "{}/../../docs/validation/coupled/pair_forces",
        env!("CARGO_MANIFEST_DIR")
    );
    let mut worst = Vec::new();
    for (name, pair, model) in [
        ("seed_p00_09", &seed, &seed_model),
        ("seed_p18_19", &seed, &seed_model),
        ("spur20", &spur, &spur_model),
        ("spur20_low_load", &spur, &spur_model),
        ("corner_p32", &seed, &seed_model),
        ("corner_p33", &seed, &seed_model),
        ("corner_p76", &seed, &seed_model),
        ("corner_p32_c05", &seed, &seed_model),
        ("corner_p76_c05", &seed, &seed_model),
        ("corner_p32_unref", &seed, &seed_model),
        ("corner_p76_unref", &seed, &seed_model),
    ] {
        let rb1 = pair.pinion.base_radius;
        let text = std::fs::read_to_string(format!("{dir}/{name}/pair_forces.csv")).unwrap();
        let head: Vec<&str> = text.lines().next().unwrap().split(',').collect();
        let col = |h: &str| head.iter().position(|c| *c == h).unwrap();
        let (angle, roll, on_path) = (
            col("pinion_angle_deg"),
            col("roll_distance_mm"),
            col("on_path"),
        );
        let rows: Vec<Vec<&str>> = text
            .lines()
            .skip(1)
            .map(|l| l.split(',').collect())
            .collect();
        let positions = fe_rows(&format!("coupled/pair_forces/{name}/fe.csv"));
        let (mut path_max, mut corner_max, mut corners) = (0.0f64, 0.0f64, 0);
        for ((a, _, t, _, _), step) in positions
            .into_iter()
            .flat_map(|p| [(p, "high"), (p, "low")])
        {
            let at: Vec<&Vec<&str>> = rows
                .iter()
                .filter(|r| (r[angle].parse::<f64>().unwrap() - a).abs() < 1e-6)
                .collect();
            assert!(!at.is_empty(), "{name} {a}: no pair forces");
            let torque = col(if step == "high" {
                "torque_high_nm"
            } else {
                "torque_low_nm"
            });
            let total: f64 = at.iter().map(|r| r[torque].parse::<f64>().unwrap()).sum();
            let theta = a.to_radians();
            let rolls = model.section_rolls(theta);
            let hi = model.solve_section(&rolls, Some(t / rb1), 0.0).unwrap();
            let r = if step == "high" {
                // The contact forces balance the hub torque.
                assert!((total / t - 1.0).abs() < 2e-3, "{name} {a}: {total} {t}");
                hi
            } else {
                // The FE's lower step turns the pinion hub by half the
                // angle: half the approach.
                model
                    .solve_section(&rolls, None, 0.5 * hi.approach)
                    .unwrap()
            };
            let path: Vec<_> = r.pairs.iter().filter(|p| !p.extended).collect();
            assert_eq!(path.len(), rolls.len());
            let mut fe_corner = 0.0;
            for row in &at {
                let share = row[torque].parse::<f64>().unwrap() / total;
                if row[on_path] == "true" {
                    let s = row[roll].parse::<f64>().unwrap() * 1e-3;
                    let k = rolls.iter().position(|q| (q.1 - s).abs() < 1e-6).unwrap();
                    let d = path[k].share - share;
                    println!("{name} {a:8.4} deg {step}: path pair at {:6.2} mm, FE {share:.4}, model {:.4}, {d:+.4}", s * 1e3, path[k].share);
                    path_max = path_max.max(d.abs());
                } else {
                    fe_corner += share;
                }
            }
            let model_corner: f64 = r.pairs.iter().filter(|p| p.extended).map(|p| p.share).sum();
            if fe_corner > 1e-3 || model_corner > 0.0 {
                let d = model_corner - fe_corner;
                println!("{name} {a:8.4} deg {step}: tip corner, FE {fe_corner:.4}, model {model_corner:.4}, {d:+.4}");
                corner_max = corner_max.max(d.abs());
                corners += 1;
            }
        }
        println!("{name}: largest difference of the shares, path pairs {path_max:.4}, tip corners {corner_max:.4} ({corners} positions)");
        worst.push((name, path_max, corner_max));
    }
    for (name, path_max, corner_max) in worst {
        assert!(
            path_max < 0.02 && corner_max < 0.02,
            "{name}: {path_max} {corner_max}"
        );
    }
}

/// The coupled model on the second pair against its own FE study
/// (`docs/validation/coupled/spur20/fe.csv`, 8 positions, 1.2 mm mesh, the
/// same fe-check pipeline): the errors by zone, measured, as bounds; and
/// the coupled model closer to FE than the paper model in the double zone.
#[test]
fn coupled_on_a_second_pair_against_fe() {
    let pair = spur20();
    assert!(pair.pinion.root_radius < pair.pinion.base_radius);
    let model = CoupledModel::new(&pair, &section_params(), &CoupledParams::default()).unwrap();
    let mut double = Vec::new();
    let mut single = Vec::new();
    let mut paper = Vec::new();
    for (a, np, t, k_fe, k_pe) in fe_rows("coupled/spur20/fe.csv") {
        let (k, shares) = fe_equivalent(&model, &pair, a, t);
        let e = 100.0 * (k - k_fe) / k_fe;
        println!(
            "spur20 {a:7.4} {np} T {t:6.1} fe {k_fe:.4e} paper {:+6.2}% coupled {k:.4e} {e:+6.2}% shares {shares:?}",
            100.0 * (k_pe - k_fe) / k_fe
        );
        paper.push((np, 100.0 * (k_pe - k_fe) / k_fe));
        if np == 2 {
            double.push(e);
        } else {
            single.push(e);
        }
    }
    let max_abs = |v: &[f64]| v.iter().fold(0.0f64, |m, e| m.max(e.abs()));
    let mean_abs = |v: &[f64]| v.iter().map(|e| e.abs()).sum::<f64>() / v.len() as f64;
    let paper_double: Vec<f64> = paper.iter().filter(|p| p.0 == 2).map(|p| p.1).collect();
    assert!(max_abs(&double) < max_abs(&paper_double) / 3.0);
    assert!(single.len() == 2 && double.len() == 6);
    // Issue 10's targets, 2 % mean and 4 % max. Measured: double +0.18 to
    // +1.51 % (mean abs 0.68 %), single -0.25 and -0.22 % (before the beams
    // stopped at the centre-line crossing: -2.4 to -3.7 %, -5.6 and -5.7 %).
    assert!(
        max_abs(&double) < 2.0 && mean_abs(&double) < 1.0,
        "{double:?}"
    );
    assert!(max_abs(&single) < 0.6, "{single:?}");
    // Load shares against the FE's flank forces (measured 0.007 and 0.003).
    let path = format!(
        "{}/../../docs/validation/coupled/spur20/fe_load_shares.csv",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(path).unwrap();
    for l in text.lines().skip(1) {
        let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
        let (_, shares) = fe_equivalent(&model, &pair, v[0], v[1]);
        assert!(
            (shares[0] - v[2]).abs() < 0.02,
            "{} deg: {shares:?} vs {}",
            v[0],
            v[2]
        );
    }
}

/// The helical coupled model against the committed 3-D FE study
/// (`docs/validation/fe3d/fe.csv`: six positions over a mesh period, 2 and
/// 3 pairs in contact), with the FE's own definition of k (load steps at
/// `T_hi` and at half its approach) and no axial correction (the FE
/// measures along the transverse line of action). Without the bodies'
/// bending ([`slices_only`]): the slices carry their cross terms within their
/// own transverse section only; nothing couples them along the face width
/// (the model of sessions 2-4; `body_bending_against_3d_fe` has the bending). Bounds: the errors measured (README of
/// docs/validation/coupled), so that a change of the model or the data
/// shows; the coupled model closer to FE than the paper model at every
/// position; and 8 -> 16 slices changes k by less than 0.2 %.
#[test]
fn coupled_helical_against_3d_fe() {
    let pair = GearPair::seed_paper();
    let rb1 = pair.pinion.base_radius;
    let rows = fe_rows("fe3d/fe.csv");
    let mut ks = Vec::new();
    for slices in [8usize, 16] {
        let params = StiffnessParams {
            slices,
            axial_correction: false,
            ..StiffnessParams::default()
        };
        let model = CoupledModel::new(&pair, &params, &slices_only()).unwrap();
        let paper = MeshModel::new(&pair, &params).unwrap();
        let mut errors = Vec::new();
        for &(a, np, t, k_fe, _) in &rows {
            let theta = a.to_radians();
            let k = model.two_step_stiffness(theta, t / rb1, false).unwrap();
            let kp = paper.stiffness_at(theta);
            let (e, ep) = (100.0 * (k - k_fe) / k_fe, 100.0 * (kp - k_fe) / k_fe);
            println!(
                "3d slices {slices} {a:7.3} deg, {np} pairs: fe {k_fe:.4e} paper {kp:.4e} {ep:+6.2}% coupled {k:.4e} {e:+6.2}%"
            );
            assert!(e.abs() < ep.abs(), "{a}: coupled {e} paper {ep}");
            errors.push(e);
            ks.push(k);
        }
        let mean = errors.iter().map(|e| e.abs()).sum::<f64>() / errors.len() as f64;
        let max = errors.iter().fold(0.0f64, |m, e| m.max(e.abs()));
        println!("3d slices {slices}: coupled mean abs {mean:.2}% max abs {max:.2}%");
        // Measured: 8 slices 14.3 % mean, 15.1 % max, all positive: the
        // slices, each within 1 % of the 2-D FE as a transverse section,
        // are stiffer than the 3-D solid (a face-width effect they do not
        // have; README of docs/validation/coupled). History: 8.57 % / 9.45 %
        // with the contact converted by cos(beta_b) and the beams to the
        // contact point, 6.04 % / 6.93 % with 1 / cos(beta_b).
        assert!(errors.iter().all(|&e| e > 0.0), "{errors:?}");
        assert!(mean > 13.0 && mean < 15.5 && max < 16.0, "{mean} {max}");
    }
    let n = rows.len();
    for i in 0..n {
        let d = (ks[n + i] - ks[i]).abs() / ks[i];
        assert!(d < 2e-3, "position {i}: 8 -> 16 slices changes k by {d:e}");
    }
    // With the paper's axial correction K = k cos^2(beta_b) (the scenario's
    // default setting), which is not a conversion of this quantity but is
    // of the size of the face-width effect here.
    let params = StiffnessParams::default();
    assert!(params.axial_correction && params.slices == 8);
    let model = CoupledModel::new(&pair, &params, &slices_only()).unwrap();
    let cos2 = pair.base_helix_angle.cos().powi(2);
    let mut errors = Vec::new();
    for (i, &(a, _, t, k_fe, _)) in rows.iter().enumerate() {
        let k = model
            .two_step_stiffness(a.to_radians(), t / rb1, false)
            .unwrap();
        // The correction multiplies the transverse result and nothing else.
        assert!((k / (ks[i] * cos2) - 1.0).abs() < 1e-9, "{k} {}", ks[i]);
        errors.push(100.0 * (k - k_fe) / k_fe);
    }
    let mean = errors.iter().map(|e| e.abs()).sum::<f64>() / n as f64;
    println!("3d with cos^2 beta_b: {errors:?}, mean abs {mean:.2}%");
    // Measured: +2.3 to +4.3 %, mean 3.49 % (against a 3-D FE that is about
    // 6.5 % too stiff by its own spur check, docs/validation/fe3d).
    assert!(errors.iter().all(|&e| e > 0.0 && e < 5.0), "{errors:?}");
    assert!(mean > 3.0 && mean < 4.0, "{mean}");
}

/// The second pair lightly loaded: its FE study at a quarter of the torque
/// (`docs/validation/coupled/spur20/low_load_fe.csv`, 100 N m, the same
/// pipeline and mesh), zone by zone, and the load dependence
/// `k(low) / k(high)` position by position against the FE's.
#[test]
fn coupled_on_a_second_pair_lightly_loaded() {
    let pair = spur20();
    let model = CoupledModel::new(&pair, &section_params(), &CoupledParams::default()).unwrap();
    let high = fe_rows("coupled/spur20/fe.csv");
    let low = fe_rows("coupled/spur20/low_load_fe.csv");
    assert_eq!(high.len(), low.len());
    let mut double = Vec::new();
    let mut single = Vec::new();
    for (h, l) in high.iter().zip(&low) {
        let (a, np, t, k_fe, k_pe) = *l;
        assert_eq!(a, h.0);
        let (k, _) = fe_equivalent(&model, &pair, a, t);
        let (k_hi, _) = fe_equivalent(&model, &pair, h.0, h.2);
        let e = 100.0 * (k - k_fe) / k_fe;
        let ep = 100.0 * (k_pe - k_fe) / k_fe;
        let (dep_fe, dep) = (k_fe / h.3, k / k_hi);
        println!(
            "spur20 low {a:7.4} {np} T {t:6.1} fe {k_fe:.4e} paper {ep:+6.2}% coupled {k:.4e} {e:+6.2}% load dependence fe {dep_fe:.4} coupled {dep:.4}"
        );
        assert!(e.abs() < ep.abs() / 2.5, "{a}: coupled {e} paper {ep}");
        // Measured: within 0.019 at every position (FE 0.932-0.980).
        assert!((dep - dep_fe).abs() < 0.025, "{a}: {dep} vs {dep_fe}");
        if np == 2 {
            double.push(e)
        } else {
            single.push(e)
        }
    }
    let max_abs = |v: &[f64]| v.iter().fold(0.0f64, |m, e| m.max(e.abs()));
    let mean_abs = |v: &[f64]| v.iter().map(|e| e.abs()).sum::<f64>() / v.len() as f64;
    println!(
        "spur20 low: double mean {:.2}% max {:.2}%, single mean {:.2}% max {:.2}%",
        mean_abs(&double),
        max_abs(&double),
        mean_abs(&single),
        max_abs(&single)
    );
    // Issue 10's targets, 2 % mean and 4 % max. Measured: double -1.08 to
    // +0.33 % (mean abs 0.73 %), single +1.50 and -0.45 % (before the beams
    // stopped at the centre-line crossing: -3.4 to -4.8 %, -3.7 and -5.6 %).
    assert!(double.len() == 6 && single.len() == 2);
    assert!(
        max_abs(&double) < 1.5 && mean_abs(&double) < 1.0,
        "{double:?}"
    );
    assert!(
        max_abs(&single) < 2.0 && mean_abs(&single) < 1.2,
        "{single:?}"
    );
}

/// The section's pairs from the coupled model agree with the FE module's
/// own kinematics (`fe::mesh_position`, written independently for the FE
/// decks) at 50 angles over two mesh periods: the same roll distances of
/// the pairs in contact.
#[test]
fn section_rolls_match_the_fe_kinematics() {
    let (pair, model) = seed_coupled();
    let period = 2.0 * std::f64::consts::PI / pair.pinion.teeth as f64;
    for i in 0..50 {
        let theta = 2.0 * period * i as f64 / 50.0 + 1e-9;
        let mut a: Vec<f64> = model.section_rolls(theta).iter().map(|r| r.1).collect();
        let mut b: Vec<f64> = geardyn::fe::mesh_position(&pair, theta)
            .pairs
            .iter()
            .filter(|p| p.in_contact)
            .map(|p| p.roll_distance)
            .collect();
        a.sort_by(f64::total_cmp);
        b.sort_by(f64::total_cmp);
        assert_eq!(a.len(), b.len(), "theta {theta}: {a:?} vs {b:?}");
        for (x, y) in a.iter().zip(&b) {
            assert!((x - y).abs() < 1e-12, "theta {theta}: {a:?} vs {b:?}");
        }
    }
}

/// The transverse section is one spur pair over the whole face width, so
/// its stiffness cannot depend on how many slices the helical model it is
/// built on has, nor on that model's axial correction (regression: the
/// section once divided its cross terms by the helical slice width).
#[test]
fn section_does_not_depend_on_the_helical_slices() {
    let pair = GearPair::seed_paper();
    let load = 1056.7 / pair.pinion.base_radius;
    let k = |slices: usize, axial_correction: bool| {
        let params = StiffnessParams {
            slices,
            axial_correction,
            ..StiffnessParams::default()
        };
        let m = CoupledModel::new(&pair, &params, &CoupledParams::default()).unwrap();
        [0.0, 0.03, 0.09].map(|t| m.two_step_stiffness(t, load, true).unwrap())
    };
    let one = k(1, false);
    for (s, a) in [(8, true), (8, false), (16, true)] {
        let other = k(s, a);
        for (x, y) in one.iter().zip(&other) {
            assert!((x - y).abs() < 1e-12 * x, "{s} slices, {a}: {x} vs {y}");
        }
    }
}
/// One probe row of `fe-check --probe` (`posNN_probes.csv`).
#[derive(Debug, Clone)]
struct Probe {
    tooth: i32,
    pinion: bool,
    root: bool,
    /// Depth along the load line, or arc length on the root arc [m].
    a: f64,
    /// Centre-line depth, or the root arc's half length [m].
    b: f64,
    x: [f64; 2],
    du: [f64; 2],
    load_increment: f64,
    approach: f64,
    face_width: f64,
    compliance: f64,
}

fn probe_rows(dir: &str, pos: usize) -> Vec<Probe> {
    let path = format!(
        "{}/../../docs/validation/coupled/fe_probe/{dir}/pos{pos:02}_probes.csv",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| head.iter().position(|h| *h == n).unwrap();
    lines
        .map(|l| {
            let v: Vec<&str> = l.split(',').collect();
            let f = |n: &str| v[col(n)].parse::<f64>().unwrap();
            Probe {
                tooth: v[col("pinion_tooth")].parse().unwrap(),
                pinion: v[col("body")] == "pinion",
                root: v[col("kind")] == "root_arc",
                a: f("depth_mm") * 1e-3,
                b: f("centre_depth_mm") * 1e-3,
                x: [f("x_mm") * 1e-3, f("y_mm") * 1e-3],
                du: [f("ux_hi_m") - f("ux_lo_m"), f("uy_hi_m") - f("uy_lo_m")],
                load_increment: f("load_increment_n"),
                approach: f("approach_m"),
                face_width: f("face_width_m"),
                compliance: f("compliance_m2_per_n"),
            }
        })
        .collect()
}

/// The FE decomposition of one tooth of a pair in contact, per unit width
/// and unit load increment of the whole mesh [m^2/N].
#[derive(Debug, Clone)]
struct ToothSplit {
    /// Depth of the centre line on the load line [m].
    h: f64,
    /// Flank point at the contact centre.
    surface: f64,
    /// Centre-line point (structural part).
    centre: f64,
    /// Body part: the root arc's rigid motion (work-conjugate averages,
    /// as the coupled model's body) seen at the centre-line point.
    body: f64,
    /// Profile (depth, compliance) along the load line.
    profile: Vec<(f64, f64)>,
}

/// Decomposes the probes of one tooth (`pinion`, pair `tooth`) from the raw
/// displacement increments: the pinion's rigid hub rotation
/// `dtheta ez x r` (`dtheta = approach / r_b1`) is removed from every
/// displacement; elastic displacements are taken towards the tooth's own
/// body along the line of action `u` (`-u` for the pinion, `+u` for the
/// gear), times `b / dF`. Body part: translation `t` = mean of the root
/// arc's displacements, rotation `omega = -(12 / S^3) int s (du . e_y) ds`
/// (the conjugates of the coupled model's uniform and linear root
/// tractions, `GearBody`), at the centre-line point P:
/// `n . (t + omega ez x (P - R_0))`, R_0 the root centre on the centre line.
fn tooth_split(pair: &GearPair, rows: &[Probe], tooth: i32, pinion: bool) -> ToothSplit {
    let awt = pair.working_pressure_angle;
    let u = [-awt.cos(), awt.sin()];
    let sign = if pinion { -1.0 } else { 1.0 };
    let rows: Vec<&Probe> = rows
        .iter()
        .filter(|r| r.tooth == tooth && r.pinion == pinion)
        .collect();
    let r0 = rows[0];
    let rb1 = pair.pinion.base_radius;
    let dtheta = if pinion { r0.approach / rb1 } else { 0.0 };
    let scale = r0.face_width / r0.load_increment;
    let elastic = |p: &Probe| [p.du[0] + dtheta * p.x[1], p.du[1] - dtheta * p.x[0]];
    let along = |v: [f64; 2]| sign * (v[0] * u[0] + v[1] * u[1]) * scale;
    let line: Vec<&&Probe> = rows.iter().filter(|r| !r.root).collect();
    let h = line[0].b;
    let profile: Vec<(f64, f64)> = line.iter().map(|p| (p.a, along(elastic(p)))).collect();
    // Independent of the CSV's own compliance column: recomputed here.
    for (p, (_, c)) in line.iter().zip(&profile) {
        assert!(
            (c - p.compliance).abs() < 1e-4 * c.abs() + 1e-16,
            "{c} {}",
            p.compliance
        );
    }
    let surface = profile[0].1;
    let pc = line.iter().find(|p| (p.a - h).abs() < 1e-9).unwrap();
    let centre = along(elastic(pc));
    let centre_xy = if pinion {
        [0.0, 0.0]
    } else {
        [0.0, pair.center_distance]
    };
    let geo = pair.gear_geometry(if pinion { Which::Pinion } else { Which::Gear });
    let d = [pc.x[0] - centre_xy[0], pc.x[1] - centre_xy[1]];
    let len = d[0].hypot(d[1]);
    let ey = [d[0] / len, d[1] / len];
    let root_c = [
        centre_xy[0] + geo.root_radius * ey[0],
        centre_xy[1] + geo.root_radius * ey[1],
    ];
    let root: Vec<&&Probe> = rows.iter().filter(|r| r.root).collect();
    let n = root.len() as f64;
    let half = root[0].b;
    let (mut t, mut m) = ([0.0; 2], 0.0);
    for p in &root {
        let v = elastic(p);
        t[0] += v[0] / n;
        t[1] += v[1] / n;
        // Midpoint rule: ds = S / n, S = 2 half.
        m += p.a * (v[0] * ey[0] + v[1] * ey[1]) * (2.0 * half / n);
    }
    let omega = -12.0 / (2.0 * half).powi(3) * m;
    let rel = [pc.x[0] - root_c[0], pc.x[1] - root_c[1]];
    let body = along([t[0] - omega * rel[1], t[1] + omega * rel[0]]);
    ToothSplit {
        h,
        surface,
        centre,
        body,
        profile,
    }
}

/// The coupled model's terms for one tooth at roll distance `s` (pinion
/// SAP) per unit width [m^2/N]: beams in plane strain (its table, load at
/// the contact point c), body self term, the model's centre-line depth h;
/// and the part of the beams between the centre-line point P and c: the
/// plane-strain cantilever compliance (`cantilever_compliance` on the
/// exact half thickness, 20 Gauss points per piece) with the load at c
/// less that with the load at P = (0, y_c - x_c tan alpha_1) on the same
/// line of action (same moments below P; beam theory's displacement of P
/// along the load).
fn model_tooth(
    pair: &GearPair,
    model: &CoupledModel,
    s: f64,
    pinion: bool,
) -> (f64, f64, f64, f64) {
    let m = &pair.spec.material;
    let nu2 = m.poisson_ratio.powi(2);
    let g = pair.path_of_contact;
    let n = model.mesh().params().table_intervals as f64;
    let u = s / g * n;
    let (c, body, which) = if pinion {
        let t = model.mesh().pinion_table();
        (
            t.components_at(t.rho_start() + s),
            model.body_compliance(Which::Pinion, u, u, 0).unwrap(),
            Which::Pinion,
        )
    } else {
        let t = model.mesh().gear_table();
        (
            t.components_at(t.rho_start() + (g - s)),
            model.body_compliance(Which::Gear, n - u, n - u, 0).unwrap(),
            Which::Gear,
        )
    };
    let beam = (c.bending + c.axial) * (1.0 - nu2) + c.shear;
    // The model's depth h = x / cos(alpha_1) at the contact radius.
    let prof = geardyn::profile::ToothProfile::new(pair, which);
    let rho_sap1 = (pair.pinion.sap_radius.powi(2) - pair.pinion.base_radius.powi(2)).sqrt();
    let rho = if pinion {
        rho_sap1 + s
    } else {
        pair.line_of_action - rho_sap1 - s
    };
    let r = prof.base_radius.hypot(rho);
    let (x, _) = prof.involute_point(r);
    let angle = (prof.base_radius / r).acos() - prof.involute_half_angle(r);
    let (_, y) = prof.involute_point(r);
    let rule = GaussLegendre::new(20).unwrap();
    let cant = |load: LoadPoint| {
        let c = cantilever_compliance(
            |yy| Section::symmetric(prof.half_thickness(yy)),
            prof.y_root(),
            &[prof.y_form()],
            &load,
            m,
            &rule,
        )
        .unwrap();
        (c.bending + c.axial) * (1.0 - nu2) + c.shear
    };
    let at_c = cant(LoadPoint {
        height: y,
        offset: x.abs(),
        angle,
    });
    let at_p = cant(LoadPoint {
        height: y - x.abs() * angle.tan(),
        offset: 0.0,
        angle,
    });
    (beam, body, x.abs() / angle.cos(), at_c - at_p)
}

/// Incremental (hi - lo) local approach per unit width of one body, as the
/// FE measures it: `(q_hi f(d, b_hi) - q_lo f(d, b_lo)) / (q_hi - q_lo)`,
/// `f` = [`depth_approach`], `b(q)` the Hertz half width.
fn model_local(contact: &LineContact, d: f64, q_hi: f64, q_lo: f64, pair: &GearPair) -> f64 {
    let m = &pair.spec.material;
    let f = |q: f64| q * depth_approach(d, contact.half_width(q, m), m);
    (f(q_hi) - f(q_lo)) / (q_hi - q_lo)
}

/// FE decomposition of the single pair at 6.21 deg (docs/validation/coupled,
/// "FE decomposition"): per gear the centre-line (structural) and local
/// (surface minus centre line) compliances, the body part from the root
/// arc, against the coupled model's beams, body self term and finite-depth
/// contact. Checks: the two surfaces' displacements add up to the FE
/// approach `r_b1 dtheta` (the penalty's overclosure only); the local part
/// changes little between the two finest meshes; the model's h equals the
/// FE geometry's; then the findings against the model.
#[test]
fn coupled_terms_against_fe_decomposition() {
    let (pair, model) = seed_coupled();
    let rb1 = pair.pinion.base_radius;
    let meshes = ["m14_c020", "m14_c005", "m10_c0035"];
    let mut splits = Vec::new();
    for dir in meshes {
        let rows = probe_rows(dir, 1);
        let p = tooth_split(&pair, &rows, 0, true);
        let g = tooth_split(&pair, &rows, 0, false);
        let approach = rows[0].approach * rows[0].face_width / rows[0].load_increment;
        let sum = p.surface + g.surface;
        println!(
            "{dir}: surfaces {:.4e} + {:.4e} = {sum:.4e}, FE approach {approach:.4e} ({:+.3} %)",
            p.surface,
            g.surface,
            100.0 * (sum / approach - 1.0)
        );
        assert!((sum / approach - 1.0).abs() < 2e-3, "{dir}");
        splits.push((rows, p, g));
    }
    // Convergence of the local part (surface - centre line) between the two finest meshes.
    let local = |s: &ToothSplit| s.surface - s.centre;
    for k in 0..2 {
        let pick = |i: usize| if k == 0 { &splits[i].1 } else { &splits[i].2 };
        let (a, b) = (local(pick(1)), local(pick(2)));
        println!(
            "{}: local {:.4e} (coarse contact) {a:.4e} {b:.4e} ({:+.2} %), centre {:.4e} {:.4e} {:.4e}",
            if k == 0 { "pinion" } else { "gear" },
            local(pick(0)),
            100.0 * (b / a - 1.0),
            pick(0).centre,
            pick(1).centre,
            pick(2).centre
        );
        assert!((b / a - 1.0).abs() < 0.02);
    }
    let (rows, p, g) = &splits[2];
    let theta = 6.206_896_551_724_138f64.to_radians();
    let s = rb1 * theta;
    let fe = fe_rows("coupled/fe_probe/m10_c0035/fe.csv");
    let t_hi = fe[1].2;
    let b = pair.common_face_width;
    let q_hi = t_hi / rb1 / b;
    let q_lo = q_hi - rows[0].load_increment / b;
    let rho_sap1 = (pair.pinion.sap_radius.powi(2) - rb1 * rb1).sqrt();
    let rho1 = rho_sap1 + s;
    let rho2 = pair.line_of_action - rho1;
    let mut totals = [0.0; 5];
    println!("per unit width [1e-12 m^2/N]   | FE centre | FE body | FE tooth | model beams+body | model body | model beams | FE local | model local");
    for (split, pinion) in [(p, true), (g, false)] {
        let (beam, body, h_model, upper) = model_tooth(&pair, &model, s, pinion);
        println!(
            "  beams between P and c: {:.3}, beams to P {:.3}",
            upper * 1e12,
            (beam - upper) * 1e12
        );
        assert!(
            (h_model - split.h).abs() < 2e-6,
            "h model {h_model} FE {}",
            split.h
        );
        let contact = LineContact {
            radius: rho1 * rho2 / (rho1 + rho2),
            depths: [split.h, split.h],
        };
        let ml = model_local(&contact, split.h, q_hi, q_lo, &pair);
        let fl = local(split);
        println!(
            "  Hertz half width at q_hi {:.3} mm",
            contact.half_width(q_hi, &pair.spec.material) * 1e3
        );
        println!(
            "{:7}                       | {:9.3} | {:7.3} | {:8.3} | {:16.3} | {:10.3} | {:11.3} | {:8.3} | {:11.3}",
            if pinion { "pinion" } else { "gear" },
            split.centre * 1e12,
            split.body * 1e12,
            (split.centre - split.body) * 1e12,
            (beam + body) * 1e12,
            body * 1e12,
            beam * 1e12,
            fl * 1e12,
            ml * 1e12
        );
        println!("  local profile (d mm: FE, model):");
        for &(d, c) in split.profile.iter().filter(|(d, _)| *d > 0.0) {
            if [0.1, 0.2, 0.5, 1.0, 2.0, 4.0]
                .iter()
                .any(|x| (d * 1e3 - x).abs() < 1e-9)
                || (d - split.h).abs() < 1e-9
            {
                println!(
                    "    {:6.3}: {:.3} {:.3}",
                    d * 1e3,
                    (split.surface - c) * 1e12,
                    model_local(&contact, d, q_hi, q_lo, &pair) * 1e12
                );
            }
        }
        totals[0] += split.centre;
        totals[1] += beam + body;
        totals[2] += fl;
        totals[3] += ml;
        totals[4] += upper;
        // Findings (README, "FE decomposition"): the body self term and the
        // finite-depth contact are close to FE; the beams to the contact
        // point are far too compliant, to the centre-line point P close.
        let fe_tooth = split.centre - split.body;
        assert!((body / split.body - 1.0).abs() < 0.05, "body");
        assert!((ml / fl - 1.0).abs() < 0.12, "contact");
        assert!(beam / fe_tooth > 1.4, "beams to c");
        assert!(((beam - upper) / fe_tooth - 1.0).abs() < 0.15, "beams to P");
    }
    let approach = rows[0].approach * rows[0].face_width / rows[0].load_increment;
    let model_c = totals[1] + totals[3];
    let model_p = model_c - totals[4];
    println!(
        "mesh compliance: FE {:.3}, model (beams to c) {:.3} ({:+.2} % in k), beams to P {:.3} ({:+.2} % in k)",
        approach * 1e12,
        model_c * 1e12,
        100.0 * (approach / model_c - 1.0),
        model_p * 1e12,
        100.0 * (approach / model_p - 1.0)
    );
    assert!((approach / model_p - 1.0).abs() < 0.02);
    assert!(approach / model_c - 1.0 < -0.06);
    println!(
        "both: FE structural {:.3}, model {:.3}; FE local {:.3}, model {:.3} [1e-12 m^2/N]",
        totals[0] * 1e12,
        totals[1] * 1e12,
        totals[2] * 1e12,
        totals[3] * 1e12
    );
}

/// FE decomposition in double contact (0 deg, pairs k0 at s = 0 and k1 at
/// s = p_bt): each tooth's centre-line compliance per unit width and unit
/// total load against the coupled model's prediction under the FE's own
/// load shares (`fe_load_shares.csv`): `s_i (beams_i + self_i) + s_j
/// cross_ij` (body cross term one pitch apart, `CoupledModel::body_compliance`),
/// with the beams to the contact point c (the model) and to the
/// centre-line point P; and the local part per unit load of the pair
/// (FE local / share) against the finite-depth contact at the pair's load.
#[test]
fn coupled_double_contact_against_fe_decomposition() {
    let (pair, model) = seed_coupled();
    let rb1 = pair.pinion.base_radius;
    let rows = probe_rows("m10_c0035", 0);
    let fe = fe_rows("coupled/fe_probe/m10_c0035/fe.csv");
    let t_hi = fe[0].2;
    let shares_text = std::fs::read_to_string(format!(
        "{}/../../docs/validation/coupled/fe_load_shares.csv",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    let v: Vec<f64> = shares_text
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .map(|x| x.parse().unwrap())
        .collect();
    assert!(v[0].abs() < 1e-9);
    let shares = [v[2], v[3]];
    let b = pair.common_face_width;
    let dfl = rows[0].load_increment;
    let g = pair.path_of_contact;
    let n = model.mesh().params().table_intervals as f64;
    let rho_sap1 = (pair.pinion.sap_radius.powi(2) - rb1 * rb1).sqrt();
    let roll = [0.0, pair.transverse_base_pitch];
    let mut approach_model = [0.0; 2];
    // 2x2 compliance matrices of the two pairs (per unit width): beams to c
    // (the model's) or to P, self and cross body terms, contact at the FE
    // shares' incremental value.
    let mut c_c = [[0.0; 2]; 2];
    let mut c_p = [[0.0; 2]; 2];
    println!("0 deg [1e-12 m^2/N per unit total load] | FE centre | model (beams to c) | model (beams to P) | FE local/share | model local");
    for k in 0..2usize {
        let j = 1 - k;
        let mut both = [0.0; 2];
        for pinion in [true, false] {
            let split = tooth_split(&pair, &rows, k as i32, pinion);
            let (beam, body, _, upper) = model_tooth(&pair, &model, roll[k], pinion);
            let (which, ui, uj) = if pinion {
                (Which::Pinion, roll[k] / g * n, roll[j] / g * n)
            } else {
                (Which::Gear, n - roll[k] / g * n, n - roll[j] / g * n)
            };
            // Mesh index of pair k is -k.
            let cross = model
                .body_compliance(which, ui, uj, j as i64 - k as i64)
                .unwrap();
            let m_c = shares[k] * (beam + body) + shares[j] * cross;
            let m_p = m_c - shares[k] * upper;
            let rho1 = rho_sap1 + roll[k];
            let rho2 = pair.line_of_action - rho1;
            let contact = LineContact {
                radius: rho1 * rho2 / (rho1 + rho2),
                depths: [split.h, split.h],
            };
            let q_hi = shares[k] * t_hi / rb1 / b;
            let q_lo = q_hi - shares[k] * dfl / b;
            let ml = model_local(&contact, split.h, q_hi, q_lo, &pair);
            let fl = (split.surface - split.centre) / shares[k];
            println!(
                "pair k{k} {:7}  h {:.3} mm | {:9.3} | {:18.3} | {:18.3} | {:14.3} | {:11.3}",
                if pinion { "pinion" } else { "gear" },
                split.h * 1e3,
                split.centre * 1e12,
                m_c * 1e12,
                m_p * 1e12,
                fl * 1e12,
                ml * 1e12
            );
            both[0] += split.surface;
            both[1] += m_c + shares[k] * ml;
            c_c[k][k] += beam + body + ml;
            c_p[k][k] += beam - upper + body + ml;
            c_c[k][j] += cross;
            c_p[k][j] += cross;
        }
        approach_model[k] = both[1];
        let approach = rows[0].approach * b / dfl;
        println!(
            "pair k{k}: surfaces sum {:.3}, FE approach {:.3} ({:+.3} %)",
            both[0] * 1e12,
            approach * 1e12,
            100.0 * (both[0] / approach - 1.0)
        );
        // Pair k0 touches at the gear's tip corner (s = 0): its contact
        // patch is not centred on the theoretical point.
        let tol = if k == 0 { 1e-2 } else { 3e-3 };
        assert!((both[0] / approach - 1.0).abs() < tol);
    }
    // Mesh compliance 1 / (1^T C^-1 1) and the shares C^-1 1 / (1^T C^-1 1).
    let solve = |c: &[[f64; 2]; 2]| {
        let det = c[0][0] * c[1][1] - c[0][1] * c[1][0];
        let x = [(c[1][1] - c[0][1]) / det, (c[0][0] - c[1][0]) / det];
        let s = x[0] + x[1];
        (1.0 / s, x[0] / s)
    };
    let fe_c = rows[0].approach * b / dfl;
    for (name, c) in [("beams to c", &c_c), ("beams to P", &c_p)] {
        let (comp, s0) = solve(c);
        println!(
            "0 deg, {name}: mesh compliance {:.3} against FE {:.3} ({:+.2} % in k), share k0 {s0:.3} (FE {:.3})",
            comp * 1e12,
            fe_c * 1e12,
            100.0 * (fe_c / comp - 1.0),
            shares[0]
        );
    }
    let (comp_p, _) = solve(&c_p);
    let (comp_c, _) = solve(&c_c);
    assert!((fe_c / comp_p - 1.0).abs() < (fe_c / comp_c - 1.0).abs());
}

/// Mean and largest absolute value of `errors`.
fn mean_max(errors: &[f64]) -> (f64, f64) {
    let mean = errors.iter().map(|e| e.abs()).sum::<f64>() / errors.len() as f64;
    (mean, errors.iter().fold(0.0f64, |m, e| m.max(e.abs())))
}

/// The seed pair with helix angle `beta_deg` and both face widths `face`
/// \[m\] (the pairs of the 3-D FE studies, `docs/validation/fe3d`).
fn seed_with(beta_deg: f64, face: f64) -> GearPair {
    let mut spec = GearPairSpec::seed_paper();
    spec.helix_angle = beta_deg.to_radians();
    spec.pinion.face_width = face;
    spec.gear.face_width = face;
    GearPair::new(spec).unwrap()
}

/// The slices of the transverse section without the bodies' bending: each
/// slice on its own (the model before the plates).
fn slices_only() -> CoupledParams {
    CoupledParams {
        tooth_section: ToothSection::Transverse,
        body_bending: false,
        tooth_plate: false,
        ..CoupledParams::default()
    }
}

/// The default settings with the teeth in `section` (the teeth's plates
/// model transverse teeth only: off in the normal section).
fn with_section(section: ToothSection) -> CoupledParams {
    CoupledParams {
        tooth_section: section,
        tooth_plate: section == ToothSection::Transverse,
        ..CoupledParams::default()
    }
}

/// With the bodies' bending, which models the axial force, the paper's
/// axial correction `cos^2(beta_b)` is not applied on top: the setting
/// leaves K unchanged; without the bending it still scales K.
#[test]
fn bending_replaces_the_axial_correction() {
    let pair = GearPair::seed_paper();
    let on = StiffnessParams::default();
    let off = StiffnessParams {
        axial_correction: false,
        ..on
    };
    assert!(on.axial_correction);
    let load = 1471.0 / pair.pinion.base_radius;
    let cos2 = pair.base_helix_angle.cos().powi(2);
    for (coupled, factor) in [(CoupledParams::default(), 1.0), (slices_only(), cos2)] {
        let a = CoupledModel::new(&pair, &on, &coupled).unwrap();
        let b = CoupledModel::new(&pair, &off, &coupled).unwrap();
        for theta in [0.0, 0.05, 0.1] {
            let (ka, kb) = (
                a.solve_at(theta, load).unwrap().secant,
                b.solve_at(theta, load).unwrap().secant,
            );
            assert!(
                (ka / (kb * factor) - 1.0).abs() < 1e-12,
                "{theta}: {ka} {kb}"
            );
        }
    }
}

/// The ISO 6336-1 virtual tooth counts `z_n = z / (cos^2(beta_b) cos(beta))`
/// (`sin(beta_b) = sin(beta) cos(alpha_n)`, computed here from the design
/// data alone), rounded; the virtual pair is a spur pair of the normal
/// module and pressure angle with the same addendum and dedendum.
#[test]
fn virtual_spur_pair_has_the_iso_tooth_counts() {
    let spec = GearPairSpec::seed_paper();
    let pair = GearPair::new(spec).unwrap();
    let v = virtual_spur_pair(&pair).unwrap();
    let sb = spec.helix_angle.sin() * spec.normal_pressure_angle.cos();
    let scale = 1.0 / ((1.0 - sb * sb) * spec.helix_angle.cos());
    for (real, virt) in [(&pair.pinion, &v.pinion), (&pair.gear, &v.gear)] {
        let zn = real.teeth as f64 * scale;
        assert_eq!(virt.teeth, zn.round() as u32, "{zn}");
        assert!((zn - virt.teeth as f64).abs() <= 0.5);
        // Same heights of tip and root over the reference circle.
        let (ta, tv) = (
            real.tip_radius - real.pitch_radius,
            virt.tip_radius - virt.pitch_radius,
        );
        let (fa, fv) = (
            real.pitch_radius - real.root_radius,
            virt.pitch_radius - virt.root_radius,
        );
        assert!(
            (ta - tv).abs() < 1e-12 && (fa - fv).abs() < 1e-12,
            "{ta} {tv} {fa} {fv}"
        );
    }
    assert_eq!(v.spec.helix_angle, 0.0);
    // 34.08 and 81.1 for the seed pair.
    assert_eq!((v.pinion.teeth, v.gear.teeth), (34, 81));
}

/// For a spur pair the normal section is the transverse one: both settings
/// give the same stiffness to rounding.
#[test]
fn normal_section_is_the_transverse_one_for_a_spur_pair() {
    let mut spec = GearPairSpec::seed_paper();
    spec.helix_angle = 0.0;
    let pair = GearPair::new(spec).unwrap();
    let params = StiffnessParams::default();
    // The teeth's plates too (a spur pair's normal section is transverse).
    let normal = CoupledParams {
        tooth_section: ToothSection::Normal,
        ..CoupledParams::default()
    };
    assert!(normal.tooth_plate);
    let t = CoupledModel::new(&pair, &params, &CoupledParams::default()).unwrap();
    let n = CoupledModel::new(&pair, &params, &normal).unwrap();
    let load = 1471.0 / pair.pinion.base_radius;
    for i in 0..8 {
        let theta = (std::f64::consts::TAU / 29.0) * i as f64 / 8.0;
        let (kt, kn) = (
            t.two_step_stiffness(theta, load, false).unwrap(),
            n.two_step_stiffness(theta, load, false).unwrap(),
        );
        assert!((kn / kt - 1.0).abs() < 1e-12, "{theta}: {kn} {kt}");
    }
}

/// The helical model against the 3-D FE (`fe-check --dim 3`, the study
/// mesh) at four helix angles and two face widths: the seed pair (beta = 20
/// deg, six positions of `docs/validation/fe3d`), the seed pair with beta =
/// 5 deg (`fe3d/beta5`) and 30 deg (`fe3d/beta30`), and the 30 deg pair at
/// half the face width (`fe3d/beta30/narrow_w3`). The default model (teeth
/// in the transverse section, the gear bodies bending out of their plane as
/// Mindlin plates, the teeth as cantilever plates along the face width)
/// against the same without the bending (and without the teeth's plates:
/// independent slices), with Kirchhoff plates, with the normal section
/// (no teeth's plates) and without the teeth's plates (session 5's
/// default). The FE's two-step k at its load, no axial correction. Bounds:
/// the errors measured, so a change of the model or the data shows; the
/// bending, and the teeth's plates, nearer the solid at every position of
/// the 20 and 30 deg pairs; 8 -> 16 slices (all slices now coupled) moves k
/// by less than 0.5 % (8 against 32 slices: within 0.45 %, 16 against 32
/// within 0.13 %).
#[test]
fn body_bending_against_3d_fe() {
    let params = StiffnessParams {
        axial_correction: false,
        ..StiffnessParams::default()
    };
    let d = CoupledParams::default();
    assert!(d.body_bending && d.tooth_plate && d.tooth_section == ToothSection::Transverse);
    assert_eq!(d.plate_theory, PlateTheory::Mindlin);
    let variants = [
        d,
        slices_only(),
        CoupledParams {
            plate_theory: PlateTheory::Kirchhoff,
            ..d
        },
        with_section(ToothSection::Normal),
        CoupledParams {
            tooth_plate: false,
            ..d
        },
    ];
    let mut means = Vec::new();
    for (beta, face, file) in [
        (5.0f64, 0.07, "fe3d/beta5/fe.csv"),
        (20.0, 0.07, "fe3d/fe.csv"),
        (30.0, 0.07, "fe3d/beta30/fe.csv"),
        (30.0, 0.035, "fe3d/beta30/narrow_w3/fe.csv"),
    ] {
        let pair = seed_with(beta, face);
        let rb1 = pair.pinion.base_radius;
        let models: Vec<CoupledModel> = variants
            .iter()
            .map(|v| CoupledModel::new(&pair, &params, v).unwrap())
            .collect();
        let fine = CoupledModel::new(
            &pair,
            &StiffnessParams {
                slices: 16,
                ..params
            },
            &d,
        )
        .unwrap();
        let mut errors = vec![Vec::new(); variants.len()];
        for &(a, np, t, k_fe, _) in &fe_rows(file) {
            let theta = a.to_radians();
            let ks: Vec<f64> = models
                .iter()
                .map(|m| m.two_step_stiffness(theta, t / rb1, false).unwrap())
                .collect();
            let e: Vec<f64> = ks.iter().map(|k| 100.0 * (k - k_fe) / k_fe).collect();
            println!(
                "beta {beta} b {face}: {a:7.3} deg, {np} pairs: fe {k_fe:.4e} default {:+6.2}% no bending {:+6.2}% kirchhoff {:+6.2}% normal {:+6.2}% no tooth plates {:+6.2}%",
                e[0], e[1], e[2], e[3], e[4]
            );
            let k16 = fine.two_step_stiffness(theta, t / rb1, false).unwrap();
            assert!((k16 / ks[0] - 1.0).abs() < 5e-3, "{a}: {} {k16}", ks[0]);
            // Shear deformation makes the plates more compliant.
            assert!(ks[0] < ks[2], "{a}: {ks:?}");
            if beta >= 20.0 {
                assert!(
                    e[0].abs() < e[4].abs() && e[4].abs() < e[1].abs(),
                    "{beta} {a}: {e:?}"
                );
            }
            for (v, x) in errors.iter_mut().zip(e) {
                v.push(x);
            }
        }
        let m: Vec<(f64, f64)> = errors.iter().map(|e| mean_max(e)).collect();
        println!("beta {beta} b {face}: mean / max default {:?} no bending {:?} kirchhoff {:?} normal {:?} no tooth plates {:?}", m[0], m[1], m[2], m[3], m[4]);
        means.push(m);
    }
    // Measured (mean |e| / max |e|, %; the default model): beta 5 deg
    // 7.3 / 9.6 (the FE too stiff: its spur check is 6.5 % above the
    // converged 2-D FE); 20 deg 5.9 / 7.0; 30 deg 3.5 / 3.6; 30 deg at 35 mm
    // 2.6. Without the teeth's plates (session 5): 7.2 / 9.6, 6.7 / 7.7,
    // 4.6 / 4.6, 3.2. Without either: 5.5-6.6 % at 5 deg, +14.3 % at 20
    // deg, +57 % at 30 deg, +191 % at 35 mm.
    let bound = [
        (6.0, 8.5, 11.0),
        (5.0, 6.5, 7.5),
        (2.8, 4.2, 4.5),
        (2.0, 3.2, 3.2),
    ];
    for (m, (lo, hi, max)) in means.iter().zip(bound) {
        assert!(m[0].0 > lo && m[0].0 < hi && m[0].1 < max, "{m:?}");
    }
    // The normal section, with the bending, is the farther from the solid.
    for m in &means[1..] {
        assert!(m[0].0 < m[3].0, "{m:?}");
    }
}

/// The default helical model against the 3-D FE refined twice (each mesh
/// size of the study mesh over 2, 14 layers instead of 7:
/// `docs/validation/fe3d/convergence`, `b20_p<i>_r2`, about 100k nodes) at
/// all six positions of the seed pair's mesh cycle, the 3-D target
/// (3 % mean). Also the 30 deg pair refined once (70 mm, `b30_p3_r1`) and
/// twice (35 mm, `w3_r2`). The FE's two-step k at its load, no axial
/// correction. The refined FE is 3.7-4.0 % softer than the study mesh and
/// still softening (each level's step 0.72 of the one before at positions
/// 0 and 3), so a converged FE would sit lower still.
#[test]
fn helical_model_against_refined_3d_fe() {
    let params = StiffnessParams {
        axial_correction: false,
        ..StiffnessParams::default()
    };
    let d = CoupledParams::default();
    let model_for = |beta: f64, face: f64| {
        let pair = seed_with(beta, face);
        (
            pair.pinion.base_radius,
            CoupledModel::new(&pair, &params, &d).unwrap(),
        )
    };
    let error = |rb1: f64, model: &CoupledModel, file: &str| {
        let rows = fe_rows(file);
        assert_eq!(rows.len(), 1, "{file}");
        let (a, np, t, k_fe, _) = rows[0];
        let k = model
            .two_step_stiffness(a.to_radians(), t / rb1, false)
            .unwrap();
        let e = 100.0 * (k - k_fe) / k_fe;
        println!("{file}: {a:7.3} deg, {np} pairs, FE {k_fe:.4e}, model {k:.4e}, {e:+.2} %");
        e
    };
    let (rb1, seed) = model_for(20.0, 0.07);
    let cycle: Vec<f64> = (0..6)
        .map(|i| error(rb1, &seed, &format!("fe3d/convergence/b20_p{i}_r2/fe.csv")))
        .collect();
    let (mean, max) = mean_max(&cycle);
    println!("beta 20 deg, second refinement level, six positions: mean |e| {mean:.2} %, max |e| {max:.2} %");
    // The target, 3 % mean. Measured (session 7): -1.78, -1.93,
    // -3.32, -2.91, -2.21, -1.34 %, mean 2.25 %, max 3.32 %; the model below
    // the FE at every position (against the study mesh -5.0 to -7.0 %).
    assert!(mean < 3.0 && max < 3.5, "{cycle:?}");
    assert!(cycle.iter().all(|&e| e < 0.0), "{cycle:?}");
    let (rb1, b30) = model_for(30.0, 0.07);
    let e30 = error(rb1, &b30, "fe3d/convergence/b30_p3_r1/fe.csv");
    let (rb1, w3) = model_for(30.0, 0.035);
    let e35 = error(rb1, &w3, "fe3d/convergence/w3_r2/fe.csv");
    // Measured -2.57 % and -0.77 % (session 6).
    assert!(e30.abs() < 3.0 && e35.abs() < 1.5, "{e30} {e35}");
}

/// The slices' coupling along the face width against the 3-D FE of a spur
/// pair (the seed's transverse section, 70 mm) loaded over part of its
/// face (`docs/validation/fe3d/spur_check/half_face`: the contact kept on
/// 30 mm next to one end face, 3 of the 7 layers, at 8.276 deg, one pair;
/// the same prescribed bore rotations as the full face, so the same
/// approaches here). FE: the partial face has 0.595 of the full face's k;
/// independent slices give exactly 3/7. With the teeth's plates the model
/// lets the unloaded part of the tooth support the loaded one, a little:
/// bounds are the values measured, so a change shows. The rest (the
/// spreading along the face in the bodies, the fillets and the contact,
/// which the plane-strain slices do not have) is not modelled.
#[test]
fn partial_face_contact_against_3d_fe() {
    let mut spec = GearPairSpec::seed_paper();
    spec.helix_angle = 0.0;
    let pair = GearPair::new(spec).unwrap();
    let params = StiffnessParams {
        slices: 7,
        axial_correction: false,
        ..StiffnessParams::default()
    };
    let theta = 8.275862f64.to_radians();
    let load = 1768.0654 / pair.pinion.base_radius;
    let fe_ratio = 0.595;
    let mut ratios = Vec::new();
    for tooth_plate in [true, false] {
        let coupled = CoupledParams {
            tooth_plate,
            ..CoupledParams::default()
        };
        let model = CoupledModel::new(&pair, &params, &coupled).unwrap();
        let full = |s: &SliceContact| model.mesh().healthy_pair_compliance(s.node);
        let part = |s: &SliceContact| {
            if s.slice < 3 {
                model.mesh().healthy_pair_compliance(s.node)
            } else {
                f64::INFINITY
            }
        };
        let delta = model.solve_at(theta, load).unwrap().approach;
        let k = |c: &dyn Fn(&SliceContact) -> f64| {
            let hi = model
                .solve_at_approach_with_slices(theta, delta, c)
                .unwrap();
            let lo = model
                .solve_at_approach_with_slices(theta, 0.5 * delta, c)
                .unwrap();
            (hi.load - lo.load) / (0.5 * delta)
        };
        let (kf, kp) = (k(&full), k(&part));
        println!(
            "partial face, tooth plates {tooth_plate}: full {kf:.4e} part {kp:.4e} ratio {:.3} (FE {fe_ratio})",
            kp / kf
        );
        ratios.push(kp / kf);
    }
    // Independent slices at the same approach: each loaded slice carries
    // what it carries in the full face, exactly 3/7.
    assert!((ratios[1] / (3.0 / 7.0) - 1.0).abs() < 1e-9, "{ratios:?}");
    // Measured 0.437: the teeth's plates give a little of the FE's
    // spreading only (0.429 -> 0.437 of 0.595).
    assert!(ratios[0] > 0.432 && ratios[0] < 0.45, "{ratios:?}");
}
