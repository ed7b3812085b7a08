//! The working gas as a real fluid (docs/model.md, real refrigerants):
//! its states at `(rho, T)` (interpolated, or CoolProp's), at `(P, T)` and
//! `(P, s)`, and those of a density with a pressure or an entropy.
//!
//! The cylinder is followed in `(rho, T)`, the Helmholtz energy's own
//! variables: one CoolProp update without iteration per evaluation
//! (1.3 us for R404A against 24 us for `(rho, s)`, BENCHMARKS.md). A state
//! given by `(rho, P)` or `(rho, s)` is found by Newton's method on `T`
//! with the derivative from the same update.

use stiction_fluid::{FluidError, Input, Output, State};

use crate::gas::dew_line::DewLine;
use crate::gas::eos_table::{self, EosTable, Quantities};
use crate::gas::saturation::{Mixture, SaturationCurve};

mod dome;

use crate::SolverError;

/// The universal gas constant, J/(mol K).
pub const UNIVERSAL_GAS_CONSTANT: f64 = 8.314462618;

/// What the cylinder and the valve flow need of a state, SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GasPoint {
    /// Density, kg/m^3; temperature, K; pressure, Pa.
    pub rho: f64,
    pub t: f64,
    pub p: f64,
    /// Specific internal energy and enthalpy, J/kg; entropy, J/(kg K).
    pub u: f64,
    pub h: f64,
    pub s: f64,
    /// Specific heats, J/(kg K).
    pub cv: f64,
    pub cp: f64,
    /// `(dP/dT)_rho`, Pa/K, and `(dP/drho)_T`, Pa m^3/kg.
    pub dp_dt: f64,
    pub dp_drho: f64,
    /// The vapour's mass share: 1 for a single-phase gas, in `(0, 1)` for
    /// the two-phase mixture of the dome ([`Mixture`]; its `c_p` is not
    /// defined, infinite for a pure fluid: `cp` holds its `c_v`, and its
    /// outflow goes through the incompressible orifice, not `kappa`'s).
    pub quality: f64,
    /// `(dP/drho)_u`, Pa m^3/kg, and `(dP/du)_rho`, Pa kg/J: the first
    /// law's pressure rate in `(rho, u)` (the mixture's form).
    pub dp_drho_u: f64,
    pub dp_du_rho: f64,
}

impl GasPoint {
    /// `kappa = c_p / c_v`, the exponent of the valve flow's isentropic
    /// nozzle (Eqs. 20–21 with the upstream state).
    pub fn kappa(&self) -> f64 {
        self.cp / self.cv
    }

    /// Whether the state is the two-phase mixture of the dome.
    pub fn two_phase(&self) -> bool {
        self.quality < 1.0
    }

    /// The mixture's state.
    fn of_mixture(m: &Mixture) -> Self {
        GasPoint {
            rho: m.rho,
            t: m.t,
            p: m.p,
            u: m.u,
            h: m.h,
            s: m.s,
            cv: m.cv,
            cp: m.cv,
            dp_dt: m.dp_dt,
            dp_drho: m.dp_drho,
            // Just past the dew line's interpolated position a state may
            // carry a quality a hair above 1 (within the flashes'
            // consistency): it is still the mixture.
            quality: m.x.min(1.0 - f64::EPSILON),
            dp_drho_u: m.dp_drho_u,
            dp_du_rho: m.dp_du_rho,
        }
    }
}

/// One fluid's CoolProp state, used for every evaluation of one run (a
/// run is single-threaded; a study makes one per case).
#[derive(Debug)]
pub struct RealGas {
    /// The fluid's state for the flashes (plenums, saturation, messages).
    state: State,
    /// The cylinder's `(rho, T)` states: the gas phase imposed, the dome
    /// judged by [`DewLine`] (CoolProp's own phase determination near the
    /// saturation curve costs tens of microseconds a state).
    gas: State,
    molar_mass: f64,
    /// The saturation densities, for the dome check of every state.
    dew: DewLine,
    /// The interpolated states (None: every state from CoolProp).
    table: Option<EosTable>,
    /// The last state found by Newton: what it matched, at which density
    /// and value; the start of the next iteration.
    last: Option<(Target, f64, f64, GasPoint)>,
    /// The last few states found, for a state asked again (an implicit
    /// integrator's Newton iterations revisit its stage times, where the
    /// sealed gas's state depends on the time alone).
    recent: [Option<(Target, f64, f64, GasPoint)>; RECENT],
    next: usize,
    /// The saturation curve against pressure, built when a state first
    /// enters the dome.
    saturation: Option<SaturationCurve>,
    /// The last state found was the mixture (at this pressure): the next
    /// is tried as one first.
    in_dome: Option<f64>,
}

