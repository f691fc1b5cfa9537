//! The sweep's outputs: a text table (stdout), `stability.csv` and a self-contained
//! `index.html`.

use super::sweep::RowStats;

/// The CSV columns, in order (the first six are the contract's).
pub const COLUMNS: [&str; 16] = [
    "model",
    "points",
    "non_finite",
    "negative",
    "guarded",
    "max_rel_err",
    "cond_at_max_err",
    "max_cond",
    "ref_points",
    "sets",
    "refused",
    "energy_checked",
    "energy_violations",
    "energy_unconverged",
    "max_albedo",
    "first_bad",
];

fn err_text(r: &RowStats) -> String {
    r.max_rel_err.map_or("n/a".to_string(), |e| format!("{e:.2e}"))
}

fn cells(r: &RowStats) -> Vec<String> {
    vec![
        r.label.clone(),
        r.points.to_string(),
        r.non_finite.to_string(),
        r.negative.to_string(),
        r.guarded.to_string(),
        err_text(r),
        if r.max_rel_err.is_some() { format!("{:.2e}", r.cond_at_max_err) } else { "n/a".into() },
        format!("{:.2e}", r.max_cond),
        r.ref_points.to_string(),
        r.sets.to_string(),
        r.refused.to_string(),
        r.energy_checked.to_string(),
        r.energy_violations.to_string(),
        r.energy_unconverged.to_string(),
        if r.energy_checked > 0 { format!("{:.6}", r.max_albedo) } else { "n/a".into() },
        r.first_bad.clone().unwrap_or_default(),
    ]
}

/// The text table for stdout.
pub fn table(rows: &[RowStats]) -> String {
    let head = [
        "model",
        "points",
        "non_finite",
        "negative",
        "guarded",
        "max_rel_err",
        "cond@err",
        "max_cond",
        "refused",
        "energy",
        "viol",
        "max_albedo",
    ];
    const PICK: [usize; 12] = [0, 1, 2, 3, 4, 5, 6, 7, 10, 11, 12, 14];
    let all: Vec<Vec<String>> = rows
        .iter()
        .map(|r| {
            let c = cells(r);
            PICK.iter().map(|&j| c[j].clone()).collect()
        })
        .collect();
    let widths: Vec<usize> = (0..head.len())
        .map(|j| all.iter().map(|c| c[j].chars().count()).chain([head[j].len()]).max().unwrap_or(0))
        .collect();
    let line = |c: &[&str]| {
        let mut s = String::new();
        for (j, v) in c.iter().enumerate() {
            if j == 0 {
                s += &format!("{v:<w$}", w = widths[j]);
            } else {
                s += &format!("  {v:>w$}", w = widths[j]);
            }
        }
        s.trim_end().to_string() + "\n"
    };
    let mut out = line(&head);
    for c in &all {
        out += &line(&c.iter().map(String::as_str).collect::<Vec<_>>());
    }
    out
}

fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) { format!("\"{}\"", s.replace('"', "\"\"")) } else { s.to_string() }
}

