//! One suction stroke from TDC (`stiction run`; docs/model.md, valve
//! dynamics to the representative case): the machine of [`crate::machine`]
//! with the suction valve alone, whose film stays ruptured once it has
//! ruptured, up to its own end angle; its rows, summary and capacity.

use crate::cylinder::real::GasModel;
use crate::cylinder::Compressor;
use crate::machine::output::{ReedShape, Row, Sink};
use crate::machine::{check_run_settings, Machine, RunSettings, Settings};
use crate::valve::contact::Contact;
use crate::valve::coupling::{FilmForceModel, Profile};
use crate::valve::{Body, FilmReform, Phase, RuptureCriterion, Side, Tilt, Valve, ValveData};

pub use crate::machine::output::OutputMode;
pub use crate::machine::StrokeMethod;
use crate::SolverError;

/// A callback for a reed's shape at the profile angles: crank angle
/// (deg), the shape.
pub type ShapeCallback<'a> = &'a mut dyn FnMut(f64, &ReedShape) -> Result<(), SolverError>;

/// What to simulate.
pub struct Simulation<'a> {
    pub compressor: Compressor,
    pub valve: ValveData,
    /// What moves on the film: the plate (`valve`'s mass and springs) or a
    /// reed (the port and coefficients of `valve`).
    pub body: Body,
    /// Initial film thickness h_0, m.
    pub initial_gap: f64,
    pub rupture: RuptureCriterion,
    /// Inertia, stiffness and initial slope of the tilts (used when the
    /// film tilts, `film.model = "fem2d"`).
    pub tilt: Tilt,
    /// The film (None: no film at all, e.g. zero viscosity: ruptured from TDC).
    pub film: Option<&'a mut dyn FilmForceModel>,
    /// End of the run, crank angle, degrees.
    pub end_deg: f64,
    /// Crank angles of film pressure profiles, degrees.
    pub profile_angles_deg: Vec<f64>,
    pub settings: Settings,
    pub output: OutputMode,
    /// Crank-angle spacing of the grid output, degrees.
    pub output_step_deg: f64,
    /// The working gas.
    pub gas: GasModel,
}

/// One output row of the stroke.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Record {
    pub t: f64,
    pub crank_deg: f64,
    pub lift: f64,
    pub velocity: f64,
    pub film_gap: f64,
    pub p_cyl: f64,
    pub m_cyl: f64,
    /// The cylinder's temperature, K, and its quality (1 outside the
    /// vapour dome).
    pub t_cyl: f64,
    pub quality: f64,
    pub f_gas: f64,
    pub f_surface: f64,
    pub f_viscous: f64,
    pub f_spring: f64,
    pub mdot: f64,
    pub film_intact: bool,
    pub cavity_fraction: f64,
    /// Tilt slopes a_x, a_y, rad (0 unless the film tilts), and their rates, rad/s.
    pub tilt_x: f64,
    pub tilt_y: f64,
    pub tilt_rate_x: f64,
    pub tilt_rate_y: f64,
    /// The seat's force on the plate pivoting on its thin edge, N.
    pub contact_force: f64,
    /// A reed's tip deflection `w(L)` and modal coordinates `q_n`, m (0
    /// for a plate).
    pub tip: f64,
    pub modes: [f64; crate::valve::reed::MAX_MODES],
}

impl From<&Row> for Record {
    fn from(r: &Row) -> Self {
        let v = &r.valves[0];
        Self {
            t: r.t,
            crank_deg: r.crank_deg,
            lift: v.lift,
            velocity: v.velocity,
            film_gap: v.film_gap,
            p_cyl: r.p_cyl,
            m_cyl: r.m_cyl,
            t_cyl: r.t_cyl,
            quality: r.quality,
            f_gas: v.f_gas,
            f_surface: v.f_surface,
            f_viscous: v.f_viscous,
            f_spring: v.f_spring,
            mdot: v.mdot,
            film_intact: v.film_intact,
            cavity_fraction: v.cavity_fraction,
            tilt_x: v.tilt_x,
            tilt_y: v.tilt_y,
            tilt_rate_x: v.tilt_rate_x,
            tilt_rate_y: v.tilt_rate_y,
            contact_force: v.contact_force,
            tip: v.tip,
            modes: v.modes,
        }
    }
}

