//! Potential-energy mesh stiffness: convergence, mechanics checks, a second
//! method for the tooth integrals, and the comparison with ISO 6336.

use std::f64::consts::TAU;

use geardyn::geometry::{GearPair, GearPairSpec, Which};
use geardyn::profile::ToothProfile;
use geardyn::stiffness::{
    cantilever_compliance, fillet_foundation_compliance, fit_errors, iso6336_stiffness,
    mesh_stiffness, ComplianceTable, FoundationGeometry, GaussLegendre, Iso6336Load, LoadPoint,
    MeshModel, MeshStiffnessResult, Section, SliceRule, StiffnessParams,
};

/// The seed pair with the helix angle set to zero (a spur pair).
fn spur_seed() -> GearPair {
    GearPair::new(GearPairSpec {
        helix_angle: 0.0,
        ..GearPairSpec::seed_paper()
    })
    .unwrap()
}

/// (relative change of the mean, largest relative change of a sample).
fn change(a: &MeshStiffnessResult, b: &MeshStiffnessResult) -> (f64, f64) {
    let dm = ((a.mean() - b.mean()) / b.mean()).abs();
    let dp = a
        .curve
        .values
        .iter()
        .zip(&b.curve.values)
        .map(|(x, y)| ((x - y) / y).abs())
        .fold(0.0, f64::max);
    (dm, dp)
}

#[test]
fn defaults_are_converged_and_the_cheapest_that_are() {
    let pair = GearPair::seed_paper();
    let d = StiffnessParams::default();
    let k = |p: StiffnessParams| mesh_stiffness(&pair, &p).unwrap();
    let base = k(d);
    let doubled = [
        (
            "slices",
            StiffnessParams {
                slices: 2 * d.slices,
                ..d
            },
        ),
        (
            "quadrature",
            StiffnessParams {
                quadrature_points: 2 * d.quadrature_points,
                ..d
            },
        ),
        (
            "table",
            StiffnessParams {
                table_intervals: 2 * d.table_intervals,
                ..d
            },
        ),
        (
            "slices+quadrature",
            StiffnessParams {
                slices: 2 * d.slices,
                quadrature_points: 2 * d.quadrature_points,
                ..d
            },
        ),
        (
            "all",
            StiffnessParams {
                slices: 2 * d.slices,
                quadrature_points: 2 * d.quadrature_points,
                table_intervals: 2 * d.table_intervals,
                ..d
            },
        ),
    ];
    for (what, p) in doubled {
        let (dm, dp) = change(&base, &k(p));
        eprintln!("doubling {what}: mean {dm:.2e}, worst sample {dp:.2e}");
        assert!(
            dm < 1e-3 && dp < 1e-3,
            "doubling {what} changes K by {dm:e} (mean), {dp:e} (worst sample)"
        );
    }
    // Each halved setting fails the same criterion against the defaults.
    let halved = [
        (
            "slices",
            StiffnessParams {
                slices: d.slices / 2,
                ..d
            },
        ),
        (
            "quadrature",
            StiffnessParams {
                quadrature_points: d.quadrature_points / 2,
                ..d
            },
        ),
        (
            "table",
            StiffnessParams {
                table_intervals: d.table_intervals / 2,
                ..d
            },
        ),
    ];
    for (what, p) in halved {
        let (dm, dp) = change(&k(p), &base);
        eprintln!("halved {what} against the defaults: mean {dm:.2e}, worst sample {dp:.2e}");
        assert!(dm.max(dp) > 1e-3, "halving {what} still meets the criterion ({dm:e}, {dp:e}): the default is not the cheapest");
    }
    // The quadrature error estimate of the tables is below the criterion too,
    // and it is an estimate: the actual error of the default rule against a
    // 32-point rule lies between a tenth of it and twice it.
    assert!(
        base.quadrature_error < 1e-3,
        "quadrature estimate {}",
        base.quadrature_error
    );
    for which in [Which::Pinion, Which::Gear] {
        let coarse = ComplianceTable::healthy(&pair, which, &d).unwrap();
        let exact = ComplianceTable::healthy(
            &pair,
            which,
            &StiffnessParams {
                quadrature_points: 32,
                ..d
            },
        )
        .unwrap();
        let actual = coarse
            .components()
            .iter()
            .zip(exact.components())
            .map(|(a, b)| ((a.total() - b.total()) / b.total()).abs())
            .fold(0.0, f64::max);
        let est = coarse.quadrature_error();
        eprintln!("{which}: quadrature error estimate {est:.2e}, actual {actual:.2e}");
        assert!(
            actual > 0.1 * est && actual < 2.0 * est,
            "{which}: estimate {est:e}, actual {actual:e}"
        );
    }
    eprintln!("{base}");
}

