//! Finite element pipeline (Gmsh + CalculiX) against closed forms, and the
//! CI-sized `geardyn fe-check` run.
//!
//! These tests need the `gmsh` and `ccx` binaries (Debian packages `gmsh`
//! and `calculix-ccx`; `.ci/run` installs them). Without them they fail
//! with a message that says what to install.

use std::path::Path;
use std::process::Command;

use geardyn::fe::{
    find_contact_force, find_table, parse_contact_forces, parse_dat, ContactPair, FaceSet,
    GeoScript, Mesh2d, Motion, PlaneStrainDeck,
};
use geardyn::geometry::Material;

fn require(tool: &str, package: &str) {
    let arg = if tool == "ccx" { "-v" } else { "--version" };
    if Command::new(tool).arg(arg).output().is_err() {
        panic!("`{tool}` is not on PATH: this test needs the Debian package `{package}` (apt-get install {package}); .ci/run installs it");
    }
}

/// Meshes `geo` with Gmsh (quadratic triangles) and reads the mesh.
fn mesh(dir: &Path, geo: String) -> Mesh2d {
    require("gmsh", "gmsh");
    std::fs::write(dir.join("m.geo"), geo).unwrap();
    let st = Command::new("gmsh")
        .args(["-2", "-format", "inp", "-v", "2", "-o"])
        .arg(dir.join("m.inp"))
        .arg(dir.join("m.geo"))
        .status()
        .unwrap();
    assert!(st.success(), "gmsh failed");
    Mesh2d::parse(&std::fs::read_to_string(dir.join("m.inp")).unwrap()).unwrap()
}

/// Runs CalculiX on `deck` and returns the `.dat` text.
fn solve(dir: &Path, deck: String) -> String {
    require("ccx", "calculix-ccx");
    std::fs::write(dir.join("job.inp"), deck).unwrap();
    let out = Command::new("ccx")
        .args(["-i", "job"])
        .current_dir(dir)
        .env("OMP_NUM_THREADS", "1")
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "ccx failed: {}",
        String::from_utf8_lossy(&out.stdout)
    );
    std::fs::read_to_string(dir.join("job.dat")).unwrap()
}

fn rectangle(
    g: &mut GeoScript,
    x0: f64,
    y0: f64,
    w: f64,
    h: f64,
    size: f64,
) -> ([usize; 4], usize) {
    let p = [
        g.point(x0, y0, size),
        g.point(x0 + w, y0, size),
        g.point(x0 + w, y0 + h, size),
        g.point(x0, y0 + h, size),
    ];
    let c = [
        g.line(p[0], p[1]),
        g.line(p[1], p[2]),
        g.line(p[2], p[3]),
        g.line(p[3], p[0]),
    ];
    let l = g.curve_loop(&c);
    (c, g.plane_surface(&[l]))
}

const STEEL: Material = Material {
    youngs_modulus: 2.06e11,
    poisson_ratio: 0.3,
    density: 7850.0,
};

