//! The numeric CSV outputs of a run, `timeseries.csv` and `profiles.csv`.
//! Every field is a number, so rows are written directly (no quoting to
//! check) with the shortest round-trip form of each float (ryu) and crank
//! angles to 1e-6 degree.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use stiction_solver::stroke::film_model::Profile;
use stiction_solver::stroke::simulation::Record;

use crate::CliError;

/// The columns of `timeseries.csv`, in order.
pub const TIMESERIES_COLUMNS: [&str; 14] = [
    "t_s",
    "crank_deg",
    "lift_m",
    "velocity_m_s",
    "film_gap_m",
    "p_cyl_pa",
    "m_cyl_kg",
    "f_gas_n",
    "f_surface_n",
    "f_viscous_n",
    "f_spring_n",
    "mdot_kg_s",
    "film_intact",
    "cavity_fraction",
];

/// The columns of `profiles.csv`.
pub const PROFILE_COLUMNS: [&str; 5] = ["crank_deg", "r_m", "xi", "p_pa", "theta_f"];

/// A buffered CSV file of numbers.
pub struct NumericCsv {
    out: BufWriter<File>,
    path: PathBuf,
    num: ryu::Buffer,
    line: Vec<u8>,
}

impl NumericCsv {
    /// Creates the file and writes the header.
    pub fn create(path: &Path, columns: &[&str]) -> Result<Self, CliError> {
        let file = File::create(path).map_err(|source| CliError::Write {
            path: path.display().to_string(),
            source,
        })?;
        let mut w = Self {
            out: BufWriter::with_capacity(1 << 16, file),
            path: path.to_path_buf(),
            num: ryu::Buffer::new(),
            line: Vec::with_capacity(512),
        };
        let header = columns.join(",") + "\n";
        w.out.write_all(header.as_bytes()).map_err(|e| w.error(e))?;
        Ok(w)
    }

    /// The error of a failed write, naming the file.
    pub fn error(&self, source: std::io::Error) -> CliError {
        CliError::Write {
            path: self.path.display().to_string(),
            source,
        }
    }

    fn number(&mut self, x: f64) {
        self.line.extend_from_slice(self.num.format(x).as_bytes());
        self.line.push(b',');
    }

    /// A crank angle to six decimals, by integer formatting: core::fmt's
    /// exact float path costs as much as all other fields together.
    fn degrees(&mut self, x: f64) {
        let micro = (x.abs() * 1e6).round() as u64;
        let sign = if x < 0.0 && micro > 0 { "-" } else { "" };
        let _ = write!(
            self.line,
            "{sign}{}.{:06},",
            micro / 1_000_000,
            micro % 1_000_000
        );
    }

    /// Ends the row (replaces the last comma) and writes it.
    fn end_row(&mut self) -> std::io::Result<()> {
        if let Some(last) = self.line.last_mut() {
            *last = b'\n';
        }
        self.out.write_all(&self.line)?;
        self.line.clear();
        Ok(())
    }

    /// One row of `timeseries.csv`.
    pub fn record(&mut self, rec: &Record) -> std::io::Result<()> {
        self.number(rec.t);
        self.degrees(rec.crank_deg);
        for x in [
            rec.lift,
            rec.velocity,
            rec.film_gap,
            rec.p_cyl,
            rec.m_cyl,
            rec.f_gas,
            rec.f_surface,
            rec.f_viscous,
            rec.f_spring,
            rec.mdot,
        ] {
            self.number(x);
        }
        self.line
            .extend_from_slice(if rec.film_intact { b"1," } else { b"0," });
        self.number(rec.cavity_fraction);
        self.end_row()
    }

    /// The rows of one film profile in `profiles.csv`.
    pub fn profile(&mut self, crank_deg: f64, p: &Profile, r_inner: f64) -> std::io::Result<()> {
        for k in 0..p.radii.len() {
            self.degrees(crank_deg);
            for x in [p.radii[k], p.radii[k] / r_inner, p.pressure[k], p.theta[k]] {
                self.number(x);
            }
            self.end_row()?;
        }
        Ok(())
    }

    /// Flushes the file.
    pub fn finish(mut self) -> Result<(), CliError> {
        self.out.flush().map_err(|e| self.error(e))
    }
}
