//! The numeric CSV outputs of a run, `timeseries.csv` and `profiles.csv`.
//! Every field is a number, so rows are written directly (no quoting to
//! check) with the shortest round-trip form of each float (ryu) and crank
//! angles to 1e-6 degree.

use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};

use stiction_solver::machine::output::Row;
use stiction_solver::stroke::Record;
use stiction_solver::valve::coupling::Profile;
use stiction_solver::valve::ValveRow;

use crate::CliError;

/// The columns of `timeseries.csv`, in order.
pub const TIMESERIES_COLUMNS: [&str; 18] = [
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
    "tilt_x_rad",
    "tilt_y_rad",
    "contact_force_n",
    "t_cyl_k",
];

/// The columns of `profiles.csv`: a 1-D film's profile has a row per
/// node of its radial mesh (`phi_rad` 0), a 2-D film's a row per node of
/// the annulus, ring by ring.
pub const PROFILE_COLUMNS: [&str; 6] = ["crank_deg", "r_m", "xi", "p_pa", "theta_f", "phi_rad"];

/// The cylinder's columns of the cycle's `timeseries.csv`; each valve's
/// follow, [`VALVE_COLUMNS`] prefixed `suction_` and `discharge_`.
pub const CYLINDER_COLUMNS: [&str; 6] = [
    "t_s",
    "crank_deg",
    "volume_m3",
    "p_cyl_pa",
    "m_cyl_kg",
    "t_cyl_k",
];

/// A valve's columns of the cycle's `timeseries.csv`.
pub const VALVE_COLUMNS: [&str; 13] = [
    "lift_m",
    "velocity_m_s",
    "film_gap_m",
    "f_gas_n",
    "f_surface_n",
    "f_viscous_n",
    "f_spring_n",
    "mdot_kg_s",
    "film_intact",
    "cavity_fraction",
    "tilt_x_rad",
    "tilt_y_rad",
    "contact_force_n",
];

/// The columns of the cycle's `timeseries.csv`.
pub fn cycle_columns() -> Vec<String> {
    let mut c: Vec<String> = CYLINDER_COLUMNS.iter().map(|s| s.to_string()).collect();
    for side in ["suction", "discharge"] {
        c.extend(VALVE_COLUMNS.iter().map(|k| format!("{side}_{k}")));
    }
    c
}

/// The columns of the cycle's `profiles.csv`: the valve (`suction` or
/// `discharge`), then those of a stroke's.
pub const CYCLE_PROFILE_COLUMNS: [&str; 7] = [
    "valve",
    "crank_deg",
    "r_m",
    "xi",
    "p_pa",
    "theta_f",
    "phi_rad",
];

/// The columns a reed of `modes` modes adds to a valve's rows: its tip
/// deflection `w(L)` and its modal coordinates, each prefixed `prefix`.
pub fn reed_columns(prefix: &str, modes: usize) -> Vec<String> {
    let mut c = vec![format!("{prefix}tip_m")];
    c.extend((1..=modes).map(|n| format!("{prefix}q_{n}_m")));
    c
}

/// The columns of a reed's `reed_shape.csv`: the deflection `w(x)` at the
/// profile angles, clamp to tip (the cycle's are prefixed by `valve`).
pub const SHAPE_COLUMNS: [&str; 3] = ["crank_deg", "x_m", "w_m"];

/// Bytes gathered before a write to the file.
const CHUNK: usize = 1 << 16;

/// Rows of numbers formatted into a byte buffer.
#[derive(Default)]
pub struct Rows {
    num: ryu::Buffer,
    bytes: Vec<u8>,
    /// The `r_m,xi,` text of each node of the last profile's radii (every
    /// profile of a run has the same nodes: formatted once, copied after).
    radii: Vec<f64>,
    radii_inner: f64,
    radii_text: Vec<u8>,
    radii_ends: Vec<usize>,
    /// Modes of each valve that is a reed (0: a plate), whose tip and
    /// modal coordinates end its rows.
    pub reed_modes: [usize; 2],
    /// A real gas's rows end with the cylinder's quality.
    pub quality: bool,
}

