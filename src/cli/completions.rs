//! `prism completions SHELL` (clap_complete) and `prism man [--out DIR]` (clap_mangen): shell
//! completion scripts and the man pages, generated from the same command definition the parser
//! uses, so they cannot drift from it.

use std::path::PathBuf;

use clap::{Args, CommandFactory};
use clap_complete::Shell;

use prism::error::{Error, InputError};

#[derive(Args, Debug)]
pub struct CompletionsArgs {
    /// The shell: bash, zsh, fish, elvish or powershell.
    #[arg(value_enum)]
    pub shell: Shell,
}

#[derive(Args, Debug)]
pub struct ManArgs {
    /// Write prism.1 and one prism-SUBCOMMAND.1 per subcommand into this directory (it must
    /// exist) instead of printing prism.1.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
}

pub fn completions(a: CompletionsArgs) -> Result<(), Error> {
    let mut cmd = super::Cli::command();
    let mut buf = Vec::new();
    clap_complete::generate(a.shell, &mut cmd, "prism", &mut buf);
    super::out(&String::from_utf8_lossy(&buf));
    Ok(())
}

pub fn man(a: ManArgs) -> Result<(), Error> {
    let cmd = super::Cli::command();
    match a.out {
        None => {
            let mut buf = Vec::new();
            clap_mangen::Man::new(cmd).render(&mut buf).map_err(|e| Error::Internal(e.to_string()))?;
            super::out(&String::from_utf8_lossy(&buf));
        }
        Some(dir) => {
            if !dir.is_dir() {
                return Err(Error::Input(
                    InputError::msg(format!("directory `{}` does not exist", dir.display())).in_file("--out"),
                ));
            }
            clap_mangen::generate_to(cmd, &dir).map_err(|e| Error::write(&dir, e))?;
        }
    }
    Ok(())
}
