//! One CoolProp state of one fluid: `AbstractState_factory`, `_update`,
//! `_keyed_output`, `_first_partial_deriv` and `_free`, with CoolProp's
//! per-call error message (never its global one, so that errors are
//! attributable under concurrent use).

use std::collections::HashMap;
use std::ffi::{c_char, CStr, CString};
use std::os::raw::c_long;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Mutex, OnceLock};

use coolprop_sys::bindings::CoolProp;

use crate::error::FluidError;
use crate::keys::{is_single_phase, Input, Output};
use crate::library::Library;

const MESSAGE: usize = 1000;

/// State updates and outputs asked of CoolProp by this process, for
/// benchmarks and reports.
static UPDATES: AtomicU64 = AtomicU64::new(0);
static OUTPUTS: AtomicU64 = AtomicU64::new(0);

/// `(updates, outputs)` asked of CoolProp so far by this process.
pub fn call_counts() -> (u64, u64) {
    (
        UPDATES.load(Ordering::Relaxed),
        OUTPUTS.load(Ordering::Relaxed),
    )
}

/// A CoolProp state of one fluid with one backend. Dropping it frees the
/// native state.
#[derive(Debug)]
pub struct State {
    handle: c_long,
    fluid: String,
    backend: String,
    /// Tabular backends share global tables: every call takes the lock
    /// exclusively.
    exclusive: bool,
    /// The last successful update, for messages.
    last: Option<(Input, f64, f64)>,
}

/// Runs `f` with a message buffer and an error code; CoolProp's message
/// if the code is set.
fn checked<R>(f: impl FnOnce(*mut c_long, *mut c_char, c_long) -> R) -> Result<R, String> {
    let mut code: c_long = 0;
    let mut buffer = [0 as c_char; MESSAGE];
    let r = f(&mut code, buffer.as_mut_ptr(), MESSAGE as c_long);
    if code == 0 {
        Ok(r)
    } else {
        // SAFETY: CoolProp writes a NUL-terminated message within the
        // buffer's length; the buffer starts zeroed.
        let text = unsafe { CStr::from_ptr(buffer.as_ptr()) };
        let text = text.to_string_lossy().trim().to_string();
        Err(if text.is_empty() {
            format!("error code {code}")
        } else {
            text
        })
    }
}

impl State {
    /// A state of `fluid` (any CoolProp name, `"R404A"`, `"Nitrogen"`) with
    /// `backend` (`"HEOS"`, or a tabular one such as `"BICUBIC&HEOS"`).
    pub fn new(fluid: &str, backend: &str) -> Result<State, FluidError> {
        let lib = Library::get()?;
        let refuse = |message: String| FluidError::Fluid {
            fluid: fluid.to_string(),
            backend: backend.to_string(),
            message,
        };
        if let Some(handle) = pooled(fluid, backend) {
            let state = State {
                handle,
                fluid: fluid.to_string(),
                backend: backend.to_string(),
                exclusive: is_tabular(backend),
                last: None,
            };
            // A handle may come back with a phase imposed: lift it.
            state
                .call(|api| {
                    checked(|code, buf, len| unsafe {
                        api.AbstractState_unspecify_phase(handle, code, buf, len)
                    })
                })?
                .map_err(refuse)?;
            return Ok(state);
        }
        let c_fluid = CString::new(fluid).map_err(|_| refuse("a NUL in the name".into()))?;
        let c_backend = CString::new(backend).map_err(|_| refuse("a NUL in the backend".into()))?;
        // Construction loads fluid data and may build tables: exclusive.
        let handle = {
            let api = lib.exclusive();
            checked(|code, buf, len| unsafe {
                api.AbstractState_factory(c_backend.as_ptr(), c_fluid.as_ptr(), code, buf, len)
            })
            .map_err(refuse)?
        };
        if handle < 0 {
            return Err(refuse(format!("handle {handle}")));
        }
        Ok(State {
            handle,
            fluid: fluid.to_string(),
            backend: backend.to_string(),
            exclusive: is_tabular(backend),
            last: None,
        })
    }

    /// Another state of the same fluid and backend (each thread its own).
    pub fn try_clone(&self) -> Result<State, FluidError> {
        State::new(&self.fluid, &self.backend)
    }

    /// The fluid's name as given.
    pub fn fluid(&self) -> &str {
        &self.fluid
    }

    /// The backend as given.
    pub fn backend(&self) -> &str {
        &self.backend
    }

    fn call<R>(&self, f: impl FnOnce(&CoolProp) -> R) -> Result<R, FluidError> {
        let lib = Library::get()?;
        Ok(if self.exclusive {
            f(&lib.exclusive())
        } else {
            f(&lib.shared())
        })
    }

