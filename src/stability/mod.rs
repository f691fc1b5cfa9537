//! `prism stability`: a sweep of every registered BRDF, the Fresnel functions and the point
//! light's irradiance over their whole parameter domain and the extreme directions
//! (docs/stability.md).
//!
//! * [`grid`]: the rows (one per model variant or function), their parameter axes, the
//!   direction and wavelength sets, and the enumeration of parameter sets for a point budget;
//! * [`reference`](mod@reference): f64 formulas, written independently of the models, for the error column;
//! * [`sweep`]: the driver (rayon over parameter sets) and the per-row statistics;
//! * [`report`]: the table, `stability.csv` and `index.html`.

pub mod functions;
pub mod grid;
pub mod reference;
pub mod report;
pub mod sweep;

pub use sweep::{RowStats, run};

/// Unit roundoff of f32, 2⁻²⁴: the scale of the condition estimate.
pub const U32: f64 = 5.960_464_477_539_063e-8;