/// Results of a run.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Summary {
    pub rupture_deg: Option<f64>,
    /// `sqrt(a_x^2 + a_y^2)` at rupture, rad (0 on a film that does not tilt).
    pub tilt_at_rupture: Option<f64>,
    /// A tilting plate's edge contact before rupture: the crank angle of
    /// the thin edge's first arrival at the seat (None without contact),
    /// the arrivals, the time spent pivoting on the edge, s, and the crank
    /// angle of the first release by the contact force falling through
    /// zero (None if none: a contact ended by rupture is not a release).
    pub edge_contact_deg: Option<f64>,
    pub edge_contacts: usize,
    pub pivot_time: f64,
    pub pivot_release_deg: Option<f64>,
    pub ideal_opening_deg: f64,
    /// Crank angle where the valve first leaves its seat, degrees.
    pub lift_off_deg: Option<f64>,
    /// Opening delay: `max(lift-off, rupture) - ideal_opening_deg`, the
    /// paper's delay (the valve is open once off its seat and free of the film).
    pub delay_deg: Option<f64>,
    pub first_impact_deg: Option<f64>,
    /// Peaks up to the first impact, found on the dense output.
    pub max_velocity_first_opening: f64,
    pub max_spring_force_first_opening: f64,
    pub max_spring_force: f64,
    pub min_cylinder_pressure: f64,
    /// `P_c` at 180 degrees (dense output).
    pub cylinder_pressure_at_bdc: Option<f64>,
    /// Last crank angle where the valve came to rest on its seat after rupture.
    pub closing_deg: Option<f64>,
    pub impacts: usize,
    pub steps: usize,
    pub rejected_steps: usize,
    pub events: usize,
    pub newton_iterations: usize,
    pub rhs_evaluations: usize,
    pub jacobian_evaluations: usize,
    /// `|M - M_rupture - integral mdot dt| / M` at the end.
    pub mass_balance_error: f64,
    pub end_deg: f64,
    /// Capacity (docs/model.md, capacity metrics): the clearance gas
    /// `M_cl = P_d V_c/(R_g T_d)`, the trapped mass at the last closing (or
    /// at the end of the run), the inducted mass `M_close - M_cl`, kg.
    pub clearance_mass: f64,
    pub trapped_mass: f64,
    pub inducted_mass: f64,
    /// `M_ind / (rho_s A_c S)` and its ideal `1 - alpha ((P_d/P_s)^(1/n) - 1)`.
    pub volumetric_efficiency: f64,
    pub ideal_volumetric_efficiency: f64,
    /// `integral (P_s - P_c) dV` from the first opening to the last closing
    /// (or the end), J: the work lost to throttling and to the late opening.
    pub suction_loss: f64,
    /// A reed's (None for a plate).
    pub reed: Option<ReedSummary>,
    /// The cylinder's passage through the vapour dome.
    pub dome: crate::machine::output::Dome,
}

/// What a reed valve adds to the summary (docs/model.md, the reed valve).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ReedSummary {
    /// `omega_n / 2 pi`, Hz.
    pub frequencies_hz: Vec<f64>,
    /// `w(x_p)` and `w(L)` at the first rupture, m (the slope `w'(x_p)` is
    /// the summary's `tilt_at_rupture`).
    pub port_lift_at_rupture: Option<f64>,
    pub tip_deflection_at_rupture: Option<f64>,
    /// The largest `w(L)` of the run, m.
    pub max_tip_deflection: f64,
    /// Time against the stop, s.
    pub stop_contact: f64,
}

impl<'a> Simulation<'a> {
    /// The simulation a case file describes, with the film model `film`
    /// (None: no film, ruptured from TDC).
    pub fn from_case(
        case: &crate::case::Case,
        film: Option<&'a mut dyn FilmForceModel>,
    ) -> Result<Self, SolverError> {
        let r = &case.run;
        Ok(Self {
            compressor: case.compressor()?,
            valve: case.valve()?,
            body: case.suction_body()?,
            initial_gap: case.film.initial_thickness_m,
            rupture: case.rupture()?,
            tilt: case.tilt()?,
            film,
            end_deg: r.end_deg,
            profile_angles_deg: r.profile_angles_deg.clone(),
            settings: case.settings()?,
            output: case.output()?,
            output_step_deg: r.output_step_deg,
            gas: case.gas_model()?,
        })
    }

    /// Whether the valve tilts on its film.
    fn tilting(&self) -> bool {
        self.film.as_ref().is_some_and(|f| f.tilts())
    }