#[test]
fn centre_rule_converges_to_the_clipped_rule() {
    // The paper's rule (a slice loaded while its centre is on the active
    // profile) has the same thin-slice limit: its mean at 512 slices is
    // within 1e-4 of the converged clipped result, its samples within its
    // single-slice steps (about 0.6/N).
    let pair = GearPair::seed_paper();
    let clipped = mesh_stiffness(
        &pair,
        &StiffnessParams {
            slices: 64,
            ..Default::default()
        },
    )
    .unwrap();
    let centre = mesh_stiffness(
        &pair,
        &StiffnessParams {
            slices: 512,
            slice_rule: SliceRule::Centre,
            ..Default::default()
        },
    )
    .unwrap();
    let (dm, dp) = change(&centre, &clipped);
    eprintln!("centre (512) vs clipped (64): mean {dm:.2e}, worst sample {dp:.2e}");
    assert!(dm < 1e-4 && dp < 1.5 / 512.0);
}

#[test]
fn tooth_compliance_rises_monotonically_toward_the_tip() {
    for pair in [GearPair::seed_paper(), spur_seed()] {
        let p = StiffnessParams {
            table_intervals: 200,
            quadrature_points: 8,
            ..Default::default()
        };
        for which in [Which::Pinion, Which::Gear] {
            let t = ComplianceTable::healthy(&pair, which, &p).unwrap();
            let c = t.components();
            for i in 1..c.len() {
                assert!(
                    c[i].total() > c[i - 1].total(),
                    "{which}: total compliance falls at node {i}"
                );
                assert!(
                    c[i].bending > c[i - 1].bending,
                    "{which}: bending compliance falls at node {i}"
                );
            }
            // From the start of the active profile to the tip the compliance
            // grows by a large factor (the lever arm of the load).
            assert!(c[c.len() - 1].total() > 2.0 * c[0].total());
        }
    }
}

#[test]
fn table_matches_direct_integration_in_the_height() {
    // Second method: the table integrates the involute in the radius; here
    // the same integrals are taken in the height with the profile's exact
    // h(y) solver (breaks at the form point), at high order.
    let pair = GearPair::seed_paper();
    let p = StiffnessParams {
        table_intervals: 16,
        quadrature_points: 24,
        ..Default::default()
    };
    let rule = GaussLegendre::new(48).unwrap();
    for which in [Which::Pinion, Which::Gear] {
        let t = ComplianceTable::healthy(&pair, which, &p).unwrap();
        let prof = ToothProfile::new(&pair, which);
        let geo = pair.gear_geometry(which);
        let found = FoundationGeometry {
            root_radius: geo.root_radius,
            bore_radius: geo.bore_radius,
            root_half_angle: geo.root_half_angle,
        };
        let rb = geo.base_radius;
        for (i, c) in t.components().iter().enumerate() {
            let rho = t.rho_start() + (t.rho_end() - t.rho_start()) * i as f64 / 16.0;
            let r = (rb * rb + rho * rho).sqrt();
            let (x, y) = prof.involute_point(r);
            let alpha = (rb / r).acos() - prof.involute_half_angle(r);
            // Load angle of the geometry module agrees with the profile's.
            assert!((alpha - pair.load_angle(which, r)).abs() < 1e-12);
            let load = LoadPoint {
                height: y,
                offset: x,
                angle: alpha,
            };
            let d = cantilever_compliance(
                |y| Section::symmetric(prof.half_thickness(y)),
                prof.y_root(),
                &[prof.y_form()],
                &load,
                &pair.spec.material,
                &rule,
            )
            .unwrap();
            let f = fillet_foundation_compliance(&found, &load, &pair.spec.material);
            for (a, b, what) in [
                (c.bending, d.bending, "bending"),
                (c.shear, d.shear, "shear"),
                (c.axial, d.axial, "axial"),
                (c.foundation, f, "foundation"),
            ] {
                assert!(
                    ((a - b) / b).abs() < 1e-6,
                    "{which} node {i} {what}: table {a:e}, direct {b:e}"
                );
            }
        }
    }
}

