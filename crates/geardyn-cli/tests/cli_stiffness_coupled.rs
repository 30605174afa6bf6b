//! `geardyn stiffness` with `stiffness.model = "coupled"`: the outputs say
//! which model made them and agree with each other; the default stays the
//! paper model.

use assert_cmd::Command;
use serde_json::Value;

fn run(config: Option<&str>, extra: &[&str]) -> (Value, String) {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("k");
    let mut cmd = Command::cargo_bin("geardyn").unwrap();
    if let Some(text) = config {
        let path = dir.path().join("s.toml");
        std::fs::write(&path, text).unwrap();
        cmd.args(["--config", path.to_str().unwrap()]);
    }
    cmd.args(["stiffness", "--out", out.to_str().unwrap()])
        .args(extra)
        .assert()
        .success();
    let s: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let csv = std::fs::read_to_string(out.join("stiffness.csv")).unwrap();
    (s, csv)
}

fn coupled_scenario() -> String {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("g.toml");
    Command::cargo_bin("geardyn")
        .unwrap()
        .args(["init", path.to_str().unwrap()])
        .assert()
        .success();
    std::fs::read_to_string(&path)
        .unwrap()
        .replace("model = \"paper\"", "model = \"coupled\"")
}

#[test]
fn coupled_model_outputs_name_it_and_agree() {
    let (paper, _) = run(None, &[]);
    assert!(paper["model"].as_str().unwrap().starts_with("paper"));
    let (s, csv) = run(Some(&coupled_scenario()), &[]);
    assert!(s["model"].as_str().unwrap().starts_with("coupled"));
    let head: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = |n: &str| head.iter().position(|h| *h == n).unwrap();
    let rows: Vec<Vec<f64>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 3600);
    let load = s["load_n"].as_f64().unwrap();
    for r in &rows {
        // STE times the secant stiffness is the load.
        assert!(
            (r[col("loaded_ste_um")] * 1e-6 * r[col("stiffness_n_per_m")] / load - 1.0).abs()
                < 1e-9
        );
        assert!(r[col("largest_share")] > 0.0 && r[col("largest_share")] <= 1.0);
    }
    // The paper column is the paper model's own output.
    let paper_mean = s["paper_mean_n_per_m"].as_f64().unwrap();
    assert!((paper_mean / paper["mean_n_per_m"].as_f64().unwrap() - 1.0).abs() < 1e-12);
    let mean: f64 = rows
        .iter()
        .map(|r| r[col("stiffness_n_per_m")])
        .sum::<f64>()
        / 3600.0;
    assert!((mean / s["mean_n_per_m"].as_f64().unwrap() - 1.0).abs() < 1e-12);
    // A crack lowers the coupled stiffness somewhere and nowhere raises it.
    let (_, cracked) = run(
        Some(&coupled_scenario()),
        &["--crack", "q0_mm=8,qe_mm=0,lc_mm=75,angle_deg=60"],
    );
    let kc: Vec<f64> = cracked
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(1).unwrap().parse().unwrap())
        .collect();
    let drop = rows
        .iter()
        .zip(&kc)
        .map(|(r, k)| 1.0 - k / r[col("stiffness_n_per_m")])
        .fold(f64::MIN, f64::max);
    assert!(drop > 0.005, "{drop}");
    assert!(rows
        .iter()
        .zip(&kc)
        .all(|(r, k)| *k <= r[col("stiffness_n_per_m")] * (1.0 + 1e-9)));
}
