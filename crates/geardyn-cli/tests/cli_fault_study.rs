//! `geardyn fault-study` and `geardyn stiffness --crack/--spall`: files
//! written, consistent with each other and with closed forms.

use assert_cmd::Command;
use serde_json::Value;

fn read_csv(path: &std::path::Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let head = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect();
    (head, rows)
}

#[test]
fn crack_study_summary_matches_its_curves_and_the_closed_form_areas() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("crack");
    Command::cargo_bin("geardyn")
        .unwrap()
        .args(["fault-study", "crack", "--out", out.to_str().unwrap()])
        .assert()
        .success();
    let s: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let h_c = s["definitions"]["crack_start_half_thickness_mm"]
        .as_f64()
        .unwrap();
    let cases = s["studies"][0]["cases"].as_array().unwrap();
    assert_eq!(cases.len(), 6);
    // Table 2's non-through cases: area q0 Lc / 2 over B h_c / sin(60 deg), B = 75 mm.
    let reference = 75.0 * h_c / 60f64.to_radians().sin();
    for (i, (q0, lc)) in [(4.0, 45.0), (6.0, 60.0), (8.0, 75.0)].iter().enumerate() {
        let want = 100.0 * 0.5 * q0 * lc / reference;
        let got = cases[i + 1]["crack_percentage"].as_f64().unwrap();
        assert!(
            (got - want).abs() < 1e-9 * want,
            "case {}: {got} vs {want}",
            i + 2
        );
    }
    // Through cases: B (2 q0 + qe) / 3.
    for (i, (q0, qe)) in [(10.0, 3.0), (12.0, 6.0)].iter().enumerate() {
        let want = 100.0 * 75.0 * (2.0 * q0 + qe) / 3.0 / reference;
        let got = cases[i + 4]["crack_percentage"].as_f64().unwrap();
        assert!((got - want).abs() < 1e-9 * want);
    }
    // The reduction CSV is 100 (k0 - kc) / k0 of the stiffness CSV, and the
    // summary's maximum and its angle are those of the CSV.
    let (_, k) = read_csv(&out.join("crack_cases_stiffness.csv"));
    let (_, p) = read_csv(&out.join("crack_cases_reduction.csv"));
    assert_eq!(k.len(), 3600);
    for (j, case) in cases.iter().enumerate() {
        let mut best = (f64::NEG_INFINITY, 0.0);
        for (rk, rp) in k.iter().zip(&p) {
            let want = 100.0 * (rk[1] - rk[2 + j]) / rk[1];
            assert!((rp[1 + j] - want).abs() < 1e-9);
            if rp[1 + j] > best.0 {
                best = (rp[1 + j], rp[0]);
            }
        }
        assert!((case["max_reduction_pct"].as_f64().unwrap() - best.0).abs() < 1e-9);
        assert!((case["max_reduction_angle_rad"].as_f64().unwrap() - best.1).abs() < 1e-12);
    }
    // The sweep's percentages are the requested ones (linear in the depth scale).
    let sweep = s["studies"][1]["cases"].as_array().unwrap();
    for (i, c) in sweep.iter().enumerate() {
        assert!((c["crack_percentage"].as_f64().unwrap() - 2.0 * i as f64).abs() < 1e-9);
    }
    for f in ["crack_cases_reduction.png", "crack_cases_stiffness.svg"] {
        assert!(std::fs::metadata(out.join(f)).unwrap().len() > 1000, "{f}");
    }
}

#[test]
fn stiffness_with_fault_flags_and_bad_flags() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("k");
    Command::cargo_bin("geardyn")
        .unwrap()
        .args([
            "stiffness",
            "--crack",
            "q0_mm=8,qe_mm=0,lc_mm=75,angle_deg=60",
            "--out",
            out.to_str().unwrap(),
        ])
        .assert()
        .success();
    let (head, rows) = read_csv(&out.join("stiffness.csv"));
    let col = |n: &str| head.iter().position(|h| h == n).unwrap();
    let (healthy, faulty) = (col("healthy_n_per_m"), col("stiffness_n_per_m"));
    let s: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let mean = rows.iter().map(|r| r[faulty]).sum::<f64>() / rows.len() as f64;
    assert!((mean / s["mean_n_per_m"].as_f64().unwrap() - 1.0).abs() < 1e-12);
    assert!(
        rows.iter().all(|r| r[faulty] <= r[healthy]),
        "a crack never raises K"
    );
    // A spall start that is not on the flank (the paper's 97.3 mm): exit 2
    // and the message names the key and the allowed range.
    let assert = Command::cargo_bin("geardyn")
        .unwrap()
        .args([
            "stiffness",
            "--spall",
            "length_mm=35,width_mm=4,depth_mm=1.2,start_mm=97.3",
            "--out",
            dir.path().join("bad").to_str().unwrap(),
        ])
        .assert()
        .code(2);
    let err = String::from_utf8_lossy(&assert.get_output().stderr).to_string();
    assert!(
        err.contains("start_mm") && err.contains("active flank"),
        "{err}"
    );
    Command::cargo_bin("geardyn")
        .unwrap()
        .args(["stiffness", "--crack", "q0_mm=8", "--out", "x"])
        .assert()
        .code(2);
}
