//! `geardyn bifurcation` and `geardyn evolve`: thread-count independent
//! files, consistent tables, interruption, parameter errors.

use std::path::Path;
use std::time::Duration;

use assert_cmd::Command;
use serde_json::Value;

fn bifurcation(out: &Path, threads: &str, extra: &[&str]) {
    let mut args = vec![
        "bifurcation",
        "--from",
        "4600",
        "--to",
        "5200",
        "--step",
        "100",
        "--points",
        "64",
        "--transient-mesh-periods",
        "200",
        "--threads",
        threads,
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    Command::cargo_bin("geardyn")
        .unwrap()
        .args(&args)
        .assert()
        .success();
}

fn files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut v: Vec<(String, Vec<u8>)> = Vec::new();
    for e in walk(dir) {
        let rel = e.strip_prefix(dir).unwrap().display().to_string();
        v.push((rel, std::fs::read(&e).unwrap()));
    }
    v.sort();
    v
}

fn walk(dir: &Path) -> Vec<std::path::PathBuf> {
    let mut out = Vec::new();
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            out.extend(walk(&p));
        } else {
            out.push(p);
        }
    }
    out
}

#[test]
fn bifurcation_files_are_identical_on_one_and_two_threads() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("t1"), dir.path().join("t2"));
    bifurcation(&a, "1", &["--detail", "5000"]);
    bifurcation(&b, "2", &["--detail", "5000"]);
    let (fa, fb) = (files(&a), files(&b));
    let names: Vec<&String> = fa.iter().map(|f| &f.0).collect();
    for want in [
        "section.csv",
        "cases.csv",
        "cases.json",
        "bifurcation.png",
        "exponent.svg",
        "force_extremes.png",
    ] {
        assert!(
            names.iter().any(|n| *n == want),
            "missing {want}: {names:?}"
        );
    }
    assert!(names.iter().any(|n| n.ends_with("detail.png")));
    assert_eq!(fa.len(), fb.len());
    for (x, y) in fa.iter().zip(&fb) {
        assert_eq!(x.0, y.0);
        assert!(x.1 == y.1, "{} differs between 1 and 2 threads", x.0);
    }
    // The table and the JSON hold the same cases; the section has `points` per speed.
    let j: Value = serde_json::from_slice(&std::fs::read(a.join("cases.json")).unwrap()).unwrap();
    assert_eq!(j["complete"], true);
    let cases = j["cases"].as_array().unwrap();
    assert_eq!(cases.len(), 7);
    let csv = std::fs::read_to_string(a.join("cases.csv")).unwrap();
    assert_eq!(csv.lines().count(), 8);
    let sec = std::fs::read_to_string(a.join("section.csv")).unwrap();
    assert_eq!(sec.lines().count(), 1 + 7 * 64);
    let head: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let mut unique = head.clone();
    unique.sort_unstable();
    unique.dedup();
    assert_eq!(unique.len(), head.len(), "a column twice: {head:?}");
    let col = |n: &str| head.iter().position(|h| *h == n).unwrap();
    for (row, c) in csv.lines().skip(1).zip(cases) {
        let f: Vec<&str> = row.split(',').collect();
        assert_eq!(f[col("label")], c["label"].as_str().unwrap());
        let fmin: f64 = f[col("mesh_force_min_n")].parse().unwrap();
        assert_eq!(fmin, c["mesh_force_min_n"].as_f64().unwrap());
    }
}

#[test]
fn continuation_writes_both_legs() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("c");
    bifurcation(&out, "2", &["--mode", "continuation"]);
    let csv = std::fs::read_to_string(out.join("cases.csv")).unwrap();
    let legs: Vec<&str> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap())
        .collect();
    assert_eq!(legs.iter().filter(|l| **l == "up").count(), 7);
    assert_eq!(legs.iter().filter(|l| **l == "down").count(), 7);
}

