//! The Lazányi & Szirmay-Kalos 2005 conductor Fresnel approximation (with Hoffman's 2019 fit of
//! `a` at cosθ = 1/7, α = 6) and Schlick's with the exact F0, against the independent mpmath
//! oracle `tools/oracles/lazanyi_oracle.py` (fixture `tests/fixtures/brdf/oracle_lazanyi.json`).

use prism::brdf::conductor::{conductor_f64, lazanyi_szirmay_kalos, schlick_conductor};

fn cases() -> Vec<serde_json::Value> {
    let path = format!("{}/tests/fixtures/brdf/oracle_lazanyi.json", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["cases"].as_array().unwrap().clone()
}

#[test]
fn lazanyi_schlick_and_exact_match_the_mpmath_oracle() {
    let cases = cases();
    assert!(cases.len() > 100);
    let mut worst = [0.0f64; 3];
    for c in &cases {
        let g = |k: &str| c[k].as_f64().unwrap();
        let (n, k, x) = (g("n"), g("k"), g("cos"));
        let got = [conductor_f64(x, n, k), lazanyi_szirmay_kalos(x, n, k), schlick_conductor(x, n, k)];
        for (i, key) in ["exact", "lsk", "schlick"].iter().enumerate() {
            let e = (got[i] - g(key)).abs();
            worst[i] = worst[i].max(e);
            assert!(e < 1e-12, "{key} at n {n} k {k} cos {x}: {} vs oracle {}", got[i], g(key));
        }
    }
    eprintln!(
        "largest |prism − oracle|: exact {:.1e}, LSK {:.1e}, Schlick {:.1e}",
        worst[0], worst[1], worst[2]
    );
}

#[test]
fn lazanyi_is_closer_than_schlick_over_the_oracle_cases() {
    // the reason the approximation exists: over the fixture's (n, k, cosθ) prism's LSK has a
    // largest error against the oracle's exact value below half of Schlick's
    let (mut lsk, mut sch) = (0.0f64, 0.0f64);
    for c in cases() {
        let g = |k: &str| c[k].as_f64().unwrap();
        let (n, k, x) = (g("n"), g("k"), g("cos"));
        lsk = lsk.max((lazanyi_szirmay_kalos(x, n, k) - g("exact")).abs());
        sch = sch.max((schlick_conductor(x, n, k) - g("exact")).abs());
    }
    assert!(lsk < 0.5 * sch, "LSK {lsk:e} vs Schlick {sch:e}");
}
