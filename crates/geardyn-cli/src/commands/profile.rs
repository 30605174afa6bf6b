//! `geardyn profile`: the exact tooth profile of one gear (one tooth or the
//! whole gear) or the meshing pair, as CSV, SVG or DXF.

use std::f64::consts::PI;
use std::path::Path;

use anyhow::{bail, Result};
use geardyn::geometry::{GearPair, Which};
use geardyn::profile::{Segment, ToothProfile};

use crate::export::{arc, bounds, dxf, svg, Label, Path2};
use crate::output::{num, write_atomic, Csv};
use crate::UsageError;

/// What to draw.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shape {
    /// One tooth of the chosen gear.
    Tooth,
    /// The whole chosen gear.
    Gear,
    /// Both gears in mesh, at a pinion angle.
    Mesh,
}

/// Options of the command.
pub struct ProfileArgs<'a> {
    pub which: Which,
    pub out: &'a Path,
    pub shape: Shape,
    pub points_per_segment: usize,
    /// Pinion rotation for `Shape::Mesh` [rad].
    pub pinion_angle: f64,
    /// For CSV: write the half-thickness h(y) instead of the outline.
    pub half_thickness: bool,
}

fn color(seg: Segment) -> &'static str {
    match seg {
        Segment::RootArc => "#7f7f7f",
        Segment::Fillet => "#d62728",
        Segment::Involute => "#1f77b4",
        Segment::TipArc => "#2ca02c",
    }
}

/// Splits an ordered outline into runs of one segment each (for colouring).
fn runs(points: &[geardyn::profile::ProfilePoint]) -> Vec<Path2> {
    let mut out: Vec<Path2> = Vec::new();
    for (i, p) in points.iter().enumerate() {
        match out.last_mut() {
            Some(last) if last.layer == p.segment.name() => last.points.push((p.x, p.y)),
            _ => {
                let mut pts = Vec::new();
                if i > 0 {
                    pts.push((points[i - 1].x, points[i - 1].y));
                }
                pts.push((p.x, p.y));
                out.push(Path2 {
                    points: pts,
                    color: color(p.segment),
                    width_mm: 0.08,
                    layer: p.segment.name(),
                    dashed: false,
                });
            }
        }
    }
    out
}

fn circle(
    r: f64,
    c: (f64, f64),
    layer: &'static str,
    color: &'static str,
    a0: f64,
    a1: f64,
    w: f64,
) -> Path2 {
    Path2 {
        points: arc(c, r, a0, a1, 240),
        color,
        width_mm: w,
        layer,
        dashed: true,
    }
}

fn tooth_drawing(pair: &GearPair, which: Which, n: usize) -> (Vec<Path2>, Vec<Label>) {
    let t = ToothProfile::new(pair, which);
    let pts = t.tooth(n);
    let mut paths = runs(&pts);
    let half = PI / t.teeth as f64;
    let (a0, a1) = (PI / 2.0 - 1.2 * half, PI / 2.0 + 1.2 * half);
    let w = 0.03;
    let g = pair.gear_geometry(which);
    paths.push(circle(
        g.root_radius,
        (0.0, 0.0),
        "root_circle",
        "#7f7f7f",
        a0,
        a1,
        w,
    ));
    paths.push(circle(
        g.base_radius,
        (0.0, 0.0),
        "base_circle",
        "#9467bd",
        a0,
        a1,
        w,
    ));
    paths.push(circle(
        g.pitch_radius,
        (0.0, 0.0),
        "pitch_circle",
        "#000000",
        a0,
        a1,
        w,
    ));
    paths.push(circle(
        g.form_radius,
        (0.0, 0.0),
        "form_circle",
        "#d62728",
        a0,
        a1,
        w,
    ));
    paths.push(circle(
        g.sap_radius,
        (0.0, 0.0),
        "sap_circle",
        "#ff7f0e",
        a0,
        a1,
        w,
    ));
    paths.push(circle(
        g.tip_radius,
        (0.0, 0.0),
        "tip_circle",
        "#2ca02c",
        a0,
        a1,
        w,
    ));
    let x = g.tip_radius * (1.2 * half).sin();
    let lab = |r: f64, text: &str, color: &'static str| Label {
        at: (x, r),
        text: text.to_string(),
        color,
    };
    let labels = vec![
        lab(
            g.tip_radius,
            &format!("tip r_a = {:.3} mm", g.tip_radius * 1e3),
            "#2ca02c",
        ),
        lab(
            g.pitch_radius,
            &format!("pitch r = {:.3} mm", g.pitch_radius * 1e3),
            "#000000",
        ),
        lab(
            g.sap_radius + 0.25 * (g.pitch_radius - g.sap_radius),
            &format!("SAP r = {:.3} mm", g.sap_radius * 1e3),
            "#ff7f0e",
        ),
        lab(
            g.form_radius,
            &format!("form r_F = {:.3} mm", g.form_radius * 1e3),
            "#d62728",
        ),
        lab(
            g.root_radius,
            &format!("root r_f = {:.3} mm", g.root_radius * 1e3),
            "#7f7f7f",
        ),
        lab(
            g.base_radius - 0.3 * (g.root_radius - g.base_radius).abs().max(1e-4),
            &format!("base r_b = {:.3} mm", g.base_radius * 1e3),
            "#9467bd",
        ),
    ];
    (paths, labels)
}

