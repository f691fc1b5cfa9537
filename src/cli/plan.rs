//! `prism plan SCENE [--json] [--spectral MODE] [-D NAME=VALUE]`: what a render of SCENE will evaluate per
//! wavelength, what it factors out and what it leaves out, with the plan's hash.

use clap::Args;

use prism::error::Error;
use prism::plan::{Plan, print};
use prism::scene::SpectralMode;

#[derive(Args, Debug)]
pub struct PlanArgs {
    #[command(flatten)]
    pub input: super::scene_input::SceneArgs,
    /// Plan for this spectral mode instead of the scene's.
    #[arg(long)]
    pub spectral: Option<String>,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

pub fn run(a: PlanArgs) -> Result<(), Error> {
    let (mut sc, _notes) = a.input.load()?;
    if let Some(m) = &a.spectral {
        sc.settings.spectral = SpectralMode::parse(m).map_err(|e| Error::Input(e.in_file("--spectral")))?;
    }
    let plan = Plan::build(&sc);
    if a.json {
        super::out(&format!(
            "{}\n",
            serde_json::to_string_pretty(&print::to_json(&plan, true)).expect("json")
        ));
    } else {
        super::out(&print::to_text(&plan));
    }
    Ok(())
}
