//! The held-out test of the diagnosis at 20 dB: recordings through a
//! transfer path the library does not use (`heldout_path`), with a 2 %
//! speed drift and a 0.5 % fluctuation, faults on other teeth and at sizes
//! between the library's grid points, 20 trials per class. The issue's
//! criteria: a crack of at least 20 % and a spall of at least 10 mm
//! detected in at least 95 % of the trials, false alarms on the healthy
//! pair in at most 5 %, the severity error at most 15 % of the library's
//! range. (`geardyn bench heldout` gives the table at 10 and 0 dB too.)

use geardyn::diagnose::FaultType;
use geardyn_scenario::heldout::{run, HeldOutSettings};
use geardyn_scenario::Scenario;

#[test]
fn heldout_recordings_at_20_db_meet_the_detection_false_alarm_and_severity_criteria() {
    let dir = tempfile_dir();
    let settings = HeldOutSettings {
        snr_db: vec![20.0],
        ..HeldOutSettings::default()
    };
    assert_eq!(settings.trials, 20);
    let (trials, rows) = run(&Scenario::builtin(), &settings, Some(&dir)).unwrap();
    assert_eq!(trials.len(), 60);
    for r in &rows {
        eprintln!("{r:?}");
        match r.truth {
            FaultType::Healthy => assert!(r.detected <= 0.05, "false alarms {r:?}"),
            _ => {
                assert!(r.detected >= 0.95, "detection {r:?}");
                assert!(r.correct_type >= 0.95, "type {r:?}");
                assert!(r.mean_severity_error <= 0.15, "severity {r:?}");
            }
        }
    }
    // Held out: every fault is off the library's grid and off tooth 0.
    for t in trials.iter().filter(|t| t.truth != FaultType::Healthy) {
        assert!(
            t.tooth != 0 && (t.severity / 5.0).fract().abs() > 1e-6,
            "{t:?}"
        );
    }
    std::fs::remove_dir_all(dir).ok();
}

fn tempfile_dir() -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("geardyn-heldout-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}
