//! Writing output files: atomically (a temporary name in the same folder,
//! then a rename), so that an interrupted or failed command never leaves a
//! half-written file under the final name.

use std::path::Path;

use anyhow::Result;

/// Writes `bytes` to `path` atomically, creating the parent folder (the
/// scenario crate's writer, shared with the sweep store and Python).
pub use geardyn_scenario::write_atomic;

/// A CSV table built in memory: a header and rows of numbers or text.
#[derive(Debug, Clone, Default)]
pub struct Csv {
    text: String,
}

impl Csv {
    /// A table with these column names (units in the names).
    pub fn new(header: &[&str]) -> Csv {
        Csv {
            text: format!("{}\n", header.join(",")),
        }
    }

    /// Appends a row of already formatted cells.
    pub fn row<S: AsRef<str>>(&mut self, cells: &[S]) {
        let line: Vec<&str> = cells.iter().map(|c| c.as_ref()).collect();
        self.text.push_str(&line.join(","));
        self.text.push('\n');
    }

    /// The table's text.
    pub fn as_bytes(&self) -> &[u8] {
        self.text.as_bytes()
    }

    /// Writes the table atomically.
    pub fn write(&self, path: &Path) -> Result<()> {
        write_atomic(path, self.text.as_bytes())
    }
}

/// Formats a number for CSV with enough digits to round-trip.
pub fn num(v: f64) -> String {
    format!("{v:e}")
}
