//! Studies over many runs, from the command line:
//!
//! * [`runner`]: runs a study's cases in parallel so that nothing finished
//!   is lost (partial table, `--resume`, signals, atomic final table);
//!   `folder`: the files of its output folder;
//! * [`sweep`]: `stiction sweep`, a product of varied values;
//! * [`montecarlo`]: `stiction montecarlo`, drawn samples, their
//!   statistics and distributions;
//! * [`merge`]: shard tables back into one;
//! * [`stats`]: `stiction stats`, the statistics of a study table.
mod folder;
pub mod merge;
pub mod montecarlo;
pub mod runner;
pub mod stats;
pub mod sweep;
