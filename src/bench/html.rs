//! The bench's `report.html`: one self-contained page (no scripts, no network) with the
//! summary table of `summary.md`, each strategy's coverage curves as inline SVG, and the list
//! of runs with a link to each run's replay (`runs/NAME/report.html`, written when the bench
//! records replays; see [`super::replays`]).
//!
//! The table is `summary.md`'s own, converted line by line (a Markdown table is a list of
//! `|`-separated rows), so the page and the Markdown can never disagree on a number.
//! The curves are the per-run area-seen curves (thin, translucent) under the strategy's
//! median curve ([`super::report::median_curve`]), one panel per scene.

use super::BenchRecord;
use super::replays::{RUNS_DIR, run_dir_name};
use super::report::{median_curve, summary_markdown};
use anyhow::Result;
use std::fmt::Write as _;
use std::path::Path;

/// The page's file name in the bench directory.
pub const BENCH_REPORT_FILE: &str = "report.html";
/// Escapes text for HTML element content and attribute values.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            _ => out.push(c),
        }
    }
    out
}

/// Markdown of `summary.md` to HTML: `#`, `##`, … headings (one level down: `#` is `<h2>`), `|` tables (the `|---|` rule dropped, the
/// first row as the header), backquoted code, other lines as paragraphs.
fn markdown_to_html(markdown: &str) -> String {
    let mut out = String::new();
    let mut in_table = false;
    let inline = |s: &str| {
        // `code` spans: odd pieces between backquotes.
        escape(s)
            .split('`')
            .enumerate()
            .map(|(i, p)| {
                if i % 2 == 1 {
                    format!("<code>{p}</code>")
                } else {
                    p.to_string()
                }
            })
            .collect::<String>()
    };
    for line in markdown.lines() {
        let t = line.trim();
        if t.starts_with('|') {
            let cells: Vec<&str> = t.trim_matches('|').split('|').map(str::trim).collect();
            if cells
                .iter()
                .all(|c| c.chars().all(|ch| ch == '-' || ch == ':'))
            {
                continue;
            }
            let tag = if in_table { "td" } else { "th" };
            if !in_table {
                out.push_str("<table class=\"summary\">\n");
                in_table = true;
            }
            out.push_str("<tr>");
            for c in cells {
                let _ = write!(out, "<{tag}>{}</{tag}>", inline(c));
            }
            out.push_str("</tr>\n");
            continue;
        }
        if in_table {
            out.push_str("</table>\n");
            in_table = false;
        }
        let hashes = t.chars().take_while(|&c| c == '#').count();
        if hashes > 0 && t[hashes..].starts_with(' ') {
            let level = (hashes + 1).min(4);
            let _ = writeln!(out, "<h{level}>{}</h{level}>", inline(t[hashes..].trim()));
        } else if !t.is_empty() {
            let _ = writeln!(out, "<p>{}</p>", inline(t));
        }
    }
    if in_table {
        out.push_str("</table>\n");
    }
    out
}

/// Colours of the strategies, in report order (repeating).
const COLOURS: [&str; 8] = [
    "#1f6fd1", "#d1661f", "#2a9d3a", "#7a4cc2", "#c0392b", "#17a2b8", "#8c6d1f", "#e0218a",
];

