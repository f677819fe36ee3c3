//! Map building from camera images (thesis Chapter 2).
//!
//! The robot carries one pan-only colour camera. From each image only the five central scan
//! lines are read; the pipeline turns them into world features with a confidence:
//!
//! ```text
//!  image ──► vertical edges ──► back-projected lines ──► accumulator ──► peaks ──► features
//!  (§2.3)    5×5 mask, NMS,      eq 2.8–2.11, through     25 mm cells,    NMS +    Cf = 1 − S/V²,
//!            RGB gradient g      the camera model         every pair of   thresh.  Bhattacharyya
//!                                eq 2.1–2.6               lines from two           merge (eq 2.16)
//!                                                         views, eq 2.12–2.15
//!        ▲                                                                          │
//!        └──── camera pose: odometry, corrected from three world–image matches ◄────┘
//!              (eq 2.33 heading, eq 2.40 position, mean shift over all triples, §2.7)
//! ```
//!
//! | module | thesis | what |
//! |---|---|---|
//! | [`camera`] | §2.4, eq 2.1–2.6, 2.26 | the 1D pinhole camera: `X' = U0 + Ku·f · A1/A2` |
//! | [`calibration`] | §2.4.1, eq 2.7 | `Ku·f`, `U0` from a chart, robust by mean shift |
//! | [`mean_shift`] | §2.4.1, §2.7 | the robust mean (Comaniciu & Meer) |
//! | [`edges`] | §2.3, Fig 2.3 | scan lines, the 5×5 mask, non-maxima suppression |
//! | [`backprojection`] | §2.4.2, §2.5.1, eq 2.8–2.15 | lines from pixels, `Cm`, the Gaussian error model |
//! | [`accumulator`] | §2.5–2.6, eq 2.13 | the sparse evidence grid, `S`, `V`, peaks |
//! | [`features`] | §2.5.2, eq 2.16 | map features, Bhattacharyya distance, fusion |
//! | [`pose_estimation`] | §2.7, eq 2.17–2.40 | camera pose from matches; odometry noise |
//! | [`mapper`] | Ch 2 | the frame-by-frame pipeline and its output for the world map |
//! | [`front_end`] | Ch 2 → §4.4 | frames in, the corner observations the explorer integrates out |
//! | [`floor_boundary`] | — (ours), eq F.1–F.3 | where the floor meets the walls in each column: the floor profile |
//!
//! Images enter as [`edges::ScanLines`] (a few RGB rows) and, for the floor boundary, as a
//! [`floor_boundary::FloorImage`] (the rows below the horizon); loading PNG files is left to the
//! caller so this crate needs no image codec. Everything is deterministic: no randomness in the
//! pipeline, outputs sorted by id or cell index.

pub mod accumulator;
pub mod backprojection;
pub mod calibration;
pub mod camera;
pub mod edges;
pub mod features;
pub mod floor_boundary;
pub mod front_end;
pub mod mapper;
pub mod mean_shift;
pub mod pose_estimation;

pub use camera::CameraIntrinsics;
pub use edges::{ImageEdge, ScanLines};
pub use features::MappedFeature;
pub use floor_boundary::{FloorBoundaryConfig, FloorImage, FloorRejection};
pub use front_end::VisionFrontEnd;
pub use mapper::{FrameOutput, Mapper, MapperConfig};
