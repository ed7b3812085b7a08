//! The real gas of a run (docs/model.md, real refrigerants): the gas
//! model a case names, the cylinder's fluid with its plenums and its
//! closed phases' isentropes, and the first law of the open cylinder in
//! temperature form. The fluid's states themselves are [`crate::gas::real`].

use std::cell::{Cell, RefCell};

use crate::cylinder::{Compressor, Plenum};
use crate::gas::isentrope::IsentropeTable;
use crate::gas::real::{GasPoint, RealGas};

use crate::SolverError;

/// The working gas of a run: the perfect gas of the compressor's keys, or
/// a CoolProp fluid.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum GasModel {
    #[default]
    Perfect,
    CoolProp {
        fluid: String,
        backend: String,
        /// The single-phase states interpolated (`gas.interpolate`).
        interpolate: bool,
    },
}

impl GasModel {
    /// The case's name of the model: "perfect" or "coolprop".
    pub fn name(&self) -> &'static str {
        match self {
            GasModel::Perfect => "perfect",
            GasModel::CoolProp { .. } => "coolprop",
        }
    }

    /// The fluid's name (None for the perfect gas).
    pub fn fluid(&self) -> Option<&str> {
        match self {
            GasModel::Perfect => None,
            GasModel::CoolProp { fluid, .. } => Some(fluid),
        }
    }

    /// The cylinder's real gas for `c` (None: the perfect gas).
    pub fn cylinder(&self, c: &Compressor) -> Result<Option<RealCylinder>, SolverError> {
        match self {
            GasModel::Perfect => Ok(None),
            GasModel::CoolProp {
                fluid,
                backend,
                interpolate,
            } => RealCylinder::new(
                fluid,
                backend,
                *interpolate,
                c.p_suction,
                c.t_suction,
                c.p_discharge,
            )
            .map(Some),
        }
    }
}

/// The real gas of a run's cylinder: the fluid's state (interior
/// mutability: the machine reads the gas through `&self`), the last
/// temperature found (the next Newton iteration's start) and the plenums.
#[derive(Debug)]
pub struct RealCylinder {
    gas: RefCell<RealGas>,
    guess: Cell<f64>,
    /// The closed phases' isentropes, interpolated in the density.
    isentropes: RefCell<IsentropeTable>,
    pub plenums: RealPlenums,
    /// The backend, for the summary.
    pub backend: String,
}

impl RealCylinder {
    /// `fluid` with `backend` between the suction state `(p_s, t_s)` and
    /// `p_d`.
    pub fn new(
        fluid: &str,
        backend: &str,
        interpolate: bool,
        p_s: f64,
        t_s: f64,
        p_d: f64,
    ) -> Result<Self, SolverError> {
        let mut gas = RealGas::new(fluid, backend)?.interpolated(interpolate);
        let plenums = RealPlenums::new(&mut gas, p_s, t_s, p_d)?;
        Ok(Self {
            gas: RefCell::new(gas),
            guess: Cell::new(plenums.discharge.t),
            isentropes: RefCell::new(IsentropeTable::default()),
            plenums,
            backend: backend.to_string(),
        })
    }

    /// The fluid's name.
    pub fn fluid(&self) -> String {
        self.gas.borrow().fluid().to_string()
    }

    /// A plenum as the valve flow sees it.
    pub fn plenum(g: &GasPoint) -> Plenum {
        Plenum {
            pressure: g.p,
            density: g.rho,
            temperature: g.t,
            enthalpy: g.h,
            kappa: g.kappa(),
        }
    }

    fn remember(&self, r: Result<GasPoint, SolverError>) -> Result<GasPoint, SolverError> {
        if let Ok(g) = &r {
            self.guess.set(g.t);
        }
        r
    }

    /// The state of density `rho` and pressure `p` (the open cylinder).
    pub fn at_rho_p(&self, rho: f64, p: f64) -> Result<GasPoint, SolverError> {
        let r = self.gas.borrow_mut().at_rho_p(rho, p, self.guess.get());
        self.remember(r)
    }

    /// The state of density `rho` on the isentrope `s` (the closed
    /// cylinder).
    pub fn on_isentrope(&self, rho: f64, s: f64) -> Result<GasPoint, SolverError> {
        let r = self.gas.borrow_mut().on_isentrope(rho, s, self.guess.get());
        self.remember(r)
    }

    /// The pressure at density `rho` on the isentrope `s` (the closed
    /// cylinder), Pa: interpolated ([`IsentropeTable`]), or solved where the
    /// interpolant cannot be built.
    pub fn isentrope_pressure(&self, rho: f64, s: f64) -> Result<f64, SolverError> {
        let table = self.isentropes.borrow_mut().pressure(
            &mut self.gas.borrow_mut(),
            rho,
            s,
            self.guess.get(),
        )?;
        match table {
            Some(p) => Ok(p),
            None => self.on_isentrope(rho, s).map(|g| g.p),
        }
    }

    /// How far `g` is from the dew line, positive outside the dome
    /// ([`RealGas::dew_margin`]).
    pub fn dew_margin(&self, g: &GasPoint) -> Result<f64, SolverError> {
        self.gas.borrow_mut().dew_margin(g)
    }