/// One SVG panel: every run's area curve of `scene` thin, each strategy's median thick.
fn coverage_svg(scene: &str, records: &[&BenchRecord], strategies: &[String]) -> String {
    let (w, h) = (460.0, 260.0);
    let (l, r, t, b) = (40.0, 10.0, 22.0, 30.0);
    let max_d = records
        .iter()
        .flat_map(|rec| rec.curve.last().map(|p| p[0]))
        .fold(0.0_f64, f64::max)
        .max(1e-6);
    let px = |d: f64| l + (w - l - r) * d / max_d;
    let py = |pct: f64| h - b - (h - t - b) * pct.clamp(0.0, 100.0) / 100.0;
    let mut svg = String::new();
    let _ = write!(
        svg,
        "<svg class=\"curves\" viewBox=\"0 0 {w} {h}\" width=\"{w}\" height=\"{h}\" role=\"img\" \
         aria-label=\"area seen against distance, {}\">",
        escape(scene)
    );
    let _ = write!(
        svg,
        "<text x=\"{l}\" y=\"14\" class=\"title\">{}</text>",
        escape(scene)
    );
    for k in 0..=4 {
        let pct = 25.0 * f64::from(k);
        let d = max_d * f64::from(k) / 4.0;
        let _ = write!(
            svg,
            "<line x1=\"{l}\" x2=\"{}\" y1=\"{y:.1}\" y2=\"{y:.1}\" class=\"grid\"/>\
             <text x=\"4\" y=\"{:.1}\">{pct:.0}</text>\
             <text x=\"{:.1}\" y=\"{}\">{d:.0}</text>",
            w - r,
            py(pct) + 3.0,
            px(d) - 6.0,
            h - b + 14.0,
            y = py(pct),
        );
    }
    let _ = write!(
        svg,
        "<text x=\"{:.0}\" y=\"{}\">distance (m) · area seen (%)</text>",
        w / 2.0 - 70.0,
        h - 3.0
    );
    let polyline = |points: &mut dyn Iterator<Item = (f64, f64)>| -> String {
        points
            .map(|(d, pct)| format!("{:.1},{:.1}", px(d), py(pct)))
            .collect::<Vec<_>>()
            .join(" ")
    };
    for (i, s) in strategies.iter().enumerate() {
        let colour = COLOURS[i % COLOURS.len()];
        let runs: Vec<&BenchRecord> = records
            .iter()
            .copied()
            .filter(|rec| &rec.strategy == s && !rec.curve.is_empty())
            .collect();
        if runs.is_empty() {
            continue;
        }
        for rec in &runs {
            let pts = polyline(&mut rec.curve.iter().map(|p| (p[0], p[1])));
            let _ = write!(
                svg,
                "<polyline points=\"{pts}\" stroke=\"{colour}\" class=\"run\"/>"
            );
        }
        let median = median_curve(&runs, max_d, 200);
        let pts = polyline(&mut median.into_iter());
        let _ = write!(
            svg,
            "<polyline points=\"{pts}\" stroke=\"{colour}\" class=\"median\"><title>{} (median of {} runs)</title></polyline>",
            escape(s),
            runs.len()
        );
    }
    svg.push_str("</svg>");
    svg
}

/// The page for `records` (strategies in `strategies` order), given the bench directory
/// `dir` to find the runs' replays in.
pub fn render(dir: &Path, records: &[BenchRecord], strategies: &[String]) -> String {
    let mut body = String::new();
    body.push_str(&markdown_to_html(&summary_markdown(records, strategies)));
    body.push_str("<h2>Coverage curves</h2>\n<p class=\"keys\">");
    for (i, s) in strategies.iter().enumerate() {
        let _ = write!(
            body,
            "<span><i style=\"background:{}\"></i>{}</span> ",
            COLOURS[i % COLOURS.len()],
            escape(s)
        );
    }
    body.push_str("— thick: median of the runs; thin: each run.</p>\n<div class=\"panels\">");
    let scenes: std::collections::BTreeSet<&str> =
        records.iter().map(|r| r.scene.as_str()).collect();
    for scene in &scenes {
        let rs: Vec<&BenchRecord> = records.iter().filter(|r| r.scene == *scene).collect();
        body.push_str(&coverage_svg(scene, &rs, strategies));
    }
    body.push_str("</div>\n<h2>Runs</h2>\n<table class=\"runs\"><tr><th>scene</th><th>strategy</th><th>seed</th><th>ended</th><th>moves</th><th>distance m</th><th>time s</th><th>area %</th><th>obstacles %</th><th>collisions</th><th>replay</th></tr>\n");
    let mut sorted: Vec<&BenchRecord> = records.iter().collect();
    sorted.sort_by_key(|r| r.key());
    for r in sorted {
        let name = run_dir_name(&r.scene, &r.strategy, r.seed);
        let rel = format!("{RUNS_DIR}/{name}/{}", crate::report::REPORT_FILE);
        let link = if dir.join(&rel).is_file() {
            format!("<a href=\"{}\">replay</a>", escape(&rel))
        } else {
            "—".to_string()
        };
        let ended = match &r.error {
            Some(e) => format!("<span class=\"bad\" title=\"{}\">error</span>", escape(e)),
            None => escape(&r.terminated),
        };
        let _ = writeln!(
            body,
            "<tr{}><td>{}</td><td>{}</td><td>{}</td><td>{ended}</td><td>{}</td><td>{:.2}</td><td>{:.0}</td><td>{:.1}</td><td>{:.1}</td><td>{}</td><td>{link}</td></tr>",
            if r.failed() { " class=\"failed\"" } else { "" },
            escape(&r.scene),
            escape(&r.strategy),
            r.seed,
            r.moves,
            r.distance_m,
            r.time_s,
            r.area_seen_pct,
            r.obstacles_seen_pct,
            r.collisions,
        );
    }
    body.push_str("</table>\n");
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
         <title>Vantage bench report</title>\n<style>\n{STYLE}</style>\n</head>\n<body>\n\
         <header><h1>Vantage bench</h1><span>{} runs</span></header>\n<main>\n{body}</main>\n</body>\n</html>\n",
        records.len()
    )
}

