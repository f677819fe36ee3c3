//! What defines a run: the scene, the explorer's settings, the simulator's noise and seed, the
//! budgets — and the robot's data sheet the explorer is told. Same spec and seed, same outputs.

use serde::{Deserialize, Serialize};
use vantage_explorer::exploration::{DataSheet, ExplorerConfig, SensorKind};
use vantage_explorer::localisation::OdometryModel;
use vantage_explorer::observation::GroundPlane;
use vantage_explorer::planning::MotionModel;
use vantage_scene::Scene;
use vantage_sim::metrics::CoverageConfig;
use vantage_sim::sensor::CornerNoise;

/// Everything that defines a run. Same spec and seed, same outputs.
#[derive(Debug, Clone)]
pub struct RunSpec {
    /// Ground truth.
    pub scene: Scene,
    /// Everything else (what a checkpoint stores to rebuild the spec).
    pub settings: RunSettings,
}

impl RunSpec {
    /// A noise-free run of `scene` with default settings.
    pub fn new(scene: Scene) -> Self {
        Self {
            scene,
            settings: RunSettings::default(),
        }
    }
}

/// A run's settings besides its scene.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunSettings {
    /// The explorer's settings.
    pub explorer: ExplorerConfig,
    /// Seed of every random choice in the simulator (sensor and odometry noise).
    pub seed: u64,
    /// Corner-sensor noise.
    pub corner_noise: CornerNoise,
    /// The simulated robot's odometry: the model its errors are drawn from.
    pub odometry_noise: OdometryModel,
    /// Stop after this many moves after the initial scan.
    pub max_moves: Option<usize>,
    /// Stop once this distance has been driven, metres.
    pub max_distance_m: Option<f64>,
    /// Stop once this much time has passed by the motion model, seconds.
    #[serde(default)]
    pub max_time_s: Option<f64>,
    /// How long each move takes: the run's time (`time_s`) and `max_time_s` count in it.
    #[serde(default)]
    pub motion: MotionModel,
    /// Coverage grid settings.
    pub coverage: CoverageConfig,
    /// Tolerance for a mapped feature to stand for a true wall end, metres.
    pub obstacle_tolerance_m: f64,
    /// Images and the Chapter 2 pipeline instead of the corner look-up table.
    pub vision: bool,
    /// Record the world map's changes view by view for `replay.json` / `report.html`.
    pub record_replay: bool,
}

impl Default for RunSettings {
    /// Noise-free, unbounded, corner sensor, no replay.
    fn default() -> Self {
        Self {
            explorer: ExplorerConfig::default(),
            seed: 1,
            corner_noise: CornerNoise::default(),
            odometry_noise: OdometryModel::default(),
            max_moves: None,
            max_distance_m: None,
            max_time_s: None,
            motion: MotionModel::default(),
            coverage: CoverageConfig::default(),
            obstacle_tolerance_m: 0.15,
            vision: false,
            record_replay: false,
        }
    }
}

/// The robot's data sheet as the simulator knows it: the sensor, its corner noise and its
/// odometry noise, stated to the explorer as beliefs
/// ([`ExplorerConfig::apply_data_sheet`] turns them into settings).
pub fn data_sheet(vision: bool, corner: &CornerNoise, odometry: &OdometryModel) -> DataSheet {
    DataSheet {
        sensor: if vision {
            SensorKind::Vision
        } else {
            SensorKind::Corners
        },
        corner_bearing_sigma_rad: corner.bearing_sigma_rad,
        corner_range_sigma_m: corner.range_sigma_m,
        odometry: *odometry,
    }
}

/// The sensors a run can simulate, by the names `--sensor` takes: the corner look-up table
/// of Chapters 4–5, the same camera also reporting the floor boundary, rendered images
/// through the Chapter 2 pipeline, and those images with the floor-boundary detector.
pub const SENSOR_NAMES: [&str; 4] = ["corners", "corners+floor", "vision", "vision+floor"];

impl RunSettings {
    /// Chooses the sensor by its name (one of [`SENSOR_NAMES`]): images or the look-up table,
    /// and whether the camera also reports the floor boundary (with the default camera's
    /// [`GroundPlane`]). Call it before [`Self::tell_explorer_the_robot`].
    pub fn set_sensor(&mut self, name: &str) -> Result<(), String> {
        let (vision, floor) = match name {
            "corners" => (false, false),
            "corners+floor" => (false, true),
            "vision" => (true, false),
            "vision+floor" => (true, true),
            other => {
                return Err(format!(
                    "unknown sensor {other:?} (available: {})",
                    SENSOR_NAMES.join(", ")
                ));
            }
        };
        self.vision = vision;
        self.explorer.sensing.floor = floor.then(GroundPlane::default);
        Ok(())
    }

    /// The name of the sensor these settings simulate (see [`Self::set_sensor`]).
    pub fn sensor_name(&self) -> &'static str {
        match (self.vision, self.explorer.sensing.floor.is_some()) {
            (true, true) => "vision+floor",
            (true, false) => "vision",
            (false, true) => "corners+floor",
            (false, false) => "corners",
        }
    }

    /// Tells the explorer what the simulated robot is ([`data_sheet`]): its settings are
    /// made to fit the sensor and the noise of this run. Call it after choosing the sensor
    /// and noise, and before any explicit override of the explorer's settings.
    pub fn tell_explorer_the_robot(&mut self) {
        let sheet = data_sheet(self.vision, &self.corner_noise, &self.odometry_noise);
        self.explorer.apply_data_sheet(&sheet);
    }
}
