//! `geardyn paper` at the tiny test resolution: every file of the report is
//! written, every figure is a valid PNG (with its SVG but for the dense
//! detail panels), the page refers only to files that exist, long
//! tables are whole in NPY beside a decimated CSV as the manifest says, the
//! single-file page embeds every figure, and claims.json holds every claim
//! ID of `shared/seed/CLAIMS.md` with a verdict and its checks.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use assert_cmd::Command;
use serde_json::Value;

/// The claim IDs of shared/seed/CLAIMS.md.
const IDS: [&str; 31] = [
    "G1", "S1", "S2", "S3", "S4", "S5", "S6", "S7", "S8", "D1", "D2", "D3", "D4", "C1", "C2", "C3",
    "C4", "C5", "C6", "C7", "C8", "P1", "P2", "P3", "P4", "P5", "P6", "P7", "I1", "I2", "I3",
];

fn files(root: &Path, ext: &str) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![root.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == ext) {
                out.push(p);
            }
        }
    }
    out
}

#[test]
fn the_tiny_report_is_complete_and_consistent() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("report");
    Command::cargo_bin("geardyn")
        .unwrap()
        .args([
            "paper",
            "--tiny",
            "--single-file",
            "--readings",
            "backlash_40um_full",
            "--out",
        ])
        .arg(&out)
        .assert()
        .success();
    for f in ["index.html", "report.html", "claims.json", "scenario.toml"] {
        assert!(out.join(f).is_file(), "{f}");
    }
    // No staging folder is left beside the report.
    let left: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(left, vec!["report".to_string()]);

    // Every PNG decodes; its SVG is there but for the dense detail panels;
    // every SVG is a closed SVG document.
    let pngs = files(&out.join("figures"), "png");
    assert!(pngs.len() >= 30, "{} figures", pngs.len());
    let mut svgs = 0;
    for p in &pngs {
        let dec = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(p).unwrap()));
        let mut reader = dec
            .read_info()
            .unwrap_or_else(|e| panic!("{}: {e}", p.display()));
        let mut buf = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut buf).unwrap();
        assert!(info.width >= 400 && info.height >= 300, "{}", p.display());
        let svg = p.with_extension("svg");
        if let Ok(text) = std::fs::read_to_string(&svg) {
            assert!(
                text.contains("<svg") && text.trim_end().ends_with("</svg>"),
                "{}",
                svg.display()
            );
            svgs += 1;
        } else {
            let name = p.file_name().unwrap().to_string_lossy();
            assert!(
                name == "detail.png" || name == "phase3d.png" || name == "basins.png",
                "only dense figures lose their SVG: {}",
                p.display()
            );
        }
    }
    assert!(
        svgs * 2 >= pngs.len(),
        "{svgs} SVGs of {} figures",
        pngs.len()
    );

    // Long tables: whole in NPY beside a CSV of every k-th row, as the
    // manifest lists them; every data file is in the manifest.
    let m: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("data/manifest.json")).unwrap())
            .unwrap();
    let listed: BTreeSet<String> = m["files"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|f| {
            let mut v = vec![f["path"].as_str().unwrap().to_string()];
            if let Some(full) = f["full"]["path"].as_str() {
                v.push(full.to_string());
            }
            v
        })
        .collect();
    let mut on_disk = BTreeSet::new();
    for ext in [
        "csv", "npy", "json", "md", "inp", "frd", "dat", "log", "geo",
    ] {
        for p in files(&out.join("data"), ext) {
            let rel = p.strip_prefix(out.join("data")).unwrap();
            let rel = rel.to_string_lossy().replace('\\', "/");
            if rel != "manifest.json" {
                on_disk.insert(rel);
            }
        }
    }
    assert_eq!(
        on_disk.difference(&listed).count(),
        0,
        "{:?}",
        on_disk.difference(&listed)
    );
    let mut long = 0;
    for f in m["files"].as_array().unwrap() {
        let Some(stride) = f["stride"].as_u64() else {
            continue;
        };
        long += 1;
        let csv_path = out.join("data").join(f["path"].as_str().unwrap());
        let csv = std::fs::read_to_string(&csv_path).unwrap();
        let rows = csv.lines().count() - 1;
        let full_rows = f["full"]["rows"].as_u64().unwrap() as usize;
        assert_eq!(
            rows,
            full_rows.div_ceil(stride as usize),
            "{}",
            csv_path.display()
        );
        assert!(rows <= 500);
        // The NPY's header names the CSV's columns and holds every row, and
        // its records fill the file exactly.
        let b = std::fs::read(out.join("data").join(f["full"]["path"].as_str().unwrap())).unwrap();
        assert_eq!(&b[..8], b"\x93NUMPY\x01\x00");
        let hlen = u16::from_le_bytes([b[8], b[9]]) as usize;
        let h = std::str::from_utf8(&b[10..10 + hlen]).unwrap();
        assert!(h.contains(&format!("'shape': ({full_rows},)")), "{h}");
        let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
        let mut record = 0;
        for name in &header {
            let at = h
                .find(&format!("('{name}', '"))
                .unwrap_or_else(|| panic!("{name} in {h}"));
            let ty = &h[at + name.len() + 6..];
            record += if ty.starts_with("<f4") {
                4
            } else {
                ty[2..]
                    .split('\'')
                    .next()
                    .unwrap()
                    .parse::<usize>()
                    .unwrap()
            };
        }
        assert_eq!(
            b.len() - 10 - hlen,
            record * full_rows,
            "{}",
            csv_path.display()
        );
        // The second CSV row is the NPY's row `stride`: compare one float32.
        if header[0] == "time_s" && rows > 1 {
            let t: f64 = csv
                .lines()
                .nth(2)
                .unwrap()
                .split(',')
                .next()
                .unwrap()
                .parse()
                .unwrap();
            let at = 10 + hlen + record * stride as usize;
            let t32 = f32::from_le_bytes(b[at..at + 4].try_into().unwrap());
            assert_eq!(t32, t as f32, "{}", csv_path.display());
        }
    }
    assert!(long >= 10, "{long} long tables");

    // The single file embeds every figure and refers to no file.
    let one = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert_eq!(
        one.matches("<img src=\"data:image/png;base64,").count(),
        pngs.len()
    );
    assert!(!one.contains("src=\"figures/") && !one.contains("href=\"figures/"));
    // Its links to figures go to the embedded figures.
    for part in one.split("href=\"#fig-").skip(1) {
        let id = part.split('"').next().unwrap();
        assert!(
            one.contains(&format!("id=\"fig-{id}\"")),
            "no embedded figure {id}"
        );
    }
    assert!(
        one.contains("[pair.pinion]") && one.contains("[load]"),
        "the scenario is written out"
    );
    // Figures live under figures/, data under data/, never mixed.
    assert!(files(&out.join("data"), "png").is_empty());
    assert!(files(&out.join("data"), "csv").len() >= 20);

    // The page: every image and link it names exists, and every figure has a caption.
    let html = std::fs::read_to_string(out.join("index.html")).unwrap();
    let mut refs = BTreeSet::new();
    for attr in ["src=\"", "href=\""] {
        for part in html.split(attr).skip(1) {
            let r = part.split('"').next().unwrap();
            if !r.starts_with('#') {
                refs.insert(r.to_string());
            }
        }
    }
    for r in &refs {
        assert!(out.join(r).exists(), "index.html refers to missing {r}");
    }
    assert_eq!(
        html.matches("<figure>").count(),
        html.matches("<figcaption>").count()
    );
    assert_eq!(
        html.matches("<img ").count(),
        pngs.len(),
        "every figure is shown"
    );

    check_orbits_section(&out, &html);

    // claims.json: every claim, a verdict from the rule, and its checks.
    let j: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("claims.json")).unwrap()).unwrap();
    let claims = j["claims"].as_array().unwrap();
    let ids: Vec<&str> = claims.iter().map(|c| c["id"].as_str().unwrap()).collect();
    assert_eq!(ids, IDS.to_vec());
    // S3 names the three candidate reference areas of the crack percentage:
    // B h_c / sin(nu), B h_c and 2 B h_c, so at the crack angle 60 deg the
    // half-section is sin(60 deg) of the centre-line area and the root
    // section twice the half-section (to the printed mm^2).
    let s3 = claims[3]["note"].as_str().unwrap();
    let area = |name: &str| -> f64 {
        let at = s3
            .find(&format!(" mm^2 ({name}"))
            .unwrap_or_else(|| panic!("{name} in {s3}"));
        s3[..at].rsplit(' ').next().unwrap().parse().unwrap()
    };
    let (centre, half, root) = (
        area("centre_line"),
        area("half_section"),
        area("root_section"),
    );
    assert!(
        (half / centre - 60f64.to_radians().sin()).abs() < 2e-3,
        "{s3}"
    );
    assert!((root / half - 2.0).abs() < 2e-3, "{s3}");
    assert!(s3.contains("this run uses centre_line"), "{s3}");
    for c in claims {
        let v = c["verdict"].as_str().unwrap();
        assert!(
            ["reproduced", "partly", "not_reproduced", "not_run"].contains(&v),
            "{v}"
        );
        let checks = c["checks"].as_array().unwrap();
        let pass = checks
            .iter()
            .filter(|k| k["pass"] == Value::Bool(true))
            .count();
        // The verdict follows from the checks by the stated rule.
        let expected = if v == "not_run" {
            v
        } else if pass == checks.len() {
            "reproduced"
        } else if pass > 0 {
            "partly"
        } else {
            "not_reproduced"
        };
        assert_eq!(v, expected, "{}", c["id"]);
        assert!(v == "not_run" || !checks.is_empty(), "{}", c["id"]);
        assert!(html.contains(&format!("id=\"claim-{}\"", c["id"].as_str().unwrap())));
    }
    let n = &j["counts"];
    let total: u64 = ["reproduced", "partly", "not_reproduced", "not_run"]
        .iter()
        .map(|k| n[k].as_u64().unwrap())
        .sum();
    assert_eq!(total as usize, IDS.len());
    // The FE check does not run at the tiny resolution, and says so.
    assert_eq!(claims[1]["verdict"], "not_run");

    // The one reading asked for: every claim has its verdict under it, and
    // the page has the table.
    let runs = j["readings"].as_array().unwrap();
    assert_eq!(runs.len(), 1);
    assert_eq!(runs[0]["name"], "backlash_40um_full");
    assert_eq!(runs[0]["changes"][0], "dynamics.half_backlash_um = 20.0");
    assert!(runs[0]["error"].is_null());
    for c in claims {
        let v = c["readings"]["backlash_40um_full"].as_str().unwrap();
        assert!(["reproduced", "partly", "not_reproduced", "not_run"].contains(&v));
    }
    assert!(html.contains("id=\"readings\""));
    assert!(j["readings_unavailable"].is_array());
    // Each claim that neither the default nor the reading reproduces names
    // its closest reading and exactly its failing checks there.
    let mut nearest = 0;
    for c in claims {
        let v = c["verdict"].as_str().unwrap();
        let r = c["readings"]["backlash_40um_full"].as_str().unwrap();
        let unreproduced = v != "reproduced" && v != "not_run" && r != "reproduced";
        assert_eq!(c.get("nearest").is_some(), unreproduced, "{}", c["id"]);
        if let Some(n) = c.get("nearest") {
            nearest += 1;
            assert!(["default", "backlash_40um_full"].contains(&n["reading"].as_str().unwrap()));
            let (p, k) = (n["passed"].as_u64().unwrap(), n["checks"].as_u64().unwrap());
            assert_eq!(n["off"].as_array().unwrap().len() as u64, k - p);
            assert!(n["off"]
                .as_array()
                .unwrap()
                .iter()
                .all(|o| o["pass"] == false));
            assert!(html.contains(&format!(
                "<a href=\"#claim-{}\">{}</a>: reproduced by no reading",
                c["id"].as_str().unwrap(),
                c["id"].as_str().unwrap()
            )));
        }
    }
    assert!(nearest > 0);

    // scenario.toml is exactly a scenario geardyn accepts.
    Command::cargo_bin("geardyn")
        .unwrap()
        .arg("--config")
        .arg(out.join("scenario.toml"))
        .args(["geometry", "--json"])
        .assert()
        .success();

    // An existing report is not overwritten without --force.
    let a = Command::cargo_bin("geardyn")
        .unwrap()
        .args(["paper", "--tiny", "--out"])
        .arg(&out)
        .assert()
        .code(2);
    let err = String::from_utf8_lossy(&a.get_output().stderr).into_owned();
    assert!(err.contains("--force"), "{err}");

    // An unknown reading is refused before anything runs.
    let a = Command::cargo_bin("geardyn")
        .unwrap()
        .args(["paper", "--tiny", "--readings", "nope", "--out"])
        .arg(dir.path().join("other"))
        .assert()
        .code(2);
    let err = String::from_utf8_lossy(&a.get_output().stderr).into_owned();
    assert!(
        err.contains("no reading \"nope\"") && err.contains("torque_on_other_gear"),
        "{err}"
    );
    assert!(!dir.path().join("other").exists());
}