const STYLE: &str = "body { margin: 0; font: 13px/1.4 system-ui, sans-serif; color: #222; background: #f4f4f2; }
header { padding: 6px 12px; background: #2b3a4a; color: #fff; display: flex; gap: 16px; align-items: baseline; }
header h1 { font-size: 16px; margin: 0; }
main { padding: 8px 14px; }
h2 { font-size: 14px; color: #2b3a4a; margin: 14px 0 4px; }
table { border-collapse: collapse; background: #fff; }
th, td { padding: 2px 6px; border: 1px solid #ddd; font-variant-numeric: tabular-nums; text-align: left; }
th { background: #eef1f4; }
tr.failed td { background: #fde8e8; }
.bad { color: #c00; font-weight: bold; }
.panels { display: flex; flex-wrap: wrap; gap: 10px; }
svg.curves { background: #fff; border: 1px solid #ccc; font-size: 10px; fill: #555; }
svg.curves .title { font-size: 12px; fill: #2b3a4a; font-weight: bold; }
svg.curves .grid { stroke: #e4e4e4; }
svg.curves polyline { fill: none; }
svg.curves .run { stroke-width: 0.8; stroke-opacity: 0.3; }
svg.curves .median { stroke-width: 2.2; }
.keys span { margin-right: 12px; white-space: nowrap; }
.keys i { display: inline-block; width: 18px; height: 4px; vertical-align: middle; margin-right: 4px; }
";

/// Writes `report.html` into the bench directory; returns its path.
pub fn write(
    dir: &Path,
    records: &[BenchRecord],
    strategies: &[String],
) -> Result<std::path::PathBuf> {
    let path = dir.join(BENCH_REPORT_FILE);
    crate::output::write_atomic(&path, render(dir, records, strategies).as_bytes())?;
    Ok(path)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn record(scene: &str, strategy: &str, seed: u64) -> BenchRecord {
        BenchRecord {
            scene: scene.into(),
            strategy: strategy.into(),
            seed,
            error: None,
            terminated: "Converged".into(),
            moves: 10,
            distance_m: 12.0,
            time_s: 80.0,
            area_seen_pct: 97.0,
            obstacles_seen_pct: 90.0,
            collisions: 0,
            distance_to_90: Some(8.0),
            distance_to_95: Some(10.0),
            distance_to_99: None,
            time_to_90: Some(50.0),
            time_to_95: Some(60.0),
            time_to_99: None,
            decisions: 10,
            planning_ms_median: 1.0,
            planning_ms_p99: 2.0,
            wall_s: 0.5,
            curve: vec![[0.0, 20.0], [6.0, 80.0], [12.0, 97.0]],
            path_rule: None,
            sensor: None,
            motion: None,
        }
    }

    #[test]
    fn page_has_table_curves_and_links_only_to_existing_replays() {
        let dir = tempfile::tempdir().unwrap();
        let records = vec![
            record("basic", "joint", 1),
            record("basic", "frontier", 1),
            record("generated:1", "joint", 1),
        ];
        let replay = dir
            .path()
            .join(RUNS_DIR)
            .join(run_dir_name("basic", "joint", 1));
        std::fs::create_dir_all(&replay).unwrap();
        std::fs::write(replay.join("report.html"), "x").unwrap();
        let strategies = vec!["joint".to_string(), "frontier".to_string()];
        let html = render(dir.path(), &records, &strategies);
        assert!(html.contains("<table class=\"summary\">"));
        assert!(html.contains("<th>strategy</th>"));
        assert_eq!(html.matches("<svg class=\"curves\"").count(), 2);
        assert_eq!(html.matches("class=\"median\"").count(), 3);
        assert_eq!(html.matches(">replay</a>").count(), 1);
        assert!(html.contains("href=\"runs/basic-joint-s1/report.html\""));
        assert!(!html.contains("<script"));
        assert!(!html.contains("http://") && !html.contains("https://"));
    }

    #[test]
    fn markdown_escapes_and_tables() {
        let html = markdown_to_html(
            "# T <x>\n\n## Sub\n\ntext `code`\n\n| a | b |\n|---|---|\n| 1 | <2> |\n",
        );
        assert!(html.contains("<h2>T &lt;x&gt;</h2>"));
        assert!(html.contains("<h3>Sub</h3>"));
        assert!(html.contains("<code>code</code>"));
        assert!(html.contains("<tr><th>a</th><th>b</th></tr>"));
        assert!(html.contains("<tr><td>1</td><td>&lt;2&gt;</td></tr>"));
        assert!(!html.contains("---"));
    }
}
