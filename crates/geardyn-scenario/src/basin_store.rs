//! The resumable store of a basin map: the rows an interrupted
//! `geardyn basins` finished, kept so that a rerun with `--resume` computes
//! only the rest.
//!
//! ```text
//! OUT/.basins-partial/run.json           what the map is (scenario, speed, options)
//! OUT/.basins-partial/rows/row-00042.json one finished grid row
//! ```
//!
//! Each row file holds the labelling-pass outcome of the row's starts
//! ([`StartOutcome`]; the states of the free runs as the bits of their
//! `f64`, so they read back exactly) and is written under a temporary name
//! and renamed into place: a row file is whole or absent, and a run killed
//! at any moment loses at most the rows in flight. The catalogue of
//! attractors is not stored: it is recomputed, deterministically, so the
//! resumed map equals an uninterrupted one bit for bit
//! ([`geardyn::orbits::BasinHooks::done_rows`]). The folder is removed once
//! the map's files are written.

use std::path::{Path, PathBuf};
use std::sync::Mutex;

use anyhow::{Context, Result};
use geardyn::orbits::StartOutcome;
use serde::{Deserialize, Serialize};
use serde_json::Value;

use crate::{write_atomic, ScenarioError};

/// Format name in `run.json`.
pub const FORMAT: &str = "geardyn-basins-partial/1";
/// The store's folder name inside the output folder.
pub const DIR: &str = ".basins-partial";

#[derive(Serialize, Deserialize)]
struct Cell {
    label: i32,
    periods: u32,
    last_bits: Vec<Vec<u64>>,
}

#[derive(Serialize, Deserialize)]
struct Row {
    row: usize,
    cells: Vec<Cell>,
}

/// An open store.
pub struct BasinStore {
    dir: PathBuf,
    grid: usize,
    error: Mutex<Option<anyhow::Error>>,
}

fn row_path(dir: &Path, j: usize) -> PathBuf {
    dir.join("rows").join(format!("row-{j:05}.json"))
}

impl BasinStore {
    /// Opens the store in `out` for the map described by `key` (anything
    /// that fixes the map: the scenario, the speed, the options) with
    /// `grid` rows, and the rows it already holds (`rows[j]`).
    ///
    /// Without `resume` an existing store is refused unless `force`
    /// (which removes it); with `resume` its `key` must equal this one.
    ///
    /// # Errors
    /// [`ScenarioError`] for a store of another map or one left without
    /// `--resume`/`--force`; an unreadable file.
    pub fn open(
        out: &Path,
        key: &Value,
        grid: usize,
        resume: bool,
        force: bool,
    ) -> Result<(BasinStore, Vec<Option<Vec<StartOutcome>>>)> {
        let dir = out.join(DIR);
        let mut rows = vec![None; grid];
        let run = dir.join("run.json");
        if dir.exists() {
            if force && !resume {
                std::fs::remove_dir_all(&dir)
                    .with_context(|| format!("removing {}", dir.display()))?;
            } else if !resume {
                let n = (0..grid).filter(|&j| row_path(&dir, j).is_file()).count();
                return Err(ScenarioError(format!(
                    "{} holds an interrupted basin map ({n} of {grid} rows done): continue it with --resume or start over with --force",
                    out.display()
                ))
                .into());
            } else {
                let text = std::fs::read_to_string(&run)
                    .with_context(|| format!("reading {}", run.display()))?;
                let stored: Value = serde_json::from_str(&text)
                    .with_context(|| format!("parsing {}", run.display()))?;
                let want = serde_json::json!({"format": FORMAT, "map": key});
                if stored != want {
                    return Err(ScenarioError(format!(
                        "--resume: the interrupted map in {} was run with other settings (scenario, speed, grid, window or options); rerun it with those, or start over with --force",
                        out.display()
                    ))
                    .into());
                }
                for (j, slot) in rows.iter_mut().enumerate() {
                    let p = row_path(&dir, j);
                    if !p.is_file() {
                        continue;
                    }
                    let text = std::fs::read_to_string(&p)
                        .with_context(|| format!("reading {}", p.display()))?;
                    let r: Row = serde_json::from_str(&text)
                        .with_context(|| format!("parsing {}", p.display()))?;
                    if r.row != j || r.cells.len() != grid {
                        return Err(ScenarioError(format!(
                            "{}: row {} with {} cells where row {j} with {grid} was expected; start over with --force",
                            p.display(),
                            r.row,
                            r.cells.len()
                        ))
                        .into());
                    }
                    *slot = Some(
                        r.cells
                            .into_iter()
                            .map(|c| StartOutcome {
                                label: c.label,
                                periods: c.periods,
                                last: c
                                    .last_bits
                                    .into_iter()
                                    .map(|v| v.into_iter().map(f64::from_bits).collect())
                                    .collect(),
                            })
                            .collect(),
                    );
                }
            }
        }
        if !run.is_file() {
            let doc = serde_json::json!({"format": FORMAT, "map": key});
            write_atomic(&run, serde_json::to_string_pretty(&doc)?.as_bytes())?;
        }
        Ok((
            BasinStore {
                dir,
                grid,
                error: Mutex::new(None),
            },
            rows,
        ))
    }

    /// Stores finished row `j` (atomically). An error is kept and returned
    /// by [`BasinStore::check`] (this is called from worker threads).
    pub fn save_row(&self, j: usize, row: &[StartOutcome]) {
        let r = Row {
            row: j,
            cells: row
                .iter()
                .map(|o| Cell {
                    label: o.label,
                    periods: o.periods,
                    last_bits: o
                        .last
                        .iter()
                        .map(|v| v.iter().map(|x| x.to_bits()).collect())
                        .collect(),
                })
                .collect(),
        };
        let res = serde_json::to_vec(&r)
            .map_err(anyhow::Error::from)
            .and_then(|b| write_atomic(&row_path(&self.dir, j), &b));
        if let Err(e) = res {
            let mut slot = self.error.lock().unwrap_or_else(|p| p.into_inner());
            slot.get_or_insert(e);
        }
    }

    /// Rows stored so far.
    pub fn rows_done(&self) -> usize {
        (0..self.grid)
            .filter(|&j| row_path(&self.dir, j).is_file())
            .count()
    }

    /// The first error of [`BasinStore::save_row`], if any.
    ///
    /// # Errors
    /// That error.
    pub fn check(&self) -> Result<()> {
        match self.error.lock().unwrap_or_else(|p| p.into_inner()).take() {
            Some(e) => Err(e.context(format!("writing a row into {}", self.dir.display()))),
            None => Ok(()),
        }
    }

    /// Removes the store (once the map's own files are written).
    ///
    /// # Errors
    /// An I/O error.
    pub fn finish(self) -> Result<()> {
        std::fs::remove_dir_all(&self.dir)
            .with_context(|| format!("removing {}", self.dir.display()))
    }
}
