//! The native library: loaded once per process, with CoolProp's indices of
//! the parameters and input pairs stiction uses, behind one lock.

use std::ffi::CString;
use std::os::raw::c_long;
use std::sync::{OnceLock, RwLock, RwLockReadGuard, RwLockWriteGuard};

use coolprop_sys::bindings::CoolProp;

use crate::error::FluidError;
use crate::keys::{Input, Output};

/// The library and the indices CoolProp gives its names.
pub(crate) struct Library {
    api: RwLock<CoolProp>,
    pub(crate) inputs: Vec<c_long>,
    pub(crate) outputs: Vec<c_long>,
}

static LIBRARY: OnceLock<Result<Library, FluidError>> = OnceLock::new();

/// The path the library is loaded from: `STICTION_COOLPROP_LIBRARY` if set,
/// else the copy built for this platform (on Linux x86-64 the one
/// `build.rs` made loadable on older glibc), else coolprop-sys's.
pub fn library_path() -> String {
    if let Some(p) = std::env::var_os("STICTION_COOLPROP_LIBRARY") {
        return p.to_string_lossy().into_owned();
    }
    #[cfg(patched_coolprop)]
    {
        env!("STICTION_COOLPROP_PATCHED").to_string()
    }
    #[cfg(not(patched_coolprop))]
    {
        coolprop_sys::COOLPROP_PATH.to_string()
    }
}

impl Library {
    /// The process's library, loaded at the first call.
    pub(crate) fn get() -> Result<&'static Library, FluidError> {
        LIBRARY
            .get_or_init(Library::load)
            .as_ref()
            .map_err(Clone::clone)
    }

    fn load() -> Result<Library, FluidError> {
        let path = library_path();
        let load_error = |reason: String| FluidError::Load {
            path: path.clone(),
            reason,
        };
        // SAFETY: the path names CoolProp's shared library; loading it runs
        // its static initialisers, nothing else.
        let api = unsafe { CoolProp::new(&path) }.map_err(|e| load_error(e.to_string()))?;
        let index = |name: &str, pair: bool| -> Result<c_long, FluidError> {
            let c = CString::new(name).expect("no NUL in a parameter name");
            // SAFETY: a NUL-terminated name; CoolProp returns -1 if unknown.
            let i = unsafe {
                if pair {
                    api.get_input_pair_index(c.as_ptr())
                } else {
                    api.get_param_index(c.as_ptr())
                }
            };
            if i < 0 {
                Err(load_error(format!("it does not know {name:?}")))
            } else {
                Ok(i)
            }
        };
        let inputs = Input::ALL
            .iter()
            .map(|i| index(i.coolprop_name(), true))
            .collect::<Result<_, _>>()?;
        let outputs = Output::ALL
            .iter()
            .map(|o| index(o.coolprop_name(), false))
            .collect::<Result<_, _>>()?;
        Ok(Library {
            api: RwLock::new(api),
            inputs,
            outputs,
        })
    }

    /// Shared access: calls on independent states of a backend that allows
    /// them concurrently (the Helmholtz one).
    pub(crate) fn shared(&self) -> RwLockReadGuard<'_, CoolProp> {
        self.api.read().unwrap_or_else(|e| e.into_inner())
    }

    /// Exclusive access: state construction and tabular backends, whose
    /// tables are global.
    pub(crate) fn exclusive(&self) -> RwLockWriteGuard<'_, CoolProp> {
        self.api.write().unwrap_or_else(|e| e.into_inner())
    }
}
