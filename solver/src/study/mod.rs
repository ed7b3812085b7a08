//! Studies over many runs:
//!
//! * [`stats`]: the statistics of a metric over the runs that succeeded.
pub mod stats;