    /// Sets the state from an input pair.
    pub fn update(&mut self, input: Input, a: f64, b: f64) -> Result<(), FluidError> {
        UPDATES.fetch_add(1, Ordering::Relaxed);
        let lib = Library::get()?;
        let pair = lib.inputs[input.slot()];
        let handle = self.handle;
        let result = self.call(|api| {
            checked(|code, buf, len| unsafe {
                api.AbstractState_update(handle, pair, a, b, code, buf, len)
            })
        })?;
        match result {
            Ok(()) => {
                self.last = Some((input, a, b));
                Ok(())
            }
            Err(message) => {
                self.last = None;
                Err(FluidError::State {
                    fluid: self.fluid.clone(),
                    input: input.describe(a, b),
                    message,
                })
            }
        }
    }

    /// Sets the state from an input pair and reads five outputs in one
    /// call into CoolProp (`AbstractState_update_and_5_out`): each call
    /// through CoolProp's C interface costs about 150 ns of its own
    /// (floating-point environment and error handling) whatever it
    /// computes, so a state read in one call instead of six saves most of
    /// that. An error as [`update`](Self::update) and [`get`](Self::get)
    /// give it.
    pub fn update_and_get(
        &mut self,
        input: Input,
        a: f64,
        b: f64,
        outputs: [Output; 5],
    ) -> Result<[f64; 5], FluidError> {
        UPDATES.fetch_add(1, Ordering::Relaxed);
        OUTPUTS.fetch_add(5, Ordering::Relaxed);
        let lib = Library::get()?;
        let pair = lib.inputs[input.slot()];
        let mut keys = outputs.map(|o| lib.outputs[o.slot()]);
        let mut v = [f64::NAN; 5];
        let handle = self.handle;
        let result = self.call(|api| {
            let [o0, o1, o2, o3, o4] = &mut v;
            checked(|code, buf, len| unsafe {
                api.AbstractState_update_and_5_out(
                    handle,
                    pair,
                    &a,
                    &b,
                    1,
                    keys.as_mut_ptr(),
                    o0,
                    o1,
                    o2,
                    o3,
                    o4,
                    code,
                    buf,
                    len,
                )
            })
        })?;
        if let Err(message) = result {
            self.last = None;
            return Err(FluidError::State {
                fluid: self.fluid.clone(),
                input: input.describe(a, b),
                message,
            });
        }
        self.last = Some((input, a, b));
        match outputs.iter().zip(&v).find(|(_, x)| !x.is_finite()) {
            // The batched call reports a failed update as non-finite
            // outputs, without CoolProp's message: the plain update gives
            // it (or, if the state is fine, the output is the error).
            Some((&o, x)) => Err(match self.update(input, a, b) {
                Err(e) => e,
                Ok(()) => self.output_error(o, format!("{x}")),
            }),
            None => Ok(v),
        }
    }

    fn describe_state(&self) -> String {
        self.last
            .map_or("no state".to_string(), |(i, a, b)| i.describe(a, b))
    }

    fn output_error(&self, output: Output, message: String) -> FluidError {
        FluidError::Output {
            fluid: self.fluid.clone(),
            output: output.coolprop_name(),
            state: self.describe_state(),
            message,
        }
    }

    /// An output at the current state; an error if it is not finite, or
    /// if there is no state (none set yet, or the last update failed:
    /// CoolProp would answer from a half-set state).
    pub fn get(&self, output: Output) -> Result<f64, FluidError> {
        if self.last.is_none()
            && !matches!(
                output,
                Output::MolarMass
                    | Output::TTriple
                    | Output::TCritical
                    | Output::PCritical
                    | Output::TMin
                    | Output::RhoCritical
            )
        {
            return Err(self.output_error(output, "no state set".into()));
        }
        let lib = Library::get()?;
        let key = lib.outputs[output.slot()];
        let handle = self.handle;
        self.finite(output, |api, code, buf, len| unsafe {
            api.AbstractState_keyed_output(handle, key, code, buf, len)
        })
    }

    /// A number from CoolProp, its message on failure and an error if it
    /// is not finite, either way naming `output` and the state.
    fn finite(
        &self,
        output: Output,
        f: impl FnOnce(&CoolProp, *mut c_long, *mut c_char, c_long) -> f64,
    ) -> Result<f64, FluidError> {
        OUTPUTS.fetch_add(1, Ordering::Relaxed);
        let v = self
            .call(|api| checked(|code, buf, len| f(api, code, buf, len)))?
            .map_err(|m| self.output_error(output, m))?;
        if v.is_finite() {
            Ok(v)
        } else {
            Err(self.output_error(output, format!("{v}")))
        }
    }