    /// The state at `(rho, T)`.
    pub fn at_rho_t(&self, rho: f64, t: f64) -> Result<GasPoint, SolverError> {
        self.gas.borrow_mut().at_rho_t(rho, t)
    }
}

/// The first law of the open cylinder (adiabatic, no leakage) in
/// temperature form, from its state `g` with mass `m` (kg) in volume `v`
/// (m^3) changing at `v_rate` (m^3/s) and the flows `(mdot_k, h_k)` in
/// (kg/s, J/kg; `h_k` upstream):
///
/// `dM/dt = sum mdot_k`,
/// `M c_v dT/dt = -T (dP/dT)_rho (V' - (dM/dt)/rho) - h dM/dt + sum mdot_k h_k`.
///
/// Returns `(dM/dt, dT/dt)` in kg/s and K/s.
pub fn temperature_rates(g: &GasPoint, m: f64, v_rate: f64, flows: &[(f64, f64)]) -> (f64, f64) {
    let dm: f64 = flows.iter().map(|f| f.0).sum();
    let inflow: f64 = flows.iter().map(|f| f.0 * f.1).sum();
    let work = g.t * g.dp_dt * (v_rate - dm / g.rho);
    (dm, (inflow - work - g.h * dm) / (m * g.cv))
}

/// The first law of the open cylinder holding the dome's mixture, in
/// `(rho, u)` (docs/model.md, the vapour dome): `dM/dt = sum mdot_k`,
/// `M du/dt = sum mdot_k h_k - P V' - u dM/dt`, `rho' = (M' - rho V')/V`
/// and `dP/dt = (dP/drho)_u rho' + (dP/du)_rho u'` with the mixture's
/// derivatives (for a pure fluid the temperature form's, since its
/// mixture obeys `T ds = du + P dv`; a blend's lever rule on its glide
/// does not quite, and this form keeps the energy exact).
///
/// Returns `(dM/dt, dP/dt)` in kg/s and Pa/s.
pub fn mixture_rates(
    g: &GasPoint,
    m: f64,
    v: f64,
    v_rate: f64,
    flows: &[(f64, f64)],
) -> (f64, f64) {
    let dm: f64 = flows.iter().map(|f| f.0).sum();
    let inflow: f64 = flows.iter().map(|f| f.0 * f.1).sum();
    let du = (inflow - g.p * v_rate - g.u * dm) / m;
    let drho = (dm - g.rho * v_rate) / v;
    (dm, g.dp_drho_u * drho + g.dp_du_rho * du)
}

/// The plenums and the capacity references of a real gas (docs/model.md):
/// suction `(P_s, T_s)`, discharge `(P_d, s_s)`, the isentropic state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RealPlenums {
    pub suction: GasPoint,
    pub discharge: GasPoint,
}

impl RealPlenums {
    /// The plenums of `gas` between `(p_s, t_s)` and `p_d`.
    /// Both plenums must be single-phase gas: a suction state at or below
    /// its dew point, or an isentropic discharge state inside the dome (its
    /// entropy below the saturated vapour's at `P_d`: compressing the
    /// vapour of a dry fluid near saturation), is refused naming the keys
    /// (before anything is written: the case's check builds the plenums).
    pub fn new(gas: &mut RealGas, p_s: f64, t_s: f64, p_d: f64) -> Result<Self, SolverError> {
        if let Some((t_dew, _)) = gas.dew_point(p_s)? {
            if t_s <= t_dew {
                return Err(SolverError::Case(format!(
                    "compressor.suction_temperature_k = {} K is at or below the dew point of {} \
                     at compressor.suction_pressure_pa = {} Pa ({} K): the suction plenum must \
                     hold superheated vapour; raise the temperature above {} K",
                    crate::decimal(t_s),
                    gas.fluid(),
                    crate::decimal(p_s),
                    crate::significant(t_dew, 6),
                    crate::significant(t_dew, 6)
                )));
            }
        }
        let suction = gas.at_p_t(p_s, t_s)?;
        if let Some((t_dew, s_dew)) = gas.dew_point(p_d)? {
            if suction.s <= s_dew {
                return Err(SolverError::Case(format!(
                    "the discharge plenum, the suction state compressed isentropically to \
                     compressor.discharge_pressure_pa = {} Pa, is inside the dome of {} (its \
                     entropy {} J/(kg K) at or below the saturated vapour's {} at {} K): raise \
                     compressor.suction_temperature_k = {} K",
                    crate::decimal(p_d),
                    gas.fluid(),
                    crate::significant(suction.s, 6),
                    crate::significant(s_dew, 6),
                    crate::significant(t_dew, 6),
                    crate::decimal(t_s)
                )));
            }
        }
        let discharge = gas.at_p_s(p_d, suction.s)?;
        Ok(Self { suction, discharge })
    }

    /// The ideal volumetric efficiency `1 - alpha (rho_d/rho_s - 1)`.
    pub fn ideal_volumetric_efficiency(&self, alpha: f64) -> f64 {
        1.0 - alpha * (self.discharge.rho / self.suction.rho - 1.0)
    }

    /// The isentropic work per unit of delivered mass `h(P_d, s_s) - h_s`,
    /// J/kg.
    pub fn isentropic_work_per_kg(&self) -> f64 {
        self.discharge.h - self.suction.h
    }
}
