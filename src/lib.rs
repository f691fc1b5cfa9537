//! prism: a spectral local-illumination renderer.
//!
//! Rooms (see `docs/architecture.md`):
//! * [`spectrum`]: spectra, the wavelengths a ray carries, integration rules (no geometry);
//! * [`colour`]: CIE observers, XYZ, RGB spaces, CIELAB, CIEDE2000;
//! * [`brdf`]: one file per reflectance model behind one interface, with declared spectral terms;
//! * [`geometry`]: rays, transforms, shapes, meshes, the BVH and shadow queries (no spectra);
//! * [`scene`]: the scene model and its readers; [`render`]: the direct-lighting renderer;
//! * [`output`]: EXR and PNG writers (atomic); [`report`]: figures (a tiny SVG plotter);
//! * [`error`]: input errors with file/line/column and their exit codes.

pub mod brdf;
pub mod colour;
pub mod error;
pub mod geometry;
pub mod output;
pub mod plan;
pub mod render;
pub mod report;
pub mod scene;
pub mod spectrum;
pub mod stability;

pub use error::{Error, InputError, Location, Result};
