//! A fluid's single-phase states interpolated in `(ln rho, T)` (docs/model.md,
//! real refrigerants): what the cylinder asks of the equation of state,
//! `P`, `h`, `s`, `c_v`, `c_p`, `(dP/dT)_rho` and `(dP/drho)_T`, each a
//! tensor-product Chebyshev series on patches of [`LN_RHO_WIDTH`] by
//! [`T_WIDTH`] K from CoolProp's `(rho, T)` states at [`NODES`] x [`NODES`]
//! points.
//!
//! Why: a CoolProp state costs 2.6 us (R404A, HEOS), most of it the
//! Helmholtz energy's transcendental terms, and a stroke asks for
//! thousands; a patch's series answers in a fraction of that, within the
//! equation of state's own round-off (2e-15, measured in the tests below).
//! A patch is built when first asked for and shared by every run of the
//! process (it is a property of the fluid and backend: the cycles of a run
//! and the samples of a study revisit the same states). The series is of
//! the gas phase's equation of state, smooth across the dew line into the
//! metastable vapour, so a patch that the dome reaches into is
//! interpolated too and its states are checked against the dome one by
//! one; a patch where CoolProp has no gas state (below the triple point,
//! outside the equation of state's range) is not: its states come from
//! CoolProp directly, or finer patches are tried.

use std::collections::HashMap;
use std::sync::{Arc, OnceLock, RwLock};

use stiction_fluid::{is_single_phase, FluidError, Input, Output, State};

use crate::gas::dew_line::DewLine;

/// Width of a patch in `ln rho` (rho in kg/m^3).
pub const LN_RHO_WIDTH: f64 = 0.2;
/// Width of a patch in `T`, K.
pub const T_WIDTH: f64 = 16.0;
/// Chebyshev points per direction.
pub const NODES: usize = 12;

/// The interpolated quantities, in this order: `P` (Pa), `h` (J/kg), `s`
/// (J/(kg K)), `c_v`, `c_p` (J/(kg K)), `(dP/dT)_rho` (Pa/K),
/// `(dP/drho)_T` (Pa m^3/kg).
pub const QUANTITIES: usize = 7;

/// One state's interpolated quantities (see [`QUANTITIES`]).
pub type Quantities = [f64; QUANTITIES];

/// A patch's series: `c[q][a][b]` of `T_a(x) T_b(y)` for quantity `q`, x
/// in `ln rho` and y in `T`.
type Series = [[[f64; NODES]; NODES]; QUANTITIES];

/// An interpolated patch: its series, and whether the dome stays off it
/// (then its states need no dome check of their own).
#[derive(Debug)]
struct Patch {
    series: Box<Series>,
    clear: bool,
}

/// A patch, None where it is not interpolated.
type Coefficients = Option<Patch>;

/// A patch, by its level `l` and cell `(i, j)`: `ln rho` in `[i w_r, (i +
/// 1) w_r]`, `T` in `[j w_T, (j + 1) w_T]` with the widths `w = W / 2^l`.
type Key = (u32, i64, i64);

/// The levels of patches, each half the last in both directions: a
/// patch whose series fails its check (near the spinodal deep inside the
/// dome) or where CoolProp has no gas state gives way to the next level,
/// down to patches of 0.00625 in `ln rho` by 0.5 K.
pub const LEVELS: u32 = 6;

type Shared = RwLock<HashMap<(String, String, Key), Arc<Coefficients>>>;

fn shared() -> &'static Shared {
    static PATCHES: OnceLock<Shared> = OnceLock::new();
    PATCHES.get_or_init(Default::default)
}

/// The patches one run has used (a look-up without the process's lock).
#[derive(Debug, Default)]
pub struct EosTable {
    local: Vec<(Key, Arc<Coefficients>)>,
    last: usize,
}

/// The quantities at `(rho, t)` from CoolProp and CoolProp's phase index
/// (the gas phase where `state` imposes it).
fn read(state: &mut State, rho: f64, t: f64) -> Result<(Quantities, f64), FluidError> {
    let [p, h, cv, cp, phase] = state.update_and_get(
        Input::DmassT,
        rho,
        t,
        [
            Output::P,
            Output::Hmass,
            Output::Cvmass,
            Output::Cpmass,
            Output::Phase,
        ],
    )?;
    let q = [
        p,
        h,
        state.get(Output::Smass)?,
        cv,
        cp,
        state.partial(Output::P, Output::T, Output::Dmass)?,
        state.partial(Output::P, Output::Dmass, Output::T)?,
    ];
    Ok((q, phase))
}

