//! The initial scan (§4.4, §5.3): 16 views at 24° intervals, rotating on the spot — "fifteen
//! rotations to cover 360°" (§5.3; the same scan, docs/design.md, E1). Because the camera is offset
//! from the rotation centre, the scan moves the camera sideways and features can be
//! triangulated from it.

use super::strategy::Decision;
use crate::robot::Move;

/// One step of the scan: rotate by `step_rad` on the spot.
pub fn next_scan_move(step_rad: f64) -> Decision {
    Decision {
        mv: Move::rotate(step_rad),
        label: "initial-scan".into(),
        ..Decision::default()
    }
}
