//! `geardyn paper --readings`: every claim's computation under each
//! alternative reading of the paper (`geardyn_scenario::readings`), and under
//! the combination of the single readings that help: those that turn at
//! least one claim to a better verdict than the default reading and none to
//! a worse one (where two change the same field, the one that helps more
//! claims is kept).
//!
//! Each reading runs the report's whole computation at the report's
//! resolution (the finite element check left out: no reading changes what
//! it checks) in a scratch folder next to the report, and keeps only the
//! verdicts and checks; `claims.json` gets, for every claim, `readings`:
//! reading name to verdict.

use std::collections::BTreeMap;
use std::path::Path;
use std::time::Instant;

use anyhow::Result;
use geardyn_scenario::readings::{readings, Reading};
use rayon::prelude::*;
use serde::Serialize;

use super::claims::{evaluate, Check, ClaimDef, ClaimResult, Verdict};
use super::{build, CaseSpeeds, Resolution};
use crate::scenario::Scenario;

/// A claim under one reading.
#[derive(Debug, Clone, Serialize)]
pub struct Outcome {
    /// Its verdict.
    pub verdict: Verdict,
    /// Checks passed.
    pub passed: usize,
    /// Checks.
    pub checks: usize,
    /// The checks that fail under this reading: what, the paper's value,
    /// geardyn's value under the reading.
    pub off: Vec<Check>,
}

/// The closest reading of a claim no reading reproduces: the one that
/// passes most of its checks (ties and no improvement: the default).
#[derive(Debug, Clone, Serialize)]
pub struct Nearest {
    /// `default` or a reading's name.
    pub reading: String,
    /// Checks passed under it.
    pub passed: usize,
    /// Checks.
    pub checks: usize,
    /// What is still off: its failing checks under that reading.
    pub off: Vec<Check>,
}

/// [`Nearest`] for `claim` under `runs`, `None` when the default or a
/// reading reproduces it or it was not run.
pub fn nearest(claim: &ClaimResult, runs: &[ReadingRun]) -> Option<Nearest> {
    if claim.verdict == Verdict::NotRun || claim.verdict == Verdict::Reproduced {
        return None;
    }
    let outcomes: Vec<(&ReadingRun, &Outcome)> = runs
        .iter()
        .filter_map(|r| r.outcomes.get(&claim.id).map(|o| (r, o)))
        .collect();
    if outcomes
        .iter()
        .any(|(_, o)| o.verdict == Verdict::Reproduced)
    {
        return None;
    }
    let passed_default = claim.checks.iter().filter(|k| k.pass).count();
    // The first of the most-passing readings (the readings' fixed order).
    let best = outcomes
        .iter()
        .fold(None::<&(&ReadingRun, &Outcome)>, |acc, x| match acc {
            Some(a) if a.1.passed >= x.1.passed => Some(a),
            _ => Some(x),
        });
    Some(match best {
        Some((r, o)) if o.passed > passed_default => Nearest {
            reading: r.name.clone(),
            passed: o.passed,
            checks: o.checks,
            off: o.off.clone(),
        },
        _ => Nearest {
            reading: "default".into(),
            passed: passed_default,
            checks: claim.checks.len(),
            off: claim.checks.iter().filter(|k| !k.pass).cloned().collect(),
        },
    })
}

/// One reading's run.
#[derive(Debug, Clone, Serialize)]
pub struct ReadingRun {
    /// The reading's name.
    pub name: String,
    /// The NOTES.md point.
    pub notes: String,
    /// What it changes.
    pub description: String,
    /// The scenario changes, dotted path = value.
    pub changes: Vec<String>,
    /// Each claim's outcome by ID (empty when the run failed).
    pub outcomes: BTreeMap<String, Outcome>,
    /// Why the run failed.
    pub error: Option<String>,
    /// Wall time [s].
    pub seconds: f64,
}

fn rank(v: Verdict) -> i32 {
    match v {
        Verdict::Reproduced => 3,
        Verdict::Partly => 2,
        Verdict::NotReproduced => 1,
        Verdict::NotRun => 0,
    }
}