    /// Runs the stroke; `on_record` gets the output rows (see
    /// [`OutputMode`]), `on_profile` the film profiles at the requested angles.
    pub fn run(
        &mut self,
        on_record: impl FnMut(&Record) -> Result<(), SolverError>,
        on_profile: impl FnMut(f64, &Profile) -> Result<(), SolverError>,
    ) -> Result<Summary, SolverError> {
        let (summary, result) = self.run_partial(on_record, on_profile);
        result.map(|()| summary)
    }

    /// As [`run`](Self::run), and when the run fails part way the summary
    /// of what it did up to the failure (events, peaks, counters) beside
    /// the error.
    pub fn run_partial(
        &mut self,
        on_record: impl FnMut(&Record) -> Result<(), SolverError>,
        on_profile: impl FnMut(f64, &Profile) -> Result<(), SolverError>,
    ) -> (Summary, Result<(), SolverError>) {
        self.run_with_shapes(on_record, on_profile, None)
    }

    /// As [`run_partial`](Self::run_partial), with a reed's shape at the
    /// profile angles to `on_shape` (crank angle, deg; the shape).
    pub fn run_with_shapes(
        &mut self,
        mut on_record: impl FnMut(&Record) -> Result<(), SolverError>,
        mut on_profile: impl FnMut(f64, &Profile) -> Result<(), SolverError>,
        on_shape: Option<ShapeCallback>,
    ) -> (Summary, Result<(), SolverError>) {
        let c = self.compressor;
        let mut summary = Summary {
            end_deg: self.end_deg,
            ..Default::default()
        };
        if let Err(e) = self.validate() {
            return (Summary::default(), Err(e));
        }
        let real = match self.gas.cylinder(&c) {
            Ok(r) => r,
            Err(e) => return (summary, Err(e)),
        };
        let valve = Valve::new(
            Side::Suction,
            self.valve,
            self.initial_gap,
            self.rupture,
            self.tilt,
            self.film
                .as_deref_mut()
                .map(|f| -> &mut dyn FilmForceModel { f }),
            FilmReform::Never,
            c.suction_plenum(),
        )
        .with_body(self.body.clone());
        let valve = match valve {
            Ok(v) => v,
            Err(e) => return (summary, Err(e)),
        };
        let mut m = match Machine::new(c, vec![valve], false, self.settings) {
            Ok(m) => m,
            Err(e) => return (summary, Err(e)),
        };
        if let Some(r) = real {
            m = m.with_real_gas(r);
        }
        summary.ideal_opening_deg = m.capacity().ideal_opening.to_degrees();
        let t_end = c.time_of_deg(self.end_deg);
        let mut on_row = |r: &Row| on_record(&Record::from(r));
        let mut on_prof = |_: usize, deg: f64, p: &Profile| on_profile(deg, p);
        let mut on_shape = on_shape;
        let mut shapes = |_: usize, deg: f64, w: &ReedShape| match on_shape.as_mut() {
            Some(f) => f(deg, w),
            None => Ok(()),
        };
        let mut sink = Sink::new(&mut on_row, &mut on_prof, self.output);
        if self.body.reed().is_some() {
            sink.on_shape = Some(&mut shapes);
        }
        sink.grid_dt = c.time_of_deg(self.output_step_deg);
        let profiles: Vec<f64> = self
            .profile_angles_deg
            .iter()
            .map(|d| c.time_of_deg(*d))
            .collect();
        sink.restart(0.0, t_end, &profiles, c.time_of_deg(180.0));
        let start = crate::machine::output::Span {
            t0: 0.0,
            t1: 0.0,
            state_at: &|_, _| {},
            samples: &[],
        };
        let result = m
            .sample_interval(&mut sink, start)
            .and_then(|()| m.advance(&mut sink, t_end));
        summary.cylinder_pressure_at_bdc = sink.p_bdc;
        let filled = fill_summary(&mut summary, &m);
        (summary, result.and(filled))
    }

    fn validate(&self) -> Result<(), SolverError> {
        use crate::error::check;
        self.compressor.validate()?;
        self.valve.validate(Side::Suction)?;
        check(
            "film.initial_thickness_m",
            self.initial_gap,
            "finite and > 0",
            |v| v > 0.0,
        )?;
        if self.tilting() {
            // The rest pose must clear the contact gap (film.roughness_m).
            self.tilt
                .validate(self.initial_gap, self.valve.outer_radius())?;
        } else if self.tilt.initial != 0.0 {
            return Err(SolverError::Case(format!(
                "film.initial_tilt_rad = {:e} needs a film the valve can tilt on (film.model = \"fem2d\")",
                self.tilt.initial
            )));
        }
        check_run_settings(&RunSettings {
            end_deg: self.end_deg,
            rtol: self.settings.rtol,
            output_step_deg: self.output_step_deg,
            event_tolerance_s: self.settings.event_tolerance,
            max_step_deg: self.settings.max_step_deg,
        })?;
        Ok(())
    }
}