/// A plane-strain beam clamped at x = 0 whose end x = L is turned by theta
/// as a rigid hub (translation held): the end moment of a clamped-clamped
/// Timoshenko beam with one end rotated,
/// `M = 4 E' I theta / L (1 + Phi/4) / (1 + Phi)`, `Phi = 12 E' I / (k G A L^2)`,
/// `E' = E / (1 - nu^2)` (plane strain), `k = 5/6` (Przemieniecki, Theory of
/// Matrix Structural Analysis, 1968, sec. 4.6). Checks the rigid-hub
/// rotation, the plane-strain thickness, and the reaction moment read from
/// the `.dat` file; the rigid ends' restraint of the Poisson contraction
/// is not in the beam theory, hence 1 %.
#[test]
fn rotated_hub_moment_matches_timoshenko_beam() {
    let dir = tempfile::tempdir().unwrap();
    let (l, h, t) = (0.1, 0.01, 0.02);
    let mut g = GeoScript::new("beam");
    let (c, s) = rectangle(&mut g, 0.0, -h / 2.0, l, h, 0.001);
    g.physical_surface("BODY", &[s]);
    g.physical_curve("LEFT", &[c[3]]);
    g.physical_curve("RIGHT", &[c[1]]);
    g.option("Mesh.ElementOrder", 2.0);
    let m = mesh(dir.path(), g.finish());
    let theta = 1e-3;
    let deck = PlaneStrainDeck {
        mesh: &m,
        bodies: vec!["BODY".into()],
        thickness: t,
        material: STEEL,
        contacts: vec![],
        penalty: 0.0,
        steps: vec![vec![
            (
                "LEFT".into(),
                Motion::Translation {
                    ux: Some(0.0),
                    uy: Some(0.0),
                },
            ),
            (
                "RIGHT".into(),
                Motion::Rotation {
                    centre: [l, 0.0],
                    angle: theta,
                },
            ),
        ]],
        print_reactions: vec!["RIGHT".into()],
        print_displacements: vec![],
        print_contact_forces: false,
    }
    .write()
    .unwrap();
    let tables = parse_dat(&solve(dir.path(), deck)).unwrap();
    let moment = find_table(&tables, "forces", "NRIGHT", 1.0)
        .unwrap()
        .moment_about(&m, [l, 0.0])
        .unwrap();
    let e = STEEL.youngs_modulus / (1.0 - STEEL.poisson_ratio.powi(2));
    let i = t * h.powi(3) / 12.0;
    let phi = 12.0 * e * i / (5.0 / 6.0 * STEEL.shear_modulus() * t * h * l * l);
    let exact = 4.0 * e * i * theta / l * (1.0 + phi / 4.0) / (1.0 + phi);
    let err = moment / exact - 1.0;
    eprintln!("beam: moment error {:.4} %", 100.0 * err);
    assert!(
        err.abs() < 0.01,
        "moment {moment:.5} N m, Timoshenko {exact:.5} N m, error {:.3} %",
        100.0 * err
    );
}

/// Two blocks stacked, frictionless contact between them, pressed by a
/// prescribed shortening d with free lateral expansion: uniaxial plane
/// strain, `F = d W t / (2 H (1 - nu^2) / E + 1 / K)` (the penalty K adds
/// its compliance 1/K per unit area in series). Non-matching meshes on the
/// two sides. Checks the contact surfaces, the penalty and the reaction
/// totals to 0.1 %.
#[test]
fn stacked_blocks_in_contact_match_uniaxial_plane_strain() {
    let dir = tempfile::tempdir().unwrap();
    let (w, h, t, d, k) = (0.01, 0.01, 0.02, 1e-6, 2e16);
    let mut g = GeoScript::new("blocks");
    let (c1, s1) = rectangle(&mut g, 0.0, 0.0, w, h, 0.001);
    let (c2, s2) = rectangle(&mut g, 0.0, h, w, h, 0.0007);
    g.physical_surface("LOWER", &[s1]);
    g.physical_surface("UPPER", &[s2]);
    g.physical_curve("BOTTOM", &[c1[0]]);
    g.physical_curve("LTOP", &[c1[2]]);
    g.physical_curve("UBOTTOM", &[c2[0]]);
    g.physical_curve("TOP", &[c2[2]]);
    g.physical_curve("LEFTS", &[c1[3], c2[3]]);
    g.option("Mesh.ElementOrder", 2.0);
    let m = mesh(dir.path(), g.finish());
    let deck = PlaneStrainDeck {
        mesh: &m,
        bodies: vec!["LOWER".into(), "UPPER".into()],
        thickness: t,
        material: STEEL,
        contacts: vec![ContactPair {
            slave: FaceSet {
                body: "UPPER".into(),
                curve: "UBOTTOM".into(),
            },
            master: FaceSet {
                body: "LOWER".into(),
                curve: "LTOP".into(),
            },
        }],
        penalty: k,
        steps: vec![vec![
            (
                "BOTTOM".into(),
                Motion::Translation {
                    ux: None,
                    uy: Some(0.0),
                },
            ),
            // x = 0 on both left edges: consistent with the uniform strain, and no rigid sliding.
            (
                "LEFTS".into(),
                Motion::Translation {
                    ux: Some(0.0),
                    uy: None,
                },
            ),
            (
                "TOP".into(),
                Motion::Translation {
                    ux: None,
                    uy: Some(-d),
                },
            ),
        ]],
        print_reactions: vec!["BOTTOM".into()],
        print_displacements: vec![],
        print_contact_forces: true,
    }
    .write()
    .unwrap();
    let dat = solve(dir.path(), deck);
    let tables = parse_dat(&dat).unwrap();
    let f = find_table(&tables, "forces", "NBOTTOM", 1.0)
        .unwrap()
        .total()[1];
    let e = STEEL.youngs_modulus;
    let exact = d * w * t / (2.0 * h * (1.0 - STEEL.poisson_ratio.powi(2)) / e + 1.0 / k);
    let err = f / exact - 1.0;
    eprintln!("blocks: force error {:.5} %", 100.0 * err);
    assert!(
        err.abs() < 1e-3,
        "force {f:.3} N, uniaxial {exact:.3} N, error {:.4} %",
        100.0 * err
    );
    // The contact force CalculiX integrates over the slave surface (the
    // upper block's bottom): the lower block pushes it up with the whole
    // load, at the middle of the face (x = w / 2: moment about the origin
    // `M_z = (w / 2) F_y`).
    let cf = parse_contact_forces(&dat).unwrap();
    let c = find_contact_force(&cf, 0, 1.0).unwrap();
    eprintln!(
        "blocks: contact force {:?} N, moment {:?} N m",
        c.force, c.moment
    );
    assert!((c.force[1] / exact - 1.0).abs() < 1e-3, "{c:?} {exact}");
    assert!(c.force[0].abs() < 1e-6 * exact, "{c:?}");
    assert!(
        (c.moment[2] / (0.5 * w * c.force[1]) - 1.0).abs() < 1e-3,
        "{c:?}"
    );
}