fn gear_paths(
    pair: &GearPair,
    which: Which,
    n: usize,
    rotation: f64,
    centre: (f64, f64),
    color: &'static str,
) -> Vec<Path2> {
    let t = ToothProfile::new(pair, which);
    let mut pts = t.gear_outline(n, rotation);
    pts.push(pts[0]);
    let g = pair.gear_geometry(which);
    let shift = |v: Vec<(f64, f64)>| {
        v.into_iter()
            .map(|(x, y)| (x + centre.0, y + centre.1))
            .collect()
    };
    vec![
        Path2 {
            points: shift(pts),
            color,
            width_mm: 0.1,
            layer: if which == Which::Pinion {
                "pinion"
            } else {
                "gear"
            },
            dashed: false,
        },
        circle(g.bore_radius, centre, "bore", color, 0.0, 2.0 * PI, 0.1),
        circle(
            g.pitch_radius,
            centre,
            "pitch_circle",
            "#000000",
            0.0,
            2.0 * PI,
            0.04,
        ),
        circle(
            g.base_radius,
            centre,
            "base_circle",
            "#9467bd",
            0.0,
            2.0 * PI,
            0.04,
        ),
    ]
}

/// Pinion at the origin with a tooth pointing at the gear along +x at
/// pinion angle 0; gear centre at (a_w, 0) with a tooth space facing the
/// pinion. The pinion turns counter-clockwise by `theta1`, the gear
/// clockwise by `theta1 z1 / z2`.
fn mesh_drawing(pair: &GearPair, n: usize, theta1: f64) -> (Vec<Path2>, Vec<Label>) {
    let z1 = pair.pinion.teeth as f64;
    let z2 = pair.gear.teeth as f64;
    let a = pair.center_distance;
    let mut paths = gear_paths(
        pair,
        Which::Pinion,
        n,
        -PI / 2.0 + theta1,
        (0.0, 0.0),
        "#1f77b4",
    );
    paths.extend(gear_paths(
        pair,
        Which::Gear,
        n,
        PI / 2.0 + PI / z2 - theta1 * z1 / z2,
        (a, 0.0),
        "#d62728",
    ));
    // Line of action between the base-circle tangent points (pinion drives
    // counter-clockwise: the tangent below the centre line).
    let awt = pair.working_pressure_angle;
    let (rb1, rb2) = (pair.pinion.base_radius, pair.gear.base_radius);
    let t1 = (rb1 * awt.cos(), -rb1 * awt.sin());
    let t2 = (a - rb2 * awt.cos(), rb2 * awt.sin());
    paths.push(Path2 {
        points: vec![t1, t2],
        color: "#ff7f0e",
        width_mm: 0.08,
        layer: "line_of_action",
        dashed: true,
    });
    let rp = pair.pinion.base_radius / awt.cos();
    let labels = vec![
        Label {
            at: (
                rp - 4.5 * pair.transverse_module,
                4.0 * pair.transverse_module,
            ),
            text: "pinion".into(),
            color: "#1f77b4",
        },
        Label {
            at: (
                rp + 2.5 * pair.transverse_module,
                4.0 * pair.transverse_module,
            ),
            text: "gear".into(),
            color: "#d62728",
        },
        Label {
            at: (
                rp + 0.8 * pair.transverse_module,
                -3.5 * pair.transverse_module,
            ),
            text: "line of action".into(),
            color: "#ff7f0e",
        },
    ];
    (paths, labels)
}