/// `stability.csv`.
pub fn csv(rows: &[RowStats]) -> String {
    let mut out = COLUMNS.join(",") + "\n";
    for r in rows {
        out += &cells(r).iter().map(|c| csv_field(c)).collect::<Vec<_>>().join(",");
        out += "\n";
    }
    out
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

/// `index.html`: the table with failing cells marked, where each row's largest error sits,
/// and how the run was made.
pub fn html(rows: &[RowStats], points: u64, seconds: f64, threads: usize) -> String {
    let total: u64 = rows.iter().map(|r| r.points).sum();
    let bad: u64 = rows.iter().map(|r| r.non_finite + r.negative + r.energy_violations).sum();
    let mut body = String::new();
    body += &format!(
        "<h1>prism stability sweep</h1>\n<p>{total} points in {} rows ({points} asked), {seconds:.1} s on {threads} \
         threads. Non-finite, negative and energy-violating points: <b class=\"{}\">{bad}</b>.</p>\n",
        rows.len(),
        if bad == 0 { "ok" } else { "fail" }
    );
    body += "<p>Columns: <i>guarded</i> counts points where a guard or clamp decided the value (docs/stability.md \
             lists them); <i>max_rel_err</i> is |f32 − f64|/|f64| against an independent f64 formula at the same \
             f32 inputs, over unguarded points with |f| ≥ 1e-30 (n/a: no reference); <i>cond</i> is the relative \
             change of f under a 1-ulp change of one input, in units of u = 2<sup>−24</sup>: an error near cond·u \
             is the inputs' rounding; <i>energy</i> counts directional albedos (θ<sub>i</sub> = 0°, 60°, 89°) \
             computed where the model claims ≤ 1.</p>\n<table>\n<tr>";
    for c in COLUMNS.iter().take(COLUMNS.len() - 1) {
        body += &format!("<th>{c}</th>");
    }
    body += "</tr>\n";
    for r in rows {
        let c = cells(r);
        body += "<tr>";
        for (j, v) in c.iter().take(COLUMNS.len() - 1).enumerate() {
            let fail = matches!(j, 2 | 3 | 12) && v != "0";
            let class = if fail {
                " class=\"fail\""
            } else if j == 0 {
                " class=\"id\""
            } else {
                ""
            };
            body += &format!("<td{class}>{}</td>", esc(v));
        }
        body += "</tr>\n";
    }
    body += "</table>\n<h2>Where each row's largest error is</h2>\n<ul>\n";
    for r in rows.iter().filter(|r| r.max_rel_err.is_some()) {
        body += &format!("<li><b>{}</b>: {} at {}</li>\n", esc(&r.label), err_text(r), esc(&r.max_err_at));
    }
    body += "</ul>\n<h2>Largest directional albedo per row (claiming sets)</h2>\n<ul>\n";
    for r in rows.iter().filter(|r| r.energy_checked > 0) {
        body +=
            &format!("<li><b>{}</b>: {:.6} at {}</li>\n", esc(&r.label), r.max_albedo, esc(&r.max_albedo_at));
    }
    body += "</ul>\n";
    let refusals: Vec<&RowStats> = rows.iter().filter(|r| r.first_refusal.is_some()).collect();
    if !refusals.is_empty() {
        body += "<h2>Refused parameter sets (first reason per row)</h2>\n<ul>\n";
        for r in refusals {
            let why = r.first_refusal.as_deref().unwrap_or("");
            body += &format!("<li><b>{}</b>: {} refused; {}</li>\n", esc(&r.label), r.refused, esc(why));
        }
        body += "</ul>\n";
    }
    let firsts: Vec<&RowStats> = rows.iter().filter(|r| r.first_bad.is_some()).collect();
    if !firsts.is_empty() {
        body += "<h2>First bad point per row</h2>\n<ul>\n";
        for r in firsts {
            body += &format!(
                "<li><b>{}</b>: {}</li>\n",
                esc(&r.label),
                esc(r.first_bad.as_deref().unwrap_or(""))
            );
        }
        body += "</ul>\n";
    }
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>prism stability</title>\n<style>\
         body{{font-family:sans-serif;margin:2em;max-width:90em}} table{{border-collapse:collapse;font-size:0.9em}} \
         td,th{{border:1px solid #bbb;padding:0.2em 0.5em;text-align:right}} td.id{{text-align:left;font-family:monospace}} \
         th{{background:#eee}} .fail{{background:#f99;font-weight:bold}} b.ok{{color:#070}} b.fail{{color:#b00}} \
         li{{font-family:monospace;font-size:0.85em;margin:0.2em 0}}</style></head>\n<body>\n{body}</body></html>\n"
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_has_the_columns_and_quotes_fields() {
        let r =
            RowStats { label: "x".into(), points: 3, first_bad: Some("a, b".into()), ..Default::default() };
        let text = csv(&[r]);
        let mut lines = text.lines();
        assert!(lines.next().unwrap().starts_with("model,points,non_finite,negative,guarded,max_rel_err,"));
        let row = lines.next().unwrap();
        assert!(row.starts_with("x,3,0,0,0,n/a,") && row.ends_with(",\"a, b\""), "{row}");
        assert!(table(&[]).starts_with("model"));
        assert!(html(&[], 0, 0.0, 1).contains("<table>"));
    }
}