/// A block of height H pressed by a prescribed shortening d (bottom held in
/// y, left edge in x, free lateral expansion): uniaxial plane strain,
/// `u_y = -d y / H`, `u_x = nu / (1 - nu) d x / H` (`eps_x = -nu/(1 - nu)
/// eps_y` when `sigma_x = 0`, `eps_z = 0`). The displacements printed for a
/// node set (`*NODE PRINT ... U`), read back and interpolated with the
/// 6-node shape functions at points that are not nodes, reproduce this
/// linear field to round-off of CalculiX's printed digits.
#[test]
fn probed_displacements_match_uniaxial_plane_strain() {
    let dir = tempfile::tempdir().unwrap();
    let (w, h, t, d) = (0.012, 0.01, 0.02, 1e-6);
    let mut g = GeoScript::new("block");
    let (c, s) = rectangle(&mut g, 0.0, 0.0, w, h, 0.0015);
    g.physical_surface("BODY", &[s]);
    g.physical_curve("BOTTOM", &[c[0]]);
    g.physical_curve("TOP", &[c[2]]);
    g.physical_curve("LEFT", &[c[3]]);
    g.option("Mesh.ElementOrder", 2.0);
    let m = mesh(dir.path(), g.finish());
    let points = [
        [0.0013, 0.0071],
        [0.0111, 0.0004],
        [0.006, 0.005],
        [0.0, 0.01],
    ];
    let locs: Vec<_> = points
        .iter()
        .map(|p| m.locate("BODY", *p, 1e-9).unwrap())
        .collect();
    let mut nodes: Vec<u64> = locs.iter().flat_map(|l| l.nodes.clone()).collect();
    nodes.sort_unstable();
    nodes.dedup();
    let deck = PlaneStrainDeck {
        mesh: &m,
        bodies: vec!["BODY".into()],
        thickness: t,
        material: STEEL,
        contacts: vec![],
        penalty: 0.0,
        steps: vec![vec![
            (
                "BOTTOM".into(),
                Motion::Translation {
                    ux: None,
                    uy: Some(0.0),
                },
            ),
            (
                "LEFT".into(),
                Motion::Translation {
                    ux: Some(0.0),
                    uy: None,
                },
            ),
            (
                "TOP".into(),
                Motion::Translation {
                    ux: None,
                    uy: Some(-d),
                },
            ),
        ]],
        print_reactions: vec![],
        print_displacements: vec![("PROBES".into(), nodes)],
        print_contact_forces: false,
    }
    .write()
    .unwrap();
    let tables = parse_dat(&solve(dir.path(), deck)).unwrap();
    let u = find_table(&tables, "displacements", "PROBES", 1.0).unwrap();
    let nu = STEEL.poisson_ratio;
    let mut worst: f64 = 0.0;
    for (p, l) in points.iter().zip(&locs) {
        let v = l
            .interpolate(|n| u.rows.iter().find(|r| r.0 == n).map(|r| [r.1[0], r.1[1]]))
            .unwrap();
        let exact = [nu / (1.0 - nu) * d * p[0] / h, -d * p[1] / h];
        let err = (v[0] - exact[0]).abs().max((v[1] - exact[1]).abs()) / d;
        worst = worst.max(err);
    }
    eprintln!("probes: largest error {worst:.2e} of d");
    assert!(worst < 1e-5, "largest probe error {worst:.3e} of d");
}

