//! One file per command.

pub mod bench;
pub mod bench_diagnose;
pub mod bench_sweep;
pub mod bifurcation;
pub mod diagnose;
pub mod evolve;
pub mod fault_study;
pub mod fe_check;
pub mod geometry;
pub mod indicators;
pub mod init;
pub mod orbits;
pub mod paper;
pub mod profile;
pub mod simulate;
pub mod stiffness;
pub mod stiffness_coupled;
mod study_out;
pub mod sweep;
pub mod synth;
