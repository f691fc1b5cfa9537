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
    /// Also say what a spectral EXR of these bins precomputes per bin, and its memory.
    #[command(flatten)]
    pub spectral_exr: super::spectral_exr::SpectralExrArgs,
}

pub fn run(a: PlanArgs) -> Result<(), Error> {
    let (mut sc, _notes) = a.input.load()?;
    if let Some(m) = &a.spectral {
        sc.settings.spectral = SpectralMode::parse(m).map_err(|e| Error::Input(e.in_file("--spectral")))?;
    }
    let bins = a.spectral_exr.grid()?;
    let plan = Plan::build(&sc)?;
    if let Some(g) = &bins {
        prism::render::spectral_film::check(&sc, g)?;
    }
    if a.json {
        let mut v = print::to_json(&plan, true);
        if let Some(g) = &bins {
            let lines: Vec<String> =
                prism::plan::bins::describe(&plan, &sc, g).lines().map(|l| l.trim().to_string()).collect();
            v["spectral_exr"] = serde_json::json!(lines);
        }
        super::out(&format!("{}\n", serde_json::to_string_pretty(&v).expect("json")));
    } else {
        super::out(&print::to_text(&plan));
        if let Some(g) = &bins {
            super::out(&prism::plan::bins::describe(&plan, &sc, g));
        }
    }
    Ok(())
}