/// Rows of an `fe.csv` as (pinion angle deg, FE k, PE k, error %, force ratio).
fn read_fe_csv(text: &str) -> Vec<(f64, f64, f64, f64, f64)> {
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| {
        head.iter()
            .position(|h| *h == name)
            .unwrap_or_else(|| panic!("no column {name}"))
    };
    let (a, f, p, e, r) = (
        col("pinion_angle_deg"),
        col("fe_stiffness_n_per_m"),
        col("pe_stiffness_n_per_m"),
        col("error_pct"),
        col("force_ratio"),
    );
    lines
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            (v[a], v[f], v[p], v[e], v[r])
        })
        .collect()
}

/// The CI-sized 2D check: the seed pair at 2 positions (double and single
/// contact) on a coarse mesh (1.4 mm on the teeth, 4.5k elements, about 25 s
/// a position on one core).
///
/// Bounds, from the full study committed in `docs/validation/fe2d/`
/// (20 positions, 1.0 mm; regenerate with the command in its README):
/// - the coarse FE stiffness is within 1 % of the full study's at the same
///   angle: refining 1.4 -> 0.99 mm changed it by 0.10 % (the convergence
///   table there);
/// - the PE error at each position is within 1.5 points of the full
///   study's error at that angle (1 % mesh tolerance plus margin): a change of the
///   potential-energy model or of the FE model that moves the agreement
///   fails here;
/// - frictionless contact transmits the force along the line of action:
///   `(T2 / r_b2) / (T1 / r_b1)` is 1 within 0.5 %.
#[test]
fn fe_check_coarse_2d_agrees_with_the_full_study() {
    require("gmsh", "gmsh");
    require("ccx", "calculix-ccx");
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("fe");
    assert_cmd::Command::cargo_bin("geardyn")
        .unwrap()
        .args([
            "fe-check",
            "--out",
            out.to_str().unwrap(),
            "--positions",
            "2",
            "--mesh-size",
            "1.4",
            "--threads",
            "2",
        ])
        .assert()
        .success();
    for f in [
        "fe.csv",
        "summary.json",
        "fe_stiffness.png",
        "fe_stiffness.svg",
        "pos00.geo",
        "pos00_mesh.inp",
        "pos00.inp",
        "pos01.dat",
    ] {
        assert!(out.join(f).exists(), "{f} missing");
    }
    let ci = read_fe_csv(&std::fs::read_to_string(out.join("fe.csv")).unwrap());
    let study_path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/validation/fe2d/fe.csv");
    let study = read_fe_csv(&std::fs::read_to_string(&study_path).unwrap());
    assert_eq!(ci.len(), 2);
    for &(angle, k_fe, _k_pe, err, ratio) in &ci {
        let s = study
            .iter()
            .find(|r| (r.0 - angle).abs() < 1e-6)
            .expect("the study has this angle");
        let dk = 100.0 * (k_fe / s.1 - 1.0);
        eprintln!("angle {angle:.4} deg: k_FE {k_fe:.5e} (study {:.5e}, {dk:+.3} %), error {err:+.3} % (study {:+.3} %), force ratio {ratio:.5}", s.1, s.3);
        assert!(
            dk.abs() < 1.0,
            "coarse FE off the full study by {dk:.3} % at {angle} deg"
        );
        assert!(
            (err - s.3).abs() < 1.5,
            "PE error {err:.3} % against the study's {:.3} % at {angle} deg",
            s.3
        );
        assert!((ratio - 1.0).abs() < 5e-3, "force ratio {ratio}");
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let mean = ci.iter().map(|r| r.3.abs()).sum::<f64>() / 2.0;
    // fe.csv writes the errors with 4 decimals.
    assert!((summary["mean_error_pct"].as_f64().unwrap() - mean).abs() < 1e-3);
    assert!(summary["elements_max"].as_u64().unwrap() > 1000);
    // The coupled model beside it: the values of the library's comparison
    // with the committed study (docs/validation/coupled: within 1 % of FE in
    // both zones), far closer to FE than the paper model.
    let text = std::fs::read_to_string(out.join("fe.csv")).unwrap();
    let head: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let col = |n: &str| head.iter().position(|h| *h == n).unwrap();
    let (cc, cp) = (col("coupled_error_pct"), col("pairs_in_contact"));
    let coupled: Vec<(f64, u32)> = text
        .lines()
        .skip(1)
        .map(|l| {
            let v: Vec<&str> = l.split(',').collect();
            (v[cc].parse().unwrap(), v[cp].parse().unwrap())
        })
        .collect();
    for (&(c, pairs), r) in coupled.iter().zip(&ci) {
        eprintln!(
            "angle {:.4} deg, {pairs} pair(s): coupled error {c:+.3} %",
            r.0
        );
        assert!(c.abs() < 2.0, "{c}");
        assert!(c.abs() < r.3.abs() / 4.0, "{pairs} pair(s): {c} vs {}", r.3);
    }
    let coupled: Vec<f64> = coupled.iter().map(|c| c.0).collect();
    let cm = coupled.iter().map(|c| c.abs()).sum::<f64>() / 2.0;
    assert!((summary["coupled_mean_error_pct"].as_f64().unwrap() - cm).abs() < 1e-3);
}

/// `fe-check --probe` regenerates the committed probe data of the FE
/// decomposition (`docs/validation/coupled/fe_probe/m14_c005`, 1.4 mm teeth,
/// 0.05 mm at the contact, 2 positions; about 2.5 min on one core): the
/// stiffness to 0.01 % and every probe's compliance to 0.2 % of the
/// largest; the probes do not change the stiffness (the same run without
/// --probe). Ignored by default: it needs gmsh and ccx and minutes.
#[test]
#[ignore]
fn fe_check_probe_reproduces_the_committed_decomposition() {
    require("gmsh", "gmsh");
    require("ccx", "calculix-ccx");
    let dir = tempfile::tempdir().unwrap();
    let committed = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../docs/validation/coupled/fe_probe/m14_c005");
    let run = |name: &str, probe: bool| {
        let out = dir.path().join(name);
        let mut args = vec![
            "fe-check".to_string(),
            "--out".into(),
            out.to_str().unwrap().into(),
            "--positions".into(),
            "2".into(),
            "--mesh-size".into(),
            "1.4".into(),
            "--contact-size-mm".into(),
            "0.05".into(),
        ];
        if probe {
            args.push("--probe".into());
        }
        assert_cmd::Command::cargo_bin("geardyn")
            .unwrap()
            .args(&args)
            .assert()
            .success();
        out
    };
    let with = run("probe", true);
    let without = run("plain", false);
    let k = |d: &Path| {
        read_fe_csv(&std::fs::read_to_string(d.join("fe.csv")).unwrap())
            .iter()
            .map(|r| r.1)
            .collect::<Vec<f64>>()
    };
    let (kw, kp, kc) = (k(&with), k(&without), k(&committed));
    for i in 0..2 {
        assert_eq!(kw[i], kp[i], "--probe changed the stiffness");
        assert!((kw[i] / kc[i] - 1.0).abs() < 1e-4, "{} {}", kw[i], kc[i]);
    }
    assert!(!without.join("pos01_probes.csv").exists());
    for pos in ["pos00_probes.csv", "pos01_probes.csv"] {
        let read = |d: &Path| {
            let text = std::fs::read_to_string(d.join(pos)).unwrap();
            let mut lines = text.lines();
            let head: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
            let c = head
                .iter()
                .position(|h| h == "compliance_m2_per_n")
                .unwrap();
            lines
                .map(|l| l.split(',').nth(c).unwrap().parse::<f64>().unwrap())
                .collect::<Vec<f64>>()
        };
        let (a, b) = (read(&with), read(&committed));
        assert_eq!(a.len(), b.len(), "{pos}: probe count");
        let top = b.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let worst = a
            .iter()
            .zip(&b)
            .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
        eprintln!(
            "{pos}: largest change {:.2e} of the largest compliance",
            worst / top
        );
        assert!(worst < 2e-3 * top, "{pos}: {worst:e} against {top:e}");
    }
}

/// `geardyn fe-check ARGS --out DIR/x` with an empty PATH (no Gmsh, no
/// CalculiX): its exit code and standard error.
fn fe_check_without_tools(args: &[&str]) -> (Option<i32>, String) {
    let dir = tempfile::tempdir().unwrap();
    let out_dir = dir.path().join("x");
    let out = assert_cmd::Command::cargo_bin("geardyn")
        .unwrap()
        .env("PATH", dir.path())
        .arg("fe-check")
        .args(args)
        .args(["--out", out_dir.to_str().unwrap()])
        .output()
        .unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).to_string(),
    )
}