/// The rows of a CSV as maps from column name to cell.
fn csv_rows(p: &Path) -> Vec<std::collections::BTreeMap<String, String>> {
    let text = std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    let mut lines = text.lines();
    let head: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    lines
        .map(|l| {
            head.iter()
                .cloned()
                .zip(l.split(',').map(String::from))
                .collect()
        })
        .collect()
}

/// The periodic-orbit section of the report: its files, and every fold of
/// the period-1 branch inside a jump of the up/down sweeps that the same
/// report ran (read from its sweep.csv and decided here, independently of
/// the report's own rule): the fold lies between two consecutive sweep
/// speeds across which one leg's largest delta jumps (by more than ten times
/// its median change between neighbouring speeds) while the two legs agree
/// at one end of the interval and differ at the other (the end of the
/// hysteresis band).
fn check_orbits_section(out: &Path, html: &str) {
    let data = out.join("data/orbits_healthy");
    for f in [
        "branches.csv",
        "bifurcation_points.csv",
        "summary.json",
        "sweep.csv",
        "folds.json",
        "basins/basins.csv",
        "basins/attractors.csv",
        "basins/summary.json",
    ] {
        assert!(data.join(f).is_file(), "data/orbits_healthy/{f}");
    }
    for f in ["continuation.png", "continuation.svg", "basins/basins.png"] {
        assert!(
            out.join("figures/orbits_healthy").join(f).is_file(),
            "figures/orbits_healthy/{f}"
        );
    }
    assert!(html.contains("id=\"orbits\""));

    // The sweep, by leg, in increasing speed.
    let sweep = csv_rows(&data.join("sweep.csv"));
    let leg = |name: &str| -> Vec<(f64, f64)> {
        let mut v: Vec<(f64, f64)> = sweep
            .iter()
            .filter(|r| r["leg"] == name)
            .map(|r| {
                (
                    r["speed_rpm"].parse().unwrap(),
                    r["delta_max_um"].parse().unwrap(),
                )
            })
            .collect();
        v.sort_by(|a, b| a.0.total_cmp(&b.0));
        v
    };
    let (up, down) = (leg("up"), leg("down"));
    assert!(up.len() > 10 && up.len() == down.len());
    assert!(up.iter().zip(&down).all(|(a, b)| a.0 == b.0));
    let median_change = |l: &[(f64, f64)]| {
        let mut d: Vec<f64> = l.windows(2).map(|w| (w[1].1 - w[0].1).abs()).collect();
        d.sort_by(f64::total_cmp);
        d[d.len() / 2]
    };
    let (mu, md) = (median_change(&up), median_change(&down));
    let folds: Vec<f64> = csv_rows(&data.join("bifurcation_points.csv"))
        .iter()
        .filter(|r| r["branch"] == "0" && r["kind"] == "fold")
        .map(|r| r["parameter"].parse().unwrap())
        .collect();
    assert!(folds.len() >= 2, "the jump's two folds: {folds:?}");
    let listed: Value =
        serde_json::from_str(&std::fs::read_to_string(data.join("folds.json")).unwrap()).unwrap();
    for (k, &f) in folds.iter().enumerate() {
        let i = up
            .windows(2)
            .position(|w| w[0].0 <= f && f <= w[1].0)
            .unwrap_or_else(|| panic!("fold {f} outside the sweep"));
        let (s0, s1) = (up[i].0, up[i + 1].0);
        let jump_up = (up[i + 1].1 - up[i].1).abs();
        let jump_down = (down[i + 1].1 - down[i].1).abs();
        let gap0 = (up[i].1 - down[i].1).abs();
        let gap1 = (up[i + 1].1 - down[i + 1].1).abs();
        println!(
            "fold {f:.3} rpm in ({s0}, {s1}): jumps up {jump_up:.3} down {jump_down:.3} um (median changes {mu:.3} {md:.3}); leg gaps {gap0:.4} {gap1:.4} um"
        );
        assert!(
            jump_up > 10.0 * mu || jump_down > 10.0 * md,
            "fold {f}: no jump across ({s0}, {s1})"
        );
        let (lo, hi) = (gap0.min(gap1), gap0.max(gap1));
        assert!(
            hi > 1.0 && hi > 100.0 * lo,
            "fold {f}: ({s0}, {s1}) does not end a hysteresis band (gaps {gap0}, {gap1} um)"
        );
        // The report lists it in that interval, and says so on the page.
        let j = &listed["folds"][k];
        assert!((j["rpm"].as_f64().unwrap() - f).abs() < 1e-6 * f, "{j}");
        assert_eq!(j["in_jump"]["from"].as_f64(), Some(s0), "{j}");
        assert_eq!(j["in_jump"]["to"].as_f64(), Some(s1), "{j}");
        assert!(
            html.contains(&format!("Fold at {f:.2} rpm"))
                && html.contains(&format!("jump ({s0}, {s1}) rpm")),
            "the page states fold {f:.2} in ({s0}, {s1})"
        );
    }

    // The basin map: every cell labelled, the attractors listed with their
    // starts, and the grid stated in the caption.
    let summary: Value =
        serde_json::from_str(&std::fs::read_to_string(data.join("basins/summary.json")).unwrap())
            .unwrap();
    let g = summary["grid"].as_u64().unwrap() as usize;
    let speed = summary["speed_rpm"].as_f64().unwrap();
    assert!(
        speed > folds.iter().copied().fold(f64::INFINITY, f64::min)
            && speed < folds.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        "the basin speed {speed} lies between the folds"
    );
    let cells = csv_rows(&data.join("basins/basins.csv"));
    assert_eq!(cells.len(), g * g);
    let atts = csv_rows(&data.join("basins/attractors.csv"));
    assert!(!atts.is_empty());
    for a in &atts {
        let label = &a["attractor"];
        let starts: usize = a["starts"].parse().unwrap();
        assert_eq!(
            cells.iter().filter(|c| &c["attractor"] == label).count(),
            starts
        );
    }
    assert!(html.contains(&format!("{g} x {g} grid")));
}
