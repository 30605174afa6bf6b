//! Faults in the mesh stiffness: healthy limits, locality, composition,
//! monotonicity (property tests), the cracked and spalled section
//! compliances against a direct integration by another quadrature, the
//! crack percentage, and input checks.

use geardyn::faults::{
    paper_crack_cases, paper_spall, Crack, CrackProfile, CrackReference, Fault, FaultGrowth,
    FaultedMesh, Spall, StiffnessReduction,
};
use geardyn::geometry::{GearPair, Which};
use geardyn::profile::ToothProfile;
use geardyn::stiffness::{ComplianceTable, MeshModel, MeshStiffnessResult, StiffnessParams};
use geardyn::Error;
use proptest::prelude::*;

const MM: f64 = 1e-3;

fn setup(samples: usize) -> (GearPair, MeshModel) {
    let pair = GearPair::seed_paper();
    let params = StiffnessParams {
        samples_per_revolution: samples,
        ..Default::default()
    };
    let model = MeshModel::new(&pair, &params).unwrap();
    (pair, model)
}

fn crack(tooth: u32, q0_mm: f64, lc_mm: f64) -> Fault {
    Fault::Crack(Crack {
        reference: Default::default(),
        gear: Which::Pinion,
        tooth,
        angle: 60f64.to_radians(),
        profile: CrackProfile::NonThrough {
            q0: q0_mm * MM,
            length: lc_mm * MM,
        },
    })
}

fn spall(pair: &GearPair, l_mm: f64, w_mm: f64, h_mm: f64) -> Spall {
    Spall {
        length: l_mm * MM,
        width: w_mm * MM,
        depth: h_mm * MM,
        ..paper_spall(pair)
    }
}

fn k_with(pair: &GearPair, model: &MeshModel, faults: &[Fault]) -> Vec<f64> {
    FaultedMesh::new(pair, model, faults)
        .unwrap()
        .compute()
        .unwrap()
        .curve
        .values
}

fn max_rel_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| ((x - y) / y).abs())
        .fold(0.0, f64::max)
}

/// Samples at which `tooth` of `which` gear carries load in the healthy mesh.
fn in_contact(h: &MeshStiffnessResult, which: Which, tooth: u32) -> Vec<bool> {
    (0..h.curve.len())
        .map(|i| {
            h.contacts(i).iter().any(|c| match which {
                Which::Pinion => c.pinion_tooth == tooth,
                Which::Gear => c.gear_tooth == tooth,
            })
        })
        .collect()
}

#[test]
fn zero_size_faults_reproduce_the_healthy_stiffness_exactly() {
    let (pair, model) = setup(3600);
    let healthy = model.compute().unwrap().curve.values;
    let zero = [
        crack(0, 0.0, 75.0),
        Fault::Crack(Crack {
            reference: Default::default(),
            gear: Which::Pinion,
            tooth: 3,
            angle: 1.0,
            profile: CrackProfile::Through { q0: 0.0, qe: 0.0 },
        }),
        Fault::Crack(Crack {
            reference: Default::default(),
            gear: Which::Pinion,
            tooth: 4,
            angle: 1.0,
            profile: CrackProfile::Tabulated {
                z: vec![0.0, 0.05],
                q: vec![0.0, 0.0],
            },
        }),
        Fault::Spall(spall(&pair, 0.0, 4.0, 1.2)),
        Fault::Spall(Spall {
            tooth: 1,
            ..spall(&pair, 35.0, 0.0, 1.2)
        }),
        Fault::Spall(Spall {
            tooth: 2,
            ..spall(&pair, 35.0, 4.0, 0.0)
        }),
    ];
    let k = k_with(&pair, &model, &zero);
    assert_eq!(
        k, healthy,
        "zero-size faults must give the healthy K bit for bit"
    );
}

#[test]
fn the_damaged_section_hook_with_healthy_sections_is_the_healthy_table() {
    let pair = GearPair::seed_paper();
    let params = StiffnessParams::default();
    for which in [Which::Pinion, Which::Gear] {
        let healthy = ComplianceTable::healthy(&pair, which, &params).unwrap();
        let same = ComplianceTable::with_damaged_section(&pair, which, &params, &[], |_, h| {
            geardyn::stiffness::DamagedSection::healthy(h)
        })
        .unwrap();
        assert_eq!(same, healthy);
    }
}

