//! How the whole-map planner approaches the target it chose: the first leg of the path when
//! the path rule accepts it; otherwise a look at the floor the leg needs, a standoff view of
//! floor too near the camera to be seen, or a closed step and a drive over proven floor.

use super::WholeMap;
use crate::exploration::safety::{FloorTrust, unproven_point};
use crate::exploration::strategy::StrategyContext;
use crate::planning::path_layer::{PathLayer, Step};
use crate::planning::standoff;
use crate::planning::viewpoints::Viewpoint;
use crate::robot::Move;
use serde::{Deserialize, Serialize};
use vantage_geometry::{Pose, Vec2, angle_between};

/// A robot facing the start of its path within this looks along it already, radians (20°).
const LOOK_ALONG_RAD: f64 = 0.35;
/// Headings this close count as facing the target's heading, radians (2°).
const FACING_RAD: f64 = 0.035;

/// The path layer over proven floor, built at most once a decision and only when a
/// target's path needs it.
pub(super) struct ProvenLayer<'a> {
    pub(super) cell: std::cell::OnceCell<Option<PathLayer>>,
    pub(super) build: &'a dyn Fn() -> Option<PathLayer>,
}

/// A first leg the robot could not drive: it faced the floor the leg needs, looked, and the
/// leg was still unsafe (its floor unproven, or too near what the map holds: the layer's
/// test of a cell is a disc at its centre, the leg's the path rule's band). The layer leaves
/// the step out while the leg stays unsafe; otherwise a path through it from a neighbouring
/// cell draws the robot back to where it cannot go on, and two targets whose paths cross
/// there keep it shuttling between them.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub(super) struct ClosedStep {
    pub(super) step: Step,
    pub(super) from: Vec2,
    pub(super) to: Vec2,
}

/// Standoffs for spots nearer than this to one already taken are not taken again, metres.
const STANDOFF_SPACING_M: f64 = 0.5;

/// The move [`WholeMap::move_towards`] hands out, and what it means for the commitment.
pub(super) struct Towards {
    pub(super) mv: Move,
    /// The plan's waypoints, for the replay.
    pub(super) plan: Vec<Vec2>,
    /// The move ends at the target: the next view is the target's.
    pub(super) arriving: bool,
    /// A detour away from the target (a standoff view): the path to it grows on purpose and
    /// the move does not count against [`super::PATIENCE`].
    pub(super) detour: bool,
}

impl Towards {
    fn turn(turn_rad: f64, arriving: bool) -> Self {
        Self {
            mv: Move::rotate(turn_rad),
            plan: Vec::new(),
            arriving,
            detour: false,
        }
    }

    fn drive(
        robot: &Pose,
        dir: f64,
        distance_m: f64,
        view: f64,
        plan: Vec<Vec2>,
        arriving: bool,
    ) -> Self {
        Self {
            mv: Move::towards(robot, dir, distance_m, view),
            plan,
            arriving,
            detour: false,
        }
    }
}

