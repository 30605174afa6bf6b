use geardyn_scenario::heldout::{run, HeldOutSettings};
use geardyn_scenario::Scenario;

#[test]
fn probe() {
    let s = Scenario::builtin();
    let dir = std::env::temp_dir().join("geardyn-probe-cache");
    let mut settings = HeldOutSettings { trials: 3, snr_db: vec![20.0], ..HeldOutSettings::default() };
    if let Ok(d) = std::env::var("DEG") { settings.estimate.gain_degree = d.parse().unwrap(); }
    if let Ok(d) = std::env::var("TRIALS") { settings.trials = d.parse().unwrap(); }
    if std::env::var("SAMEPATH").is_ok() { settings.path = geardyn::sensor::HousingPath::default(); settings.drift_fraction = 0.0; }
    let t0 = std::time::Instant::now();
    let (trials, rows) = run(&s, &settings, Some(&dir)).unwrap();
    for t in &trials { println!("{t:?}"); }
    for r in &rows { println!("{r:?}"); }
    println!("{:.1} s", t0.elapsed().as_secs_f64());
}
