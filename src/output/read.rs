//! Reading images back for comparisons: EXR (linear, as written) and PNG (sRGB-decoded to
//! linear, 8 or 16 bit, through the `image` crate).

use std::path::Path;

use super::LinearImage;
use crate::colour::srgb::decode;
use crate::error::{Error, InputError, Location};

/// Read an `.exr` or `.png` image as linear sRGB (an EXR in other primaries is converted).
pub fn read_linear(path: &Path) -> Result<LinearImage, Error> {
    if !path.exists() {
        return Err(Error::Input(InputError::new(Location::path(path), "no such file")));
    }
    crate::limits::check_input(path)?;
    match super::Format::from_path(path)? {
        super::Format::Exr => {
            // values in other primaries (the `chromaticities` attribute) become linear sRGB
            let mut img = super::exr_out::read(path)?;
            if let Some(c) = super::chromaticities::read_exr_chromaticities(path)? {
                super::chromaticities::convert_to_srgb(&mut img, &c);
            }
            Ok(img)
        }
        super::Format::Png => {
            let img = image::open(path)
                .map_err(|e| {
                    Error::Input(InputError::new(Location::path(path), format!("cannot read PNG: {e}")))
                })?
                .into_rgb32f();
            let (w, h) = (img.width() as usize, img.height() as usize);
            let rgb = img.pixels().map(|p| [0, 1, 2].map(|c| decode(p.0[c] as f64) as f32)).collect();
            Ok(LinearImage { width: w, height: h, rgb, ..Default::default() })
        }
    }
}