/// SIGINT during a long sweep: exit code 130, and the files on disk are
/// whole and agree with each other (`complete: false`, fewer cases).
#[test]
fn ctrl_c_leaves_the_finished_cases_written() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("int");
    let bin = assert_cmd::cargo::cargo_bin("geardyn");
    let mut child = std::process::Command::new(bin)
        .args([
            "bifurcation",
            "--from",
            "1000",
            "--to",
            "10000",
            "--step",
            "10",
            "--mode",
            "continuation",
            "--out",
            out.to_str().unwrap(),
        ])
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_secs(3));
    let st = std::process::Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(st.success());
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(130));
    let j: Value = serde_json::from_slice(&std::fs::read(out.join("cases.json")).unwrap()).unwrap();
    assert_eq!(j["complete"], false);
    let n = j["cases"].as_array().unwrap().len();
    assert!(n > 0 && n < 1802, "{n} cases");
    let csv = std::fs::read_to_string(out.join("cases.csv")).unwrap();
    assert_eq!(csv.lines().count(), n + 1);
    // No temporary file left behind.
    assert!(walk(&out)
        .iter()
        .all(|p| !p.display().to_string().ends_with(".tmp")));
}

#[test]
fn evolve_a_scenario_field() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("e");
    Command::cargo_bin("geardyn")
        .unwrap()
        .args([
            "evolve",
            "dynamics.te_amplitude_um",
            "--from",
            "0",
            "--to",
            "20",
            "--step",
            "10",
            "--speed",
            "4000",
            "--points",
            "64",
            "--transient-mesh-periods",
            "200",
            "--out",
            out.to_str().unwrap(),
        ])
        .assert()
        .success();
    let j: Value = serde_json::from_slice(&std::fs::read(out.join("cases.json")).unwrap()).unwrap();
    let c = j["cases"].as_array().unwrap();
    assert_eq!(c.len(), 3);
    // No transmission error and a mesh-periodic stiffness still vibrate
    // (parametric excitation), but the force range must grow with the TE
    // amplitude at 4000 rpm, below the impact speed.
    let range = |i: usize| {
        c[i]["mesh_force_max_n"].as_f64().unwrap() - c[i]["mesh_force_min_n"].as_f64().unwrap()
    };
    assert!(
        range(0) < range(1) && range(1) < range(2),
        "{} {} {}",
        range(0),
        range(1),
        range(2)
    );
}

#[test]
fn evolve_rejects_unknown_and_non_numeric_fields_and_impossible_faults() {
    for (param, needle) in [
        ("dynamics.nope", "no field `nope`"),
        ("dynamics.te_projection", "not a number"),
    ] {
        let a = Command::cargo_bin("geardyn")
            .unwrap()
            .args(
                [
                    param, "--from", "0", "--to", "1", "--step", "1", "--speed", "3000",
                ]
                .iter()
                .fold(vec!["evolve"], |mut v, s| {
                    v.push(s);
                    v
                }),
            )
            .assert()
            .code(2);
        let err = String::from_utf8_lossy(&a.get_output().stderr).to_string();
        assert!(err.contains(needle), "{param}: {err}");
    }
}

#[test]
fn evolve_crack_and_spall_grow_the_fault_and_refuse_impossible_sizes() {
    let dir = tempfile::tempdir().unwrap();
    for (kind, to, col) in [("crack", "60", "crack"), ("spall", "70", "spall")] {
        let out = dir.path().join(kind);
        Command::cargo_bin("geardyn")
            .unwrap()
            .args([
                "evolve",
                kind,
                "--from",
                "0",
                "--to",
                to,
                "--step",
                to,
                "--speed",
                "3500",
                "--points",
                "20",
                "--transient-mesh-periods",
                "150",
                "--no-exponent",
                "--out",
            ])
            .arg(&out)
            .assert()
            .success();
        let j: Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("cases.json")).unwrap())
                .unwrap();
        let c = j["cases"].as_array().unwrap();
        assert_eq!(c.len(), 2, "{col}");
        // A fault lowers K on its tooth, so the largest dynamic transmission
        // error grows with it.
        let dmax = |i: usize| c[i]["delta_max_um"].as_f64().unwrap();
        assert!(dmax(1) > dmax(0), "{kind}: {} vs {}", dmax(1), dmax(0));
        assert_eq!(
            j["settings"]["clock"].as_str().unwrap(),
            "revolution",
            "a fault's section is taken once per revolution"
        );
    }
    for (kind, to, needle) in [
        ("crack", "150", "crack.q_mm"),
        ("spall", "90", "spall.length_mm"),
    ] {
        let a = Command::cargo_bin("geardyn")
            .unwrap()
            .args([
                "evolve", kind, "--from", "0", "--to", to, "--step", to, "--speed", "3500", "--out",
            ])
            .arg(dir.path().join("bad"))
            .assert()
            .code(2);
        let err = String::from_utf8_lossy(&a.get_output().stderr).to_string();
        assert!(err.contains(needle), "{kind}: {err}");
    }
}