#[test]
fn spur_stiffness_steps_by_one_pair_where_a_pair_enters_or_leaves() {
    let pair = spur_seed();
    let model = MeshModel::new(&pair, &StiffnessParams::default()).unwrap();
    let b = pair.common_face_width;
    let rb1 = pair.pinion.base_radius;
    let g = model.path_of_contact();
    let d = 1e-9;
    for n in 0..3 {
        let enter = n as f64 * TAU / pair.pinion.teeth as f64;
        let step = model.stiffness_at(enter + d) - model.stiffness_at(enter - d);
        let want = b * model.slice_stiffness_per_width(0.0);
        assert!(
            ((step - want) / want).abs() < 1e-5,
            "entry {n}: step {step:e}, one pair at its start {want:e}"
        );
        let leave = enter + g / rb1;
        let drop = model.stiffness_at(leave - d) - model.stiffness_at(leave + d);
        let want = b * model.slice_stiffness_per_width(g);
        assert!(
            ((drop - want) / want).abs() < 1e-5,
            "exit {n}: drop {drop:e}, one pair at the tip {want:e}"
        );
    }
    // Single and double contact alternate; the double-contact share of the
    // mesh cycle is eps_alpha - 1.
    let k = model.compute().unwrap();
    let n = k.curve.len() as f64;
    let doubles = k.curve.pairs_in_contact.iter().filter(|&&p| p == 2).count() as f64;
    assert!(k.curve.pairs_in_contact.iter().all(|&p| p == 1 || p == 2));
    let eps = pair.contact_ratios.transverse;
    assert!(
        (doubles / n - (eps - 1.0)).abs() < 2.0 * pair.pinion.teeth as f64 / n,
        "double share {}",
        doubles / n
    );
    eprintln!(
        "spur seed pair: K mean {:.4e}, min {:.4e}, max {:.4e} N/m",
        k.mean(),
        k.min(),
        k.max()
    );
}

#[test]
fn helical_stiffness_is_continuous_with_clipped_slices_and_steps_by_one_slice_with_centre_slices() {
    let pair = GearPair::seed_paper();
    let d = 1e-10;
    let rb1 = pair.pinion.base_radius;
    let enter = TAU / pair.pinion.teeth as f64; // front face of tooth 1 reaches the SAP
    let clipped = MeshModel::new(&pair, &StiffnessParams::default()).unwrap();
    let jump = (clipped.stiffness_at(enter + d) - clipped.stiffness_at(enter - d)).abs();
    assert!(
        jump < 1e-6 * clipped.stiffness_at(enter),
        "clipped rule jumps by {jump:e} at entry"
    );
    let p = StiffnessParams {
        slice_rule: SliceRule::Centre,
        ..Default::default()
    };
    let centre = MeshModel::new(&pair, &p).unwrap();
    let dz = pair.common_face_width / p.slices as f64;
    let ds = dz * pair.base_helix_angle.tan();
    let first_centre = enter - 0.5 * ds / rb1; // the first slice's centre line enters
    let step = centre.stiffness_at(first_centre + d) - centre.stiffness_at(first_centre - d);
    let want = dz * centre.slice_stiffness_per_width(0.0) * pair.base_helix_angle.cos().powi(2);
    assert!(
        ((step - want) / want).abs() < 1e-5,
        "centre rule: step {step:e}, one slice {want:e}"
    );
}

#[test]
fn slices_of_a_spur_pair_add_up_to_one_slice() {
    let pair = spur_seed();
    let one = mesh_stiffness(
        &pair,
        &StiffnessParams {
            slices: 1,
            ..Default::default()
        },
    )
    .unwrap();
    for n in [2, 16, 37] {
        let many = mesh_stiffness(
            &pair,
            &StiffnessParams {
                slices: n,
                ..Default::default()
            },
        )
        .unwrap();
        let (dm, dp) = change(&many, &one);
        assert!(dm < 1e-13 && dp < 1e-13, "{n} slices: {dm:e} {dp:e}");
        assert_eq!(many.curve.pairs_in_contact, one.curve.pairs_in_contact);
    }
}