impl Rows {
    fn number(&mut self, x: f64) {
        self.bytes.extend_from_slice(self.num.format(x).as_bytes());
        self.bytes.push(b',');
    }

    /// A crank angle to six decimals, digit by digit: core::fmt's exact
    /// float path cost as much as all other fields together, and its
    /// integer path still a tenth.
    fn degrees(&mut self, x: f64) {
        let micro = (x.abs() * 1e6).round() as u64;
        if x < 0.0 && micro > 0 {
            self.bytes.push(b'-');
        }
        let mut digits = [0u8; 20];
        let mut n = micro;
        let mut k = digits.len();
        // At least seven digits: "0.000000".
        while n > 0 || digits.len() - k < 7 {
            k -= 1;
            digits[k] = b'0' + (n % 10) as u8;
            n /= 10;
        }
        let point = digits.len() - 6;
        self.bytes.extend_from_slice(&digits[k..point]);
        self.bytes.push(b'.');
        self.bytes.extend_from_slice(&digits[point..]);
        self.bytes.push(b',');
    }

    /// Ends the row: the last comma becomes the newline.
    fn end_row(&mut self) {
        if let Some(last) = self.bytes.last_mut() {
            *last = b'\n';
        }
    }

    /// One row of `timeseries.csv`.
    pub fn record(&mut self, rec: &Record) {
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
        self.bytes
            .extend_from_slice(if rec.film_intact { b"1," } else { b"0," });
        self.number(rec.cavity_fraction);
        self.number(rec.tilt_x);
        self.number(rec.tilt_y);
        self.number(rec.contact_force);
        self.number(rec.t_cyl);
        if self.reed_modes[0] > 0 {
            self.number(rec.tip);
            for k in 0..self.reed_modes[0] {
                self.number(rec.modes[k]);
            }
        }
        if self.quality {
            self.number(rec.quality);
        }
        self.end_row();
    }

    /// One row of `reed_shape.csv` per point of a reed's shape (`prefix`
    /// first: the cycle's valve).
    pub fn shape(
        &mut self,
        prefix: &[u8],
        crank_deg: f64,
        s: &stiction_solver::machine::output::ReedShape,
    ) {
        for (x, w) in s.x.iter().zip(&s.w) {
            self.bytes.extend_from_slice(prefix);
            self.degrees(crank_deg);
            self.number(*x);
            self.number(*w);
            self.end_row();
        }
    }

    fn valve(&mut self, v: &ValveRow) {
        for x in v.motion_and_forces() {
            self.number(x);
        }
        self.bytes
            .extend_from_slice(if v.film_intact { b"1," } else { b"0," });
        self.number(v.cavity_fraction);
        self.number(v.tilt_x);
        self.number(v.tilt_y);
        self.number(v.contact_force);
    }

    /// One row of the cycle's `timeseries.csv`, its time and crank angle
    /// from the cycle's TDC at `t0` (s) and `deg0` (degrees).
    pub fn cycle_row(&mut self, r: &Row, t0: f64, deg0: f64) {
        self.number(r.t - t0);
        self.degrees(r.crank_deg - deg0);
        for x in [r.volume, r.p_cyl, r.m_cyl, r.t_cyl] {
            self.number(x);
        }
        for v in &r.valves {
            self.valve(v);
        }
        for (k, v) in r.valves.iter().enumerate() {
            let n = self.reed_modes.get(k).copied().unwrap_or(0);
            if n > 0 {
                self.number(v.tip);
                for q in &v.modes[..n] {
                    self.number(*q);
                }
            }
        }
        if self.quality {
            self.number(r.quality);
        }
        self.end_row();
    }

    /// The rows of one film profile in the cycle's `profiles.csv`.
    pub fn cycle_profile(&mut self, valve: &str, crank_deg: f64, p: &Profile, r_inner: f64) {
        let mut prefix = valve.as_bytes().to_vec();
        prefix.push(b',');
        self.profile_rows(&prefix, crank_deg, p, r_inner);
    }

    /// The rows of one film profile in `profiles.csv`.
    pub fn profile(&mut self, crank_deg: f64, p: &Profile, r_inner: f64) {
        self.profile_rows(&[], crank_deg, p, r_inner);
    }

