//! Every output of a tiny report under both stiffness models: the same files,
//! the same CSV columns (each name once), the same JSON keys, and no NaN or
//! infinity written anywhere.
//!
//! The report at the tiny resolution runs every command's code path
//! (stiffness, fault studies, simulations, bifurcations, evolutions,
//! indicators); the coupled model's runs take about twice the paper model's.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use assert_cmd::Command;
use serde_json::Value;

/// Every file under `root`, by path relative to it.
fn tree(root: &Path) -> BTreeMap<String, PathBuf> {
    let mut out = BTreeMap::new();
    let mut stack = vec![root.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                let rel = p.strip_prefix(root).unwrap().display().to_string();
                out.insert(rel, p);
            }
        }
    }
    out
}

fn report(dir: &Path, name: &str, config: Option<&Path>) -> PathBuf {
    let out = dir.join(name);
    let mut cmd = Command::cargo_bin("geardyn").unwrap();
    if let Some(c) = config {
        cmd.arg("--config").arg(c);
    }
    cmd.args(["paper", "--tiny", "--no-fe", "--out"])
        .arg(&out)
        .assert()
        .success();
    out
}

/// The dotted key paths of a JSON value; a `null` where the other model has
/// an object counts as that object's keys being absent, so it is compared
/// only above that level.
fn keys(v: &Value, prefix: &str, out: &mut BTreeSet<String>) {
    if let Value::Object(m) = v {
        for (k, x) in m {
            let p = format!("{prefix}{k}");
            out.insert(p.clone());
            keys(x, &format!("{p}."), out);
        }
    }
}

/// Paths under which one side has `null` and the other an object.
fn null_objects(a: &Value, b: &Value, prefix: &str, out: &mut Vec<String>) {
    if let (Value::Object(x), Value::Object(y)) = (a, b) {
        for (k, va) in x {
            if let Some(vb) = y.get(k) {
                let p = format!("{prefix}{k}");
                match (va, vb) {
                    (Value::Null, Value::Object(_)) | (Value::Object(_), Value::Null) => {
                        out.push(format!("{p}."))
                    }
                    _ => null_objects(va, vb, &format!("{p}."), out),
                }
            }
        }
    }
}

fn header(p: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(p).unwrap();
    text.lines()
        .next()
        .unwrap_or("")
        .split(',')
        .map(String::from)
        .collect()
}

fn assert_finite_csv(p: &Path) {
    let text = std::fs::read_to_string(p).unwrap();
    for (i, line) in text.lines().enumerate().skip(1) {
        for cell in line.split(',') {
            let c = cell.trim().to_ascii_lowercase();
            assert!(
                !matches!(
                    c.as_str(),
                    "nan" | "inf" | "-inf" | "+inf" | "infinity" | "-infinity"
                ),
                "{}: line {}: {cell}",
                p.display(),
                i + 1
            );
        }
    }
}

#[test]
fn both_models_write_the_same_columns_and_keys() {
    let dir = tempfile::tempdir().unwrap();
    let coupled_toml = dir.path().join("coupled.toml");
    let text = geardyn_builtin_with_coupled();
    std::fs::write(&coupled_toml, text).unwrap();
    let (paper, coupled) = std::thread::scope(|s| {
        let a = s.spawn(|| report(dir.path(), "paper", None));
        let b = s.spawn(|| report(dir.path(), "coupled", Some(&coupled_toml)));
        (a.join().unwrap(), b.join().unwrap())
    });
    let (tp, tc) = (tree(&paper), tree(&coupled));
    let data = |t: &BTreeMap<String, PathBuf>| -> BTreeSet<String> {
        t.keys()
            .filter(|k| k.ends_with(".csv") || k.ends_with(".json"))
            .cloned()
            .collect()
    };
    assert_eq!(
        data(&tp),
        data(&tc),
        "the same data files under both models"
    );
    let mut csvs = 0;
    for (rel, p) in &tp {
        if rel.ends_with(".csv") {
            csvs += 1;
            let (hp, hc) = (header(p), header(&tc[rel]));
            let unique: BTreeSet<&String> = hp.iter().collect();
            assert_eq!(unique.len(), hp.len(), "{rel}: a column twice: {hp:?}");
            assert_eq!(hp, hc, "{rel}: other columns under the coupled model");
            assert_finite_csv(p);
            assert_finite_csv(&tc[rel]);
        }
        if rel.ends_with(".json") {
            let text_p = std::fs::read_to_string(p).unwrap();
            let text_c = std::fs::read_to_string(&tc[rel]).unwrap();
            for (t, which) in [(&text_p, "paper"), (&text_c, "coupled")] {
                assert!(
                    !t.contains("NaN") && !t.contains("Infinity"),
                    "{which} {rel}: a non-finite number"
                );
            }
            let (vp, vc): (Value, Value) = (
                serde_json::from_str(&text_p).unwrap(),
                serde_json::from_str(&text_c).unwrap(),
            );
            let mut skip = Vec::new();
            null_objects(&vp, &vc, "", &mut skip);
            let mut kp = BTreeSet::new();
            let mut kc = BTreeSet::new();
            keys(&vp, "", &mut kp);
            keys(&vc, "", &mut kc);
            let keep = |k: &String| !skip.iter().any(|s| k.starts_with(s.as_str()));
            let kp: BTreeSet<&String> = kp.iter().filter(|k| keep(k)).collect();
            let kc: BTreeSet<&String> = kc.iter().filter(|k| keep(k)).collect();
            // Lists of cases are compared by their first element only (the
            // keys of one case), which `keys` does not enter: arrays are leaves.
            assert_eq!(kp, kc, "{rel}: other keys under the coupled model");
        }
    }
    assert!(csvs >= 20, "{csvs} CSV files");
}

/// The built-in scenario with `stiffness.model = "coupled"`.
fn geardyn_builtin_with_coupled() -> String {
    let text = geardyn_scenario::BUILTIN_TOML;
    assert!(text.contains("model = \"paper\""));
    text.replace("model = \"paper\"", "model = \"coupled\"")
}
