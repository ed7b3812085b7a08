//! What a run puts out and keeps: the rows (a grid in crank angle, or a
//! row per step), the film profiles, the pressure at BDC, and the cylinder's
//! tally (indicated work, enthalpy flows, extremes) since its last reset;
//! the interval (`Span`) each comes from.

use std::str::FromStr;

use crate::machine::layout::{MAX_DIM, MAX_VALVES};
use crate::valve::coupling::Profile;
use crate::valve::ValveRow;
use crate::SolverError;

/// Interior points of every step where events and peaks are sampled on the
/// dense output.
pub(crate) const STEP_SAMPLES: usize = 4;

/// Which rows a run reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OutputMode {
    /// A row every `output_step_deg` of crank from the dense output, plus
    /// rows at every event.
    Grid,
    /// A row per accepted step and event.
    Steps,
    /// No rows (the summary only; studies).
    None,
}

impl FromStr for OutputMode {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "grid" => Ok(Self::Grid),
            "steps" => Ok(Self::Steps),
            "none" => Ok(Self::None),
            other => Err(format!(
                "output must be \"grid\", \"steps\" or \"none\", got {other:?}"
            )),
        }
    }
}

/// One output row: the cylinder and each valve.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Row {
    pub t: f64,
    pub crank_deg: f64,
    /// Cylinder volume (m^3), pressure (Pa), mass (kg), temperature (K).
    pub volume: f64,
    pub p_cyl: f64,
    pub m_cyl: f64,
    pub t_cyl: f64,
    /// The vapour's mass share in the cylinder (1 outside the dome and for
    /// the perfect gas).
    pub quality: f64,
    /// The suction valve, then the discharge valve (with the ideal
    /// discharge, only its flow).
    pub valves: [ValveRow; MAX_VALVES],
}

/// The state at a time inside the current interval (the integrated
/// components; nothing on an exact interval).
pub(crate) type StateAt<'f> = &'f dyn Fn(f64, &mut [f64]);

/// An interval `(t0, t1]`: its state as a function of time and the
/// interior samples of the step it belongs to (none for exact intervals).
#[derive(Clone, Copy)]
pub(crate) struct Span<'f> {
    pub t0: f64,
    pub t1: f64,
    pub state_at: StateAt<'f>,
    pub samples: &'f [(f64, [f64; MAX_DIM])],
}

/// A callback for the rows.
pub type RowFn<'o> = &'o mut dyn FnMut(&Row) -> Result<(), SolverError>;
/// A callback for the film profiles: valve index, crank angle (deg), profile.
pub type ProfileFn<'o> = &'o mut dyn FnMut(usize, f64, &Profile) -> Result<(), SolverError>;

/// A callback for a reed's shape at the profile angles: valve index, crank
/// angle (deg), `(x, w(x))` on [`SHAPE_POINTS`] points (m).
pub type ShapeFn<'o> = &'o mut dyn FnMut(usize, f64, &ReedShape) -> Result<(), SolverError>;

/// Points of a reed's reported shape, clamp to tip.
pub const SHAPE_POINTS: usize = 41;

/// A reed's deflection `w(x)` at [`SHAPE_POINTS`] evenly spaced points from
/// the clamp to the tip, m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReedShape {
    pub x: [f64; SHAPE_POINTS],
    pub w: [f64; SHAPE_POINTS],
}

/// Where rows and profiles go, and when.
pub struct Sink<'o> {
    pub on_row: RowFn<'o>,
    pub on_profile: ProfileFn<'o>,
    /// A reed's shape at the profile angles (None: not wanted).
    pub on_shape: Option<ShapeFn<'o>>,
    pub mode: OutputMode,
    /// Grid spacing, s; rows at `origin + k grid_dt` up to `t_end`.
    pub grid_dt: f64,
    pub origin: f64,
    pub t_end: f64,
    pub(crate) next_grid: u64,
    /// Profile times, s, sorted.
    pub profiles: Vec<f64>,
    pub(crate) next_profile: usize,
    /// The time of BDC and `P_c` there once passed.
    pub t_bdc: f64,
    pub p_bdc: Option<f64>,
}