    /// `prefix`, then `crank_deg,r_m,xi,p_pa,theta_f,phi_rad` for each node:
    /// the crank angle is formatted once per profile and the radii once per
    /// run (the profile's own columns, pressure and film fraction, are the
    /// numbers that change), and the exact values 0 and 1 (a full film's
    /// fraction, a 1-D profile's angle) are copied as ryu writes them.
    fn profile_rows(&mut self, prefix: &[u8], crank_deg: f64, p: &Profile, r_inner: f64) {
        if self.radii != p.radii || self.radii_inner != r_inner {
            self.radii.clone_from(&p.radii);
            self.radii_inner = r_inner;
            self.radii_text.clear();
            self.radii_ends.clear();
            for &r in &p.radii {
                for x in [r, r / r_inner] {
                    self.radii_text
                        .extend_from_slice(self.num.format(x).as_bytes());
                    self.radii_text.push(b',');
                }
                self.radii_ends.push(self.radii_text.len());
            }
        }
        let at = self.bytes.len();
        self.bytes.extend_from_slice(prefix);
        self.degrees(crank_deg);
        let head = self.bytes[at..].to_vec();
        self.bytes.truncate(at);
        let mut from = 0;
        for k in 0..p.radii.len() {
            self.bytes.extend_from_slice(&head);
            let to = self.radii_ends[k];
            self.bytes.extend_from_slice(&self.radii_text[from..to]);
            from = to;
            self.number(p.pressure[k]);
            self.exact_or_number(p.theta[k]);
            self.exact_or_number(p.phi.get(k).copied().unwrap_or(0.0));
            self.end_row();
        }
    }

    /// As [`Self::number`], with 0 and 1 copied ("0.0", "1.0", ryu's text).
    fn exact_or_number(&mut self, x: f64) {
        if x == 1.0 {
            self.bytes.extend_from_slice(b"1.0,");
        } else if x.to_bits() == 0 {
            self.bytes.extend_from_slice(b"0.0,");
        } else {
            self.number(x);
        }
    }
}

/// A CSV file of numbers: rows are formatted straight into one buffer that
/// goes to the file in chunks (no second copy per row).
pub struct NumericCsv {
    out: File,
    path: PathBuf,
    rows: Rows,
}

impl NumericCsv {
    /// Creates the file and writes the header; the rows end with the
    /// columns of each reed of `reed_modes` modes (prefixed as the
    /// header's `reed_columns`).
    /// Creates the file of `columns`, whose rows end with each reed's
    /// tip and modes and, with `quality` (a real gas), the cylinder's
    /// quality (the caller's `columns` name them).
    pub fn create_with_reeds(
        path: &Path,
        columns: &[String],
        reed_modes: [usize; 2],
        quality: bool,
    ) -> Result<Self, CliError> {
        let names: Vec<&str> = columns.iter().map(|s| s.as_str()).collect();
        let mut csv = Self::create(path, &names)?;
        csv.rows.reed_modes = reed_modes;
        csv.rows.quality = quality;
        Ok(csv)
    }

    /// Creates the file and writes the header.
    pub fn create(path: &Path, columns: &[&str]) -> Result<Self, CliError> {
        let file = File::create(path).map_err(|source| CliError::Write {
            path: path.display().to_string(),
            source,
        })?;
        let mut rows = Rows {
            bytes: Vec::with_capacity(CHUNK + 1024),
            ..Default::default()
        };
        rows.bytes.extend_from_slice(columns.join(",").as_bytes());
        rows.bytes.push(b'\n');
        Ok(Self {
            out: file,
            path: path.to_path_buf(),
            rows,
        })
    }

    /// The error of a failed write, naming the file.
    pub fn error(&self, source: std::io::Error) -> CliError {
        CliError::Write {
            path: self.path.display().to_string(),
            source,
        }
    }

    /// Writes the buffer once it holds a chunk.
    fn spill(&mut self) -> std::io::Result<()> {
        if self.rows.bytes.len() >= CHUNK {
            self.out.write_all(&self.rows.bytes)?;
            self.rows.bytes.clear();
        }
        Ok(())
    }

