//! `report.html`: one self-contained page to replay a run move by move.
//!
//! The page is the template `template.html` (inline CSS and JavaScript, no network) with the
//! run's data embedded as JSON in a `<script type="application/json">` element. The data is
//! read back from the run directory's files — `summary.json` and `replay.json` — so that
//! `vantage explore` and `vantage report RUN_DIR` produce byte-identical pages.
//!
//! Embedding JSON in HTML: the HTML parser ends a script element at the first `</script`,
//! whatever JavaScript or JSON thinks. Every `<` in the JSON text is written as the JSON
//! escape `\u003c` (legal only inside strings — the only place a `<` can occur in JSON), so
//! no scene or strategy name can close the element early.

use crate::run::replay::ReplayFile;
use anyhow::{Context, Result};
use std::path::Path;

/// The page's template; `__VANTAGE_DATA__` is replaced by the data.
const TEMPLATE: &str = include_str!("template.html");
/// The placeholder in [`TEMPLATE`].
const PLACEHOLDER: &str = "__VANTAGE_DATA__";

/// The file name of the page in a run directory.
pub const REPORT_FILE: &str = "report.html";

/// JSON text made safe to sit inside an HTML `<script>` element (see the module docs).
pub fn json_for_script(json: &str) -> String {
    json.replace('<', "\\u003c")
}

/// The page for the given summary (as read from `summary.json`) and replay.
pub fn render(summary: &serde_json::Value, replay: &ReplayFile) -> Result<String> {
    let data = serde_json::json!({ "summary": summary, "replay": replay });
    let json = json_for_script(&serde_json::to_string(&data)?);
    Ok(TEMPLATE.replacen(PLACEHOLDER, &json, 1))
}

/// The page of the run in `run_dir`, from its `summary.json` and `replay.json`.
pub fn build(run_dir: &Path) -> Result<String> {
    let read = |name: &str| -> Result<String> {
        let path = run_dir.join(name);
        std::fs::read_to_string(&path).with_context(|| format!("cannot read {}", path.display()))
    };
    let summary: serde_json::Value =
        serde_json::from_str(&read("summary.json")?).context("summary.json is not valid JSON")?;
    let replay: ReplayFile = serde_json::from_str(&read("replay.json")?)
        .context("replay.json is not a replay file (rerun `vantage explore`)")?;
    render(&summary, &replay)
}

/// Builds the page of the run in `run_dir` and writes it there as `report.html`; returns its
/// path.
pub fn write(run_dir: &Path) -> Result<std::path::PathBuf> {
    let html = build(run_dir)?;
    let path = run_dir.join(REPORT_FILE);
    crate::output::write_atomic(&path, html.as_bytes())?;
    Ok(path)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn script_end_tags_are_escaped() {
        let json = serde_json::to_string(&serde_json::json!({"name": "</script><b>"})).unwrap();
        let safe = json_for_script(&json);
        assert!(!safe.to_ascii_lowercase().contains("</script"));
        let back: serde_json::Value = serde_json::from_str(&safe).unwrap();
        assert_eq!(back["name"], "</script><b>");
    }

    #[test]
    fn template_has_one_placeholder_and_no_network() {
        assert_eq!(TEMPLATE.matches(PLACEHOLDER).count(), 1);
        for bad in ["http://", "https://"] {
            assert!(!TEMPLATE.contains(bad), "template mentions {bad}");
        }
    }
}
