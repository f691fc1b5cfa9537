//! `-o -`: the render's image on standard output, in the format `--format-out` names.

use std::path::Path;

use prism::error::{Error, InputError};
use prism::output::{self, Format, WriteOptions};

/// An image format for `--format-out`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum OutFormat {
    /// sRGB-encoded PNG.
    Png,
    /// Linear OpenEXR.
    Exr,
}

/// The output format: from --format-out for `-o -`, else from the extension.
pub fn out_format(output: &Path, format_out: Option<OutFormat>) -> Result<Format, Error> {
    let to_stdout = output.as_os_str() == "-";
    match (to_stdout, format_out) {
        (true, Some(OutFormat::Png)) => Ok(Format::Png),
        (true, Some(OutFormat::Exr)) => Ok(Format::Exr),
        (true, None) => {
            Err(bad("--output", "writing to standard output (`-o -`) needs --format-out png|exr".into()))
        }
        (false, Some(_)) => Err(bad(
            "--format-out",
            "--format-out applies to `-o -`; a file's extension names its format".into(),
        )),
        (false, None) => Format::from_path(output).map_err(|e| Error::Input(e.in_file("--output"))),
    }
}

/// Write the image to standard output: through a temporary file (the writers take a path, and
/// a failed write must not leave half an image on the pipe), then copied in one piece.
pub fn write_stdout(
    img: &output::LinearImage,
    format: Format,
    opts: &WriteOptions,
) -> Result<output::WriteReport, Error> {
    let ext = if format == Format::Png { "png" } else { "exr" };
    let tmp = std::env::temp_dir().join(format!("prism-stdout-{}.{ext}", std::process::id()));
    let rep = output::write(img, &tmp, opts);
    let bytes = rep.as_ref().ok().map(|_| std::fs::read(&tmp));
    let _ = std::fs::remove_file(&tmp);
    let bytes = bytes.transpose().map_err(|e| Error::read(&tmp, e))?;
    let rep = rep?;
    use std::io::Write;
    let mut o = std::io::stdout().lock();
    o.write_all(&bytes.unwrap_or_default())
        .and_then(|_| o.flush())
        .map_err(|e| Error::write(Path::new("<stdout>"), e))?;
    Ok(rep)
}

fn bad(flag: &str, msg: String) -> Error {
    Error::Input(InputError::msg(msg).in_file(flag))
}
