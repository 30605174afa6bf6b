//! `index.html` of the report: one self-contained page (no scripts, no
//! network), sections in the paper's order, every figure with a caption,
//! links to its SVG and to the data behind it, and the claims table.

use std::fmt::Write as _;
use std::path::Path;

use anyhow::{Context, Result};

use super::claims::{counts, ClaimResult, Verdict, VERDICT_RULE};
use super::readings::ReadingRun;
use super::Results;
use crate::output::write_atomic;
use crate::scenario::Scenario;

pub(super) fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

const CSS: &str = "body{font-family:sans-serif;max-width:1200px;margin:2em auto;padding:0 1em;color:#222;line-height:1.45}
h1{font-size:1.7em}h2{border-bottom:2px solid #ccd;padding-bottom:.2em;margin-top:2em}
figure{margin:1.2em 0;padding:.6em;border:1px solid #dde;background:#fafbfd}
figure img{max-width:100%;height:auto;display:block;margin:auto}
figcaption{font-size:.92em;margin-top:.4em}
table{border-collapse:collapse;margin:1em 0;font-size:.9em}
td,th{border:1px solid #ccd;padding:.25em .5em;vertical-align:top;text-align:left}
th{background:#eef}
.v-reproduced{background:#d8f0d8}.v-partly{background:#fbf0c8}.v-not_reproduced{background:#f6d0d0}.v-not_run{background:#e4e4e4}
.small{font-size:.85em;color:#555}pre{background:#f4f4f8;padding:.6em;overflow-x:auto;font-size:.85em}
nav a{margin-right:1em}";

/// A report section: anchor, title, the data folders whose figures it
/// shows (prefix match), the claim sections it lists, and an introduction.
struct Section {
    anchor: &'static str,
    title: &'static str,
    folders: &'static [&'static str],
    claims: &'static [&'static str],
    intro: String,
}

fn verdict_class(v: Verdict) -> &'static str {
    match v {
        Verdict::Reproduced => "v-reproduced",
        Verdict::Partly => "v-partly",
        Verdict::NotReproduced => "v-not_reproduced",
        Verdict::NotRun => "v-not_run",
    }
}

/// The figure's caption, from its folder and file name and the run's
/// settings.
fn caption(rel: &str, r: &Results) -> String {
    let res = &r.resolution;
    let parts: Vec<&str> = rel.split('/').collect();
    let folder = parts.first().copied().unwrap_or("");
    let stem = parts.last().copied().unwrap_or("").trim_end_matches(".png");
    let detail = parts
        .iter()
        .find(|p| p.starts_with("detail_"))
        .map(|p| p.trim_start_matches("detail_"));
    let cond = folder.trim_start_matches("bifurcation_");
    let steps = res.params(false).steps_per_mesh_period;
    let sweep = |faulty: bool| {
        if faulty {
            format!(
                "sections once per pinion revolution, {} points per speed, speed step {} rpm, transient {} mesh periods, {} RK4 steps per mesh period",
                res.points_revolution, res.fault_step_rpm, res.transient_mesh_periods, steps
            )
        } else {
            format!(
                "sections once per mesh period, {} points per speed, speed step {} rpm, transient {} mesh periods, {} RK4 steps per mesh period",
                res.points_mesh, res.healthy_step_rpm, res.transient_mesh_periods, steps
            )
        }
    };
    let evo = |f: &str| -> String {
        // evolution_crack_5400rpm
        let rest = f.trim_start_matches("evolution_");
        let (kind, rpm) = rest.split_once('_').unwrap_or((rest, ""));
        let what = if kind == "crack" {
            "crack percentage [%]"
        } else {
            "spall length [mm]"
        };
        format!("{what} at {}", rpm.replace("rpm", " rpm"))
    };
    if folder == super::orbits::DIR {
        if let Some(c) = super::orbits::caption(stem, r) {
            return c;
        }
    }
    match (folder, stem) {
        ("geometry", _) => "Exact transverse tooth profiles of pinion and gear from the rack generation: fillet (envelope of the cutter tip round), involute and tip; horizontal lines at the root, base, pitch and tip circle radii. Data: data/geometry/tooth_profiles.csv.".into(),
        ("stiffness", "stiffness_mesh_periods") => format!(
            "Healthy mesh stiffness K over two mesh periods by the potential energy method on the exact profile ({} slices across the face width, {} samples per revolution, Sainsot fillet foundation, constant Hertz term); shading: number of tooth pairs in contact. Data: data/stiffness/stiffness.csv.",
            r.healthy.params.slices, r.healthy.params.samples_per_revolution
        ),
        ("stiffness_coupled", _) => "geardyn's coupled model of the same pair (stiffness.model = \"coupled\": the teeth coupled through the gear bodies, finite-depth contact, the slices coupled along the face width through the bodies' out-of-plane bending under the axial mesh force and through the teeth as cantilever plates, load sharing under the scenario's torque; secant and tangent stiffness along the transverse line of action: the bending models the axial force, so the paper's axial correction is not applied to it) beside the paper's model, over two mesh periods. Its transverse section agrees with the 2D FE within 1 % in the single and double zones, and each pair's load share with the FE's contact forces within 0.02; the helical model is 2.2 % (mean over the mesh cycle) more compliant than the 3D FE refined twice, 5.9 % than its study mesh (docs/validation/coupled). It is geardyn's default model; the dynamics of this report use the scenario's model (the built-in scenario names the paper's, to reproduce its figures). Data: data/stiffness_coupled/stiffness.csv.".into(),
        ("stiffness", "stiffness_revolution") => "Healthy K over a whole pinion revolution (the same model; it repeats every mesh period for a healthy pair). Data: data/stiffness/stiffness.csv.".into(),
        ("fe", _) => "Mesh stiffness by 2D plane-strain finite elements (Gmsh mesh, CalculiX static contact) beside geardyn's spur potential-energy value of the same transverse section (the paper's model, line) and geardyn's coupled model (line at the scenario's torque; small points at each position's FE load, the like-for-like comparison), over one mesh period. Data: data/fe/fe.csv.".into(),
        (f, s) if f.starts_with("fault_stiffness") => {
            let what = if s.ends_with("_reduction") {
                "stiffness reduction P = 100 (K_healthy - K) / K_healthy [%] against the pinion angle"
            } else if s.ends_with("max_reduction") {
                "largest stiffness reduction against crack percentage"
            } else {
                "mesh stiffness K against the pinion angle"
            };
            let study = s.trim_end_matches("_reduction").trim_end_matches("_stiffness").replace('_', " ");
            format!("{study}: {what}, one curve per case (fault on pinion tooth 0). Data: data/{f}/{s}.csv and summary.json.")
        }
        (f, "bifurcation") if f.starts_with("bifurcation_") => format!(
            "{cond} pinion: bifurcation diagram, the Poincare section points of the dynamic transmission error delta against pinion speed ({}). Data: data/{f}/section.csv, cases.csv.",
            sweep(cond != "healthy")
        ),
        (f, "exponent") if f.starts_with("bifurcation_") => format!(
            "{cond} pinion: largest Lyapunov exponent against speed (tangent equations of the reduced relative-rotation model, Benettin renormalisation; zero line = quasi-periodic boundary). Data: data/{f}/cases.csv."
        ),
        (f, "force_extremes") if f.starts_with("bifurcation_") => format!(
            "{cond} pinion: largest and smallest mesh force against speed, impact states shaded (none / single-sided: teeth separate / double-sided: back flanks touch). Data: data/{f}/cases.csv."
        ),
        (_, "phase3d") => format!(
            "Three-dimensional phase trajectory at {}: delta, its rate, and the phase within the section period (mesh period for a healthy pair, pinion revolution with a fault), so a period-n orbit closes after n turns. Data: data/{}/signals.csv.",
            detail.unwrap_or("").replace("rpm", " rpm"),
            rel.trim_end_matches("/phase3d.png")
        ),
        (f, "detail") if f.starts_with("bifurcation_") => format!(
            "{cond} pinion at {} rpm: phase portrait of delta, Poincare section, time signal and amplitude spectrum of delta in orders of the mesh frequency; the title gives the motion label and lambda_1 T. Data: data/{}/signals.csv, spectrum.csv, detail.json.",
            detail.unwrap_or("").trim_end_matches("rpm"),
            rel.trim_end_matches("/detail.png")
        ),
        (f, "detail") if f.starts_with("evolution_") => format!(
            "{} = {}: phase portrait, section, time signal and spectrum. Data: data/{}/.",
            evo(f),
            detail.unwrap_or(""),
            rel.trim_end_matches("/detail.png")
        ),
        (f, s) if f.starts_with("evolution_") => format!(
            "Fault evolution, {}: {} (sections once per pinion revolution, {} points per value, transient {} mesh periods). Data: data/{f}/cases.csv, section.csv.",
            evo(f),
            match s {
                "bifurcation" => "section points of delta against the fault size",
                "exponent" => "largest Lyapunov exponent against the fault size",
                _ => "largest and smallest mesh force against the fault size, impact zones shaded",
            },
            res.points_revolution,
            res.transient_mesh_periods
        ),
        (f, s) if f.starts_with("indicators_") => {
            let what = match s {
                "method1" => "Method 1: the paper's five indicators of the difference signal (faulty minus healthy, aligned on the pinion angle)",
                "method2" => "Method 2: percentage change of each indicator from its healthy value",
                _ => "standard gear metrics (FM0, FM4, NA4, NB4, M6A, M8A, energy ratio, sideband level factor, sideband index, energy operator, NA4* and NB4* against the healthy run) of the faulty time-synchronous average",
            };
            let (which, data) = if rel.contains("/table2/") {
                ("Table 2's exact crack geometries (healthy and cases 2 to 6 at their own percentages)", format!("{f}/table2"))
            } else {
                ("one fault shape throughout the sweep", f.to_string())
            };
            format!("{what}, against fault severity; {}; {which}. Signal: transverse acceleration of the gear bodies. Data: data/{data}/indicators.csv, sensitivity.md.", f.trim_start_matches("indicators_").replace('_', " "))
        }
        _ => format!("Data: data/{}.", rel.trim_end_matches(".png")),
    }
}

/// A readable title of a data folder (`evolution_crack_5400rpm` ->
/// "crack at 5400 rpm").
fn folder_title(top: &str) -> String {
    let t = top
        .trim_start_matches("evolution_")
        .trim_start_matches("indicators_")
        .trim_start_matches("fault_stiffness_");
    let mut parts: Vec<String> = Vec::new();
    for p in t.split('_') {
        if let Some(rpm) = p.strip_suffix("rpm") {
            parts.push(format!("at {rpm} rpm"));
        } else if let Some(db) = p.strip_prefix("snr").and_then(|x| x.strip_suffix("db")) {
            parts.push(format!("with measurement noise, SNR {db} dB"));
        } else {
            parts.push(p.to_string());
        }
    }
    parts.join(" ")
}

fn figures_under(stage: &Path, folder_prefix: &str) -> Result<Vec<String>> {
    let root = stage.join("figures");
    let mut out: Vec<String> = super::files_under(&root, &["png"])?
        .iter()
        .map(|p| {
            p.strip_prefix(&root)
                .expect("under figures")
                .to_string_lossy()
                .replace('\\', "/")
        })
        .filter(|rel| rel.starts_with(folder_prefix))
        .collect();
    // By folder; in each, overview figures before case details, then by name.
    out.sort_by_key(|r| {
        (
            r.split('/').next().unwrap_or("").to_string(),
            r.contains("/table2/"),
            r.contains("detail_"),
            detail_key(r),
            // A folder's own figures before its sub-folders' (the orbit
            // section's diagram before its basin map).
            r.split('/').count(),
            r.clone(),
        )
    });
    Ok(out)
}

fn detail_key(rel: &str) -> i64 {
    rel.split('/')
        .find(|p| p.starts_with("detail_"))
        .and_then(|p| {
            p.trim_start_matches("detail_")
                .trim_end_matches("rpm")
                .parse::<f64>()
                .ok()
        })
        .map_or(0, |v| (v * 1000.0) as i64)
}

/// How the page refers to its figures and files.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Page {
    /// `index.html`: figures and files by relative links into the folder.
    Folder,
    /// `report.html` (`--single-file`): every figure embedded as a PNG data
    /// URI and the scenario written out, so the one file stands alone.
    SingleFile,
}

fn figure_html(stage: &Path, rel: &str, r: &Results, page: Page) -> Result<String> {
    let cap = esc(&caption(rel, r));
    Ok(match page {
        Page::Folder => {
            let svg = rel.trim_end_matches(".png").to_string() + ".svg";
            if stage.join("figures").join(&svg).is_file() {
                format!(
                    "<figure><a href=\"figures/{svg}\"><img src=\"figures/{rel}\" alt=\"{alt}\" loading=\"lazy\"></a><figcaption>{cap} <span class=\"small\">(<a href=\"figures/{svg}\">SVG</a>)</span></figcaption></figure>\n",
                    svg = esc(&svg),
                    rel = esc(rel),
                    alt = esc(rel),
                )
            } else {
                format!(
                    "<figure><img src=\"figures/{rel}\" alt=\"{alt}\" loading=\"lazy\"><figcaption>{cap} <span class=\"small\">(PNG only: the vector copy of this dense figure is left out of the report; the command that makes it writes it)</span></figcaption></figure>\n",
                    rel = esc(rel),
                    alt = esc(rel),
                )
            }
        }
        Page::SingleFile => {
            use base64::Engine as _;
            let path = stage.join("figures").join(rel);
            let png =
                std::fs::read(&path).with_context(|| format!("reading {}", path.display()))?;
            format!(
                "<figure id=\"fig-{alt}\"><img src=\"data:image/png;base64,{b64}\" alt=\"{alt}\"><figcaption>{cap} <span class=\"small\">(figures/{alt} in the report folder)</span></figcaption></figure>\n",
                b64 = base64::engine::general_purpose::STANDARD.encode(png),
                alt = esc(rel),
            )
        }
    })
}

/// The claims against the alternative readings: one row a claim, one
/// column a reading (the default first), each cell the verdict; then, for
/// each claim that no reading reproduces, the reading that passes most of
/// its checks.
fn readings_table(verdicts: &[ClaimResult], runs: &[ReadingRun]) -> String {
    let mut s = String::from("<h2 id=\"readings\">11. The paper's unstated choices: claims under each reading</h2>\n<p>Each column recomputes every claim with one alternative reading of a point the paper leaves open or contradicts (shared/seed/NOTES.md), at this report's resolution without the FE check; the last column, where there is one, combines the readings that turn a claim to a better verdict and none to a worse. The default reading is the first column.</p>\n<table><tr><th>reading</th><th>NOTES.md</th><th>changes</th><th>time [s]</th></tr>\n");
    for run in runs {
        let _ = writeln!(
            s,
            "<tr><td>{}</td><td>{}</td><td>{}{}</td><td>{:.0}</td></tr>",
            esc(&run.name),
            esc(&run.notes),
            esc(&run.changes.join("; ")),
            run.error
                .as_ref()
                .map(|e| format!(" <b>failed: {}</b>", esc(e)))
                .unwrap_or_default(),
            run.seconds
        );
    }
    s.push_str("</table>\n<table><tr><th>claim</th><th>default</th>");
    for (i, run) in runs.iter().enumerate() {
        let _ = write!(s, "<th title=\"{}\">R{}</th>", esc(&run.name), i + 1);
    }
    s.push_str("</tr>\n");
    let mut none = Vec::new();
    for c in verdicts {
        let _ = write!(
            s,
            "<tr><td><a href=\"#claim-{id}\">{id}</a></td><td class=\"{cls}\">{v}</td>",
            id = esc(&c.id),
            cls = verdict_class(c.verdict),
            v = c.verdict.label()
        );
        for run in runs {
            match run.outcomes.get(&c.id) {
                Some(o) => {
                    let _ = write!(
                        s,
                        "<td class=\"{}\">{} ({}/{})</td>",
                        verdict_class(o.verdict),
                        o.verdict.label(),
                        o.passed,
                        o.checks
                    );
                }
                None => s.push_str("<td>-</td>"),
            }
        }
        s.push_str("</tr>\n");
        if let Some(n) = &c.nearest {
            let passed_default = c.checks.iter().filter(|k| k.pass).count();
            let off: Vec<String> = n
                .off
                .iter()
                .map(|k| {
                    format!(
                        "{}: paper {}, geardyn {}",
                        esc(&k.what),
                        esc(&k.paper),
                        esc(&k.geardyn)
                    )
                })
                .collect();
            none.push(format!(
                "<li><a href=\"#claim-{id}\">{id}</a>: reproduced by no reading; closest: {which} ({} of {} checks; the default {passed_default}). Still off: {}</li>",
                n.passed,
                n.checks,
                if off.is_empty() { "nothing".to_string() } else { off.join("; ") },
                id = esc(&c.id),
                which = if n.reading == "default" {
                    "the default (no reading passes more of its checks)".to_string()
                } else {
                    esc(&n.reading)
                },
            ));
        }
    }
    s.push_str("</table>\n");
    let helpful = super::readings::helpful(runs, verdicts);
    let _ = writeln!(
        s,
        "<p>{} The default reading stays as it is: at each point it is the reading the paper's own text supports (the formula as printed, the load of its FE section, Table 3's values as given; each choice is argued in the scenario file's comments and in shared/seed/NOTES.md), and a reading that reproduces more claims is no evidence that the paper meant it, since it may compensate for another difference.</p>",
        if helpful.is_empty() {
            "No reading turns a claim to a better verdict without turning another to a worse one.".to_string()
        } else {
            format!(
                "Readings that turn at least one claim to a better verdict and none to a worse one: {}{}{}.",
                if helpful.len() == 1 { "only " } else { "" },
                helpful
                    .iter()
                    .map(|(n, name)| format!("{} ({n} claim{})", esc(name), if *n == 1 { "" } else { "s" }))
                    .collect::<Vec<_>>()
                    .join(", "),
                if helpful.len() == 1 { "; with one there is no combination to run" } else { "" }
            )
        }
    );
    if !none.is_empty() {
        let _ = writeln!(
            s,
            "<p>Claims that no reading reproduces:</p><ul>{}</ul>",
            none.join("")
        );
    }
    s
}

/// A Markdown table (the indicators' sensitivity.md) as HTML.
fn markdown_table(md: &str) -> String {
    let mut s = String::new();
    let rows: Vec<&str> = md.lines().filter(|l| l.starts_with('|')).collect();
    if rows.is_empty() {
        return s;
    }
    s.push_str("<table>");
    for (i, row) in rows.iter().enumerate() {
        if row.contains("---") {
            continue;
        }
        let cells: Vec<&str> = row.trim_matches('|').split('|').map(str::trim).collect();
        let tag = if i == 0 { "th" } else { "td" };
        s.push_str("<tr>");
        for c in cells {
            let _ = write!(s, "<{tag}>{}</{tag}>", esc(c));
        }
        s.push_str("</tr>");
    }
    s.push_str("</table>\n");
    s
}

fn claims_rows(v: &[&ClaimResult]) -> String {
    let mut s = String::from("<table><tr><th>ID</th><th>Claim (in geardyn's words)</th><th>Checks: paper / geardyn</th><th>Verdict</th><th>Note</th></tr>\n");
    for c in v {
        let mut checks = String::new();
        for k in &c.checks {
            let _ = write!(
                checks,
                "<div>{} {}: <b>{}</b> / <b>{}</b></div>",
                if k.pass { "&#10003;" } else { "&#10007;" },
                esc(&k.what),
                esc(&k.paper),
                esc(&k.geardyn)
            );
        }
        let fig = c
            .figure
            .as_ref()
            .map(|f| format!(" <a href=\"{}\">figure</a>", esc(f)))
            .unwrap_or_default();
        let _ = writeln!(
            s,
            "<tr id=\"claim-{id}\"><td>{id}</td><td>{claim}</td><td>{checks}</td><td class=\"{cls}\">{verdict}</td><td>{note}{fig}</td></tr>",
            id = esc(&c.id),
            claim = esc(&c.claim),
            cls = verdict_class(c.verdict),
            verdict = c.verdict.label(),
            note = esc(&c.note),
        );
    }
    s.push_str("</table>\n");
    s
}

/// Writes `index.html` into `stage`.
/// Writes `index.html` into `stage`, and with `single_file` also
/// `report.html`: the same page with every figure embedded and the scenario
/// written out, one file to send.
pub fn write(
    stage: &Path,
    scenario: &Scenario,
    r: &Results,
    verdicts: &[ClaimResult],
    runs: &[ReadingRun],
    total_s: f64,
    single_file: bool,
) -> Result<()> {
    let index = page(stage, scenario, r, verdicts, runs, total_s, Page::Folder)?;
    write_atomic(&stage.join("index.html"), index.as_bytes())?;
    if single_file {
        let one = page(
            stage,
            scenario,
            r,
            verdicts,
            runs,
            total_s,
            Page::SingleFile,
        )?;
        write_atomic(&stage.join(SINGLE_FILE), one.as_bytes())?;
    }
    Ok(())
}

/// The name of the single-file page in the report folder.
pub const SINGLE_FILE: &str = "report.html";

fn page(
    stage: &Path,
    scenario: &Scenario,
    r: &Results,
    verdicts: &[ClaimResult],
    runs: &[ReadingRun],
    total_s: f64,
    page: Page,
) -> Result<String> {
    let k = &r.healthy.curve;
    let n = counts(verdicts);
    let pair = &r.pair;
    let geometry = super::super::geometry::to_table(pair);
    // The paper's FE errors, as the claims table states them.
    let s1_paper = |i: usize| {
        verdicts
            .iter()
            .find(|c| c.id == "S1")
            .and_then(|c| c.checks.get(i))
            .map_or_else(|| "-".to_string(), |k| k.paper.clone())
    };
    let fe_text = match (&r.fe, &r.fe_skipped) {
        (Some(fe), _) => format!(
            "Mean |error| of the potential-energy stiffness against FE: {:.2} %, max {:.2} % (paper: {} % and {} %), at {} positions. geardyn's coupled model (stiffness.model = \"coupled\": the teeth coupled through the gear bodies, finite-depth contact, load sharing at the FE's load) at the same positions: mean |error| {:.2} %, max {:.2} % (docs/validation/coupled).",
            fe["mean_error_pct"].as_f64().unwrap_or(f64::NAN),
            fe["max_error_pct"].as_f64().unwrap_or(f64::NAN),
            s1_paper(0),
            s1_paper(1),
            fe["positions"].as_u64().unwrap_or(0),
            fe["coupled_mean_error_pct"].as_f64().unwrap_or(f64::NAN),
            fe["coupled_max_error_pct"].as_f64().unwrap_or(f64::NAN)
        ),
        (None, Some(why)) => format!("The finite element check was {why}."),
        (None, None) => "The finite element check was not run.".into(),
    };
    let mut indicator_tables = String::new();
    for (kind, rpm, snr, _) in &r.indicators {
        let folder = super::indicators_dir(*kind, *rpm, *snr);
        if let Ok(md) =
            std::fs::read_to_string(stage.join("data").join(&folder).join("sensitivity.md"))
        {
            let _ = write!(
                indicator_tables,
                "<h3>{} at {rpm:.0} rpm{}</h3>{}",
                kind.name(),
                snr.map(|s| format!(", measurement noise SNR {s:.0} dB"))
                    .unwrap_or_default(),
                markdown_table(&md)
            );
        }
    }
    let sections = vec![
        Section {
            anchor: "geometry",
            title: "1. Gear pair and exact tooth profile",
            folders: &["geometry"],
            claims: &["geometry"],
            intro: format!("<p>The helical pair of the built-in scenario (seed Tables 1 and 3, NOTES.md choices written out in scenario.toml). Derived geometry (ISO 21771):</p><pre>{}</pre>", esc(&geometry)),
        },
        Section {
            anchor: "stiffness",
            title: "2. Healthy time-varying mesh stiffness",
            folders: &["stiffness"],
            claims: &["stiffness"],
            intro: format!(
                "<p>Potential energy method (bending, shear, axial compression on the exact section; Sainsot 2004 fillet foundation; Hertz), slices along the face width. Mean {:.4e} N/m, min {:.4e}, max {:.4e} N/m; ISO 6336-1 Method B c_gamma_alpha = {:.4e} N/m (ratio mean/ISO {:.3}). Fits: linear interpolation max error {:.4} % between samples, Fourier series ({} mesh harmonics) max error {:.3} %.</p>",
                k.mean(), k.min(), k.max(), r.iso_c_gamma_alpha, k.mean() / r.iso_c_gamma_alpha,
                r.fits.linear_between.max_relative * 100.0, r.fits.mesh_harmonics,
                r.fits.fourier_at_samples.max_relative.max(r.fits.fourier_between.max_relative) * 100.0
            ),
        },
        Section {
            anchor: "fe",
            title: "3. Finite element check",
            folders: &["fe"],
            claims: &["fe"],
            intro: format!("<p>{}</p>", esc(&fe_text)),
        },
        Section {
            anchor: "faults",
            title: "4. Mesh stiffness with a root crack and with spalling",
            folders: &["fault_stiffness"],
            claims: &["faults"],
            intro: "<p>Table 2's six crack cases (crack angle 60 deg), the crack percentage sweep (Case 6's shape scaled), and the four spall studies (length, width, depth, start position) around the paper's spall, all on pinion tooth 0.</p>".into(),
        },
        Section {
            anchor: "healthy",
            title: "5. Healthy dynamics over speed",
            folders: &["bifurcation_healthy"],
            claims: &["healthy"],
            intro: format!("<p>The 6-DOF model with backlash, mesh damping and transmission error, integrated by RK4 ({} steps per mesh period, converged in the dynamics tests). Every speed starts from the static equilibrium.</p>", r.resolution.params(false).steps_per_mesh_period),
        },
        Section {
            anchor: "orbits",
            title: "5b. Healthy pair: periodic orbits, stability and basins of attraction",
            folders: &[super::orbits::DIR],
            claims: &[],
            intro: r.orbits.as_ref().map_or_else(
                || "<p>Not run.</p>".to_string(),
                super::orbits::intro,
            ),
        },
        Section {
            anchor: "crack",
            title: "6. Cracked pinion",
            folders: &["bifurcation_crack"],
            claims: &["crack"],
            intro: format!("<p>Crack: {}.</p>", esc(&serde_json::to_string(&r.crack).unwrap_or_default())),
        },
        Section {
            anchor: "spall",
            title: "7. Spalled pinion",
            folders: &["bifurcation_spall"],
            claims: &["spall"],
            intro: format!("<p>Spall (SI units): {}.</p>", esc(&serde_json::to_string(&r.spall).unwrap_or_default())),
        },
        Section {
            anchor: "evolution",
            title: "8. Fault evolution at fixed speed",
            folders: &["evolution_"],
            claims: &["evolution"],
            intro: "<p>The crack percentage 0..78 % (Table 2's exact geometries at their own percentages, elsewhere Case 6's shape scaled) and the spall length 0..70 mm (the paper's spall) at the paper's speeds.</p>".into(),
        },
        Section {
            anchor: "indicators",
            title: "9. Condition indicators",
            folders: &["indicators_"],
            claims: &["indicators"],
            intro: format!("<p>Every indicator against fault severity at a low and a high speed, clean and with seeded measurement noise. The sensitivity tables in the paper's form are computed from the tables by the stated rule.</p>{indicator_tables}"),
        },
    ];

    let mut body = String::new();
    let _ = write!(
        body,
        "<h1>geardyn reproduction of the seed paper</h1>\n<p>Helical gear pair with root crack and spalling: mesh stiffness, nonlinear dynamics and condition indicators, recomputed by geardyn {} at the <b>{}</b> resolution in {:.0} s. Stiffness sections: the paper's uncoupled potential-energy model (constant Hertz term); stiffness model of the dynamics and indicators: <b>{}</b> (scenario setting <code>stiffness.model</code>). {}</p>\n<p><b>Claims:</b> {} reproduced, {} partly, {} not reproduced, {} not run (of {}). <a href=\"#claims\">Claims table</a>.</p>\n",
        env!("CARGO_PKG_VERSION"),
        r.resolution.name,
        total_s,
        format!("{:?}", scenario.stiffness.model).to_lowercase(),
        match page {
            Page::Folder => format!("Scenario: <a href=\"scenario.toml\">scenario.toml</a>; claims: <a href=\"claims.json\">claims.json</a>; data: <a href=\"data/\">data/</a> (every file in <a href=\"data/manifest.json\">data/manifest.json</a>; {})", esc(super::compact::RULE)),
            Page::SingleFile => "This page stands alone: figures embedded, the scenario written out under <a href=\"#settings\">Settings</a>. The report folder it came from also holds claims.json, scenario.toml, the figures as PNG and SVG and the data behind every figure (data/manifest.json).".to_string(),
        },
        n[0], n[1], n[2], n[3],
        verdicts.len()
    );
    body.push_str("<nav>");
    for s in &sections {
        let _ = write!(body, "<a href=\"#{}\">{}</a>", s.anchor, esc(s.title));
    }
    body.push_str("<a href=\"#claims\">10. Claims</a><a href=\"#settings\">Settings</a></nav>\n");
    for s in &sections {
        let _ = write!(
            body,
            "<h2 id=\"{}\">{}</h2>\n{}\n",
            s.anchor,
            esc(s.title),
            s.intro
        );
        let claims: Vec<&ClaimResult> = verdicts
            .iter()
            .filter(|c| s.claims.contains(&c.section.as_str()))
            .collect();
        if !claims.is_empty() {
            body.push_str("<p>Claims of this section: ");
            for c in &claims {
                let _ = write!(
                    body,
                    "<a href=\"#claim-{id}\" class=\"{cls}\">{id}: {v}</a> ",
                    id = esc(&c.id),
                    cls = verdict_class(c.verdict),
                    v = c.verdict.label()
                );
            }
            body.push_str("</p>\n");
        }
        for folder in s.folders {
            let figs = figures_under(stage, folder)?;
            let tops: Vec<&str> = {
                let mut t: Vec<&str> = figs.iter().filter_map(|f| f.split('/').next()).collect();
                t.dedup();
                t
            };
            let mut last_top = "";
            for rel in &figs {
                let top = rel.split('/').next().unwrap_or("");
                if tops.len() > 1 && top != last_top {
                    let _ = writeln!(body, "<h3>{}</h3>", esc(&folder_title(top)));
                    last_top = top;
                }
                body.push_str(&figure_html(stage, rel, r, page)?);
            }
        }
    }
    let _ = write!(
        body,
        "<h2 id=\"claims\">10. The paper's claims beside geardyn</h2>\n<p>{}</p>\n{}",
        esc(VERDICT_RULE),
        claims_rows(&verdicts.iter().collect::<Vec<_>>())
    );
    if !runs.is_empty() {
        body.push_str(&readings_table(verdicts, runs));
    }
    let _ = writeln!(
        body,
        "<h2 id=\"settings\">Settings and timings</h2><pre>{}</pre><table><tr><th>stage</th><th>wall time [s]</th></tr>{}</table>",
        esc(&serde_json::to_string_pretty(&r.resolution).unwrap_or_default()),
        r.timings
            .iter()
            .map(|(n, t)| format!("<tr><td>{}</td><td>{t:.1}</td></tr>", esc(n)))
            .collect::<String>()
    );
    if page == Page::SingleFile {
        let _ = writeln!(
            body,
            "<h3>Scenario (scenario.toml)</h3><pre>{}</pre>",
            esc(&toml::to_string(scenario)?)
        );
    }
    if page == Page::SingleFile {
        // The claims table's links to figures point at the embedded ones.
        body = body.replace("href=\"figures/", "href=\"#fig-");
    }
    Ok(format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>geardyn: reproduction of the seed paper</title><style>{CSS}</style></head><body>\n{body}</body></html>\n"
    ))
}
