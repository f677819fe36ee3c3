//! `examples/own_robot.rs`: a stand-in robot driven through the `Sensor` and `Motion` traits
//! explores its room.

#[allow(dead_code)] // the example's `main` is not called here
#[path = "../examples/own_robot.rs"]
mod own_robot;

use vantage::explorer::exploration::Termination;

#[test]
fn the_stand_in_robot_maps_its_room_without_bumping() {
    let (explorer, explored) = own_robot::explore_room(200).expect("the stand-in robot explores");
    assert_eq!(explored.bumps, 0);
    assert!(explored.strategy_moves > 0, "{explored:?}");
    assert_ne!(explored.termination, Termination::InitialScan);
    // The room's four corners and the wall's two ends, each mapped once within a centimetre.
    let features = explorer.map().features();
    assert_eq!(features.len(), own_robot::CORNERS.len(), "{features:?}");
    for f in features {
        let near = own_robot::CORNERS
            .iter()
            .any(|&c| (f.position - vantage::geometry::Vec2::from(c)).length() < 0.01);
        assert!(near, "{f:?}");
    }
}
