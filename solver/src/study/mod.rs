//! Studies over many runs:
//!
//! * [`dist`]: the distributions of Monte Carlo inputs (`uniform:LO:HI`, ...);
//! * [`montecarlo`]: a Monte Carlo study's definition and its samples;
//! * [`stats`]: the statistics of a metric over the runs that succeeded.
pub mod dist;
pub mod montecarlo;
pub mod stats;