/// How many states [`RealGas`] remembers.
const RECENT: usize = 8;

/// What a Newton iteration on `T` matches.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Target {
    Pressure,
    Entropy,
}

/// Newton's iterations on `T` end with the step after one below this
/// share of `T` (quadratic convergence: the error is then about its
/// square, below CoolProp's own consistency of about 1e-13).
const NEWTON_ACCEPT: f64 = 1e-7;
const NEWTON_MAX: usize = 50;

fn fluid_error(key: &'static str, e: FluidError) -> SolverError {
    SolverError::Case(format!("{key}: {e}"))
}

impl RealGas {
    /// `fluid` (any CoolProp name) with `backend` (`"HEOS"`, or a tabular
    /// one such as `"BICUBIC&HEOS"`); an unknown name is an error naming
    /// `gas.fluid` and CoolProp's message.
    pub fn new(fluid: &str, backend: &str) -> Result<Self, SolverError> {
        let state = State::new(fluid, backend).map_err(|e| fluid_error("gas.fluid", e))?;
        let molar_mass = state
            .get(Output::MolarMass)
            .map_err(|e| fluid_error("gas.fluid", e))?;
        let dew = DewLine::new(&state).map_err(|e| fluid_error("gas.fluid", e))?;
        let mut gas = state.try_clone().map_err(|e| fluid_error("gas.fluid", e))?;
        gas.impose_gas_phase()
            .map_err(|e| fluid_error("gas.fluid", e))?;
        Ok(Self {
            state,
            gas,
            molar_mass,
            dew,
            table: None,
            last: None,
            recent: [None; RECENT],
            next: 0,
            saturation: None,
            in_dome: None,
        })
    }

    /// The gas with its single-phase states interpolated ([`EosTable`]:
    /// within the equation of state's round-off, a fraction of its cost) or
    /// every state from CoolProp.
    pub fn interpolated(mut self, on: bool) -> Self {
        self.table = on.then(EosTable::default);
        self
    }

    /// The fluid's name.
    pub fn fluid(&self) -> &str {
        self.state.fluid()
    }

    /// The molar mass, kg/mol.
    pub fn molar_mass(&self) -> f64 {
        self.molar_mass
    }

    /// The saturated liquid's viscosity at `t`, Pa s; an error naming
    /// `key` when `t` is outside the liquid's range, from the triple point
    /// to the critical point.
    pub fn saturated_liquid_viscosity(&mut self, t: f64, key: &str) -> Result<f64, SolverError> {
        let range = |s: &State| -> Result<(f64, f64), FluidError> {
            Ok((s.get(Output::TTriple)?, s.get(Output::TCritical)?))
        };
        let (t_tr, t_c) = range(&self.state).map_err(|e| fluid_error("gas.fluid", e))?;
        if !(t >= t_tr && t < t_c) {
            return Err(SolverError::Case(format!(
                "{key} = {t} K is outside the liquid range of {} (triple point {t_tr} K to \
                 critical point {t_c} K), where a dissolved refrigerant has a viscosity",
                self.fluid()
            )));
        }
        self.state
            .update(Input::QT, 0.0, t)
            .and_then(|_| self.state.get(Output::Viscosity))
            .map_err(|e| fluid_error("gas.fluid", e))
    }

    /// The dew point at pressure `p` (Pa): CoolProp's saturated vapour
    /// `(P, Q = 1)`, its temperature (K) and specific entropy (J/(kg K));
    /// None at or above the critical pressure (no dome there).
    pub fn dew_point(&mut self, p: f64) -> Result<Option<(f64, f64)>, SolverError> {
        let p_c = self
            .state
            .get(Output::PCritical)
            .map_err(|e| fluid_error("gas.fluid", e))?;
        if p >= p_c {
            return Ok(None);
        }
        let st = &mut self.state;
        st.update(Input::PQ, p, 1.0)
            .and_then(|_| Ok(Some((st.get(Output::T)?, st.get(Output::Smass)?))))
            .map_err(|e| fluid_error("gas.fluid", e))
    }