    /// The partial derivative `(d of / d wrt)_constant` at the current state.
    pub fn partial(&self, of: Output, wrt: Output, constant: Output) -> Result<f64, FluidError> {
        if self.last.is_none() {
            return Err(self.output_error(of, "no state set".into()));
        }
        let lib = Library::get()?;
        let (o, w, c) = (
            lib.outputs[of.slot()],
            lib.outputs[wrt.slot()],
            lib.outputs[constant.slot()],
        );
        let handle = self.handle;
        self.finite(of, |api, code, buf, len| unsafe {
            api.AbstractState_first_partial_deriv(handle, o, w, c, code, buf, len)
        })
    }

    /// Every later update takes the gas phase (CoolProp's `phase_gas`)
    /// without determining it: a `(rho, T)` update is then the equation of
    /// state's value there, also inside the dome (the metastable vapour),
    /// and costs about 1.2 us where CoolProp's own phase determination
    /// near the saturation curve costs tens of microseconds. The caller
    /// judges the dome itself; [`Output::Phase`] then answers gas.
    pub fn impose_gas_phase(&mut self) -> Result<(), FluidError> {
        let handle = self.handle;
        self.call(|api| {
            checked(|code, buf, len| unsafe {
                api.AbstractState_specify_phase(handle, c"phase_gas".as_ptr(), code, buf, len)
            })
        })?
        .map_err(|message| FluidError::Fluid {
            fluid: self.fluid.clone(),
            backend: self.backend.clone(),
            message,
        })
    }

    /// Whether the current state is one phase (liquid, gas or
    /// supercritical): not two-phase, not the critical point.
    pub fn is_single_phase(&self) -> Result<bool, FluidError> {
        Ok(is_single_phase(self.get(Output::Phase)?))
    }
}

/// Whether `backend` is tabular (global tables: calls take the lock
/// exclusively).
fn is_tabular(backend: &str) -> bool {
    backend.contains('&') || backend.contains("BICUBIC") || backend.contains("TTSE")
}

/// Handles of dropped states, by fluid and backend, for the next state of
/// the same fluid: a new CoolProp state costs about 90 us (R404A, HEOS),
/// and a study makes several per case.
type Pool = Mutex<HashMap<(String, String), Vec<c_long>>>;

fn pool() -> &'static Pool {
    static POOL: OnceLock<Pool> = OnceLock::new();
    POOL.get_or_init(Default::default)
}

/// At most this many idle handles are kept per fluid and backend.
const POOLED: usize = 64;

fn pooled(fluid: &str, backend: &str) -> Option<c_long> {
    pool()
        .lock()
        .unwrap_or_else(|e| e.into_inner())
        .get_mut(&(fluid.to_string(), backend.to_string()))?
        .pop()
}