/// Without the tools on PATH the command says which Debian package to install.
#[test]
fn fe_check_names_the_missing_package() {
    let (code, stderr) = fe_check_without_tools(&[]);
    assert!(code.is_some_and(|c| c != 0), "{code:?}");
    assert!(stderr.contains("Debian package `gmsh`"), "{stderr}");
}

/// The 3D check needs the Debian packages too, and says so.
#[test]
fn fe_check_3d_names_the_missing_package() {
    let (code, stderr) = fe_check_without_tools(&["--dim", "3"]);
    assert!(code.is_some_and(|c| c != 0), "{code:?}");
    assert!(stderr.contains("Debian package `gmsh`"), "{stderr}");
}

/// `--refine-corners` is a 2D option: with `--dim 3` a usage error (exit
/// code 2) that names it, before any tool is looked for.
#[test]
fn fe_check_refine_corners_is_2d_only() {
    let (code, stderr) = fe_check_without_tools(&["--dim", "3", "--refine-corners"]);
    assert_eq!(code, Some(2), "{stderr}");
    assert!(
        stderr.contains("--refine-corners is for --dim 2 only"),
        "{stderr}"
    );
}

/// The 3D helical check at the first position of the committed study
/// (`docs/validation/fe3d/`, same mesh: `--mesh-size 3.5 --layers 7
/// --body-size-mm 40`). Ignored: 160 s here on a lightly loaded machine
/// (about 24k nodes, a dozen contact iterations), up to 14 min while other
/// jobs load it; more than the CI budget. Run it with
///
///     cargo test --release -p geardyn-cli --test fe_check -- --ignored fe_check_3d
///
/// Checks:
/// - frictionless contact transmits the load increment along the line of
///   action, `(dT2 / r_b2) / (dT1 / r_b1)` = 1 within 1 %;
/// - the flank normal of a helical tooth lies in the base plane at the
///   base helix angle, so the axial force on the pinion hub over the
///   transverse force is `tan(beta_b)`: the ratio `axial_ratio` is 1
///   within 2 %;
/// - the same model, mesh and solver reproduce the study's stiffness at
///   this angle within 0.1 % (CalculiX's direct solver is deterministic;
///   a change of the model, the mesh or the deck shows here).
#[test]
#[ignore]
fn fe_check_3d_reproduces_the_study_position() {
    require("gmsh", "gmsh");
    require("ccx", "calculix-ccx");
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("fe3");
    assert_cmd::Command::cargo_bin("geardyn")
        .unwrap()
        .args([
            "fe-check",
            "--dim",
            "3",
            "--out",
            out.to_str().unwrap(),
            "--positions",
            "6",
            "--last",
            "0",
            "--mesh-size",
            "3.5",
            "--layers",
            "7",
            "--body-size-mm",
            "40",
            "--timeout-s",
            "3600",
        ])
        .assert()
        .success();
    let text = std::fs::read_to_string(out.join("fe.csv")).unwrap();
    let study_path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/validation/fe3d/fe.csv");
    let study = std::fs::read_to_string(&study_path).unwrap();
    let row = |t: &str, name: &str| -> f64 {
        let mut lines = t.lines();
        let head: Vec<&str> = lines.next().unwrap().split(',').collect();
        let c = head.iter().position(|h| *h == name).unwrap();
        lines
            .next()
            .unwrap()
            .split(',')
            .nth(c)
            .unwrap()
            .parse()
            .unwrap()
    };
    assert_eq!(row(&study, "position"), 0.0);
    let k = row(&text, "fe_stiffness_n_per_m");
    let k_study = row(&study, "fe_stiffness_n_per_m");
    let force = row(&text, "force_ratio");
    let axial = row(&text, "axial_ratio");
    eprintln!(
        "k_FE {k:.5e} N/m (study {k_study:.5e}), force ratio {force:.5}, axial ratio {axial:.5}"
    );
    assert!((force - 1.0).abs() < 0.01, "force ratio {force}");
    assert!((axial - 1.0).abs() < 0.02, "axial ratio {axial}");
    assert!((k / k_study - 1.0).abs() < 1e-3, "{k} vs {k_study}");
}