#[test]
fn small_faults_converge_to_the_healthy_stiffness_at_their_order() {
    // The change of K is second order in the crack depth (the section loses
    // a width proportional to q over a height proportional to q, where the
    // flank falls to h_q at a finite slope above the root), and first order
    // in the spall length and width (the covered, uncontacted measure of
    // the contact line): halving the size divides the largest change by
    // 4 and by 2, to within the next term.
    let (pair, model) = setup(720);
    let healthy = model.compute().unwrap().curve.values;
    type Make<'a> = Box<dyn Fn(f64) -> Vec<Fault> + 'a>;
    let families: Vec<(&str, f64, Make)> = vec![
        (
            "crack depth",
            4.0,
            Box::new(|s| vec![crack(0, 0.5 * s, 75.0)]),
        ),
        (
            "spall length",
            2.0,
            Box::new(|s| vec![Fault::Spall(spall(&pair, 2.0 * s, 4.0, 1.2))]),
        ),
        (
            "spall width",
            2.0,
            Box::new(|s| vec![Fault::Spall(spall(&pair, 35.0, 0.2 * s, 1.2))]),
        ),
    ];
    for (name, order_ratio, make) in families {
        let d: Vec<f64> = [1.0, 0.5, 0.25, 0.125]
            .iter()
            .map(|&s| max_rel_diff(&k_with(&pair, &model, &make(s)), &healthy))
            .collect();
        assert!(d[0] > 0.0, "{name}: no change at all");
        for w in d.windows(2) {
            let ratio = w[0] / w[1];
            assert!(
                (ratio / order_ratio - 1.0).abs() < 0.25,
                "{name}: changes {d:?} do not fall by {order_ratio} when the size halves (ratio {ratio})"
            );
        }
    }
}

#[test]
fn a_fault_changes_k_only_while_its_tooth_is_in_contact() {
    let (pair, model) = setup(3600);
    let h = model.compute().unwrap();
    let cases = [
        (Which::Pinion, 5, crack(5, 8.0, 75.0)),
        (
            Which::Pinion,
            11,
            Fault::Spall(Spall {
                tooth: 11,
                ..paper_spall(&pair)
            }),
        ),
        (
            Which::Gear,
            7,
            Fault::Crack(Crack {
                reference: Default::default(),
                gear: Which::Gear,
                tooth: 7,
                angle: 60f64.to_radians(),
                profile: CrackProfile::NonThrough {
                    q0: 8.0 * MM,
                    length: 70.0 * MM,
                },
            }),
        ),
    ];
    for (which, tooth, fault) in cases {
        let k = k_with(&pair, &model, std::slice::from_ref(&fault));
        let window = in_contact(&h, which, tooth);
        let mut changed = 0;
        for i in 0..k.len() {
            if window[i] {
                changed += usize::from(k[i] != h.curve.values[i]);
            } else {
                assert_eq!(
                    k[i], h.curve.values[i],
                    "{which} tooth {tooth}: K changed at sample {i}, outside its contact window"
                );
            }
        }
        assert!(
            changed > 50,
            "{which} tooth {tooth}: only {changed} samples changed"
        );
    }
}

#[test]
fn faults_on_different_teeth_and_on_one_tooth_compose() {
    let (pair, model) = setup(3600);
    let h = model.compute().unwrap();
    let c0 = crack(0, 8.0, 75.0);
    let s10 = Fault::Spall(Spall {
        tooth: 10,
        ..paper_spall(&pair)
    });
    let kc = k_with(&pair, &model, std::slice::from_ref(&c0));
    let ks = k_with(&pair, &model, std::slice::from_ref(&s10));
    let both = k_with(&pair, &model, &[c0.clone(), s10]);
    let w0 = in_contact(&h, Which::Pinion, 0);
    let w10 = in_contact(&h, Which::Pinion, 10);
    for i in 0..both.len() {
        assert!(!(w0[i] && w10[i]), "teeth 0 and 10 never mesh together");
        let want = if w10[i] { ks[i] } else { kc[i] };
        assert_eq!(both[i], want, "sample {i}");
    }
    // A crack and a spall on one tooth: below either alone, and the spall
    // adds to the crack's reduction where its slices are loaded.
    let s0 = Fault::Spall(paper_spall(&pair));
    let ks0 = k_with(&pair, &model, std::slice::from_ref(&s0));
    let one = k_with(&pair, &model, &[c0, s0]);
    let mut lower = 0;
    for i in 0..one.len() {
        let tol = 1e-12 * h.curve.values[i];
        assert!(
            one[i] <= kc[i] + tol && one[i] <= ks0[i] + tol,
            "sample {i}"
        );
        lower += usize::from(one[i] < kc[i].min(ks0[i]) - tol);
    }
    assert!(
        lower > 50,
        "combined fault lower than both at only {lower} samples"
    );
}

