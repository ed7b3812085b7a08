//! The names CoolProp is asked in: the input pairs of a state update, the
//! keyed outputs, and which of its phase indices count as one phase. The
//! library resolves them to CoolProp's indices once; a state uses them.

/// The input pairs used here (SI: kg/m^3, K, Pa, J/kg, J/(kg K)).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Input {
    /// Density and temperature: the Helmholtz energy's own variables, no
    /// iteration.
    DmassT,
    PT,
    DmassSmass,
    PSmass,
    DmassUmass,
    /// Saturation at a temperature, quality 0..1.
    QT,
    /// Saturation at a pressure, `(P, Q)`: the dew point at `Q = 1`.
    PQ,
}

impl Input {
    pub(crate) const ALL: [Input; 7] = [
        Input::DmassT,
        Input::PT,
        Input::DmassSmass,
        Input::PSmass,
        Input::DmassUmass,
        Input::QT,
        Input::PQ,
    ];

    pub(crate) fn coolprop_name(self) -> &'static str {
        match self {
            Input::DmassT => "DmassT_INPUTS",
            Input::PT => "PT_INPUTS",
            Input::DmassSmass => "DmassSmass_INPUTS",
            Input::PSmass => "PSmass_INPUTS",
            Input::DmassUmass => "DmassUmass_INPUTS",
            Input::QT => "QT_INPUTS",
            Input::PQ => "PQ_INPUTS",
        }
    }

    /// The pair with values, for messages: "rho = 9.1 kg/m^3, T = 253 K".
    pub(crate) fn describe(self, a: f64, b: f64) -> String {
        let (na, ua, nb, ub) = match self {
            Input::DmassT => ("rho", "kg/m^3", "T", "K"),
            Input::PT => ("P", "Pa", "T", "K"),
            Input::DmassSmass => ("rho", "kg/m^3", "s", "J/(kg K)"),
            Input::PSmass => ("P", "Pa", "s", "J/(kg K)"),
            Input::DmassUmass => ("rho", "kg/m^3", "u", "J/kg"),
            Input::QT => ("quality", "", "T", "K"),
            Input::PQ => ("P", "Pa", "quality", ""),
        };
        format!("{na} = {a} {ua}, {nb} = {b} {ub}")
            .replace("  ", " ")
            .replace(" ,", ",")
    }

    /// Where the pair's values sit among [`Input::ALL`].
    pub(crate) fn slot(self) -> usize {
        Input::ALL.iter().position(|&i| i == self).expect("listed")
    }
}

/// The outputs used here, SI units.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Output {
    /// Pa.
    P,
    /// K.
    T,
    /// kg/m^3.
    Dmass,
    /// J/kg.
    Umass,
    Hmass,
    /// J/(kg K).
    Smass,
    Cpmass,
    Cvmass,
    /// kg/mol.
    MolarMass,
    /// m/s.
    SpeedOfSound,
    /// Pa s.
    Viscosity,
    /// CoolProp's phase index (see [`State::is_single_phase`]).
    Phase,
    /// K and Pa: the fluid's triple and critical points.
    TTriple,
    TCritical,
    PCritical,
    /// K: the lowest temperature of the fluid's equation of state.
    TMin,
    /// kg/m^3: the critical density.
    RhoCritical,
}

impl Output {
    pub(crate) const ALL: [Output; 17] = [
        Output::P,
        Output::T,
        Output::Dmass,
        Output::Umass,
        Output::Hmass,
        Output::Smass,
        Output::Cpmass,
        Output::Cvmass,
        Output::MolarMass,
        Output::SpeedOfSound,
        Output::Viscosity,
        Output::Phase,
        Output::TTriple,
        Output::TCritical,
        Output::PCritical,
        Output::TMin,
        Output::RhoCritical,
    ];

    pub(crate) fn coolprop_name(self) -> &'static str {
        match self {
            Output::P => "P",
            Output::T => "T",
            Output::Dmass => "Dmass",
            Output::Umass => "Umass",
            Output::Hmass => "Hmass",
            Output::Smass => "Smass",
            Output::Cpmass => "Cpmass",
            Output::Cvmass => "Cvmass",
            Output::MolarMass => "molar_mass",
            Output::SpeedOfSound => "speed_of_sound",
            Output::Viscosity => "viscosity",
            Output::Phase => "Phase",
            Output::TTriple => "T_triple",
            Output::TCritical => "T_critical",
            Output::PCritical => "p_critical",
            Output::TMin => "Tmin",
            Output::RhoCritical => "rhomass_critical",
        }
    }

    pub(crate) fn slot(self) -> usize {
        Output::ALL.iter().position(|&o| o == self).expect("listed")
    }
}

/// CoolProp's phase indices (`phases` in its DataStructures.h) that count
/// as one phase: liquid, supercritical (three kinds) and gas; two-phase,
/// the critical point itself and unknown do not.
const SINGLE_PHASES: [f64; 5] = [0.0, 1.0, 2.0, 3.0, 5.0];

/// Whether CoolProp's phase index `phase` (the output [`Output::Phase`])
/// is one phase (liquid, gas or supercritical).
pub fn is_single_phase(phase: f64) -> bool {
    SINGLE_PHASES.contains(&phase)
}
