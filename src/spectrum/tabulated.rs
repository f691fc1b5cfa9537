//! Piecewise-linear spectra on irregular wavelength grids.
//!
//! `S(λ) = S_i + (S_{i+1} − S_i)(λ − λ_i)/(λ_{i+1} − λ_i)` for `λ_i ≤ λ ≤ λ_{i+1}`.
//! Outside `[λ_0, λ_last]` each spectrum carries its rule ([`OutOfRange`], conventions §1):
//! prism's own data clamps to the end value; spectra read from Mitsuba scenes are zero.

use crate::error::InputError;

/// What a tabulated spectrum is outside its table.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum OutOfRange {
    /// Hold the first/last value (prism's own data, pbrt-v4).
    Clamp,
    /// Zero outside the table (Mitsuba 3's `<spectrum value=...>` and `.spd` semantics).
    Zero,
}

/// A piecewise-linear spectrum: strictly increasing wavelengths (nm), finite values.
#[derive(Clone, Debug, PartialEq)]
pub struct Tabulated {
    lambda: Vec<f64>,
    value: Vec<f64>,
    rule: OutOfRange,
}

impl Tabulated {
    /// Checks: at least two points, equal lengths, strictly increasing finite wavelengths,
    /// finite values.
    pub fn new(lambda: Vec<f64>, value: Vec<f64>, rule: OutOfRange) -> Result<Self, InputError> {
        if lambda.len() != value.len() {
            return Err(InputError::msg(format!("{} wavelengths but {} values", lambda.len(), value.len())));
        }
        if lambda.len() < 2 {
            return Err(InputError::msg(format!(
                "a tabulated spectrum needs at least two points, found {}",
                lambda.len()
            )));
        }
        for w in lambda.windows(2) {
            if !(w[1] > w[0]) {
                return Err(InputError::msg(format!(
                    "wavelengths must be strictly increasing ({} nm then {} nm)",
                    w[0], w[1]
                )));
            }
        }
        if let Some(l) = lambda.iter().find(|l| !l.is_finite()) {
            return Err(InputError::msg(format!("wavelength {l} is not finite")));
        }
        if let Some(v) = value.iter().find(|v| !v.is_finite()) {
            return Err(InputError::msg(format!("spectrum value {v} is not finite")));
        }
        Ok(Tabulated { lambda, value, rule })
    }

    /// The wavelengths (nm), ascending.
    pub fn lambda(&self) -> &[f64] {
        &self.lambda
    }

    /// The values at those wavelengths.
    pub fn values(&self) -> &[f64] {
        &self.value
    }

    /// What happens outside the table.
    pub fn rule(&self) -> OutOfRange {
        self.rule
    }

    /// The tabulated range (first, last wavelength).
    pub fn range(&self) -> (f64, f64) {
        (self.lambda[0], *self.lambda.last().unwrap())
    }

    /// Value at `l` nm (f64).
    #[inline]
    pub fn eval(&self, l: f64) -> f64 {
        let n = self.lambda.len();
        if !(l >= self.lambda[0]) {
            return match self.rule {
                OutOfRange::Clamp => self.value[0],
                OutOfRange::Zero => {
                    if l == self.lambda[0] {
                        self.value[0]
                    } else {
                        0.0
                    }
                }
            };
        }
        if l >= self.lambda[n - 1] {
            return match self.rule {
                OutOfRange::Clamp => self.value[n - 1],
                OutOfRange::Zero => {
                    if l == self.lambda[n - 1] {
                        self.value[n - 1]
                    } else {
                        0.0
                    }
                }
            };
        }
        // first index with lambda[i] > l, so lambda[i-1] <= l < lambda[i]
        let i = self.lambda.partition_point(|&x| x <= l);
        let (l0, l1) = (self.lambda[i - 1], self.lambda[i]);
        let (v0, v1) = (self.value[i - 1], self.value[i]);
        let t = (l - l0) / (l1 - l0);
        v0 + (v1 - v0) * t
    }

    /// Multiply every value by `s`.
    pub fn scaled(&self, s: f64) -> Tabulated {
        Tabulated {
            lambda: self.lambda.clone(),
            value: self.value.iter().map(|v| v * s).collect(),
            rule: self.rule,
        }
    }

    /// The exact integral ∫ S(λ) dλ over `[a, b]` of this piecewise-linear function
    /// (including its out-of-range rule).
    pub fn integral(&self, a: f64, b: f64) -> f64 {
        let (a, b) = match self.rule {
            // zero outside: clip to the table so no trapezoid straddles the jump
            OutOfRange::Zero => (a.max(self.lambda[0]), b.min(*self.lambda.last().unwrap())),
            OutOfRange::Clamp => (a, b),
        };
        if b <= a {
            return 0.0;
        }
        // breakpoints inside (a, b)
        let mut xs = vec![a];
        xs.extend(self.lambda.iter().copied().filter(|&x| x > a && x < b));
        xs.push(b);
        xs.windows(2).map(|w| 0.5 * (self.eval(w[0]) + self.eval(w[1])) * (w[1] - w[0])).sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn t(rule: OutOfRange) -> Tabulated {
        Tabulated::new(vec![400.0, 500.0, 700.0], vec![1.0, 3.0, 2.0], rule).unwrap()
    }

    #[test]
    fn interpolates_linearly_between_irregular_points() {
        let s = t(OutOfRange::Clamp);
        assert_eq!(s.eval(400.0), 1.0);
        assert_eq!(s.eval(450.0), 2.0);
        assert_eq!(s.eval(500.0), 3.0);
        assert_eq!(s.eval(600.0), 2.5);
        assert_eq!(s.eval(700.0), 2.0);
    }

    #[test]
    fn out_of_range_rules() {
        let c = t(OutOfRange::Clamp);
        assert_eq!(c.eval(300.0), 1.0);
        assert_eq!(c.eval(800.0), 2.0);
        let z = t(OutOfRange::Zero);
        assert_eq!(z.eval(399.999), 0.0);
        assert_eq!(z.eval(400.0), 1.0);
        assert_eq!(z.eval(700.0), 2.0);
        assert_eq!(z.eval(700.001), 0.0);
        assert_eq!(z.eval(f64::NAN), 0.0);
    }

    #[test]
    fn rejects_bad_tables() {
        assert!(Tabulated::new(vec![400.0], vec![1.0], OutOfRange::Clamp).is_err());
        assert!(Tabulated::new(vec![400.0, 400.0], vec![1.0, 2.0], OutOfRange::Clamp).is_err());
        assert!(Tabulated::new(vec![500.0, 400.0], vec![1.0, 2.0], OutOfRange::Clamp).is_err());
        assert!(Tabulated::new(vec![400.0, 500.0], vec![1.0, f64::NAN], OutOfRange::Clamp).is_err());
        assert!(Tabulated::new(vec![400.0, 500.0], vec![1.0], OutOfRange::Clamp).is_err());
    }

    #[test]
    fn exact_integral_of_piecewise_linear() {
        let s = t(OutOfRange::Clamp);
        // 400..500: trapezoid (1+3)/2*100 = 200; 500..700: (3+2)/2*200 = 500; clamp tails
        assert!((s.integral(400.0, 700.0) - 700.0).abs() < 1e-12);
        assert!((s.integral(300.0, 800.0) - (700.0 + 100.0 + 200.0)).abs() < 1e-12);
        assert!((s.integral(450.0, 460.0) - 0.5 * (2.0 + 2.2) * 10.0).abs() < 1e-12);
        let z = t(OutOfRange::Zero);
        assert!((z.integral(300.0, 800.0) - 700.0).abs() < 1e-9);
    }
}
