//! The simulated signature library: the bearing forces of the healthy pair,
//! of cracks over their percentage and of spalls over their length, at one
//! speed and load.

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::sensor::ForceOrders;

/// The three answers of a diagnosis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FaultType {
    /// No tooth fault.
    Healthy,
    /// A tooth-root crack; severity its crack percentage \[%\].
    Crack,
    /// A surface spall; severity its length along the face width \[mm\].
    Spall,
}

impl FaultType {
    /// All three, in the order of the probabilities.
    pub const ALL: [FaultType; 3] = [FaultType::Healthy, FaultType::Crack, FaultType::Spall];

    /// `healthy`, `crack` or `spall`.
    pub fn name(self) -> &'static str {
        match self {
            FaultType::Healthy => "healthy",
            FaultType::Crack => "crack",
            FaultType::Spall => "spall",
        }
    }

    /// Unit of the severity.
    pub fn unit(self) -> &'static str {
        match self {
            FaultType::Healthy => "none",
            FaultType::Crack => "crack_pct",
            FaultType::Spall => "spall_length_mm",
        }
    }
}

/// One simulated signature.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Signature {
    /// The fault.
    pub fault: FaultType,
    /// Its severity in field units (% or mm; 0 for healthy).
    pub severity: f64,
    /// The bearing forces of the run.
    pub forces: ForceOrders,
}

/// Signatures at one speed: one healthy, cracks and spalls in increasing
/// severity.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SignatureLibrary {
    /// Pinion speed of the runs \[rpm\].
    pub speed_rpm: f64,
    /// Pinion teeth.
    pub teeth: usize,
    /// The signatures.
    pub signatures: Vec<Signature>,
}

impl SignatureLibrary {
    /// Checks the library: one healthy signature, at least two of each fault
    /// in strictly increasing positive severity, every one of the same order
    /// count.
    pub fn validate(&self) -> Result<()> {
        let healthy = self
            .signatures
            .iter()
            .filter(|s| s.fault == FaultType::Healthy)
            .count();
        if healthy != 1 {
            return Err(Error::invalid(
                "library",
                format!("{healthy} healthy signatures"),
                "needs exactly one",
            ));
        }
        for f in [FaultType::Crack, FaultType::Spall] {
            let s = self.severities(f);
            if s.len() < 2 || s[0] <= 0.0 || s.windows(2).any(|w| w[1] <= w[0]) {
                return Err(Error::invalid(
                    format!("library.{}", f.name()),
                    format!("{s:?}"),
                    "needs at least two strictly increasing positive severities",
                ));
            }
        }
        let k = self.signatures[0].forces.orders.len();
        if self.signatures.iter().any(|s| s.forces.orders.len() != k) {
            return Err(Error::invalid(
                "library",
                "signatures of different lengths",
                "every signature must have the same orders",
            ));
        }
        Ok(())
    }

    /// The severities of `fault`, in order.
    pub fn severities(&self, fault: FaultType) -> Vec<f64> {
        self.signatures
            .iter()
            .filter(|s| s.fault == fault)
            .map(|s| s.severity)
            .collect()
    }

    /// The healthy signature.
    pub fn healthy(&self) -> Option<&Signature> {
        self.signatures
            .iter()
            .find(|s| s.fault == FaultType::Healthy)
    }

    /// The signatures of `fault`, in order.
    pub fn of(&self, fault: FaultType) -> Vec<&Signature> {
        self.signatures
            .iter()
            .filter(|s| s.fault == fault)
            .collect()
    }
}