#[test]
fn pair_shares_add_up_and_every_pinion_tooth_repeats_the_same_curve() {
    let pair = GearPair::seed_paper();
    let p = StiffnessParams {
        samples_per_revolution: 29 * 40,
        ..Default::default()
    };
    let model = MeshModel::new(&pair, &p).unwrap();
    let k = model.compute().unwrap();
    for i in 0..k.curve.len() {
        let sum: f64 = k.contacts(i).iter().map(|c| c.stiffness).sum();
        assert!((sum - k.curve.values[i]).abs() <= 1e-12 * sum);
        assert_eq!(k.contacts(i).len(), k.curve.pairs_in_contact[i] as usize);
        let frac: f64 = k.shares(i).map(|(_, _, f)| f).sum();
        assert!((frac - 1.0).abs() < 1e-12);
        let th = k.curve.angle(i);
        assert!((model.stiffness_at(th) - k.curve.values[i]).abs() <= 1e-12 * sum);
    }
    // Healthy teeth: tooth j's share is tooth 0's, delayed by j pitches (40 samples).
    let t0 = k.tooth_stiffness(0);
    for j in [1u32, 7, 28] {
        let tj = k.tooth_stiffness(j);
        for i in 0..t0.len() {
            let shifted = t0[(i + t0.len() - 40 * j as usize) % t0.len()];
            assert!(
                (tj[i] - shifted).abs() <= 1e-9 * k.max(),
                "tooth {j} sample {i}"
            );
        }
    }
    // The general path with a per-tooth, per-slice table gives the same.
    let general = model.compute_with(|_, _| model.pinion_table()).unwrap();
    let (dm, dp) = change(&general, &k);
    assert!(dm < 1e-14 && dp < 1e-13, "{dm:e} {dp:e}");
}

#[test]
fn axial_correction_is_the_factor_cos_squared_beta_b() {
    let pair = GearPair::seed_paper();
    let on = mesh_stiffness(&pair, &StiffnessParams::default()).unwrap();
    let off = mesh_stiffness(
        &pair,
        &StiffnessParams {
            axial_correction: false,
            ..Default::default()
        },
    )
    .unwrap();
    let c2 = pair.base_helix_angle.cos().powi(2);
    for (a, b) in on.curve.values.iter().zip(&off.curve.values) {
        assert!((a - b * c2).abs() <= 1e-13 * a);
    }
}

#[test]
fn helical_mean_against_iso_6336_c_gamma_alpha() {
    // ISO 6336-1 Method B is an empirical mean mesh stiffness for solid steel
    // gears built on Weber/Schmidt-type tooth deflections, with C_M = 0.8 for
    // the difference between measured and theoretical stiffness; agreement
    // with a potential-energy model to within 15 % is what the literature
    // reports for standard proportions (the test bound), not a tight oracle.
    let pair = GearPair::seed_paper();
    let k = mesh_stiffness(&pair, &StiffnessParams::default()).unwrap();
    let iso = iso6336_stiffness(&pair, &Iso6336Load::default()).unwrap();
    let ratio = k.mean() / iso.c_gamma_alpha_n_per_m;
    eprintln!(
        "seed pair: K mean {:.4e} min {:.4e} max {:.4e} N/m; ISO c'_th {:.3} c' {:.3} c_ga {:.3} c_gb {:.3} N/(mm um), c_ga b {:.4e} N/m; ratio {ratio:.4}",
        k.mean(),
        k.min(),
        k.max(),
        iso.c_prime_th,
        iso.c_prime,
        iso.c_gamma_alpha,
        iso.c_gamma_beta,
        iso.c_gamma_alpha_n_per_m
    );
    assert!(
        (0.85..1.15).contains(&ratio),
        "PE mean / ISO c_gamma_alpha b = {ratio}"
    );
    // Spur variant: the single-pair stiffness at the pitch point per unit
    // width against ISO's single stiffness c' (the same empirical band).
    let spur = spur_seed();
    let model = MeshModel::new(&spur, &StiffnessParams::default()).unwrap();
    let rb1 = spur.pinion.base_radius;
    let rho_sap = (spur.pinion.sap_radius.powi(2) - rb1 * rb1).sqrt();
    let rho_pitch = (spur.pinion.pitch_radius.powi(2) - rb1 * rb1).sqrt();
    let k_pitch = model.slice_stiffness_per_width(rho_pitch - rho_sap) * 1e-9; // N/(mm um)
    let iso_spur = iso6336_stiffness(&spur, &Iso6336Load::default()).unwrap();
    let r = k_pitch / iso_spur.c_prime;
    eprintln!("spur seed pair: PE single pair at the pitch point {k_pitch:.3} N/(mm um), ISO c' {:.3}; ratio {r:.4}", iso_spur.c_prime);
    assert!(
        (0.85..1.15).contains(&r),
        "PE pitch-point single stiffness / ISO c' = {r}"
    );
}

