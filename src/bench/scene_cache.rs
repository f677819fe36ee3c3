//! Scenes shared by the runs of a bench: each is loaded and measured once (import, coverage
//! grid, observable walls: most of a run's cost on a large map) and dropped when its last run
//! is done, so a bench over many large maps holds only the scenes in flight.

use super::run_list::RunKey;
use crate::run::{RunSpec, SceneTruth};
use anyhow::{Result, anyhow};
use std::collections::BTreeMap;
use std::sync::{Arc, Mutex, OnceLock};
use vantage_explorer::exploration::ExplorerConfig;
use vantage_scene::load;

/// A loaded scene and its truth ([`SceneTruth`]), shared by the runs of one scene.
#[derive(Debug)]
pub(super) struct Prepared {
    /// The loaded scene.
    pub(super) scene: vantage_scene::Scene,
    /// What its runs measure against.
    pub(super) truth: SceneTruth,
}

type Slot = Arc<OnceLock<std::result::Result<Arc<Prepared>, String>>>;

/// Scenes loaded and measured once for all their runs (import, coverage grid, observable
/// walls: most of a run's cost on a large map). A scene is dropped when its last run is done.
#[derive(Debug, Default)]
pub struct SceneCache {
    slots: Mutex<BTreeMap<String, (Slot, usize)>>,
}

impl SceneCache {
    /// A cache expecting these runs (each scene is kept until its runs are done).
    pub fn for_runs(keys: &[RunKey]) -> Self {
        let mut slots = BTreeMap::new();
        for k in keys {
            slots
                .entry(k.scene.clone())
                .or_insert_with(|| (Slot::default(), 0))
                .1 += 1;
        }
        Self {
            slots: Mutex::new(slots),
        }
    }

    /// The scene, loaded on first use.
    pub(super) fn get(&self, scene: &str, explorer: &ExplorerConfig) -> Result<Arc<Prepared>> {
        let slot = {
            let mut slots = self.slots.lock().map_err(|_| anyhow!("scene cache lock"))?;
            slots
                .entry(scene.to_string())
                .or_insert_with(|| (Slot::default(), 1))
                .0
                .clone()
        };
        slot.get_or_init(|| {
            let loaded = load(scene, explorer.robot.radius_m).map_err(|e| e.to_string())?;
            let mut spec = RunSpec::new(loaded.clone());
            spec.settings.explorer = *explorer;
            Ok(Arc::new(Prepared {
                truth: SceneTruth::new(&spec),
                scene: loaded,
            }))
        })
        .clone()
        .map_err(|e| anyhow!(e))
    }

    /// One run of `scene` is done (the last one drops it).
    pub(super) fn done(&self, scene: &str) {
        if let Ok(mut slots) = self.slots.lock()
            && let Some((_, left)) = slots.get_mut(scene)
        {
            *left = left.saturating_sub(1);
            if *left == 0 {
                slots.remove(scene);
            }
        }
    }
}