/// The state's quantities at `(rho, t)` from CoolProp, or `Err(P)` if the
/// state is not a single phase (CoolProp's phase, where `state` does not
/// impose the gas phase), lies inside the dome of the fluid's saturation
/// curve (`dew`: the two disagree for pseudo-pure fluids) or below its
/// triple point.
pub fn exact(
    state: &mut State,
    dew: &mut DewLine,
    rho: f64,
    t: f64,
) -> Result<Result<Quantities, f64>, FluidError> {
    let (q, phase) = read(state, rho, t)?;
    if !is_single_phase(phase) || dew.below_triple(t) || dew.inside(rho, t)? {
        return Ok(Err(q[0]));
    }
    Ok(Ok(q))
}

impl EosTable {
    /// The interpolated quantities at `(rho, t)`, or None where the patch
    /// holding it is not interpolated (the caller asks CoolProp). `state`
    /// and `dew` build a patch not yet built in this process.
    ///
    /// The answer's flag says whether the dome reaches into the patch: the
    /// series is the gas phase's, also inside the dome, so the caller then
    /// checks the state itself.
    pub fn at(
        &mut self,
        state: &mut State,
        dew: &mut DewLine,
        rho: f64,
        t: f64,
    ) -> Result<Option<(Quantities, bool)>, FluidError> {
        let Some((p, tx, ty)) = self.locate(state, dew, rho, t)? else {
            return Ok(None);
        };
        let q = std::array::from_fn(|q| evaluate(&p.series[q], &tx, &ty));
        Ok(Some((q, !p.clear)))
    }

    /// Two of the quantities at `(rho, t)` (indices into [`Quantities`]),
    /// as [`at`](Self::at): what a Newton iteration's residual needs.
    pub fn pair_at(
        &mut self,
        state: &mut State,
        dew: &mut DewLine,
        rho: f64,
        t: f64,
        which: [usize; 2],
    ) -> Result<Option<([f64; 2], bool)>, FluidError> {
        let Some((p, tx, ty)) = self.locate(state, dew, rho, t)? else {
            return Ok(None);
        };
        Ok(Some((
            which.map(|q| evaluate(&p.series[q], &tx, &ty)),
            !p.clear,
        )))
    }

    /// The coarsest interpolated patch holding `(rho, t)` (near the dome a
    /// coarse patch reaches into it and a finer one may not), and the
    /// Chebyshev polynomials' values at the state in the patch's
    /// coordinates.
    #[allow(clippy::type_complexity)]
    fn locate(
        &mut self,
        state: &mut State,
        dew: &mut DewLine,
        rho: f64,
        t: f64,
    ) -> Result<Option<(&Patch, [f64; NODES], [f64; NODES])>, FluidError> {
        if !(rho > 0.0 && t > 0.0 && rho.is_finite() && t.is_finite()) {
            return Ok(None);
        }
        let (lx, ly) = (rho.ln() / LN_RHO_WIDTH, t / T_WIDTH);
        for level in 0..LEVELS {
            let scale = f64::from(1u32 << level);
            let (x, y) = (lx * scale, ly * scale);
            let key = (level, x.floor() as i64, y.floor() as i64);
            let i = self.patch(state, dew, key)?;
            if self.local[i].1.is_some() {
                // The patch's own coordinates in [-1, 1].
                let tx = chebyshev_values(2.0 * (x - key.1 as f64) - 1.0);
                let ty = chebyshev_values(2.0 * (y - key.2 as f64) - 1.0);
                return Ok(self.local[i].1.as_ref().as_ref().map(|p| (p, tx, ty)));
            }
        }
        Ok(None)
    }

    /// The index of patch `key` among this run's: the process's, or built
    /// now.
    fn patch(
        &mut self,
        state: &mut State,
        dew: &mut DewLine,
        key: Key,
    ) -> Result<usize, FluidError> {
        if self.local.get(self.last).is_some_and(|(k, _)| *k == key) {
            return Ok(self.last);
        }
        if let Some(i) = self.local.iter().position(|(k, _)| *k == key) {
            self.last = i;
            return Ok(i);
        }
        let name = (state.fluid().to_string(), state.backend().to_string(), key);
        let known = shared()
            .read()
            .unwrap_or_else(|e| e.into_inner())
            .get(&name)
            .cloned();
        let c = match known {
            Some(c) => c,
            None => {
                // Built outside the lock: two threads may both build a
                // patch, and keep the same numbers.
                let c = Arc::new(build(state, dew, key)?);
                shared()
                    .write()
                    .unwrap_or_else(|e| e.into_inner())
                    .insert(name, c.clone());
                c
            }
        };
        self.local.push((key, c));
        self.last = self.local.len() - 1;
        Ok(self.last)
    }
}