    /// The specific gas constant `R / M_w`, J/(kg K).
    pub fn gas_constant(&self) -> f64 {
        UNIVERSAL_GAS_CONSTANT / self.molar_mass
    }

    /// The state's quantities at `(rho, T)`: interpolated where the table
    /// has the patch, else CoolProp's; `Err(P)` for a state that is not a
    /// single phase or lies inside the dome.
    fn quantities(&mut self, rho: f64, t: f64) -> Result<Result<Quantities, f64>, FluidError> {
        if let Some(table) = self.table.as_mut() {
            if let Some((q, near_dome)) = table.at(&mut self.gas, &mut self.dew, rho, t)? {
                let inside = near_dome && self.dew.inside(rho, t)?;
                return Ok(if inside { Err(q[0]) } else { Ok(q) });
            }
        }
        eos_table::exact(&mut self.gas, &mut self.dew, rho, t)
    }

    /// The state at `(rho, T)`; an error if it is not a single phase
    /// (CoolProp's `(rho, T)` update returns two-phase states without
    /// complaint) or not in the equation of state's range.
    pub fn at_rho_t(&mut self, rho: f64, t: f64) -> Result<GasPoint, SolverError> {
        match self.quantities(rho, t).map_err(|e| fluid_error("gas", e))? {
            // (du/drho)_T = (P - T (dP/dT)_rho)/rho^2, so at fixed u
            // dT/drho = (T (dP/dT)_rho - P)/(rho^2 c_v).
            Ok([p, h, s, cv, cp, dp_dt, dp_drho]) => Ok(GasPoint {
                rho,
                t,
                p,
                u: h - p / rho,
                h,
                s,
                cv,
                cp,
                dp_dt,
                dp_drho,
                quality: 1.0,
                dp_drho_u: dp_drho + dp_dt * (t * dp_dt - p) / (rho * rho * cv),
                dp_du_rho: dp_dt / cv,
            }),
            Err(p) => Err(SolverError::TwoPhase {
                fluid: self.fluid().to_string(),
                p,
                t,
                crank_deg: None,
            }),
        }
    }

    /// The state at `(P, T)` (the plenums), single-phase.
    pub fn at_p_t(&mut self, p: f64, t: f64) -> Result<GasPoint, SolverError> {
        self.state
            .update(Input::PT, p, t)
            .and_then(|_| self.state.get(Output::Dmass))
            .map_err(|e| fluid_error("compressor", e))
            .and_then(|rho| self.at_rho_t(rho, t))
    }

    /// The state at `(P, s)` (the isentropic discharge plenum).
    pub fn at_p_s(&mut self, p: f64, s: f64) -> Result<GasPoint, SolverError> {
        let (rho, t) = self
            .state
            .update(Input::PSmass, p, s)
            .and_then(|_| Ok((self.state.get(Output::Dmass)?, self.state.get(Output::T)?)))
            .map_err(|e| fluid_error("compressor", e))?;
        self.at_rho_t(rho, t)
    }

    /// One Newton iterate's evaluation at `(rho, T)`: the residual's
    /// quantity and its `T`-derivative only (pressure and `(dP/dT)_rho`, or
    /// entropy and `c_v/T`), of the gas phase's equation of state (the
    /// metastable vapour inside the dome: smooth across the dew line, so
    /// that the iteration converges there too and its root is judged);
    /// None below the triple point.
    fn probe(&mut self, rho: f64, t: f64, of: Target) -> Result<Option<(f64, f64)>, FluidError> {
        if self.dew.below_triple(t) {
            return Ok(None);
        }
        if let Some(table) = self.table.as_mut() {
            // P and (dP/dT)_rho, or s and c_v.
            let which = match of {
                Target::Pressure => [0, 5],
                Target::Entropy => [2, 3],
            };
            if let Some(([f, df], _)) =
                table.pair_at(&mut self.gas, &mut self.dew, rho, t, which)?
            {
                return Ok(Some(match of {
                    Target::Pressure => (f, df),
                    Target::Entropy => (f, df / t),
                }));
            }
        }
        // Only what the residual needs: each caloric output evaluates the
        // ideal-gas part anew (a repeated output comes for free).
        let outputs = match of {
            Target::Pressure => [Output::P; 5],
            Target::Entropy => [
                Output::Smass,
                Output::Cvmass,
                Output::Cvmass,
                Output::Cvmass,
                Output::Cvmass,
            ],
        };
        let [f, second, ..] = self.gas.update_and_get(Input::DmassT, rho, t, outputs)?;
        Ok(Some(match of {
            Target::Pressure => (f, self.gas.partial(Output::P, Output::T, Output::Dmass)?),
            Target::Entropy => (f, second / t),
        }))
    }

