//! Periodic orbits: shooting, continuation, Floquet stability, basins.

#[path = "../studies/common.rs"]
mod common;

mod basins;
mod brute;
mod duffing;
mod gear;
mod ks;
mod ns;
