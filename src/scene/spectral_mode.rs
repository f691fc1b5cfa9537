//! The spectral modes: how wavelength is integrated for each pixel sample. A mode's name, its
//! parser, its one-line description and the kind of λ integration it does live here, so the
//! plan and its printout ask the mode instead of matching on it (docs/architecture.md, "What a
//! change touches"). So do a fixed-node mode's rule ([`SpectralMode::node_rule`]) and a Monte
//! Carlo mode's strategy ([`SpectralMode::monte_carlo`]), which the per-wavelength estimator,
//! its ambient term, environment maps and the spectral EXR all build from: a new mode of either
//! kind is this file (plus, for a new way of drawing wavelengths, its `McStrategy` in
//! `spectrum::sampling`).

use crate::error::InputError;
use crate::spectrum::observer::Observer;
use crate::spectrum::quadrature::QuadratureRule;
use crate::spectrum::{McStrategy, Spectrum};

/// How wavelength is integrated for each pixel sample.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SpectralMode {
    /// The render plan decides per term (docs/architecture.md, "The plan"); the default.
    Auto,
    /// Deterministic grid every `step` nm (1, 2, 5, 10, 20); `grid:1` is the exact target.
    Grid {
        /// Grid spacing in nm.
        step: u32,
    },
    /// Monte Carlo: a uniform hero wavelength and N−1 equally spaced rotations, the hero
    /// stratified across the pixel's samples (Wilkie et al. 2014).
    Hero {
        /// Wavelengths per sample.
        n: u32,
    },
    /// Monte Carlo with pbrt-v4 / Mitsuba 3's visible-wavelength pdf (Radziszewski et al. 2009).
    Visible {
        /// Wavelengths per sample.
        n: u32,
    },
    /// K-node quadrature against CMF × light SPD for every term.
    Quadrature {
        /// Nodes per light shape.
        k: u32,
    },
    /// Three-lane RGB rendering in Mitsuba 3 `scalar_rgb` conventions (for comparison only).
    Rgb {
        /// `rgb:point`: every spectrum sampled at 650/550/450 nm instead of reduced.
        point_samples: bool,
    },
}

impl SpectralMode {
    /// Parse `auto`, `grid:Δ`, `hero:N`, `visible:N`, `quadrature:K`, `rgb`, `rgb:point`.
    pub fn parse(s: &str) -> Result<Self, InputError> {
        let (name, arg) = match s.split_once(':') {
            Some((n, a)) => (n, Some(a)),
            None => (s, None),
        };
        let num = |what: &str, lo: u32, hi: u32| -> Result<u32, InputError> {
            let a = arg.ok_or_else(|| {
                InputError::msg(format!("spectral mode `{name}` needs {what}"))
                    .with_hint(format!("e.g. `{name}:{lo}`"))
            })?;
            match a.parse::<u32>() {
                Ok(v) if (lo..=hi).contains(&v) => Ok(v),
                _ => Err(InputError::msg(format!("`{a}` is not a valid {what} for `{name}`"))
                    .with_hint(format!("use a whole number in {lo}..={hi}"))),
            }
        };
        match name {
            "auto" if arg.is_none() => Ok(SpectralMode::Auto),
            "grid" => {
                let step = num("step in nm", 1, 20)?;
                if ![1, 2, 5, 10, 20].contains(&step) {
                    return Err(InputError::msg(format!("grid step {step} nm is not supported"))
                        .with_hint("use grid:1, grid:2, grid:5, grid:10 or grid:20"));
                }
                Ok(SpectralMode::Grid { step })
            }
            "hero" => Ok(SpectralMode::Hero { n: num("wavelength count", 1, 64)? }),
            "visible" => Ok(SpectralMode::Visible { n: num("wavelength count", 1, 64)? }),
            "quadrature" => Ok(SpectralMode::Quadrature { k: num("node count", 1, 64)? }),
            "rgb" => match arg {
                None => Ok(SpectralMode::Rgb { point_samples: false }),
                Some("point") => Ok(SpectralMode::Rgb { point_samples: true }),
                Some(a) => Err(InputError::msg(format!("unknown rgb variant `{a}`"))
                    .with_hint("use `rgb` or `rgb:point`")),
            },
            _ => Err(InputError::msg(format!("unknown spectral mode `{s}`"))
                .with_hint("use auto, grid:Δλ, hero:N, visible:N, quadrature:K, rgb or rgb:point")),
        }
    }

    /// What kind of λ integration the mode does (what the plan and its printout read).
    pub fn integration(&self) -> Integration {
        match self {
            SpectralMode::Auto => Integration::Planned,
            SpectralMode::Grid { .. } | SpectralMode::Quadrature { .. } => Integration::Nodes,
            SpectralMode::Hero { .. } | SpectralMode::Visible { .. } => Integration::MonteCarlo,
            SpectralMode::Rgb { .. } => Integration::Rgb,
        }
    }

    /// A fixed-node mode's rule for CMF × `light` (a light's normalised spectrum, or the
    /// ambient radiance) under `observer`; `None` for a mode without fixed nodes.
    pub fn node_rule(
        &self,
        observer: Observer,
        light: &Spectrum,
    ) -> Option<Result<QuadratureRule, InputError>> {
        match *self {
            SpectralMode::Grid { step } => Some(QuadratureRule::grid(step, observer, light)),
            SpectralMode::Quadrature { k } => Some(QuadratureRule::build(k as usize, observer, light)),
            _ => None,
        }
    }