impl<'o> Sink<'o> {
    pub fn new(on_row: RowFn<'o>, on_profile: ProfileFn<'o>, mode: OutputMode) -> Self {
        Self {
            on_row,
            on_profile,
            on_shape: None,
            mode,
            grid_dt: 1.0,
            origin: 0.0,
            t_end: 0.0,
            next_grid: 0,
            profiles: Vec::new(),
            next_profile: 0,
            t_bdc: f64::INFINITY,
            p_bdc: None,
        }
    }

    /// Restarts the grid, profiles and BDC at `origin` for an interval of
    /// output ending at `t_end` (profile times relative to `origin`).
    pub fn restart(&mut self, origin: f64, t_end: f64, profiles: &[f64], t_bdc: f64) {
        self.origin = origin;
        self.t_end = t_end;
        self.next_grid = 0;
        self.profiles = profiles
            .iter()
            .map(|t| origin + t)
            .filter(|t| *t <= t_end)
            .collect();
        self.profiles.sort_by(f64::total_cmp);
        self.next_profile = 0;
        self.t_bdc = origin + t_bdc;
        self.p_bdc = None;
    }

    pub(crate) fn grid_time(&self, k: u64) -> f64 {
        (self.origin + k as f64 * self.grid_dt).min(self.t_end)
    }
}

/// The cylinder's integrals and extremes since the last reset (a cycle's).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tally {
    /// Whether the energy integrals are taken (the cycle).
    pub energy: bool,
    /// `-integral P_c dV`, J.
    pub work: f64,
    /// `integral c_p T_k |mdot_k| dt` into and out of the cylinder, J.
    pub h_in: f64,
    pub h_out: f64,
    pub p_min: f64,
    pub p_max: f64,
    /// Each valve's largest |velocity| seen (step ends, samples, events), m/s.
    pub speed: [f64; MAX_VALVES],
    /// The cylinder's lowest quality (1: it never entered the vapour
    /// dome), and the times of its first entry into the dome and of its
    /// last exit, s.
    pub quality_min: f64,
    pub dome_entry: Option<f64>,
    pub dome_exit: Option<f64>,
    /// Whether the cylinder held the dome's mixture when last observed.
    pub in_dome: bool,
}

impl Default for Tally {
    fn default() -> Self {
        Self {
            energy: false,
            work: 0.0,
            h_in: 0.0,
            h_out: 0.0,
            p_min: f64::INFINITY,
            p_max: f64::NEG_INFINITY,
            speed: [0.0; MAX_VALVES],
            quality_min: 1.0,
            dome_entry: None,
            dome_exit: None,
            in_dome: false,
        }
    }
}

/// The cylinder's passage through the vapour dome over a run or a cycle
/// (docs/model.md, the vapour dome).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dome {
    /// The lowest quality, 1 when the gas never entered the dome.
    pub min_quality: f64,
    /// The crank angles of the first entry and of the last exit, degrees
    /// (None: never).
    pub entry_deg: Option<f64>,
    pub exit_deg: Option<f64>,
}

impl Default for Dome {
    fn default() -> Self {
        Self {
            min_quality: 1.0,
            entry_deg: None,
            exit_deg: None,
        }
    }
}

impl Tally {
    /// The dome's passage since the last reset, its times as crank angles
    /// by `deg`.
    pub fn dome(&self, deg: impl Fn(f64) -> f64) -> Dome {
        Dome {
            min_quality: self.quality_min,
            entry_deg: self.dome_entry.map(&deg),
            exit_deg: self.dome_exit.map(&deg),
        }
    }

    /// Zero, keeping whether the energy integrals are on and which side
    /// of the dew line the cylinder is on.
    pub fn reset(&mut self) {
        *self = Tally {
            energy: self.energy,
            in_dome: self.in_dome,
            ..Default::default()
        };
    }

    /// A crossing of the dew line at `t` (s): into the dome if the
    /// cylinder was outside it.
    pub fn dew_line(&mut self, t: f64) {
        if self.in_dome {
            self.dome_exit = Some(t);
        } else {
            self.dome_entry.get_or_insert(t);
        }
        self.in_dome = !self.in_dome;
    }
}