    /// One row of `timeseries.csv`.
    pub fn record(&mut self, rec: &Record) -> std::io::Result<()> {
        self.rows.record(rec);
        self.spill()
    }

    /// The rows of one film profile in `profiles.csv`.
    pub fn profile(&mut self, crank_deg: f64, p: &Profile, r_inner: f64) -> std::io::Result<()> {
        self.rows.profile(crank_deg, p, r_inner);
        self.spill()
    }

    /// Rows formatted by `f` (a [`Rows`] method), written once they fill
    /// a chunk.
    pub fn write(&mut self, f: impl FnOnce(&mut Rows)) -> std::io::Result<()> {
        f(&mut self.rows);
        self.spill()
    }

    /// Writes what is left and flushes the file.
    pub fn finish(mut self) -> Result<(), CliError> {
        let rest = std::mem::take(&mut self.rows.bytes);
        self.out
            .write_all(&rest)
            .and_then(|()| self.out.flush())
            .map_err(|e| self.error(e))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A profile's rows as each field formatted alone would give them.
    fn naive(prefix: &str, crank_deg: f64, p: &Profile, r_inner: f64) -> String {
        let mut w = Rows::default();
        let mut out = String::new();
        for k in 0..p.radii.len() {
            w.bytes.clear();
            w.degrees(crank_deg);
            let mut row = format!("{prefix}{}", String::from_utf8(w.bytes.clone()).unwrap());
            for x in [
                p.radii[k],
                p.radii[k] / r_inner,
                p.pressure[k],
                p.theta[k],
                p.phi.get(k).copied().unwrap_or(0.0),
            ] {
                row.push_str(ryu::Buffer::new().format(x));
                row.push(',');
            }
            row.pop();
            out.push_str(&row);
            out.push('\n');
        }
        out
    }

    #[test]
    fn profile_rows_with_cached_radii_equal_each_field_formatted_alone() {
        let profile = |radii: Vec<f64>, phi: Vec<f64>| Profile {
            pressure: radii.iter().map(|r| 2e5 - 1e7 * r).collect(),
            theta: (0..radii.len())
                .map(|k| [1.0, 0.0, -0.0, 0.37][k % 4])
                .collect(),
            radii,
            phi,
        };
        let a = profile(vec![7e-3, 7.7e-3, 8.4e-3, 8.05e-3], vec![]);
        let b = profile(vec![7e-3, 7.35e-3, 8.4e-3], vec![0.0, -0.0, 1.5]);
        let mut w = Rows::default();
        let mut expect = String::new();
        // The same radii twice (the cache reused), then other radii and
        // another inner radius (the cache rebuilt).
        for (deg, p, r_i, prefix) in [
            (30.0, &a, 7e-3, ""),
            (40.5, &a, 7e-3, "suction,"),
            (45.0, &b, 7e-3, ""),
            (50.0, &b, 6e-3, "discharge,"),
        ] {
            if prefix.is_empty() {
                w.profile(deg, p, r_i);
            } else {
                w.cycle_profile(&prefix[..prefix.len() - 1], deg, p, r_i);
            }
            expect.push_str(&naive(prefix, deg, p, r_i));
        }
        assert_eq!(String::from_utf8(w.bytes).unwrap(), expect);
    }

    #[test]
    fn crank_angles_have_six_decimals() {
        let mut w = Rows::default();
        for x in [0.0, 0.05, 25.4640976, 240.0, -0.0000004, -1.5, 359.9999996] {
            w.degrees(x);
            w.end_row();
        }
        let text = String::from_utf8(w.bytes).unwrap();
        let text = format!("d\n{text}");
        let expect = [
            "0.000000",
            "0.050000",
            "25.464098",
            "240.000000",
            "0.000000",
            "-1.500000",
            "360.000000",
        ];
        let got: Vec<&str> = text.lines().skip(1).collect();
        assert_eq!(got, expect);
        for (g, x) in got
            .iter()
            .zip([0.0, 0.05, 25.4640976, 240.0, -0.0000004, -1.5, 359.9999996])
        {
            assert_eq!(*g, format!("{:.6}", x).replace("-0.000000", "0.000000"));
        }
    }
}