/// `sum_ab c[a][b] T_a(x) T_b(y)` from the values `tx`, `ty` of the
/// polynomials (the sums over `a` first, lane by lane, so that they
/// vectorise).
fn evaluate(c: &[[f64; NODES]; NODES], tx: &[f64; NODES], ty: &[f64; NODES]) -> f64 {
    let mut w = [0.0; NODES];
    for (row, txa) in c.iter().zip(tx) {
        for (wb, cab) in w.iter_mut().zip(row) {
            *wb += txa * cab;
        }
    }
    w.iter().zip(ty).map(|(w, t)| w * t).sum()
}

/// `T_0(x) .. T_{N-1}(x)`.
fn chebyshev_values(x: f64) -> [f64; NODES] {
    let mut t = [0.0; NODES];
    t[0] = 1.0;
    t[1] = x;
    for m in 2..NODES {
        t[m] = 2.0 * x * t[m - 1] - t[m - 2];
    }
    t
}

/// The coefficients of patch `key` from CoolProp's states at its
/// Chebyshev points, None if one of them is not a single-phase state
/// outside the dome (or CoolProp has none there).
fn build(state: &mut State, dew: &mut DewLine, key: Key) -> Result<Coefficients, FluidError> {
    let n = NODES as f64;
    let node = |j: usize| (std::f64::consts::PI * (j as f64 + 0.5) / n).cos();
    let (level, i, j) = key;
    let scale = f64::from(1u32 << level);
    let mut values = Box::new([[[0.0; NODES]; NODES]; QUANTITIES]);
    for a in 0..NODES {
        let rho = ((i as f64 + 0.5 + 0.5 * node(a)) * LN_RHO_WIDTH / scale).exp();
        for b in 0..NODES {
            let t = (j as f64 + 0.5 + 0.5 * node(b)) * T_WIDTH / scale;
            // The gas phase's equation of state, the metastable vapour
            // inside the dome included (smooth across the dew line: the
            // patch's states are judged one by one).
            let Ok((q, phase)) = read(state, rho, t) else {
                return Ok(None);
            };
            if !is_single_phase(phase) || dew.below_triple(t) || !q.iter().all(|v| v.is_finite()) {
                return Ok(None);
            }
            for (v, qv) in values.iter_mut().zip(q) {
                v[a][b] = qv;
            }
        }
    }
    // The 2-D transform: c_ab = (4/n^2) sum_ij f_ij cos(pi a (i+1/2)/n)
    // cos(pi b (j+1/2)/n), halved for a = 0 and for b = 0.
    let mut cos = [[0.0; NODES]; NODES];
    for (m, row) in cos.iter_mut().enumerate() {
        for (j, c) in row.iter_mut().enumerate() {
            *c = (std::f64::consts::PI * m as f64 * (j as f64 + 0.5) / n).cos();
        }
    }
    let mut c: Box<Series> = Box::new([[[0.0; NODES]; NODES]; QUANTITIES]);
    for (cq, fq) in c.iter_mut().zip(values.iter()) {
        // Along T first, then along ln rho.
        let mut half = [[0.0; NODES]; NODES];
        for i in 0..NODES {
            for b in 0..NODES {
                half[i][b] = (0..NODES).map(|j| fq[i][j] * cos[b][j]).sum::<f64>();
            }
        }
        for a in 0..NODES {
            for b in 0..NODES {
                let mut v = 4.0 / (n * n) * (0..NODES).map(|i| half[i][b] * cos[a][i]).sum::<f64>();
                if a == 0 {
                    v *= 0.5;
                }
                if b == 0 {
                    v *= 0.5;
                }
                cq[a][b] = v;
            }
        }
    }
    // The dome stays off the patch if it reaches none of the points along
    // its edges, corners included: the dome is far larger than a patch
    // (it cannot lie inside one), and on the gas side, where the saturated
    // vapour's density rises with T, it reaches into a patch only through
    // the corner of the highest density and lowest temperature.
    let (rho_lo, rho_hi) = (
        (i as f64 * LN_RHO_WIDTH / scale).exp(),
        ((i + 1) as f64 * LN_RHO_WIDTH / scale).exp(),
    );
    let (t_lo, t_hi) = (j as f64 * T_WIDTH / scale, (j + 1) as f64 * T_WIDTH / scale);
    let mut clear = true;
    for k in 0..=EDGE_POINTS {
        let f = k as f64 / EDGE_POINTS as f64;
        let (rho, t) = (rho_lo * (rho_hi / rho_lo).powf(f), t_lo + (t_hi - t_lo) * f);
        for (r, tt) in [(rho, t_lo), (rho, t_hi), (rho_lo, t), (rho_hi, t)] {
            clear &= !dew.inside(r, tt)?;
        }
    }
    // The series checked between its points, where its error is largest:
    // near the spinodal deep inside the dome, where c_p diverges, a patch
    // converges slowly; it is then left to finer patches.
    let tolerance = 1e-12;
    for (fx, fy) in CHECKS {
        let x = i as f64 + 0.5 + 0.5 * fx;
        let y = j as f64 + 0.5 + 0.5 * fy;
        let (rho, t) = ((x * LN_RHO_WIDTH / scale).exp(), y * T_WIDTH / scale);
        let Ok((e, _)) = read(state, rho, t) else {
            return Ok(None);
        };
        let (tx, ty) = (chebyshev_values(fx), chebyshev_values(fy));
        for (q, (cq, eq)) in c.iter().zip(e).enumerate() {
            if (evaluate(cq, &tx, &ty) - eq).abs() > tolerance * scale_of(q, eq) {
                return Ok(None);
            }
        }
    }
    Ok(Some(Patch { series: c, clear }))
}

