//! Load-extended (tip-corner) contact in the coupled mesh stiffness.

use geardyn::geometry::GearPair;
use geardyn::stiffness::{CoupledModel, CoupledParams, StiffnessParams};

fn section_params() -> StiffnessParams {
    StiffnessParams {
        slices: 1,
        axial_correction: false,
        ..StiffnessParams::default()
    }
}

fn seed() -> (GearPair, CoupledModel) {
    let pair = GearPair::seed_paper();
    let model = CoupledModel::new(&pair, &section_params(), &CoupledParams::default()).unwrap();
    (pair, model)
}

#[test]
fn diagnostics_corner() {
    let (pair, model) = seed();
    let rb1 = pair.pinion.base_radius;
    for (a, t, kfe) in [(4.965517, 1917.7180, 1.420276e9), (11.793103, 1759.6380, 1.314294e9), (6.206897, 1613.0717, 1.107752e9), (0.0, 1054.8020, 1.438458e9)] {
        let theta = f64::to_radians(a);
        let rolls = model.section_rolls(theta);
        let p = pair.transverse_base_pitch;
        for s in [rolls[0].1 - p, rolls.last().unwrap().1 + p] {
            if let Some(c) = model.corners().contact(s) {
                println!("{a}: corner {:?} s {:.4} mm gap {:.3} um lambda {:.5} tilt {:.5} touch r {:.3} roll {:.3}", c.side, s * 1e3, c.gap * 1e6, c.closure, c.tilt, c.touch_radius * 1e3, c.touch_roll * 1e3);
            }
        }
        let f = t / rb1;
        let hi = model.solve_section(&rolls, Some(f), 0.0).unwrap();
        let k = model.two_step_stiffness(theta, f, true).unwrap();
        println!("{a}: k {k:.5e} fe {kfe:.5e} err {:+.2}% delta {:.3} um it {} pairs {:?}", 100.0 * (k - kfe) / kfe, hi.approach * 1e6, hi.iterations, hi.pairs);
    }
}
