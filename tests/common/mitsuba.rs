//! Helpers of the Mitsuba-reader tests: a scene around a snippet, and loading it.
#![allow(dead_code)]

use std::path::Path;

use prism::scene::mitsuba::{self, Loaded};

pub const DIR: &str = "tests/fixtures/mitsuba";

/// A scene around `body`: a small perspective sensor and the direct integrator.
pub fn wrap(body: &str) -> String {
    format!(
        r#"<scene version="3.0.0">
    <integrator type="direct"/>
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film>
    </sensor>
{body}
</scene>"#
    )
}

pub fn load(text: &str) -> Result<Loaded, prism::InputError> {
    mitsuba::parse("t.xml", text, Path::new(DIR), &[])
}

pub fn load_ok(text: &str) -> Loaded {
    load(text).unwrap_or_else(|e| panic!("{e}\n{text}"))
}

/// The error message for `text` (which must fail).
pub fn error(text: &str) -> String {
    match load(text) {
        Ok(_) => panic!("expected an error for\n{text}"),
        Err(e) => e.to_string(),
    }
}
