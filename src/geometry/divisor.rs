//! Division by a small positive integer that is often a power of two (an image size, a
//! sampler's grid): then `1/d` is exact, and `x · (1/d)` is the same correctly rounded quotient
//! as `x / d` (IEEE 754), the same bits without a division's latency.

/// `x / d` for a fixed small positive integer `d` ([`ExactDivisor::div`]).
#[derive(Clone, Copy, Debug)]
pub struct ExactDivisor {
    d: f64,
    /// `1/d` when it is exact (d a power of two), else 0.
    inv: f64,
}

impl ExactDivisor {
    /// The divisor `d` (> 0).
    pub fn new(d: u32) -> ExactDivisor {
        ExactDivisor { d: d as f64, inv: if d.is_power_of_two() { 1.0 / d as f64 } else { 0.0 } }
    }

    /// `x / d`, bit for bit. The division is out of line, so that the power-of-two path
    /// branches past it instead of computing both and selecting.
    #[inline]
    pub fn div(&self, x: f64) -> f64 {
        if self.inv != 0.0 { x * self.inv } else { divide(x, self.d) }
    }
}

#[cold]
#[inline(never)]
fn divide(x: f64, d: f64) -> f64 {
    x / d
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn has_the_bits_of_the_division() {
        let mut x = 0.123_456_789f64;
        for d in [1u32, 2, 3, 5, 7, 8, 64, 100, 256, 450, 800, 1024] {
            let e = ExactDivisor::new(d);
            for _ in 0..1000 {
                x = (x * 9301.0 + 0.218_034) % 2000.0;
                assert_eq!(e.div(x).to_bits(), (x / d as f64).to_bits(), "{x} / {d}");
            }
        }
    }
}