/// Composite Simpson rule with `n` (even) intervals. The end values are
/// taken 1e-12 of the interval inside, so that a section that jumps at a
/// piece's end is evaluated on the piece's own side.
fn simpson(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
    let h = (b - a) / n as f64;
    let eps = 1e-12 * (b - a);
    let mut s = f(a + eps) + f(b - eps);
    for i in 1..n {
        s += f(a + h * i as f64) * if i % 2 == 1 { 4.0 } else { 2.0 };
    }
    s * h / 3.0
}

/// Bending and shear compliances per unit width of the pinion tooth for a
/// unit load on the involute at radius `r`, integrated directly in the
/// height by Simpson's rule: `int M^2 / (E I) dy` with the moment about the
/// section's neutral axis `e(y)`, `M = cos(a)(y_c - y) - sin(a)(h_c - e)`,
/// and `1.2 cos^2(a) int dy / (G A)`. `section(y, h) = (A, I, e)`. The
/// fillet is integrated in `t` with `y = y_0 + L t^2` (the fillet leaves the
/// root circle tangentially, so `h` has a square-root term in `y - y_0`);
/// `cuts` are heights where the section kinks or jumps.
fn direct(
    pair: &GearPair,
    r: f64,
    cuts: &[f64],
    section: &dyn Fn(f64, f64) -> (f64, f64, f64),
) -> (f64, f64) {
    let p = ToothProfile::new(pair, Which::Pinion);
    let m = &pair.spec.material;
    let (e_mod, g_mod) = (m.youngs_modulus, m.shear_modulus());
    let (xc, yc) = p.involute_point(r);
    let alpha = (p.base_radius / r).acos() - p.involute_half_angle(r);
    let (s, c) = alpha.sin_cos();
    let y0 = p.y_root();
    let yf = p.y_form();
    let mut pts = vec![y0, yf.min(yc)];
    pts.extend(cuts.iter().copied().filter(|&y| y > y0 && y < yc));
    pts.push(yc);
    pts.sort_by(f64::total_cmp);
    pts.dedup();
    let (mut bend, mut shear) = (0.0, 0.0);
    for w in pts.windows(2) {
        let (a, b) = (w[0], w[1]);
        if b <= a {
            continue;
        }
        let fb = |y: f64| {
            let h = p.half_thickness(y);
            let (_, i, e) = section(y, h);
            let mo = c * (yc - y) - s * (xc - e);
            mo * mo / (e_mod * i)
        };
        let fs = |y: f64| {
            let h = p.half_thickness(y);
            let (area, _, _) = section(y, h);
            1.2 * c * c / (g_mod * area)
        };
        if a == y0 {
            // y = a + L t^2 on [0, 1].
            let l = b - a;
            bend += simpson(|t| fb(a + l * t * t) * 2.0 * l * t, 0.0, 1.0, 4000);
            shear += simpson(|t| fs(a + l * t * t) * 2.0 * l * t, 0.0, 1.0, 4000);
        } else {
            bend += simpson(fb, a, b, 4000);
            shear += simpson(fs, a, b, 4000);
        }
    }
    (bend, shear)
}