impl Drop for State {
    fn drop(&mut self) {
        {
            let mut pool = pool().lock().unwrap_or_else(|e| e.into_inner());
            let idle = pool
                .entry((self.fluid.clone(), self.backend.clone()))
                .or_default();
            if idle.len() < POOLED {
                idle.push(self.handle);
                return;
            }
        }
        if let Ok(lib) = Library::get() {
            let handle = self.handle;
            let api = lib.exclusive();
            // A failure to free leaves a handle behind; nothing to report.
            let _ =
                checked(|code, buf, len| unsafe { api.AbstractState_free(handle, code, buf, len) });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nitrogen_at_ambient_is_nearly_perfect() {
        let mut s = State::new("Nitrogen", "HEOS").expect("CoolProp loads");
        s.update(Input::PT, 101_325.0, 300.0).expect("a gas state");
        let rho = s.get(Output::Dmass).expect("density");
        let r_g = 8.314462618 / s.get(Output::MolarMass).expect("molar mass");
        // Z = P/(rho R T) of nitrogen at 1 atm and 300 K: 0.9998.
        let z = 101_325.0 / (rho * r_g * 300.0);
        assert!((z - 1.0).abs() < 1e-3, "Z = {z}");
        assert!(s.is_single_phase().expect("phase"));
    }

    #[test]
    fn an_unknown_fluid_is_named() {
        let e = State::new("R9999", "HEOS").expect_err("no such fluid");
        let text = e.to_string();
        assert!(text.contains("R9999") && text.contains("HEOS"), "{text}");
    }

    #[test]
    fn a_state_outside_the_range_is_an_error_with_its_inputs() {
        let mut s = State::new("R404A", "HEOS").expect("R404A");
        let e = s
            .update(Input::PT, -5.0, 300.0)
            .expect_err("negative pressure");
        let text = e.to_string();
        assert!(
            text.contains("R404A") && text.contains("P = -5 Pa"),
            "{text}"
        );
        // No state after a failed update: outputs refuse, naming that.
        let e = s.get(Output::T).expect_err("no state");
        assert!(e.to_string().contains("no state"), "{e}");
    }

    #[test]
    fn one_call_reads_what_five_calls_read() {
        let mut s = State::new("R404A", "HEOS").expect("R404A");
        let outs = [
            Output::P,
            Output::Hmass,
            Output::Cvmass,
            Output::Cpmass,
            Output::Phase,
        ];
        let v = s
            .update_and_get(Input::DmassT, 9.9, 253.0, outs)
            .expect("a gas state");
        s.update(Input::DmassT, 9.9, 253.0).expect("a gas state");
        for (o, x) in outs.iter().zip(v) {
            assert_eq!(x, s.get(*o).expect("output"), "{o:?}");
        }
        // The state stays set for further outputs.
        assert!(s.get(Output::Smass).is_ok());
        let e = s
            .update_and_get(Input::PT, -5.0, 300.0, outs)
            .expect_err("negative pressure");
        assert!(e.to_string().contains("P = -5 Pa"), "{e}");
        assert!(s.get(Output::T).is_err());
    }

    #[test]
    fn an_imposed_gas_phase_gives_the_equation_of_states_value() {
        let mut free = State::new("R404A", "HEOS").expect("R404A");
        let mut gas = State::new("R404A", "HEOS").expect("R404A");
        gas.impose_gas_phase().expect("phase_gas");
        // A superheated state: the same numbers either way.
        for s in [&mut free, &mut gas] {
            s.update(Input::DmassT, 9.9, 253.0).expect("gas");
        }
        for o in [Output::P, Output::Hmass, Output::Smass, Output::Cvmass] {
            assert_eq!(free.get(o).expect("o"), gas.get(o).expect("o"), "{o:?}");
        }
        // Just inside the dome: CoolProp's own phase says two-phase, the
        // imposed one gives the metastable vapour, a little above the
        // saturation pressure.
        free.update(Input::QT, 1.0, 240.0).expect("saturation");
        let (rho_v, p_sat) = (
            free.get(Output::Dmass).expect("rho"),
            free.get(Output::P).expect("p"),
        );
        free.update(Input::DmassT, rho_v * 1.1, 240.0)
            .expect("two-phase");
        assert!(!free.is_single_phase().expect("phase"));
        gas.update(Input::DmassT, rho_v * 1.1, 240.0)
            .expect("metastable");
        assert!(gas.is_single_phase().expect("phase"));
        let p = gas.get(Output::P).expect("p");
        assert!(p > p_sat && p < 1.1 * p_sat, "{p} against {p_sat}");
    }

    #[test]
    fn a_pooled_handle_comes_back_without_its_imposed_phase() {
        let mut free = State::new("R134a", "HEOS").expect("R134a");
        free.update(Input::QT, 1.0, 263.0).expect("saturation");
        let rho_v = free.get(Output::Dmass).expect("density");
        for _ in 0..3 {
            let mut gas = State::new("R134a", "HEOS").expect("R134a");
            gas.impose_gas_phase().expect("phase_gas");
        }
        // However many handles went back to the pool with the gas phase
        // imposed, a new state determines its phase again.
        let mut s = State::new("R134a", "HEOS").expect("R134a");
        s.update(Input::DmassT, rho_v * 1.5, 263.0)
            .expect("two-phase");
        assert!(!s.is_single_phase().expect("phase"));
    }

    #[test]
    fn the_two_phase_region_is_seen() {
        let mut s = State::new("R134a", "HEOS").expect("R134a");
        s.update(Input::QT, 0.5, 263.0).expect("saturation");
        assert!(!s.is_single_phase().expect("phase"));
        let rho = s.get(Output::Dmass).expect("density");
        s.update(Input::DmassT, rho, 263.0)
            .expect("the same state by (rho, T)");
        assert!(!s.is_single_phase().expect("phase"));
    }

    #[test]
    fn states_on_several_threads_answer_as_one_thread_does() {
        let rho = |i: usize| 5.0 + 0.01 * i as f64;
        let mut serial = State::new("R404A", "HEOS").expect("R404A");
        let expected: Vec<f64> = (0..400)
            .map(|i| {
                serial.update(Input::DmassT, rho(i), 260.0).expect("gas");
                serial.get(Output::P).expect("P")
            })
            .collect();
        let threads: Vec<_> = (0..4)
            .map(|part| {
                std::thread::spawn(move || {
                    let mut s = State::new("R404A", "HEOS").expect("R404A");
                    (part..400)
                        .step_by(4)
                        .map(|i| {
                            s.update(Input::DmassT, rho(i), 260.0).expect("gas");
                            (i, s.get(Output::P).expect("P"))
                        })
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        for t in threads {
            for (i, p) in t.join().expect("no panic") {
                assert_eq!(p, expected[i], "state {i}");
            }
        }
    }
}