impl WholeMap {
    /// The move towards `v`, or `None` when no safe first leg exists.
    pub(super) fn move_towards(
        &mut self,
        ctx: &StrategyContext<'_>,
        layer: &PathLayer,
        proven: &ProvenLayer<'_>,
        v: &Viewpoint,
    ) -> Option<Towards> {
        let robot = ctx.robot;
        let cell_m = ctx.memory.area().cell_m();
        if v.cell == layer.start() || (v.position - robot.position).length() < 0.5 * cell_m {
            let turn = angle_between(robot.heading_rad, v.heading_rad);
            if turn.abs() < FACING_RAD {
                return None;
            }
            return Some(Towards::turn(turn, true));
        }
        let Some(legs) = layer.smoothed(ctx, robot.position, v.cell, self.settings.max_leg_m)
        else {
            // No safe first leg: the floor ahead on the path is not proven yet. Face the
            // first floor the drive to the path's first cell needs and no view has proven
            // (or the cell itself when the map blocks the drive) and look: the view proves the
            // floor it sees. A spot beside the path, ahead of its end, lies off the path's
            // direction, and a view along the path leaves it out of the field of view.
            let first_cell = *layer.cells_to(v.cell).first()?;
            let first = layer.centre(first_cell);
            let unproven = unproven_point(ctx, robot.position, first);
            let spot = unproven.unwrap_or(first);
            if unproven.is_some()
                && let Some(towards) = self.standoff(ctx, layer, spot)
            {
                return Some(towards);
            }
            let d = spot - robot.position;
            let turn = angle_between(robot.heading_rad, d.y.atan2(d.x));
            if turn.abs() > LOOK_ALONG_RAD {
                return Some(Towards::turn(turn, false));
            }
            // The last view faced that floor and left the drive unsafe (`smoothed` found no
            // safe leg, to the first cell either): close the step.
            let step = (layer.start(), first_cell);
            if !self.closed.iter().any(|c| c.step == step) {
                self.closed.push(ClosedStep {
                    step,
                    from: robot.position,
                    to: first,
                });
            }
            // Facing it already: go as far towards the target as proven floor allows, to the
            // proven cell nearest it, and look from there.
            let proven = proven.cell.get_or_init(proven.build).as_ref()?;
            let cell = proven.nearest_reachable(v.position, ctx.config.robot.range_m)?;
            if cell == proven.start() {
                return None;
            }
            let legs = proven.smoothed(ctx, robot.position, cell, self.settings.max_leg_m)?;
            let w = *legs.first()?;
            let d = w - robot.position;
            let dir = d.y.atan2(d.x);
            return Some(Towards::drive(&robot, dir, d.length(), dir, legs, false));
        };
        let w = *legs.first()?;
        let d = w - robot.position;
        let dir = d.y.atan2(d.x);
        let arriving = legs.len() == 1;
        // On the way, when views must prove the floor, the view at the leg's end looks along
        // the next leg: it proves the floor that leg needs (the rule drives only proven
        // floor), and the turn it costs is the one the next move would make before driving.
        // The corner camera's seen-area rule needs no proof, and the view looks along the leg
        // just driven.
        let looking = FloorTrust::of(ctx).needs_looking();
        let view = match legs.get(1) {
            _ if arriving => v.heading_rad,
            Some(&next) if looking => {
                let e = next - w;
                e.y.atan2(e.x)
            }
            _ => dir,
        };
        Some(Towards::drive(
            &robot,
            dir,
            d.length(),
            view,
            legs,
            arriving,
        ))
    }

    /// The move to a standoff view of `spot`, floor the next leg needs and no view has been
    /// able to prove: it lies too near the camera to be seen from here
    /// ([`crate::planning::standoff`]). `None` without a floor camera, when a view from here
    /// can prove it (facing it is the look), when some view could already, when a standoff
    /// for it has been taken, or when no cell one safe leg away sees it.
    fn standoff(
        &mut self,
        ctx: &StrategyContext<'_>,
        layer: &PathLayer,
        spot: Vec2,
    ) -> Option<Towards> {
        let ground = ctx.config.sensing.floor.as_ref()?;
        let robot = ctx.robot;
        let d = spot - robot.position;
        let facing = Pose {
            position: robot.position,
            heading_rad: d.y.atan2(d.x),
        };
        let camera = ctx.config.robot.camera_pose(&facing);
        if standoff::can_prove(ctx, ground, &camera, spot)
            || self
                .standoffs
                .iter()
                .any(|s| (*s - spot).length() < STANDOFF_SPACING_M)
            || standoff::seen_from_afar(ctx, ground, spot)
        {
            return None;
        }
        let w = standoff::standoff_cell(ctx, ground, layer, spot, self.settings.max_leg_m)?;
        self.standoffs.push(spot);
        let d = w - robot.position;
        let dir = d.y.atan2(d.x);
        let e = spot - w;
        let view = e.y.atan2(e.x);
        let mut towards = Towards::drive(&robot, dir, d.length(), view, vec![w], false);
        towards.detour = true;
        Some(towards)
    }
}