/// The height where the pinion's half-thickness falls to `target`.
fn height_of(p: &ToothProfile, target: f64) -> f64 {
    let (mut lo, mut hi) = (p.y_root(), p.y_tip());
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if p.half_thickness(mid) > target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

#[test]
fn cracked_section_compliances_match_a_direct_simpson_integration() {
    // Tian's (2004) sections written out again here, integrated by Simpson's
    // rule in the height, against the table (Gauss-Legendre, in the radius
    // on the involute) at every node. Both crack cases: tip before the
    // centre line (q = 8 mm at 60 deg) and past it (q = 14 mm).
    let pair = GearPair::seed_paper();
    let params = StiffnessParams {
        quadrature_points: 32,
        ..Default::default()
    };
    let p = ToothProfile::new(&pair, Which::Pinion);
    let nu = 60f64.to_radians();
    let crack = Crack {
        reference: Default::default(),
        gear: Which::Pinion,
        tooth: 0,
        angle: nu,
        profile: CrackProfile::NonThrough {
            q0: 0.0,
            length: 0.0,
        },
    };
    let h_c = p.half_thickness(p.y_root());
    let mut worst: f64 = 0.0;
    for q in [8.0 * MM, 14.0 * MM] {
        let table = crack.slice_table(&pair, &params, q).unwrap();
        let h_q = h_c - q * nu.sin();
        let y_t = p.y_root() + q * nu.cos();
        let y_end = if h_q >= 0.0 {
            height_of(&p, h_q)
        } else {
            p.y_tip()
        };
        let y_top = p.y_tip();
        let sec = move |y: f64, h: f64| {
            let e = if h_q >= 0.0 {
                if y < y_end {
                    h_q
                } else {
                    h
                }
            } else if y <= y_t {
                h_q
            } else {
                h_q * (y_top - y) / (y_top - y_t)
            };
            let w = h + e;
            (w, w.powi(3) / 12.0, 0.0)
        };
        let rb = p.base_radius;
        for (i, comp) in table.components().iter().enumerate() {
            let rho = table.rho_start() + i as f64 * table.step();
            let r = (rb * rb + rho * rho).sqrt();
            let (b, s) = direct(&pair, r, &[y_end, y_t], &sec);
            let eb = ((comp.bending - b) / b).abs();
            let es = ((comp.shear - s) / s).abs();
            worst = worst.max(eb).max(es);
            assert!(
                eb < 1e-7 && es < 1e-7,
                "q {q}: node {i}: bending {} vs {b} ({eb:e}), shear {} vs {s} ({es:e})",
                comp.bending,
                comp.shear
            );
        }
        // The axial term stays that of the healthy tooth.
        let healthy = ComplianceTable::healthy(&pair, Which::Pinion, &params).unwrap();
        for (a, b) in table.components().iter().zip(healthy.components()) {
            assert!(((a.axial - b.axial) / b.axial).abs() < 1e-6);
            assert_eq!(a.foundation, b.foundation);
        }
    }
    eprintln!("cracked sections: largest relative difference to Simpson {worst:e}");
}

#[test]
fn spalled_section_compliances_match_a_direct_simpson_integration() {
    // Section [-h, h - h_s] between the spall's edges, neutral axis at
    // -h_s / 2 (its moment arm enters M), written out again here.
    let pair = GearPair::seed_paper();
    let params = StiffnessParams {
        quadrature_points: 32,
        ..Default::default()
    };
    let p = ToothProfile::new(&pair, Which::Pinion);
    let sp = spall(&pair, 35.0, 4.0, 1.2);
    let table = sp.table(&pair, &params).unwrap();
    let rb = p.base_radius;
    let edge = |rho: f64| p.involute_point((rb * rb + rho * rho).sqrt()).1;
    let (y1, y2) = (edge(sp.start), edge(sp.end(&pair)));
    let hs = sp.depth;
    let sec = move |y: f64, h: f64| {
        if (y1..=y2).contains(&y) {
            let w = 2.0 * h - hs;
            (w, w.powi(3) / 12.0, -0.5 * hs)
        } else {
            (2.0 * h, (2.0 * h).powi(3) / 12.0, 0.0)
        }
    };
    let mut worst: f64 = 0.0;
    for (i, comp) in table.components().iter().enumerate() {
        let rho = table.rho_start() + i as f64 * table.step();
        let r = (rb * rb + rho * rho).sqrt();
        let (b, s) = direct(&pair, r, &[y1, y2], &sec);
        let eb = ((comp.bending - b) / b).abs();
        let es = ((comp.shear - s) / s).abs();
        worst = worst.max(eb).max(es);
        assert!(eb < 1e-7 && es < 1e-7, "node {i}: {eb:e} {es:e}");
    }
    eprintln!("spalled sections: largest relative difference to Simpson {worst:e}");
}

#[test]
fn crack_percentage_areas_match_the_integral_of_the_depth() {
    let pair = GearPair::seed_paper();
    let b = pair.pinion.face_width;
    for (label, c) in paper_crack_cases(0) {
        let (area, reference) = c.areas(&pair);
        let n = 200_000;
        let num = simpson(|z| c.profile.depth(z, b), 0.0, b, n);
        // The non-through profile has a kink at L_c: Simpson is first order
        // there, hence the tolerance.
        assert!(
            (area - num).abs() <= 1e-6 * reference,
            "{label}: closed form {area} vs Simpson {num}"
        );
    }
    // A crack reaching the centre line all across the width is 100 %.
    let p = ToothProfile::new(&pair, Which::Pinion);
    let nu: f64 = 0.9;
    let q = p.half_thickness(p.y_root()) / nu.sin();
    let full = Crack {
        reference: Default::default(),
        gear: Which::Pinion,
        tooth: 0,
        angle: nu,
        profile: CrackProfile::Tabulated {
            z: vec![0.0, b],
            q: vec![q, q],
        },
    };
    assert!((full.percentage(&pair) - 100.0).abs() < 1e-9);
    // Through parabola meets both end depths.
    let t = CrackProfile::Through {
        q0: 12.0 * MM,
        qe: 6.0 * MM,
    };
    assert_eq!(t.depth(0.0, b), 12.0 * MM);
    assert!((t.depth(b, b) - 6.0 * MM).abs() < 1e-18);
}

#[test]
fn the_reduction_curve_is_zero_for_the_healthy_pair_and_finds_its_maximum() {
    let (pair, model) = setup(3600);
    let h = model.compute().unwrap().curve;
    let zero = StiffnessReduction::new(&h, &h).unwrap();
    assert!(zero.percent.iter().all(|&p| p == 0.0));
    let (_, c6) = paper_crack_cases(0).remove(5);
    let k = FaultedMesh::new(&pair, &model, &[Fault::Crack(c6)])
        .unwrap()
        .compute()
        .unwrap()
        .curve;
    let p = StiffnessReduction::new(&h, &k).unwrap();
    let i = p.max_index;
    let direct = 100.0 * (h.values[i] - k.values[i]) / h.values[i];
    assert_eq!(direct, p.max_percent);
    assert!(p.percent.iter().all(|&v| v <= p.max_percent));
    assert!((p.max_angle - h.angle(i)).abs() < 1e-12);
    assert!(
        p.percent.iter().all(|&v| v >= -1e-9),
        "a crack never raises K"
    );
}

#[test]
fn a_crack_grown_to_a_percentage_has_the_closed_form_depth() {
    // Non-through crack: area q0 L_c / 2 over the reference B h_c / sin(nu),
    // so the depth for a percentage P is q0 = 2 P B h_c / (100 L_c sin nu).
    let pair = GearPair::seed_paper();
    let (_, case4) = paper_crack_cases(0).remove(3);
    let p = ToothProfile::new(&pair, Which::Pinion);
    let h_c = p.half_thickness(p.y_root());
    let b = pair.pinion.face_width;
    for target in [5.0, 27.0, 50.0] {
        let c = case4.with_percentage(&pair, target, "crack_pct").unwrap();
        let CrackProfile::NonThrough { q0, length } = c.profile else {
            panic!("shape kept")
        };
        assert_eq!(length, 75.0 * MM);
        let q0_closed = 2.0 * target / 100.0 * b * h_c / (length * c.angle.sin());
        assert!((q0 - q0_closed).abs() < 1e-12, "{q0} vs {q0_closed}");
    }
    // Too deep: the tip would leave the tooth; negative: no crack.
    let deep = case4.with_percentage(&pair, 95.0, "crack_pct").unwrap_err();
    assert_eq!(field_of(deep), "crack_pct.q_mm");
    assert_eq!(
        field_of(case4.with_percentage(&pair, -1.0, "crack_pct").unwrap_err()),
        "crack_pct"
    );
}

#[test]
fn the_largest_crack_percentage_is_where_validation_starts_to_refuse() {
    // Crack::max_percentage (the depth limit scaled linearly) against the
    // validation of the grown crack (a second method: the tip position),
    // under each reference area; the three limits scale as the areas do
    // (B h_c / sin nu, B h_c, 2 B h_c).
    let pair = GearPair::seed_paper();
    let (_, case6) = paper_crack_cases(0).remove(5);
    let mut limits = Vec::new();
    for r in [
        CrackReference::CentreLine,
        CrackReference::HalfSection,
        CrackReference::RootSection,
    ] {
        let c = case6.clone().with_reference(r);
        let max = c.max_percentage(&pair);
        assert!(
            c.with_percentage(&pair, max * (1.0 - 1e-9), "p").is_ok(),
            "{r:?} {max}"
        );
        let err = c
            .with_percentage(&pair, max * (1.0 + 1e-6), "p")
            .unwrap_err();
        assert_eq!(field_of(err), "p.q_mm");
        limits.push(max);
    }
    let sin_nu = case6.angle.sin();
    assert!((limits[1] / limits[0] - 1.0 / sin_nu).abs() < 1e-12);
    assert!((limits[2] / limits[1] - 0.5).abs() < 1e-12);
    // No shape to scale: no limit.
    let (_, case1) = paper_crack_cases(0).remove(0);
    assert_eq!(case1.max_percentage(&pair), f64::INFINITY);
}

#[test]
fn grown_faults_at_zero_severity_give_the_healthy_stiffness_and_lower_it_as_they_grow() {
    let (pair, model) = setup(720);
    let healthy = model.compute().unwrap().curve;
    for growth in [FaultGrowth::paper_crack(), FaultGrowth::paper_spall(&pair)] {
        let scale = match growth {
            FaultGrowth::CrackPercentage(_) => 1.0,
            FaultGrowth::SpallLength(_) => MM,
        };
        let k0 = growth.stiffness(&pair, &model, &[], 0.0, "s").unwrap();
        assert!(max_rel_diff(&k0.values, &healthy.values) < 1e-12);
        let mut last = healthy.values.clone();
        for s in [10.0, 30.0, 60.0] {
            let k = growth
                .stiffness(&pair, &model, &[], s * scale, "s")
                .unwrap();
            // A larger fault never raises K at any angle.
            assert!(k
                .values
                .iter()
                .zip(&last)
                .all(|(a, b)| *a <= b * (1.0 + 1e-12)));
            assert!(k.mean() < healthy.mean());
            last = k.values;
        }
    }
    // A spall longer than the common face width is refused.
    let e = FaultGrowth::paper_spall(&pair)
        .stiffness(&pair, &model, &[], 80.0 * MM, "spall_length_mm")
        .unwrap_err();
    assert_eq!(field_of(e), "spall_length_mm.length_mm");
}

fn field_of(e: Error) -> String {
    match e {
        Error::InvalidInput { field, .. } => field,
        other => panic!("expected an input error, got {other}"),
    }
}

#[test]
fn faults_out_of_range_are_rejected_naming_the_field() {
    let (pair, model) = setup(720);
    let (lo, hi) = Spall::active_flank(&pair, Which::Pinion);
    let bad = |f: Fault| field_of(FaultedMesh::new(&pair, &model, &[f]).unwrap_err());
    let base = paper_spall(&pair);
    assert_eq!(
        bad(Fault::Spall(Spall {
            start: lo - 1.0 * MM,
            ..base.clone()
        })),
        "fault[0].start_mm"
    );
    assert_eq!(
        bad(Fault::Spall(Spall {
            start: hi - 1.0 * MM,
            ..base.clone()
        })),
        "fault[0].width_mm"
    );
    assert_eq!(
        bad(Fault::Spall(Spall {
            depth: 20.0 * MM,
            ..base.clone()
        })),
        "fault[0].depth_mm"
    );
    assert_eq!(
        bad(Fault::Spall(Spall {
            length: 71.0 * MM,
            ..base.clone()
        })),
        "fault[0].length_mm"
    );
    assert_eq!(
        bad(Fault::Spall(Spall {
            tooth: 29,
            ..base.clone()
        })),
        "fault[0].tooth"
    );
    assert_eq!(bad(crack(0, 40.0, 75.0)), "fault[0].q_mm");
    assert_eq!(bad(crack(0, 8.0, 80.0)), "fault[0].lc_mm");
    assert_eq!(
        bad(Fault::Crack(Crack {
            reference: Default::default(),
            gear: Which::Pinion,
            tooth: 0,
            angle: 0.0,
            profile: CrackProfile::Through { q0: 0.0, qe: 0.0 },
        })),
        "fault[0].angle_deg"
    );
    assert_eq!(
        bad(Fault::Crack(Crack {
            reference: Default::default(),
            gear: Which::Gear,
            tooth: 40,
            angle: 1.0,
            profile: CrackProfile::Through { q0: 0.0, qe: 0.0 },
        })),
        "fault[0].tooth"
    );
    let two = FaultedMesh::new(&pair, &model, &[crack(2, 4.0, 40.0), crack(2, 2.0, 20.0)]);
    assert_eq!(field_of(two.unwrap_err()), "fault[1].tooth");
}

fn never_above(bigger: &[f64], smaller: &[f64]) -> std::result::Result<(), TestCaseError> {
    for (i, (a, b)) in bigger.iter().zip(smaller).enumerate() {
        prop_assert!(
            *a <= b + 1e-12 * b,
            "the larger fault raised K at sample {}: {} > {}",
            i,
            a,
            b
        );
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    #[test]
    fn a_deeper_or_longer_crack_never_raises_k(
        q0 in 0.0f64..14.0, dq in 0.0f64..3.0, lc in 5.0f64..75.0, dl in 0.0f64..20.0,
        nu in 30.0f64..75.0, qe in 0.0f64..6.0,
    ) {
        let (pair, model) = setup(360);
        let nu = nu.to_radians();
        let mk = |profile| vec![Fault::Crack(Crack { reference: Default::default(), gear: Which::Pinion, tooth: 0, angle: nu, profile })];
        let small = mk(CrackProfile::NonThrough { q0: q0 * MM, length: lc * MM });
        let big = mk(CrackProfile::NonThrough { q0: (q0 + dq) * MM, length: (lc + dl).min(75.0) * MM });
        // Skip cracks whose tip leaves the tooth (rejected inputs).
        if let (Ok(a), Ok(b)) = (FaultedMesh::new(&pair, &model, &small), FaultedMesh::new(&pair, &model, &big)) {
            never_above(&b.compute().unwrap().curve.values, &a.compute().unwrap().curve.values)?;
        }
        let t_small = mk(CrackProfile::Through { q0: q0 * MM, qe: qe * MM });
        let t_big = mk(CrackProfile::Through { q0: (q0 + dq) * MM, qe: (qe + dq) * MM });
        if let (Ok(a), Ok(b)) = (FaultedMesh::new(&pair, &model, &t_small), FaultedMesh::new(&pair, &model, &t_big)) {
            never_above(&b.compute().unwrap().curve.values, &a.compute().unwrap().curve.values)?;
        }
    }

    #[test]
    fn a_longer_wider_or_deeper_spall_never_raises_k(
        l in 0.0f64..60.0, dl in 0.0f64..10.0, w in 0.0f64..5.0, dw in 0.0f64..2.0,
        h in 0.0f64..2.0, dh in 0.0f64..1.0, at in 0.0f64..1.0,
    ) {
        let (pair, model) = setup(360);
        let (lo, hi) = Spall::active_flank(&pair, Which::Pinion);
        let rb = pair.pinion.base_radius;
        // Start anywhere that leaves room for the widest spall.
        let w_max = (w + dw) * MM;
        let top = (hi * hi - 2.0 * rb * w_max).sqrt();
        let start = lo + at * (top - lo);
        let s = |l: f64, w: f64, h: f64| vec![Fault::Spall(Spall {
            gear: Which::Pinion, tooth: 0, length: l * MM, width: w * MM, depth: h * MM, start,
        })];
        // A depth beyond the half-thickness at the spall's upper edge is a
        // rejected input (near the tip), not a case of the property.
        prop_assume!(FaultedMesh::new(&pair, &model, &s(l, w + dw, h + dh)).is_ok());
        let k = |f: Vec<Fault>| k_with(&pair, &model, &f);
        let base = k(s(l, w, h));
        never_above(&k(s(l + dl, w, h)), &base)?;
        never_above(&k(s(l, w + dw, h)), &base)?;
        never_above(&k(s(l, w, h + dh)), &base)?;
    }
}