/// Runs the command.
pub fn run(pair: &GearPair, args: &ProfileArgs) -> Result<()> {
    let ext = args
        .out
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase();
    geardyn_scenario::run::check_profile_points(args.points_per_segment)
        .map_err(|e| UsageError(format!("--points: {e}")))?;
    if !args.pinion_angle.is_finite() {
        bail!(UsageError(format!(
            "invalid --angle-deg {}: must be a finite angle",
            args.pinion_angle.to_degrees()
        )));
    }
    let n = args.points_per_segment;
    let which_name = args.which.to_string();
    match ext.as_str() {
        "csv" => {
            let t = ToothProfile::new(pair, args.which);
            if args.half_thickness {
                let mut csv = Csv::new(&["y_mm", "half_thickness_mm"]);
                let (y0, y1) = (t.y_root(), t.y_tip());
                let m = 20 * n;
                for k in 0..=m {
                    let y = y0 + (y1 - y0) * k as f64 / m as f64;
                    csv.row(&[num(y * 1e3), num(t.half_thickness(y) * 1e3)]);
                }
                csv.write(args.out)?;
            } else {
                let mut csv = Csv::new(&["tooth", "x_mm", "y_mm", "arc_length_mm", "segment"]);
                let teeth = if args.shape == Shape::Gear {
                    t.teeth
                } else {
                    1
                };
                let pts = t.tooth(n);
                for k in 0..teeth {
                    let a = -2.0 * PI * k as f64 / t.teeth as f64;
                    let (s, c) = a.sin_cos();
                    for p in &pts {
                        // Tooth 0 as computed (rotating by zero would
                        // turn a -0.0 into 0.0).
                        let (x, y) = if k == 0 {
                            (p.x, p.y)
                        } else {
                            (p.x * c - p.y * s, p.x * s + p.y * c)
                        };
                        csv.row(&[
                            k.to_string(),
                            num(x * 1e3),
                            num(y * 1e3),
                            num(p.s * 1e3),
                            p.segment.name().to_string(),
                        ]);
                    }
                }
                csv.write(args.out)?;
            }
        }
        "svg" | "dxf" => {
            let (paths, labels, title) = match args.shape {
                Shape::Tooth => {
                    let (p, l) = tooth_drawing(pair, args.which, n);
                    (
                        p,
                        l,
                        format!("{which_name} tooth: fillet (red), involute (blue), tip (green)"),
                    )
                }
                Shape::Gear => (
                    gear_paths(pair, args.which, n, 0.0, (0.0, 0.0), "#1f77b4"),
                    Vec::new(),
                    format!(
                        "{which_name}, {} teeth",
                        pair.gear_geometry(args.which).teeth
                    ),
                ),
                Shape::Mesh => {
                    let (p, l) = mesh_drawing(pair, n, args.pinion_angle);
                    (
                        p,
                        l,
                        format!(
                            "meshing pair at pinion angle {:.3} deg",
                            args.pinion_angle.to_degrees()
                        ),
                    )
                }
            };
            if ext == "dxf" {
                write_atomic(args.out, dxf(&paths).as_bytes())?;
            } else {
                let view = match args.shape {
                    Shape::Mesh => {
                        // Window around the pitch point, three transverse pitches wide each way.
                        let rp = pair.pinion.base_radius / pair.working_pressure_angle.cos();
                        let w = 1.6 * PI * pair.transverse_module;
                        (rp - w, -w, rp + w, w)
                    }
                    Shape::Tooth => {
                        // Room on the right for the circle labels.
                        let b = bounds(&paths);
                        (b.0, b.1, b.2 + 0.6 * (b.2 - b.0), b.3)
                    }
                    Shape::Gear => bounds(&paths),
                };
                write_atomic(args.out, svg(&paths, &labels, view, &title).as_bytes())?;
            }
        }
        other => bail!(UsageError(format!(
            "invalid --out extension `{other}`: use .csv, .svg or .dxf"
        ))),
    }
    eprintln!("wrote {}", args.out.display());
    Ok(())
}