    /// The temperature of `(rho, target)` to first order from the last
    /// state found: `dT = (dP - (dP/drho)_T drho) / (dP/dT)_rho`, or with
    /// `(ds/dT)_rho = c_v/T` and `(ds/drho)_T = -(dP/dT)_rho / rho^2`,
    /// `dT = (T/c_v)(ds + (dP/dT)_rho drho / rho^2)`. Its error is of second
    /// order in the change, so Newton usually ends after one probe.
    fn linearised_guess(&self, rho: f64, of: Target, target: f64) -> Option<f64> {
        let (_, _, _, g) = self.last?;
        let drho = rho - g.rho;
        let dt = match of {
            Target::Pressure => (target - g.p - g.dp_drho * drho) / g.dp_dt,
            Target::Entropy => g.t / g.cv * (target - g.s + g.dp_dt * drho / (g.rho * g.rho)),
        };
        let t = g.t + dt;
        (t.is_finite() && t > 0.0 && (dt / g.t).abs() < 0.2).then_some(t)
    }

    /// Newton's method on `T` at fixed `rho` for the pressure or entropy
    /// `target`, from `t_guess`; the full state at the root.
    fn solve_t(
        &mut self,
        rho: f64,
        t_guess: f64,
        of: Target,
        target: f64,
    ) -> Result<GasPoint, SolverError> {
        let hit = self
            .recent
            .iter()
            .flatten()
            .find(|(o, r, v, _)| *o == of && *r == rho && *v == target);
        if let Some(&(_, _, _, g)) = hit {
            return Ok(g);
        }
        let mut t = self.linearised_guess(rho, of, target).unwrap_or(t_guess);
        for _ in 0..NEWTON_MAX {
            let Some((f, df)) = self.probe(rho, t, of).map_err(|e| fluid_error("gas", e))? else {
                // An iterate below the triple point (a guess too cold):
                // warm up and try again.
                t *= 1.05;
                continue;
            };
            let step = (f - target) / df;
            if !step.is_finite() {
                break;
            }
            t -= step;
            // Newton converges quadratically: after a step of relative
            // size e the error is of order e^2, so a step below 1e-7 T
            // leaves T within about 1e-14 T (tested).
            if step.abs() <= NEWTON_ACCEPT * t {
                let g = match self.at_rho_t(rho, t) {
                    Err(SolverError::TwoPhase { p, .. }) => {
                        return Err(self.entering_the_dome(rho, of, target, p, t))
                    }
                    r => r?,
                };
                self.last = Some((of, rho, target, g));
                self.recent[self.next] = self.last;
                self.next = (self.next + 1) % RECENT;
                return Ok(g);
            }
        }
        Err(SolverError::Case(format!(
            "gas: no temperature of {} at rho = {rho} kg/m^3 with the {} {target} \
             (Newton's method from {t_guess} K did not converge)",
            self.fluid(),
            match of {
                Target::Pressure => "pressure (Pa)",
                Target::Entropy => "entropy (J/(kg K))",
            }
        )))
    }

    /// The error of a state `(rho, target)` inside the dome, whose
    /// metastable vapour is at `(p, t)`: an isentrope names the equilibrium
    /// state there (CoolProp's `(rho, s)` flash, when it lands in the dome
    /// below the critical point), an isobar its own pressure.
    fn entering_the_dome(
        &mut self,
        rho: f64,
        of: Target,
        target: f64,
        p: f64,
        t: f64,
    ) -> SolverError {
        let flash = match of {
            Target::Entropy => self
                .state
                .update(Input::DmassSmass, rho, target)
                .and_then(|_| {
                    Ok((
                        self.state.get(Output::P)?,
                        self.state.get(Output::T)?,
                        self.state.is_single_phase()?,
                        self.state.get(Output::TCritical)?,
                    ))
                })
                .ok()
                .filter(|&(p, t, single, t_c)| !single && p.is_finite() && t < t_c - 0.01)
                .map(|(p, t, _, _)| (p, t)),
            Target::Pressure => Some((target, t)),
        };
        let (p, t) = flash.unwrap_or((p, t));
        SolverError::TwoPhase {
            fluid: self.fluid().to_string(),
            p,
            t,
            crank_deg: None,
        }
    }

