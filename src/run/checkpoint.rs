//! Checkpoints: a run's whole state on disk, so that a run killed at any moment — `SIGKILL`,
//! power cut — continues where it was and ends exactly as if it had never stopped.
//!
//! `vantage explore --checkpoint-every N` writes `checkpoint.json` into the run directory
//! after every N-th strategy move; `vantage explore --resume DIR` reads it back and runs on.
//! A checkpoint holds three things:
//!
//! * the [`Setup`]: what the command line asked for (scene, strategy, sensor, seed, noise,
//!   budgets, explorer settings) — the resumed run rebuilds its [`RunSpec`] from this alone,
//!   so `--resume` takes no other options;
//! * the [`RunState`]: the simulator (true pose, and the ChaCha generators of the odometry and
//!   corner-sensor noise, mid-stream), the coverage grid, the explorer (world map with its
//!   triangulation, free space, pose estimate, views and path), every [`super::MoveRecord`],
//!   the replay recording and the summary's running totals;
//! * the strategy's [`StrategyState`] (its view memory, plateau counters, goals and generator;
//!   see [`vantage_explorer::exploration::strategy_state`] for the design).
//!
//! Things derived from the scene alone (the observable-wall list, the vision renderer) are
//! recomputed. The file is written with [`crate::output::write_atomic`] (temporary file, then
//! rename), so a kill while saving leaves the previous checkpoint whole. It is JSON because
//! `serde_json` writes every `f64` so that it reads back to the same bits: the resumed run
//! computes with exactly the numbers the killed one had, and writes a byte-identical
//! `summary.json` and `moves.csv`. Only `timing.json` (wall-clock decision times) differs
//! between any two runs, resumed or not.
//!
//! The scene is stored by its command-line name (a file path is made absolute) and its walls;
//! resuming reloads the scene and refuses to continue if the walls changed.

use super::{RunSettings, RunSpec, RunState};
use crate::output::write_atomic;
use anyhow::{Context, Result, bail};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use vantage_explorer::exploration::StrategyState;
use vantage_scene::Scene;

/// File name of the checkpoint in a run directory.
pub const CHECKPOINT_FILE: &str = "checkpoint.json";

/// Version of the checkpoint layout; a different version is refused (a run state without the
/// time of its moves would resume with a wrong `time_s`).
pub const FORMAT_VERSION: u32 = 5;

/// What the command line asked for: enough to rebuild the [`RunSpec`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Setup {
    /// The `--scene` argument (a path made absolute).
    pub scene: String,
    /// Strategy name.
    pub strategy: String,
    /// Sensor mode (`corners`).
    pub sensor: String,
    /// Everything else the run was started with (`vision` agrees with `sensor`).
    pub run: RunSettings,
    /// Strategy moves between checkpoints (0: none).
    pub checkpoint_every: usize,
    /// Also write a Rerun recording here at the end (`--rerun`).
    #[serde(default)]
    pub rerun: Option<std::path::PathBuf>,
}

impl Setup {
    /// The run spec of this setup on `scene`.
    pub fn spec(&self, scene: Scene) -> RunSpec {
        RunSpec {
            scene,
            settings: self.run.clone(),
        }
    }
}

/// The scene argument as stored: a path to an existing file made absolute (so `--resume`
/// works from another directory), anything else (built-in names, `generated:SEED`) as given.
pub fn scene_argument(scene: &str) -> String {
    let path = Path::new(scene);
    if path.is_file() {
        std::fs::canonicalize(path)
            .map(|p| p.display().to_string())
            .unwrap_or_else(|_| scene.to_owned())
    } else {
        scene.to_owned()
    }
}

/// A saved run.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Checkpoint {
    /// [`FORMAT_VERSION`] of the writer.
    pub format: u32,
    /// What the command line asked for.
    pub setup: Setup,
    /// The scene's walls, to notice a scene file changed before the resume.
    pub scene_walls: serde_json::Value,
    /// The run so far.
    pub state: RunState,
    /// The strategy's state.
    pub strategy: StrategyState,
}

impl Checkpoint {
    /// The checkpoint path in run directory `dir`.
    pub fn path(dir: &Path) -> PathBuf {
        dir.join(CHECKPOINT_FILE)
    }

    /// Writes the checkpoint of a run into `dir` atomically.
    pub fn save(
        dir: &Path,
        setup: &Setup,
        scene: &Scene,
        state: &RunState,
        strategy: StrategyState,
    ) -> Result<()> {
        #[derive(Serialize)]
        struct Borrowed<'a> {
            format: u32,
            setup: &'a Setup,
            scene_walls: serde_json::Value,
            state: &'a RunState,
            strategy: StrategyState,
        }
        let file = Borrowed {
            format: FORMAT_VERSION,
            setup,
            scene_walls: serde_json::to_value(&scene.walls)?,
            state,
            strategy,
        };
        let text = serde_json::to_vec(&file).context("cannot serialise the checkpoint")?;
        write_atomic(&Self::path(dir), &text)
    }

    /// Reads the checkpoint in run directory `dir`.
    pub fn load(dir: &Path) -> Result<Self> {
        let path = Self::path(dir);
        let text = std::fs::read(&path).with_context(|| {
            format!(
                "cannot read {} (was the run started with --checkpoint-every, and has it not finished?)",
                path.display()
            )
        })?;
        let checkpoint: Self = serde_json::from_slice(&text)
            .with_context(|| format!("{}: not a readable checkpoint", path.display()))?;
        if checkpoint.format != FORMAT_VERSION {
            bail!(
                "{}: checkpoint format {} (this vantage reads {FORMAT_VERSION})",
                path.display(),
                checkpoint.format
            );
        }
        Ok(checkpoint)
    }

    /// Checks that `scene` (reloaded from [`Setup::scene`]) is the scene the run started on.
    pub fn check_scene(&self, scene: &Scene) -> Result<()> {
        if serde_json::to_value(&scene.walls)? != self.scene_walls {
            bail!(
                "scene {:?} has changed since the checkpoint was written; cannot resume",
                self.setup.scene
            );
        }
        Ok(())
    }
}