#[test]
fn fit_errors_at_and_between_samples() {
    let pair = GearPair::seed_paper();
    let model = MeshModel::new(&pair, &StiffnessParams::default()).unwrap();
    let k = model.compute().unwrap();
    let mut last = f64::INFINITY;
    for h in [1, 5, 20] {
        let f = fit_errors(&model, &k.curve, h).unwrap();
        eprintln!(
            "h = {h}: linear between max {:.2e} mean {:.2e}; Fourier at samples max {:.2e} mean {:.2e}, between max {:.2e} mean {:.2e}",
            f.linear_between.max_relative,
            f.linear_between.mean_relative,
            f.fourier_at_samples.max_relative,
            f.fourier_at_samples.mean_relative,
            f.fourier_between.max_relative,
            f.fourier_between.mean_relative
        );
        assert!(f.linear_at_samples.max_relative < 1e-14);
        assert!(f.linear_between.max_relative < f.fourier_between.max_relative);
        assert!(f.fourier_between.max_relative < last);
        last = f.fourier_between.max_relative;
    }
    // Linear interpolation between samples 0.1 deg apart: second-order in the
    // spacing, so halving the spacing cuts the mean error about fourfold.
    let fine = MeshModel::new(
        &pair,
        &StiffnessParams {
            samples_per_revolution: 7200,
            ..Default::default()
        },
    )
    .unwrap();
    let kf = fine.compute().unwrap();
    let e1 = fit_errors(&model, &k.curve, 1)
        .unwrap()
        .linear_between
        .mean_relative;
    let e2 = fit_errors(&fine, &kf.curve, 1)
        .unwrap()
        .linear_between
        .mean_relative;
    assert!(
        e2 < 0.5 * e1,
        "linear error {e1:e} -> {e2:e} on halving the spacing"
    );
}

#[test]
fn rejects_bad_settings() {
    let pair = GearPair::seed_paper();
    for p in [
        StiffnessParams {
            slices: 0,
            ..Default::default()
        },
        StiffnessParams {
            quadrature_points: 0,
            ..Default::default()
        },
        StiffnessParams {
            table_intervals: 1,
            ..Default::default()
        },
        StiffnessParams {
            samples_per_revolution: 10,
            ..Default::default()
        },
    ] {
        assert!(mesh_stiffness(&pair, &p).is_err(), "{p:?}");
    }
    let model = MeshModel::new(&pair, &StiffnessParams::default()).unwrap();
    let other = ComplianceTable::healthy(
        &pair,
        Which::Pinion,
        &StiffnessParams {
            table_intervals: 10,
            ..Default::default()
        },
    )
    .unwrap();
    assert!(model.compute_with(|_, _| &other).is_err());
}

/// The Hertz term's two readings of a slice's contact line (issue 23):
/// with `L = dy` instead of `dy / cos(beta_b)` every slice compliance grows
/// by exactly `4 (1 - nu^2) (1 - cos(beta_b)) / (pi E)` per unit width (the
/// closed form of the two line-contact compliances), and nothing else
/// changes.
#[test]
fn hertz_contact_line_readings_differ_by_the_closed_form() {
    let pair = GearPair::seed_paper();
    let inclined = MeshModel::new(&pair, &StiffnessParams::default()).unwrap();
    let axial = MeshModel::new(
        &pair,
        &StiffnessParams {
            hertz_inclined_line: false,
            ..StiffnessParams::default()
        },
    )
    .unwrap();
    let m = &pair.spec.material;
    let nu = m.poisson_ratio;
    let cb = pair.base_helix_angle.cos();
    let extra = 4.0 * (1.0 - nu * nu) * (1.0 - cb) / (std::f64::consts::PI * m.youngs_modulus);
    assert!(cb < 0.99, "a helical pair: {cb}");
    for i in 0..=20 {
        let s = 0.05 * i as f64 * inclined.path_of_contact();
        let d =
            1.0 / axial.slice_stiffness_per_width(s) - 1.0 / inclined.slice_stiffness_per_width(s);
        assert!((d - extra).abs() <= 1e-9 * extra, "s = {s}: {d} vs {extra}");
    }
}
