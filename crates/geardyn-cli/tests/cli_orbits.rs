//! `geardyn continuation` and `geardyn basins`: files, columns, errors.

use assert_cmd::Command;

fn geardyn(args: &[&str]) -> assert_cmd::assert::Assert {
    Command::cargo_bin("geardyn").unwrap().args(args).assert()
}

#[test]
fn continuation_writes_branches_points_and_plots() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("c");
    geardyn(&[
        "continuation",
        "--from",
        "3800",
        "--to",
        "5400",
        "--sweep-step",
        "200",
        "--out",
        out.to_str().unwrap(),
    ])
    .success();
    let branches = std::fs::read_to_string(out.join("branches.csv")).unwrap();
    let header: Vec<&str> = branches.lines().next().unwrap().split(',').collect();
    assert_eq!(
        &header[..5],
        ["branch", "multiplicity", "parent", "point", "parameter"]
    );
    assert!(header.contains(&"stable") && header.contains(&"mu10_im"));
    let points = std::fs::read_to_string(out.join("bifurcation_points.csv")).unwrap();
    let folds: Vec<f64> = points
        .lines()
        .skip(1)
        .filter(|l| l.split(',').nth(1) == Some("fold"))
        .map(|l| l.split(',').nth(3).unwrap().parse().unwrap())
        .collect();
    // The jump's two folds (library tests: 5003.74 and 4128.74 rpm).
    assert_eq!(folds.len(), 2, "{points}");
    assert!(folds.iter().any(|f| (f - 5003.74).abs() < 0.5));
    assert!(folds.iter().any(|f| (f - 4128.74).abs() < 0.5));
    for f in ["summary.json", "continuation.png", "continuation.svg"] {
        assert!(out.join(f).exists(), "{f}");
    }
}

#[test]
fn continuation_in_a_field() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("f");
    geardyn(&[
        "continuation",
        "--field",
        "dynamics.mesh_damping_ratio",
        "--from",
        "0.05",
        "--to",
        "0.1",
        "--speed",
        "3000",
        "--sweep-step",
        "0",
        "--out",
        out.to_str().unwrap(),
    ])
    .success();
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert!(s["parameter"]
        .as_str()
        .unwrap()
        .contains("dynamics.mesh_damping_ratio"));
    assert!(s["branches"][0]["points"].as_u64().unwrap() > 2);
}

#[test]
fn bad_input_is_refused_and_nothing_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x");
    let o = out.to_str().unwrap();
    let a = geardyn(&["continuation", "--from", "0", "--to", "1000", "--out", o]).code(2);
    assert!(String::from_utf8_lossy(&a.get_output().stderr).contains("positive"));
    geardyn(&[
        "continuation",
        "--field",
        "no.such",
        "--from",
        "1",
        "--to",
        "2",
        "--out",
        o,
    ])
    .code(2);
    let a = geardyn(&["basins", "--speed", "4500", "--grid", "1", "--out", o]).code(2);
    assert!(String::from_utf8_lossy(&a.get_output().stderr).contains("grid"));
    assert!(!out.exists());
}

#[test]
fn basins_writes_the_map_and_the_attractors() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("b");
    geardyn(&[
        "basins",
        "--speed",
        "4500",
        "--grid",
        "12",
        "--out",
        out.to_str().unwrap(),
    ])
    .success();
    let atts = std::fs::read_to_string(out.join("attractors.csv")).unwrap();
    assert_eq!(atts.lines().count(), 3, "{atts}");
    let cells = std::fs::read_to_string(out.join("basins.csv")).unwrap();
    assert_eq!(cells.lines().count(), 1 + 144);
    for f in ["summary.json", "basins.png", "basins.svg"] {
        assert!(out.join(f).exists(), "{f}");
    }
}

/// A map stopped after 5 of its 12 rows (exit 130, as Ctrl-C) keeps those
/// rows and writes no map; a rerun without --resume is refused; with
/// --resume it computes the rest, and its map and attractor list equal an
/// uninterrupted run's byte for byte; the store is then removed.
#[test]
fn an_interrupted_basin_map_resumes_with_its_rows_kept() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    let args = |out: &std::path::Path| {
        vec![
            "basins".to_string(),
            "--speed".into(),
            "4500".into(),
            "--grid".into(),
            "12".into(),
            "--threads".into(),
            "1".into(),
            "--out".into(),
            out.to_str().unwrap().into(),
        ]
    };
    let run = |extra: &[&str], out: &std::path::Path| {
        let mut v = args(out);
        v.extend(extra.iter().map(|s| s.to_string()));
        Command::cargo_bin("geardyn").unwrap().args(v).assert()
    };
    let stopped = run(&["--stop-after-rows", "5"], &a).code(130);
    let err = String::from_utf8_lossy(&stopped.get_output().stderr).into_owned();
    assert!(
        err.contains("rows kept") && err.contains("--resume"),
        "{err}"
    );
    let rows = std::fs::read_dir(a.join(".basins-partial/rows"))
        .unwrap()
        .count();
    assert!((5..12).contains(&rows), "{rows} rows kept");
    assert!(!a.join("basins.csv").exists());
    let refused = run(&[], &a).code(2);
    let err = String::from_utf8_lossy(&refused.get_output().stderr).into_owned();
    assert!(err.contains("--resume") && err.contains("--force"), "{err}");
    let resumed = run(&["--resume"], &a).success();
    let err = String::from_utf8_lossy(&resumed.get_output().stderr).into_owned();
    assert!(err.contains(&format!("{rows} of 12 rows done")), "{err}");
    run(&[], &b).success();
    for f in ["basins.csv", "attractors.csv"] {
        assert_eq!(
            std::fs::read(a.join(f)).unwrap(),
            std::fs::read(b.join(f)).unwrap(),
            "{f}"
        );
    }
    assert!(!a.join(".basins-partial").exists());
    // Another speed cannot resume this store.
    run(&["--stop-after-rows", "2"], &a).code(130);
    let mut v = args(&a);
    v[2] = "4600".into();
    v.push("--resume".into());
    let other = Command::cargo_bin("geardyn")
        .unwrap()
        .args(v)
        .assert()
        .code(2);
    let err = String::from_utf8_lossy(&other.get_output().stderr).into_owned();
    assert!(err.contains("other settings"), "{err}");
}
