//! Bench suites: which scenes a `--suite` names. The `thesis` scenes, `generated:N` office
//! plans, the shared maps, or every scene file and importable map under a directory (files that
//! do not load are listed, with the importer's reason, rather than failing the bench).

use anyhow::{Context, Result, bail};
use std::path::Path;
use vantage_scene::load;

/// Built-in scenes of the `thesis` suite.
pub const THESIS_SCENES: [&str; 3] = ["basic", "hidden-room", "complex"];

/// Where `--suite shared` looks for maps, relative to the working directory (the repository
/// root, next to the `shared` checkout).
pub const SHARED_DATA_DIR: &str = "../shared/data";

/// A resolved suite: the scenes to run, and the files of a directory suite that were left out
/// because they do not import (with the importer's reason).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Suite {
    /// Scene names or paths, in run order.
    pub scenes: Vec<String>,
    /// Files skipped: (path, reason).
    pub skipped: Vec<(String, String)>,
}

/// The scene names of a suite: `thesis`, or `generated:N` (N generated office plans,
/// `generated:1` … `generated:N`). Directory suites (`shared`, a path) are resolved by
/// [`resolve_suite`].
pub fn suite_scenes(suite: &str) -> Result<Vec<String>> {
    if suite == "thesis" {
        return Ok(THESIS_SCENES.iter().map(|s| s.to_string()).collect());
    }
    if let Some(n) = suite.strip_prefix("generated:") {
        let n: u64 = n
            .parse()
            .with_context(|| format!("suite {suite:?}: N must be a whole number"))?;
        if n == 0 {
            bail!("suite {suite:?}: N must be at least 1");
        }
        return Ok((1..=n).map(|k| format!("generated:{k}")).collect());
    }
    bail!("unknown suite {suite:?} (available: thesis, shared, generated:N, or a directory)")
}

/// Resolves any suite: `thesis`, `generated:N`, `shared` (every map under
/// [`SHARED_DATA_DIR`] that imports) or a directory (every `.toml` scene file and every map
/// [`vantage_scene::import::survey::find_maps`] finds under it, recursively, that loads). Files that do
/// not load are listed in [`Suite::skipped`]; a directory with no loadable scene is an error.
pub fn resolve_suite(suite: &str, robot_radius_m: f64) -> Result<Suite> {
    if suite == "thesis" || suite.starts_with("generated:") {
        return Ok(Suite {
            scenes: suite_scenes(suite)?,
            skipped: Vec::new(),
        });
    }
    let dir = if suite == "shared" {
        let dir = Path::new(SHARED_DATA_DIR);
        if !dir.is_dir() {
            bail!(
                "suite shared: {SHARED_DATA_DIR} not found (run from the repository root, next \
                 to the shared checkout), so the shared maps are skipped"
            );
        }
        dir
    } else {
        let dir = Path::new(suite);
        if !dir.is_dir() {
            return suite_scenes(suite).map(|scenes| Suite {
                scenes,
                skipped: Vec::new(),
            });
        }
        dir
    };
    let files = scene_files(dir);
    let mut out = Suite::default();
    for f in files {
        let name = f.display().to_string();
        match load(&name, robot_radius_m) {
            Ok(_) => out.scenes.push(name),
            Err(e) => out.skipped.push((name, e.to_string())),
        }
    }
    if out.scenes.is_empty() {
        bail!(
            "suite {suite:?}: no scene file or importable map in {} ({} skipped)",
            dir.display(),
            out.skipped.len()
        );
    }
    Ok(out)
}

/// Scene files (`.toml`) and importable maps under `dir`, recursively, sorted.
pub fn scene_files(dir: &Path) -> Vec<std::path::PathBuf> {
    let mut out = vantage_scene::import::survey::find_maps(dir);
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let Ok(entries) = std::fs::read_dir(&d) else {
            continue;
        };
        for e in entries.flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else if p
                .extension()
                .is_some_and(|x| x.eq_ignore_ascii_case("toml"))
            {
                out.push(p);
            }
        }
    }
    out.sort();
    out.dedup();
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suite_parsing() {
        assert!(suite_scenes("nope").is_err());
        assert!(suite_scenes("generated:0").is_err());
        assert_eq!(suite_scenes("thesis").unwrap().len(), 3);
        assert_eq!(resolve_suite("generated:4", 0.25).unwrap().scenes.len(), 4);
        assert!(resolve_suite("generated:x", 0.25).is_err());
    }

    #[test]
    fn directory_suite_lists_scene_files_and_skips_broken_ones() {
        let dir = tempfile::tempdir().unwrap();
        let good = "region = [[0, 0], [6, 0], [6, 4], [0, 4]]\n[start]\nposition = [1.0, 1.0]\n\
                    [[wall]]\npoints = [[0, 0], [6, 0], [6, 4], [0, 4]]\nclosed = true\n";
        std::fs::create_dir(dir.path().join("sub")).unwrap();
        std::fs::write(dir.path().join("a.toml"), good).unwrap();
        std::fs::write(dir.path().join("sub/b.toml"), good).unwrap();
        std::fs::write(dir.path().join("broken.toml"), "region = 3").unwrap();
        std::fs::write(dir.path().join("notes.txt"), "not a scene").unwrap();
        let suite = resolve_suite(dir.path().to_str().unwrap(), 0.25).unwrap();
        assert_eq!(suite.scenes.len(), 2, "{suite:?}");
        assert!(suite.scenes[0].ends_with("a.toml"));
        assert!(suite.scenes[1].ends_with("b.toml"));
        assert_eq!(suite.skipped.len(), 1);
        assert!(suite.skipped[0].0.ends_with("broken.toml"));
        let empty = tempfile::tempdir().unwrap();
        assert!(resolve_suite(empty.path().to_str().unwrap(), 0.25).is_err());
    }

    #[test]
    fn shared_suite_imports_the_shared_maps() {
        if !Path::new(SHARED_DATA_DIR).is_dir() {
            println!("skipped: {SHARED_DATA_DIR} is absent");
            return;
        }
        let suite = resolve_suite("shared", 0.25).unwrap();
        // docs/maps.md: 53 of 54 files import; the bare intel.pgm needs a resolution.
        assert!(suite.scenes.len() >= 50, "{}", suite.scenes.len());
        assert!(suite.skipped.iter().all(|(_, why)| !why.is_empty()));
    }
}
