//! From a [`Sensor`]'s reading to the explorer's world map: corners pass through, frames go
//! through the Chapter 2 front end first.
//!
//! The front end is the explorer's, not the sensor's: a frame is mapped at the camera pose
//! the explorer believes in ([`Explorer::camera_estimate`]), so a simulated camera, a recorded
//! sequence and a real camera all hand over nothing but pixels.

use super::{Reading, Sensor};
use crate::exploration::Explorer;
use crate::observation::{CornerObservation, FloorProfile};
use crate::vision::VisionFrontEnd;
use crate::world_map::{MapError, MapUpdate};
use vantage_geometry::Pose;

/// What turns readings into corners: nothing for a corner sensor, the Chapter 2 pipeline for
/// a camera that gives frames.
#[derive(Debug, Clone, Default)]
pub struct FrontEnd {
    vision: Option<Box<VisionFrontEnd>>,
}

/// A reading the front end cannot use.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FrontEndError {
    /// A frame arrived but the front end has no vision pipeline ([`FrontEnd::corners_only`]).
    #[error("the sensor gave a camera frame, but the explorer has no vision front end")]
    FrameWithoutVision,
}

impl FrontEnd {
    /// For a sensor that reports corners itself.
    pub fn corners_only() -> Self {
        Self::default()
    }

    /// For a camera that gives frames: `vision` maps them.
    pub fn vision(vision: VisionFrontEnd) -> Self {
        Self {
            vision: Some(Box::new(vision)),
        }
    }

    /// The vision pipeline, when there is one.
    pub fn vision_front_end(&self) -> Option<&VisionFrontEnd> {
        self.vision.as_deref()
    }

    /// The corners of `reading`, in the camera frame of `believed_camera_in_world`, and its
    /// floor profile when the reading has one.
    pub fn perceive(
        &mut self,
        reading: Reading,
        believed_camera_in_world: &Pose,
    ) -> Result<(Vec<CornerObservation>, Option<FloorProfile>), FrontEndError> {
        match (reading, self.vision.as_mut()) {
            (Reading::Corners(corners), _) => Ok((corners, None)),
            (Reading::CornersAndFloor(corners, floor), _) => Ok((corners, Some(floor))),
            (Reading::Frame(frame), Some(vision)) => {
                Ok((vision.corners(&frame, believed_camera_in_world), None))
            }
            (Reading::FrameAndFloor(frame, floor), Some(vision)) => {
                // A frame the floor detector cannot trust gives no floor rays this view.
                let profile = vision.floor_profile(&floor).ok();
                Ok((vision.corners(&frame, believed_camera_in_world), profile))
            }
            (Reading::Frame(_) | Reading::FrameAndFloor(..), None) => {
                Err(FrontEndError::FrameWithoutVision)
            }
        }
    }
}

/// Why a look failed.
#[derive(Debug, thiserror::Error)]
pub enum LookError<S> {
    /// The sensor could not read.
    #[error("sensor: {0}")]
    Sensor(S),
    /// The reading did not fit the front end.
    #[error(transparent)]
    FrontEnd(#[from] FrontEndError),
    /// The world map refused the observations.
    #[error("world map: {0}")]
    Map(#[from] MapError),
}

/// Reads `sensor` from the current pose and integrates what it saw into `explorer`'s map.
pub fn look<S: Sensor + ?Sized>(
    explorer: &mut Explorer,
    sensor: &mut S,
    front_end: &mut FrontEnd,
) -> Result<MapUpdate, LookError<S::Error>> {
    let reading = sensor.read().map_err(LookError::Sensor)?;
    let (corners, floor) = front_end.perceive(reading, &explorer.camera_estimate())?;
    Ok(explorer.observe_with_floor(&corners, floor.as_ref())?)
}