fn run_one(
    scenario: &Scenario,
    reading: &Reading,
    res: &Resolution,
    speeds: &CaseSpeeds,
    defs: &[ClaimDef],
    scratch: &Path,
) -> ReadingRun {
    let started = Instant::now();
    eprintln!("reading {}: {}", reading.name, reading.description);
    let result = (|| -> Result<Vec<ClaimResult>> {
        let s = reading.apply(scenario)?;
        let stage = scratch.join(reading.name.replace([':', '+'], "_"));
        let data = stage.join("data");
        std::fs::create_dir_all(&data)?;
        let r = build(&s, res, speeds, &stage, &data);
        let _ = std::fs::remove_dir_all(&stage);
        evaluate(defs, &r?)
    })();
    let (outcomes, error) = match result {
        Ok(v) => (
            v.iter()
                .map(|c| {
                    (
                        c.id.clone(),
                        Outcome {
                            verdict: c.verdict,
                            passed: c.checks.iter().filter(|k| k.pass).count(),
                            checks: c.checks.len(),
                            off: c.checks.iter().filter(|k| !k.pass).cloned().collect(),
                        },
                    )
                })
                .collect(),
            None,
        ),
        Err(e) => (BTreeMap::new(), Some(format!("{e:#}"))),
    };
    ReadingRun {
        name: reading.name.clone(),
        notes: reading.notes.to_string(),
        description: reading.description.clone(),
        changes: reading
            .changes
            .iter()
            .map(|(p, v)| format!("{p} = {v}"))
            .collect(),
        outcomes,
        error,
        seconds: started.elapsed().as_secs_f64(),
    }
}

/// The names of `--readings LIST` (empty for all), each checked to be a
/// reading of `scenario`: an unknown one is a usage error before anything
/// runs.
pub fn parse(scenario: &Scenario, list: &str) -> Result<Vec<String>> {
    if list == "all" {
        return Ok(Vec::new());
    }
    let all = readings(scenario)?;
    let only: Vec<String> = list.split(',').map(|n| n.trim().to_string()).collect();
    if let Some(bad) = only.iter().find(|n| !all.iter().any(|r| &r.name == *n)) {
        anyhow::bail!(crate::UsageError(format!(
            "--readings: no reading {bad:?}; the readings: {} (or all)",
            all.iter()
                .map(|r| r.name.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        )));
    }
    Ok(only)
}

/// The readings of `runs` that turn at least one claim to a better verdict
/// than `default` and none to a worse one, with the number they improve,
/// in the order of `runs`.
pub fn helpful(runs: &[ReadingRun], default: &[ClaimResult]) -> Vec<(usize, String)> {
    let base: BTreeMap<&str, Verdict> =
        default.iter().map(|c| (c.id.as_str(), c.verdict)).collect();
    let mut out = Vec::new();
    for run in runs {
        if run.error.is_some() || run.name.starts_with("combined:") {
            continue;
        }
        let delta: Vec<i32> = run
            .outcomes
            .iter()
            .filter_map(|(id, o)| {
                base.get(id.as_str())
                    .filter(|v| **v != Verdict::NotRun && o.verdict != Verdict::NotRun)
                    .map(|v| rank(o.verdict) - rank(*v))
            })
            .collect();
        let better = delta.iter().filter(|d| **d > 0).count();
        if better > 0 && delta.iter().all(|d| *d >= 0) {
            out.push((better, run.name.clone()));
        }
    }
    out
}

/// Runs the readings named in `only` (all when empty) and their
/// combination, against the default reading's `default` verdicts.
pub fn run(
    scenario: &Scenario,
    res: &Resolution,
    speeds: &CaseSpeeds,
    defs: &[ClaimDef],
    default: &[ClaimResult],
    only: &[String],
    scratch: &Path,
) -> Result<Vec<ReadingRun>> {
    let all = readings(scenario)?;
    let chosen: Vec<&Reading> = all
        .iter()
        .filter(|r| only.is_empty() || only.contains(&r.name))
        .collect();
    let res = Resolution {
        fe_positions: 0,
        ..*res
    };
    // The readings side by side (each run's own sweeps are parallel too;
    // rayon shares the cores between them), in the readings' order.
    let mut runs: Vec<ReadingRun> = chosen
        .par_iter()
        .map(|r| run_one(scenario, r, &res, speeds, defs, scratch))
        .collect();
    // The combination: the readings that help and harm nothing.
    let helpful_names = helpful(&runs, default);
    let mut helpful: Vec<(usize, &Reading)> = helpful_names
        .iter()
        .filter_map(|(n, name)| chosen.iter().find(|r| r.name == *name).map(|r| (*n, *r)))
        .collect();
    helpful.sort_by_key(|h| std::cmp::Reverse(h.0));
    let mut combined: Vec<(String, toml::Value)> = Vec::new();
    let mut names = Vec::new();
    for (_, r) in &helpful {
        if r.changes
            .iter()
            .any(|(p, _)| combined.iter().any(|(q, _)| q == p))
        {
            continue;
        }
        combined.extend(r.changes.iter().cloned());
        names.push(r.name.as_str());
    }
    if names.len() >= 2 {
        let combo = Reading {
            name: format!("combined:{}", names.join("+")),
            notes: "the single readings that help and harm none",
            description: format!("together: {}", names.join(", ")),
            changes: combined,
        };
        runs.push(run_one(scenario, &combo, &res, speeds, defs, scratch));
    }
    Ok(runs)
}
