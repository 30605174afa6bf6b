//! Periodic orbits: shooting, continuation, Floquet stability, basins.

mod basins;
mod brute;
mod duffing;
mod gear;
mod ks;