    /// The state of density `rho` and pressure `p`: Newton on `T` with
    /// `(dP/dT)_rho`.
    ///
    /// Inside the dome (its density above the saturated vapour's at `p`)
    /// the state is the mixture ([`Self::mixture_at_rho_p`]).
    pub fn at_rho_p(&mut self, rho: f64, p: f64, t_guess: f64) -> Result<GasPoint, SolverError> {
        if self.in_dome.is_some() {
            if let Some(g) = self.mixture_at_rho_p(rho, p, false)? {
                return Ok(g);
            }
        }
        match self.solve_t(rho, t_guess, Target::Pressure, p) {
            Ok(g) => {
                self.in_dome = None;
                Ok(g)
            }
            Err(e) => self.mixture_at_rho_p(rho, p, true)?.ok_or(e),
        }
    }

    /// The state of density `rho` on the isentrope `s`: Newton on `T` with
    /// `(ds/dT)_rho = c_v / T`.
    ///
    /// Inside the dome the state is the mixture of that entropy
    /// ([`Self::mixture_on_isentrope`]).
    pub fn on_isentrope(
        &mut self,
        rho: f64,
        s: f64,
        t_guess: f64,
    ) -> Result<GasPoint, SolverError> {
        if let Some(p) = self.in_dome {
            if let Some(g) = self.mixture_on_isentrope(rho, s, p, false)? {
                return Ok(g);
            }
        }
        match self.solve_t(rho, t_guess, Target::Entropy, s) {
            Ok(g) => {
                self.in_dome = None;
                Ok(g)
            }
            Err(e) => {
                // The metastable vapour's pressure starts the mixture's
                // iteration (close to it just inside the dew line).
                let guess = match &e {
                    SolverError::TwoPhase { p, .. } => *p,
                    _ => self.saturation_curve()?.p_min() * 2.0,
                };
                self.mixture_on_isentrope(rho, s, guess, true)?.ok_or(e)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cylinder::real::{temperature_rates, RealPlenums};

    fn nitrogen() -> RealGas {
        RealGas::new("Nitrogen", "HEOS").expect("CoolProp knows nitrogen")
    }

    #[test]
    fn newton_finds_the_state_of_a_pressure_and_of_an_entropy() {
        let mut g = RealGas::new("R404A", "HEOS").expect("R404A");
        let a = g.at_p_t(2e5, 253.0).expect("suction");
        let b = g.at_rho_p(a.rho, a.p, 300.0).expect("(rho, P)");
        assert!((b.t / 253.0 - 1.0).abs() < 1e-12, "{}", b.t);
        // From guesses near and far, the state matches to round-off.
        for guess in [253.0 * (1.0 + 1e-6), 254.0, 400.0] {
            let c = g
                .at_rho_p(a.rho * 1.01, a.p * 1.02, guess)
                .expect("(rho, P)");
            assert!((c.p / (a.p * 1.02) - 1.0).abs() < 1e-13, "{guess}: {}", c.p);
        }
        let c = g.on_isentrope(a.rho * 2.0, a.s, 253.0).expect("(rho, s)");
        assert!((c.s - a.s).abs() < 1e-9 * a.s.abs(), "{} {}", c.s, a.s);
        assert!(c.t > a.t && c.p > 2.0 * a.p);
    }

    #[test]
    fn the_closed_cylinder_follows_its_isentrope() {
        // With no flow, T' from the first law keeps s: integrate rho' =
        // -rho V'/V and T' by RK4 along a compression to half the volume
        // and compare with the isentrope at the end.
        let mut g = RealGas::new("R404A", "HEOS").expect("R404A");
        let start = g.at_p_t(2e5, 253.0).expect("suction");
        let (m, v0, v_rate) = (start.rho * 1e-4, 1e-4, -1e-4);
        let mut rhs = |y: [f64; 2], t: f64| {
            let v = v0 + v_rate * t;
            let point = g.at_rho_t(m / v, y[1]).expect("gas");
            let (_, dt) = temperature_rates(&point, m, v_rate, &[]);
            [0.0, dt]
        };
        let steps = 200;
        let h = 0.5 / steps as f64;
        let mut y = [0.0, start.t];
        for i in 0..steps {
            let t = i as f64 * h;
            let add = |y: [f64; 2], k: [f64; 2], f: f64| [y[0] + f * k[0], y[1] + f * k[1]];
            let k1 = rhs(y, t);
            let k2 = rhs(add(y, k1, h / 2.0), t + h / 2.0);
            let k3 = rhs(add(y, k2, h / 2.0), t + h / 2.0);
            let k4 = rhs(add(y, k3, h), t + h);
            y[1] += h / 6.0 * (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + k4[1]);
        }
        let end = g
            .on_isentrope(m / (v0 * 0.5), start.s, y[1])
            .expect("isentrope");
        assert!((y[1] / end.t - 1.0).abs() < 1e-9, "{} vs {}", y[1], end.t);
    }

    #[test]
    fn nitrogen_at_low_pressure_is_the_perfect_gas() {
        let mut g = nitrogen();
        let r_g = g.gas_constant();
        assert!((r_g / 296.8 - 1.0).abs() < 1e-3, "R_g = {r_g}");
        let pl = RealPlenums::new(&mut g, 1e5, 300.0, 5e5).expect("plenums");
        let n = pl.suction.kappa();
        // The isentropic discharge temperature against the perfect gas's
        // with the suction's exponent: 474.34 against 475.62 K, since
        // kappa falls from 1.4012 at 300 K to 1.3957 at 474 K (c_p rises),
        // not Z; with the mean exponent
        // they agree to 4.4e-4 (the 1e-3 asked of nitrogen between 1 and 5 bar).
        let n_d = pl.discharge.kappa();
        assert!(
            (n - 1.4012).abs() < 1e-4 && (n_d - 1.3957).abs() < 1e-4,
            "{n} {n_d}"
        );
        let mean = 0.5 * (n + n_d);
        let t_d = 300.0 * 5f64.powf((mean - 1.0) / mean);
        assert!(
            (pl.discharge.t / t_d - 1.0).abs() < 1e-3,
            "{} vs {t_d}",
            pl.discharge.t
        );
        let eta = pl.ideal_volumetric_efficiency(0.05);
        let eta_perfect = 1.0 - 0.05 * (5f64.powf(1.0 / n) - 1.0);
        // Measured 1.1e-4 (0.89222 against 0.89231).
        assert!(
            (eta / eta_perfect - 1.0).abs() < 1e-3,
            "{eta} vs {eta_perfect}"
        );
        // The open-cylinder rates against the perfect gas's
        // dP/dt = (n R_g / V) sum T_k mdot_k - n P V'/V.
        let c = g.at_p_t(1.5e5, 300.0).expect("cylinder");
        let (v, v_rate, mdot) = (1e-4, 2e-3, 1e-3);
        let m = c.rho * v;
        let flows = [(mdot, pl.suction.h)];
        let (dm, dt) = temperature_rates(&c, m, v_rate, &flows);
        let dp_real = {
            let drho = (dm - c.rho * v_rate) / v;
            let h = 1e-4 * c.rho;
            let up = g.at_rho_t(c.rho + h, c.t).expect("gas").p;
            let down = g.at_rho_t(c.rho - h, c.t).expect("gas").p;
            (up - down) / (2.0 * h) * drho + c.dp_dt * dt
        };
        let dp_perfect = n * r_g / v * 300.0 * mdot - n * c.p * v_rate / v;
        // Measured 3.1e-4 at 1.5 bar.
        assert!(
            (dp_real / dp_perfect - 1.0).abs() < 1e-3,
            "{dp_real} vs {dp_perfect}"
        );
    }

    #[test]
    fn two_phase_states_are_refused() {
        let mut g = RealGas::new("R134a", "HEOS").expect("R134a");
        let e = g.at_rho_t(50.0, 263.0).expect_err("inside the dome");
        let text = e.to_string();
        assert!(text.contains("R134a") && text.contains("263"), "{text}");
        let e = RealGas::new("R9999", "HEOS").expect_err("unknown");
        assert!(e.to_string().contains("gas.fluid") && e.to_string().contains("R9999"));
    }
}