    /// A Monte Carlo mode's wavelength strategy and wavelengths per sample; `None` otherwise.
    pub fn monte_carlo(&self) -> Option<(McStrategy, u32)> {
        match *self {
            SpectralMode::Hero { n } => Some((McStrategy::UniformHero, n)),
            SpectralMode::Visible { n } => Some((McStrategy::Visible, n)),
            _ => None,
        }
    }

    /// Do the wavelengths vary per sample (hero, visible)?
    pub fn is_monte_carlo(&self) -> bool {
        self.integration() == Integration::MonteCarlo
    }

    /// Is it one of the rgb comparison modes (three lanes, no spectrum)?
    pub fn is_rgb(&self) -> bool {
        self.integration() == Integration::Rgb
    }

    /// The mode in one line, as render stats (`spectral_mode`) and `prism plan` (its `rgb:`
    /// line) print it: the name of a spectral mode; for the rgb comparison modes the name and
    /// what they are.
    pub fn describe(&self) -> String {
        match self {
            SpectralMode::Rgb { point_samples: true } => {
                "rgb:point — three lanes, every spectrum sampled at 650/550/450 nm (comparison only)"
                    .to_string()
            }
            SpectralMode::Rgb { point_samples: false } => {
                "rgb — three lanes in Mitsuba 3 scalar_rgb conventions (comparison only)".to_string()
            }
            mode => mode.to_string(),
        }
    }
}

/// How a spectral mode integrates over wavelength ([`SpectralMode::integration`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Integration {
    /// The render plan decides per term: separable XYZ constants, XYZ(x) tables, K-node
    /// quadrature (`auto`).
    Planned,
    /// Every lane per λ, at nodes fixed per light shape (`grid:Δ`, `quadrature:K`).
    Nodes,
    /// Every lane per λ, at wavelengths drawn per sample (`hero:N`, `visible:N`).
    MonteCarlo,
    /// Three lanes R, G, B with every spectrum reduced to linear sRGB (`rgb`, `rgb:point`).
    Rgb,
}

impl std::fmt::Display for SpectralMode {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SpectralMode::Auto => write!(f, "auto"),
            SpectralMode::Grid { step } => write!(f, "grid:{step}"),
            SpectralMode::Hero { n } => write!(f, "hero:{n}"),
            SpectralMode::Visible { n } => write!(f, "visible:{n}"),
            SpectralMode::Quadrature { k } => write!(f, "quadrature:{k}"),
            SpectralMode::Rgb { point_samples: false } => write!(f, "rgb"),
            SpectralMode::Rgb { point_samples: true } => write!(f, "rgb:point"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const ALL: [&str; 7] = ["auto", "grid:5", "hero:4", "visible:3", "quadrature:6", "rgb", "rgb:point"];

    #[test]
    fn parse_display_round_trip() {
        for s in ALL {
            assert_eq!(SpectralMode::parse(s).unwrap().to_string(), s);
        }
        for bad in ["grid:3", "hero", "hero:0", "rgb:spectral", "auto:1", "exact"] {
            assert!(SpectralMode::parse(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn integration_and_description() {
        let of = |s| SpectralMode::parse(s).unwrap();
        let kinds: Vec<Integration> = ALL.iter().map(|s| of(s).integration()).collect();
        use Integration::*;
        assert_eq!(kinds, [Planned, Nodes, MonteCarlo, MonteCarlo, Nodes, Rgb, Rgb]);
        assert!(of("hero:4").is_monte_carlo() && !of("grid:5").is_monte_carlo());
        assert!(of("rgb:point").is_rgb() && !of("auto").is_rgb());
        // the spectral modes are described by their name; the rgb ones say what they are for
        assert_eq!(of("quadrature:6").describe(), "quadrature:6");
        assert!(of("rgb").describe().starts_with("rgb — three lanes"));
        assert!(of("rgb:point").describe().starts_with("rgb:point — three lanes"));
    }

    #[test]
    fn each_kind_names_its_rule_or_its_strategy() {
        let of = |s| SpectralMode::parse(s).unwrap();
        let observer = Observer::Cie1931_2;
        let white = Spectrum::Constant(1.0);
        for s in ALL {
            let m = of(s);
            // a mode has fixed nodes exactly when it is a Nodes mode, drawn λ exactly when Monte Carlo
            assert_eq!(m.node_rule(observer, &white).is_some(), m.integration() == Integration::Nodes, "{s}");
            assert_eq!(m.monte_carlo().is_some(), m.is_monte_carlo(), "{s}");
        }
        assert_eq!(of("hero:4").monte_carlo(), Some((McStrategy::UniformHero, 4)));
        assert_eq!(of("visible:3").monte_carlo(), Some((McStrategy::Visible, 3)));
        let grid = of("grid:5").node_rule(observer, &white).unwrap().unwrap();
        assert_eq!(grid.nodes.len(), 95); // 360, 365, ..., 830
        let gauss = of("quadrature:6").node_rule(observer, &white).unwrap().unwrap();
        assert_eq!(gauss.nodes.len(), 6);
    }
}
