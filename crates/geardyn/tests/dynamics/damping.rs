//! The mesh-damping settings (issue 23's readings): the damping on the
//! minimum stiffness against its closed form, the damping switched off in
//! the backlash, and the analytic Jacobian and tangent product against
//! central differences of the right-hand side under each setting.

use geardyn::dynamics::{DampingGap, DampingStiffness, RelativeDynamics, DOF, STATES};
use geardyn::ode::OdeSystem;

use crate::common::{contact_pattern, model, seed_params};

/// `c_m = 2 xi sqrt(k_ref m_e)` with `k_ref` the minimum of the contact
/// pattern (K_DOUBLE): the model's damping and the damping part of its mesh
/// force at a state with only `delta_dot` non-zero.
#[test]
fn damping_on_the_minimum_stiffness_is_the_closed_form() {
    let k = contact_pattern();
    let mut p = seed_params();
    let mean = model(p, &k, 3000.0);
    p.damping_stiffness = DampingStiffness::Min;
    let min = model(p, &k, 3000.0);
    let m_e = p.equivalent_mass();
    let expected = 2.0 * p.damping_ratio * (k.min() * m_e).sqrt();
    assert!((min.mesh_damping() - expected).abs() <= 1e-12 * expected);
    assert!((min.mesh_damping() / mean.mesh_damping() - (k.min() / k.mean()).sqrt()).abs() < 1e-12);
    // Deep in contact, at rest but for a relative rotation rate.
    for m in [&mean, &min] {
        let mut x = m.static_state();
        x[DOF + 2] = 0.37;
        let f = m.mesh_force(0.0, &x) - m.elastic_mesh_force(0.0, &x);
        let want = m.mesh_damping() * m.delta_rate(0.0, &x);
        assert!((f - want).abs() <= 1e-9 * want.abs(), "{f} vs {want}");
    }
}

/// In the backlash the mesh force is the damping force alone under
/// `Always` and zero under `InContact`; in contact the two agree to the bit.
#[test]
fn damping_in_contact_only_vanishes_in_the_gap() {
    let k = contact_pattern();
    let mut p = seed_params();
    let always = model(p, &k, 3000.0);
    p.damping_gap = DampingGap::InContact;
    let contact = model(p, &k, 3000.0);
    let b = p.half_backlash;
    let mut x = always.static_state();
    x[DOF + 2] = 0.5;
    let f_always = always.mesh_force(0.0, &x);
    assert_eq!(f_always.to_bits(), contact.mesh_force(0.0, &x).to_bits());
    // Move the relative rotation into the gap: delta = 0.
    let d = always.delta(0.0, &x);
    x[2] -= d / always.length_scale();
    assert!(always.delta(0.0, &x).abs() < 0.01 * b);
    let gap_always = always.mesh_force(0.0, &x);
    let want = always.mesh_damping() * always.delta_rate(0.0, &x);
    assert!((gap_always - want).abs() <= 1e-9 * want.abs());
    assert_eq!(contact.mesh_force(0.0, &x), 0.0);
}

fn fd_check<S: OdeSystem>(sys: &S, tau: f64, y: &[f64]) {
    let n = sys.dim();
    let mut jac = vec![0.0; n * n];
    assert!(sys.jacobian(tau, y, &mut jac));
    let h = 1e-6;
    for k in 0..n {
        let (mut yp, mut ym) = (y.to_vec(), y.to_vec());
        yp[k] += h;
        ym[k] -= h;
        let (mut fp, mut fm) = (vec![0.0; n], vec![0.0; n]);
        sys.rhs(tau, &yp, &mut fp);
        sys.rhs(tau, &ym, &mut fm);
        for i in 0..n {
            let fd = (fp[i] - fm[i]) / (2.0 * h);
            let scale = 1.0 + fd.abs();
            assert!(
                (jac[i * n + k] - fd).abs() < 1e-6 * scale,
                "d f_{i} / d y_{k}: {} vs {fd}",
                jac[i * n + k]
            );
        }
    }
    // The O(n) tangent product (where there is one) equals the dense
    // Jacobian times v.
    let v: Vec<f64> = (0..n).map(|i| (1.0 + i as f64).sin()).collect();
    let (mut f, mut jv) = (vec![0.0; n], vec![0.0; n]);
    if !sys.rhs_tangent(tau, y, &v, &mut f, &mut jv) {
        return;
    }
    let mut f0 = vec![0.0; n];
    sys.rhs(tau, y, &mut f0);
    assert_eq!(f, f0);
    for i in 0..n {
        let dense: f64 = (0..n).map(|j| jac[i * n + j] * v[j]).sum();
        assert!(
            (jv[i] - dense).abs() < 1e-12 * (1.0 + dense.abs()),
            "row {i}"
        );
    }
}

/// The analytic Jacobians of the full and the reduced model, and the
/// reduced tangent product, against central differences, in contact and in
/// the middle of the gap, under every damping setting (away from the
/// switching surface, where the Jacobian is the one-sided one).
#[test]
fn jacobians_follow_the_damping_settings() {
    let k = contact_pattern();
    for gap in [DampingGap::Always, DampingGap::InContact] {
        for stiff in [DampingStiffness::Mean, DampingStiffness::Min] {
            let mut p = seed_params();
            p.damping_gap = gap;
            p.damping_stiffness = stiff;
            let m = model(p, &k, 4000.0);
            let mut x = m.static_state();
            for (i, xi) in x.iter_mut().enumerate().skip(DOF) {
                *xi = 0.05 * (i as f64).cos();
            }
            let contact = x;
            let d = m.delta(0.1, &x);
            x[2] -= d / m.length_scale();
            for state in [contact, x] {
                let s: [f64; STATES] = state;
                fd_check(&m, 0.1, &s);
                let r = RelativeDynamics::new(m.clone());
                fd_check(&r, 0.1, &RelativeDynamics::reduce(&s));
            }
        }
    }
}
