//! Helpers shared by the BRDF benches.

use glam::Vec3;

/// `n` fixed pseudo-random direction pairs in the upper hemisphere (cosθ ≥ 1e-4), the same in
/// every bench and every run.
pub fn pairs(n: usize) -> Vec<(Vec3, Vec3)> {
    let mut s = 0x9E37_79B9_7F4A_7C15u64;
    let mut u = || {
        s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut d = || {
        let ct = u().max(1e-4);
        let st = (1.0 - ct * ct).sqrt();
        let p = 2.0 * std::f64::consts::PI * u();
        Vec3::new((st * p.cos()) as f32, (st * p.sin()) as f32, ct as f32)
    };
    (0..n).map(|_| (d(), d())).collect()
}
