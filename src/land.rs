use clap::Args;
use stiction_solver::{ElementOrder, FilmParams, FilmSettings, Seat};

use crate::CliError;

/// The land's radii, the oil and its meniscus: shared by `film`, `squeeze`
/// (through [`LandArgs`]) and `film2d`.
#[derive(Debug, Args)]
pub struct LandGeometryArgs {
    /// Port radius R_i, m.
    #[arg(long, default_value_t = 7e-3, allow_hyphen_values = true)]
    ri: f64,
    /// Land ratio X = R_o/R_i (> 1).
    #[arg(
        long,
        default_value_t = 1.2,
        conflicts_with = "ro",
        allow_hyphen_values = true
    )]
    x: f64,
    /// Outer land radius R_o, m (instead of --x).
    #[arg(long, allow_hyphen_values = true)]
    ro: Option<f64>,
    /// Dynamic viscosity mu, Pa s.
    #[arg(long, default_value_t = 0.38, allow_hyphen_values = true)]
    viscosity: f64,
    /// Surface tension sigma, N/m.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    sigma: f64,
    /// Contact angle beta, degrees.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    beta: f64,
    /// Apply the meniscus jump at the port edge too.
    #[arg(long)]
    pub inner_meniscus: bool,
}

impl LandGeometryArgs {
    /// Port radius R_i, m.
    pub fn r_inner(&self) -> f64 {
        self.ri
    }

    /// Rim radius: --ro, or X R_i.
    pub fn r_outer(&self) -> f64 {
        self.ro.unwrap_or(self.x * self.ri)
    }

    pub fn viscosity(&self) -> f64 {
        self.viscosity
    }

    pub fn sigma(&self) -> f64 {
        self.sigma
    }

    pub fn beta(&self) -> f64 {
        self.beta
    }
}

/// The seat land, the oil and the 1-D mesh: shared by `film` and `squeeze`.
#[derive(Debug, Args)]
pub struct LandArgs {
    #[command(flatten)]
    geometry: LandGeometryArgs,
    /// Number of elements N (>= 2).
    #[arg(long, default_value_t = 200)]
    nodes: usize,
    /// Grading ratio G >= 1 (largest/smallest element, refined toward both rims).
    #[arg(long, default_value_t = 1.0, allow_hyphen_values = true)]
    grading: f64,
    /// Element order: p1 (linear) or p2 (quadratic, statically condensed).
    #[arg(long, default_value = "p1")]
    order: String,
    /// Seat profile: flat, cone:DEG or groove:R1:R2:DEPTH (metres).
    #[arg(long, default_value = "flat")]
    seat: String,
}

impl LandArgs {
    /// The film parameters and discretisation settings the flags describe.
    pub fn film(&self) -> Result<(FilmParams, FilmSettings), CliError> {
        let seat: Seat = self.seat.parse()?;
        let g = &self.geometry;
        let params = FilmParams::new(g.ri, g.r_outer(), g.viscosity)
            .seat(seat)
            .meniscus(g.sigma, g.beta)
            .inner_meniscus(g.inner_meniscus);
        let order: ElementOrder = self.order.parse().map_err(CliError::Input)?;
        let settings = FilmSettings::default()
            .elements(self.nodes)
            .grading(self.grading)
            .order(order);
        Ok((params, settings))
    }
}
