//! The explorer's view memory, updated incrementally after every view, equals a memory rebuilt
//! from the same map and every view — on scenes where obstacles appear, move and vanish.

use vantage::explorer::exploration::strategies::{Measure, ViewImprovement};
use vantage::explorer::exploration::{Explorer, ExplorerConfig};
use vantage::explorer::localisation::OdometryModel;
use vantage::explorer::region::Region;
use vantage::explorer::view_memory::ViewMemory;
use vantage::scene::load;
use vantage::sim::robot::SimRobot;
use vantage::sim::sensor::{CornerNoise, CornerSensor};

/// Runs `views` views of the joint strategy on `scene_name` and checks the memory after each.
fn incremental_equals_rebuilt(scene_name: &str, noise: CornerNoise, views: usize) -> usize {
    let config = ExplorerConfig::default();
    let scene = load(scene_name, config.robot.radius_m).expect("scene");
    let mut robot = SimRobot::new(
        scene.start,
        config.robot.radius_m,
        OdometryModel::default(),
        5,
    );
    let mut sensor = CornerSensor::new(config.robot.fov_rad, config.robot.range_m, noise, 5);
    let mut explorer = Explorer::new(config, Region::new(scene.region.clone()), scene.start);
    let mut strategy = ViewImprovement::new(Measure::Joint);
    for k in 0..views {
        if k > 0 {
            let Ok(d) = explorer.next_move(&mut strategy) else {
                break;
            };
            let out = robot.execute(&scene, &d.mv);
            explorer.apply_odometry(&out.odometry);
        }
        let camera = config.robot.camera_pose(&robot.true_pose());
        explorer
            .observe(&sensor.observe(&scene, &camera))
            .expect("finite observations");
        let mut rebuilt = ViewMemory::new(config.memory, explorer.region());
        rebuilt.update(
            explorer.region(),
            explorer.map(),
            explorer.views(),
            &config.robot,
        );
        assert!(
            *explorer.memory() == rebuilt,
            "{scene_name}: memory after view {k} differs from a rebuild"
        );
    }
    explorer.memory().rebuilds()
}

#[test]
fn the_incremental_view_memory_equals_a_rebuild() {
    let noisy = CornerNoise {
        bearing_sigma_rad: 0.01,
        range_sigma_m: 0.04,
    };
    let cases = [
        ("hidden-room", noisy, 50),
        ("complex", CornerNoise::default(), 60),
        ("generated:3", CornerNoise::default(), 50),
    ];
    for (scene, noise, views) in cases {
        let reassessed = incremental_equals_rebuilt(scene, noise, views);
        // The obstacles must have changed often enough to exercise the re-assessment.
        assert!(reassessed >= 5, "{scene}: re-assessed {reassessed} times");
    }
}
