//! Where `render` and `plan` read a scene from: a file (its extension names the format) or,
//! for `-`, standard input (format from `--format toml|xml`, else sniffed: a first
//! non-blank character `<` is Mitsuba XML, anything else TOML). Files a scene read from stdin
//! names (meshes, spectra, `<include>`s) are resolved relative to the current directory.
//! `-D NAME=VALUE` parameters apply to Mitsuba scenes; a name given twice is an error.

use std::io::Read;
use std::path::{Path, PathBuf};

use clap::{Args, ValueEnum};

use prism::error::{Error, InputError};
use prism::scene::{self, Scene, mitsuba};

/// A scene format, for `--format`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum SceneFormat {
    /// prism's TOML scene format (docs/scene-format.md).
    Toml,
    /// Mitsuba 3 XML (docs/mitsuba.md).
    Xml,
}

/// The scene arguments `render` and `plan` share.
#[derive(Args, Debug)]
pub struct SceneArgs {
    /// Scene file: prism TOML (.toml) or Mitsuba 3 XML (.xml); `-` reads the scene from
    /// standard input (files it names are then relative to the current directory).
    pub scene: PathBuf,
    /// Format of a scene read from standard input (default: sniffed, `<` first means XML).
    #[arg(long, value_enum)]
    pub format: Option<SceneFormat>,
    /// Mitsuba scene parameter: replaces $NAME in an .xml scene, e.g. -D spp=16. Repeatable,
    /// once per name.
    #[arg(short = 'D', value_name = "NAME=VALUE")]
    pub define: Vec<String>,
}

impl SceneArgs {
    /// Is the scene read from standard input?
    pub fn is_stdin(&self) -> bool {
        self.scene.as_os_str() == "-"
    }

    /// The scene's name in messages and metadata.
    pub fn display(&self) -> String {
        if self.is_stdin() { "<stdin>".to_string() } else { self.scene.display().to_string() }
    }

    /// Read the scene and the reader's notes.
    pub fn load(&self) -> Result<(Scene, mitsuba::Notes), Error> {
        let defines = parse_defines(&self.define)?;
        if !self.is_stdin() {
            if self.format.is_some() {
                return Err(bad(
                    "--format",
                    "--format applies to a scene read from standard input (`-`); a file's extension names its format",
                ));
            }
            return mitsuba::load_any(&self.scene, &self.define);
        }
        let mut text = String::new();
        std::io::stdin().read_to_string(&mut text).map_err(|e| Error::read(Path::new("<stdin>"), e))?;
        let cwd = std::env::current_dir().map_err(|e| Error::read(Path::new("."), e))?;
        let format = self.format.unwrap_or_else(|| sniff(&text));
        match format {
            SceneFormat::Toml => {
                if let Some(d) = self.define.first() {
                    return Err(bad(&format!("-D {d}"), "parameters apply to Mitsuba .xml scenes only"));
                }
                let sc = scene::toml_format::parse("<stdin>", &text, &cwd).map_err(Error::Input)?;
                Ok((sc, Vec::new()))
            }
            SceneFormat::Xml => {
                let l = mitsuba::parse("<stdin>", &text, &cwd, &defines).map_err(Error::Input)?;
                Ok((l.scene, l.notes))
            }
        }
    }
}

/// XML if the first non-blank character is `<`, TOML otherwise.
pub fn sniff(text: &str) -> SceneFormat {
    if text.trim_start().starts_with('<') { SceneFormat::Xml } else { SceneFormat::Toml }
}

/// Parse `-D NAME=VALUE` arguments; a NAME given twice is an error (not first- or last-wins).
pub fn parse_defines(defines: &[String]) -> Result<Vec<(String, String)>, Error> {
    let mut out: Vec<(String, String)> = Vec::new();
    for d in defines {
        let (k, v) = mitsuba::parse_define(d)?;
        if let Some((_, first)) = out.iter().find(|(n, _)| *n == k) {
            return Err(Error::Input(
                InputError::msg(format!("parameter `{k}` is given twice ({k}={first} and {k}={v})"))
                    .in_file(format!("-D {d}"))
                    .with_hint("give each -D name once"),
            ));
        }
        out.push((k, v));
    }
    Ok(out)
}

fn bad(flag: &str, msg: &str) -> Error {
    Error::Input(InputError::msg(msg).in_file(flag))
}