/// Where a patch's series is checked, in its coordinates: off the
/// Chebyshev points, towards the corners.
const CHECKS: [(f64, f64); 4] = [(0.93, 0.91), (-0.95, 0.89), (0.97, -0.94), (-0.9, -0.96)];

/// The scale of quantity `q` of value `v` for relative errors: `h` and `s`
/// against 1e5 J/kg (their zero is a convention), the rest against
/// themselves.
fn scale_of(q: usize, v: f64) -> f64 {
    if q == 1 || q == 2 {
        v.abs().max(1e5)
    } else {
        v.abs()
    }
}

/// Points along each edge of a patch for its dome check.
const EDGE_POINTS: usize = 32;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolated_states_are_coolprops_to_round_off() {
        let mut state = State::new("R404A", "HEOS").expect("R404A");
        state.impose_gas_phase().expect("phase_gas");
        let mut dew = DewLine::new(&state).expect("saturation");
        let mut table = EosTable::default();
        // The worst relative error of each quantity, of the gas states and
        // of the metastable ones inside the dome.
        let mut worst = [[0.0f64; QUANTITIES]; 2];
        let mut interpolated = 0;
        // Over the cylinder's states of the default case and beyond:
        // 3 to 40 kg/m^3, 215 to 345 K (the dome's edge at the cold end).
        for k in 0..600 {
            let rho = 3.0 * (40.0f64 / 3.0).powf(((k * 37) % 600) as f64 / 600.0);
            let t = 215.0 + 130.0 * ((k * 91) % 600) as f64 / 600.0;
            let Some((q, _)) = table.at(&mut state, &mut dew, rho, t).expect("a state") else {
                continue;
            };
            interpolated += 1;
            let (e, _) = read(&mut state, rho, t).expect("a state");
            let w = &mut worst[usize::from(dew.inside(rho, t).expect("dome"))];
            for i in 0..QUANTITIES {
                w[i] = w[i].max((q[i] - e[i]).abs() / scale_of(i, e[i]));
            }
        }
        assert!(
            interpolated > 590,
            "{interpolated} of 600 states interpolated"
        );
        // Measured: gas states at most 3.3e-15 for every quantity; inside
        // the dome, where the series near the spinodal converge slowly,
        // 8.9e-13 (c_p; the patches' own check allows 1e-12 at its points).
        for (i, (gas, dome)) in worst[0].iter().zip(&worst[1]).enumerate() {
            assert!(*gas < 1e-14, "quantity {i}: {gas:e}");
            assert!(*dome < 2e-12, "quantity {i}, in the dome: {dome:e}");
        }
    }

    #[test]
    fn across_the_dew_line_the_metastable_vapour_is_interpolated_and_flagged() {
        let mut free = State::new("R404A", "HEOS").expect("R404A");
        let mut gas = free.try_clone().expect("R404A");
        gas.impose_gas_phase().expect("phase_gas");
        let mut dew = DewLine::new(&free).expect("saturation");
        let mut table = EosTable::default();
        let mut worst: f64 = 0.0;
        for t in [216.0, 228.3, 240.0, 251.7] {
            free.update(Input::QT, 1.0, t).expect("saturation");
            let rho_v = free.get(Output::Dmass).expect("density");
            for f in [0.98, 0.999, 1.001, 1.02] {
                let rho = rho_v * f;
                let (q, near_dome) = table
                    .at(&mut gas, &mut dew, rho, t)
                    .expect("no CoolProp error")
                    .expect("interpolated");
                assert!(near_dome, "{t} K, {f}: the patch holds the dew line");
                let (e, _) = read(&mut gas, rho, t).expect("a state");
                for i in 0..QUANTITIES {
                    worst = worst.max((q[i] - e[i]).abs() / scale_of(i, e[i]));
                }
                assert_eq!(dew.inside(rho, t).expect("dome"), f > 1.0, "{t} K, {f}");
            }
        }
        assert!(worst < 1e-14, "{worst:e}");
    }
}
