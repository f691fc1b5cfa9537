//! Colorimetry on top of the CIE observers of [`crate::spectrum::observer`]: spectrum → XYZ
//! scales, XYZ → RGB spaces, CIELAB and CIEDE2000.
//! Runs in f64 (conventions §1). Knows nothing of geometry or BRDFs.

pub mod delta_e;
pub mod image;
pub mod lab;
pub mod rgb_spaces;
pub mod srgb;
pub mod xyz;

pub use crate::spectrum::observer::{Cmf, Observer, Xyz};

/// Linear RGB in a named space (linear sRGB unless a function says otherwise), as opposed to
/// [`Xyz`]. A name, not a new type (like [`Xyz`], which the film and the estimators carry as a
/// `DVec3`): its values meet exposure, clamping and the rgb modes' arithmetic as plain vectors.
pub type LinearRgb = glam::DVec3;
pub use delta_e::delta_e_2000;
pub use image::{DeltaEStats, RgbImageView, image_delta_e, pixel_delta_e};
pub use lab::{Lab, xyz_to_lab, xyz_to_lab_d65};
pub use rgb_spaces::{Cat, RgbSpace};
pub use xyz::{emissive_xyz, radiance_to_xyz, reflectance_xyz, xyz_to_xy};