/// The stroke's summary from the machine's counters and its one valve's
/// openings.
fn fill_summary(s: &mut Summary, m: &Machine) -> Result<(), SolverError> {
    let c = m.compressor;
    let deg = |t: f64| c.crank_deg(t);
    let v = &m.valves[0];
    let log = &v.log;
    let first = log.openings.first();
    s.steps = m.stats.steps;
    s.rejected_steps = m.stats.rejected;
    s.events = m.events;
    s.newton_iterations = m.stats.newton_iterations;
    s.rhs_evaluations = m.stats.rhs_evaluations;
    s.jacobian_evaluations = m.stats.jacobians;
    s.lift_off_deg = first.map(|o| deg(o.lift_off));
    s.rupture_deg = match log.ruptured_at_start {
        true => Some(0.0),
        false => first.and_then(|o| o.rupture).map(deg),
    };
    s.tilt_at_rupture = first.and_then(|o| o.tilt_at_rupture);
    s.edge_contact_deg = first.and_then(|o| o.edge_contact).map(deg);
    s.edge_contacts = first.map_or(0, |o| o.edge_contacts);
    // A run that ends while the plate pivots counts the pivot so far.
    let pivoting = match (v.contact, log.openings.len()) {
        (Some(Contact::Edge { since, .. }), 1) if v.phase() == Phase::Film => m.t - since,
        _ => 0.0,
    };
    s.pivot_time = first.map_or(0.0, |o| o.pivot_time) + pivoting;
    s.pivot_release_deg = first.and_then(|o| o.pivot_release).map(deg);
    s.delay_deg = match (s.lift_off_deg, s.rupture_deg) {
        (Some(l), Some(r)) => Some(l.max(r) - s.ideal_opening_deg),
        _ => None,
    };
    s.first_impact_deg = log.openings.iter().find_map(|o| o.first_impact).map(deg);
    s.max_velocity_first_opening = first.map_or(0.0, |o| o.peak_velocity);
    s.max_spring_force_first_opening = first.map_or(0.0, |o| o.peak_spring_force_first);
    s.max_spring_force = log
        .openings
        .iter()
        .fold(0.0, |a: f64, o| a.max(o.peak_spring_force));
    s.min_cylinder_pressure = match m.tally.p_min.is_finite() {
        true => m.tally.p_min,
        false => 0.0,
    };
    let last = log.openings.last();
    s.closing_deg = last.and_then(|o| o.closing).map(deg);
    s.impacts = log.openings.iter().map(|o| o.impacts).sum();
    let cap = m.capacity();
    let m0 = cap.clearance_mass;
    let (_, mass) = m.gas_now()?;
    if !v.phase().film_intact() {
        let m_h = m.handover_mass.unwrap_or(m0);
        s.mass_balance_error = ((mass - m_h) - m.flow_through(0)).abs() / mass;
    }
    // Capacity: seated after the last closing there is no flow, so the
    // mass at the end is the mass at the closing.
    s.clearance_mass = m0;
    s.trapped_mass = if v.phase().film_intact() { m0 } else { mass };
    s.inducted_mass = s.trapped_mass - s.clearance_mass;
    s.volumetric_efficiency = s.inducted_mass / cap.swept_mass;
    s.ideal_volumetric_efficiency = cap.ideal_volumetric_efficiency;
    s.suction_loss = last.and_then(|o| o.loss_at_close).unwrap_or(log.loss);
    s.dome = m.tally.dome(deg);
    if let Some(r) = v.reed() {
        let at = first.and_then(|o| o.reed_at_rupture);
        if let Some(a) = at {
            s.tilt_at_rupture = Some(a.slope);
        }
        s.reed = Some(ReedSummary {
            frequencies_hz: r.frequencies_hz(),
            port_lift_at_rupture: at.map(|a| a.port_lift),
            tip_deflection_at_rupture: at.map(|a| a.tip),
            max_tip_deflection: log.max_tip,
            stop_contact: log.stop_time_at(m.t),
        });
    }
    Ok(())
}
