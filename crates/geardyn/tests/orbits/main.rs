//! Periodic orbits: shooting, continuation, Floquet stability, basins.

mod duffing;
mod gear;
