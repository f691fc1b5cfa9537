#![warn(missing_docs)]
//! prism: a spectral local-illumination renderer.
//!
//! Rooms (see `docs/architecture.md`):
//! * [`spectrum`]: spectra, the wavelengths a ray carries, integration rules (no geometry);
//! * [`colour`]: CIE observers, XYZ, RGB spaces, CIELAB, CIEDE2000;
//! * [`brdf`]: one file per reflectance model behind one interface, with declared spectral terms;
//! * [`geometry`]: rays, transforms, shapes, meshes, the BVH and shadow queries (no spectra);
//! * [`scene`]: the scene model and its readers; [`render`]: the direct-lighting renderer;
//! * [`output`]: EXR and PNG writers (atomic); [`report`]: figures (a tiny SVG plotter);
//! * [`error`]: input errors with file/line/column and their exit codes; [`limits`]: bounded
//!   reads of every input file (`docs/limits.md`); [`simd`]: which instructions the lane
//!   kernels use (the same bits either way).

pub mod brdf;
pub mod colour;
pub mod error;
pub mod geometry;
pub mod limits;
pub mod output;
pub mod plan;
pub mod render;
pub mod report;
pub mod scene;
pub mod simd;
pub mod spectrum;
pub mod stability;
pub mod texture;

pub use error::{Error, InputError, Location, Result};

/// The README's Rust examples, run as doc tests so they cannot drift from the API.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
