//! A run as a Rerun recording (`.rrd`), for people who already watch their robots in the
//! [Rerun](https://rerun.io) viewer.
//!
//! The recording is made from the same [`ReplayFile`] as `report.html`, so both show the same
//! run and the export needs nothing the run did not already keep. Entities, all in the
//! world frame (metres, x right, y up):
//!
//! ```text
//! scene/walls        static   ground-truth walls (grey)
//! scene/region       static   the explorable region's outline
//! map/lines          per view construction lines, blue where Co ≥ the obstacle threshold,
//!                             light grey below (thesis Fig 4.8); width grows with Co
//! map/features       per view world features, labelled by id
//! robot/view         per view the camera position and heading (arrow)
//! robot/fov          per view the two edges of the field of view
//! robot/path         per view the camera positions so far
//! robot/target       per move the strategy's target position, if it had one
//! curves/area_pct, curves/obstacles_pct, curves/ij      scalars over the `move` timeline
//! ```
//!
//! Time is the `move` sequence: view `k` of the replay (0 = the initial view) is logged at
//! `move = k`, so scrubbing the viewer's timeline steps through the run as the report's slider
//! does. A second timeline, `distance_m`, lets the curves be read against distance as in the
//! thesis.
//!
//! Rerun keeps only the latest value of an entity at a time point, so the path is re-logged
//! whole at each view. For very long runs that would grow quadratically; beyond
//! [`MAX_PATH_LOGS`] views the path is re-logged only every few views.
//!
//! The file is written atomically like every other output: to a temporary name first, then
//! renamed once the stream has been flushed and closed.

use crate::run::replay::{MapState, ReplayFile};
use anyhow::{Context, Result, bail};
use rerun::{
    Arrows2D, Color, LineStrips2D, Points2D, RecordingStream, RecordingStreamBuilder, Scalars,
};
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

/// Above this many views the path is re-logged only every `views / MAX_PATH_LOGS` views.
pub const MAX_PATH_LOGS: usize = 500;

/// The application id the recordings carry (the viewer groups recordings by it).
pub const APPLICATION_ID: &str = "vantage";

const WALL: [u8; 4] = [90, 90, 90, 255];
const REGION: [u8; 4] = [120, 160, 120, 160];
const OBSTACLE: [u8; 4] = [31, 119, 180, 255];
const CONSTRUCTION: [u8; 4] = [170, 170, 170, 150];
const FEATURE: [u8; 4] = [214, 39, 40, 255];
const CAMERA: [u8; 4] = [255, 127, 14, 255];
const PATH: [u8; 4] = [255, 127, 14, 140];
const FOV: [u8; 4] = [255, 127, 14, 90];

/// A colour from unmultiplied RGBA bytes.
fn color([r, g, b, a]: [u8; 4]) -> Color {
    Color::from_unmultiplied_rgba(r, g, b, a)
}

fn xy(x: f64, y: f64) -> [f32; 2] {
    [x as f32, y as f32]
}

/// Writes `replay` as a Rerun recording at `path` (atomically).
pub fn write(path: &Path, replay: &ReplayFile) -> Result<()> {
    let tmp = temporary_path(path)?;
    let result = (|| -> Result<()> {
        let rec = RecordingStreamBuilder::new(APPLICATION_ID)
            .save(&tmp)
            .with_context(|| format!("{}: cannot start a Rerun recording", tmp.display()))?;
        log_run(&rec, replay)?;
        rec.flush_blocking()
            .with_context(|| format!("{}: cannot flush the Rerun recording", tmp.display()))?;
        // Dropping the last handle closes the file sink.
        drop(rec);
        Ok(())
    })();
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(e);
    }
    std::fs::rename(&tmp, path)
        .with_context(|| format!("{}: cannot move the recording into place", path.display()))?;
    Ok(())
}

fn temporary_path(path: &Path) -> Result<PathBuf> {
    let Some(name) = path.file_name() else {
        bail!("{}: not a file name", path.display());
    };
    let mut tmp_name = std::ffi::OsString::from(".");
    tmp_name.push(name);
    tmp_name.push(".tmp");
    Ok(path.with_file_name(tmp_name))
}

fn log_run(rec: &RecordingStream, replay: &ReplayFile) -> Result<()> {
    let walls: Vec<Vec<[f32; 2]>> = replay
        .walls
        .iter()
        .map(|w| vec![xy(w[0], w[1]), xy(w[2], w[3])])
        .collect();
    rec.log_static(
        "scene/walls",
        &LineStrips2D::new(walls)
            .with_colors([color(WALL)])
            .with_radii([0.03]),
    )?;
    let mut outline: Vec<[f32; 2]> = replay.region.iter().map(|p| xy(p[0], p[1])).collect();
    if let Some(&first) = outline.first() {
        outline.push(first);
    }
    rec.log_static(
        "scene/region",
        &LineStrips2D::new([outline])
            .with_colors([color(REGION)])
            .with_radii([0.015]),
    )?;

    let half_fov = replay.fov_rad / 2.0;
    let path_every = replay.steps.len().div_ceil(MAX_PATH_LOGS).max(1);
    let mut state = MapState::default();
    let mut path: Vec<[f32; 2]> = Vec::with_capacity(replay.steps.len());
    for (k, step) in replay.steps.iter().enumerate() {
        rec.set_time_sequence("move", k as i64);
        // Step k ≥ 1 follows move k − 1; step 0 is the start.
        let brief = k.checked_sub(1).and_then(|m| replay.moves.get(m));
        rec.set_duration_secs("distance_m", brief.map_or(0.0, |b| b.distance_m));
        state.apply(step);
        log_map(rec, &state, replay.obstacle_co)?;

        let [x, y, heading] = step.view;
        let (dx, dy) = (heading.cos(), heading.sin());
        rec.log(
            "robot/view",
            &Arrows2D::from_vectors([xy(0.5 * dx, 0.5 * dy)])
                .with_origins([xy(x, y)])
                .with_colors([color(CAMERA)])
                .with_radii([0.03]),
        )?;
        let ray = |a: f64| {
            vec![
                xy(x, y),
                xy(
                    x + replay.range_m * (heading + a).cos(),
                    y + replay.range_m * (heading + a).sin(),
                ),
            ]
        };
        rec.log(
            "robot/fov",
            &LineStrips2D::new([ray(half_fov), ray(-half_fov)])
                .with_colors([color(FOV)])
                .with_radii([0.01]),
        )?;
        path.push(xy(x, y));
        if k % path_every == 0 || k + 1 == replay.steps.len() {
            rec.log(
                "robot/path",
                &LineStrips2D::new([path.clone()])
                    .with_colors([color(PATH)])
                    .with_radii([0.02]),
            )?;
        }
        if let Some(b) = brief {
            if let Some(t) = b.target {
                rec.log(
                    "robot/target",
                    &Points2D::new([xy(t[0], t[1])])
                        .with_colors([color(CAMERA)])
                        .with_radii([0.08]),
                )?;
            }
            rec.log("curves/area_pct", &Scalars::single(b.area_pct))?;
            rec.log("curves/obstacles_pct", &Scalars::single(b.obstacles_pct))?;
            if let Some(ij) = b.ij {
                rec.log("curves/ij", &Scalars::single(ij))?;
            }
        }
    }
    Ok(())
}

fn log_map(rec: &RecordingStream, state: &MapState, obstacle_co: f64) -> Result<()> {
    let mut strips = Vec::with_capacity(state.lines.len());
    let mut colors = Vec::with_capacity(state.lines.len());
    let mut radii = Vec::with_capacity(state.lines.len());
    for (&(a, b), &co) in &state.lines {
        let (Some(pa), Some(pb)) = (state.features.get(&a), state.features.get(&b)) else {
            continue;
        };
        strips.push(vec![xy(pa[0], pa[1]), xy(pb[0], pb[1])]);
        colors.push(color(if co >= obstacle_co {
            OBSTACLE
        } else {
            CONSTRUCTION
        }));
        radii.push((0.005 + 0.025 * co.clamp(0.0, 1.0)) as f32);
    }
    rec.log(
        "map/lines",
        &LineStrips2D::new(strips)
            .with_colors(colors)
            .with_radii(radii),
    )?;
    let positions: Vec<[f32; 2]> = state.features.values().map(|p| xy(p[0], p[1])).collect();
    let labels: Vec<String> = state.features.keys().map(|id| id.to_string()).collect();
    rec.log(
        "map/features",
        &Points2D::new(positions)
            .with_labels(labels)
            .with_colors([color(FEATURE)])
            .with_radii([0.05]),
    )?;
    Ok(())
}

/// What a `.rrd` file holds, read back with Rerun's own decoder.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct RrdContents {
    /// Application ids of the recordings in the file.
    pub applications: BTreeSet<String>,
    /// Entity paths with data, e.g. `/map/lines`.
    pub entities: BTreeSet<String>,
    /// Timeline names used by the data.
    pub timelines: BTreeSet<String>,
    /// Data chunks (Arrow messages).
    pub chunks: usize,
    /// Largest `move` sequence value seen.
    pub last_move: Option<i64>,
}

/// Reads a `.rrd` file with Rerun's decoder and lists what it holds. A file that is not a
/// Rerun recording, or is truncated, is an error naming the file.
pub fn inspect(path: &Path) -> Result<RrdContents> {
    use rerun::external::re_log_encoding::DecoderApp;
    use rerun::log::{Chunk, LogMsg};
    let file = std::fs::File::open(path).with_context(|| format!("{}", path.display()))?;
    let mut contents = RrdContents::default();
    for msg in DecoderApp::decode_lazy(std::io::BufReader::new(file)) {
        let msg =
            msg.with_context(|| format!("{}: not a readable Rerun recording", path.display()))?;
        match msg {
            LogMsg::SetStoreInfo(info) => {
                contents
                    .applications
                    .insert(info.info.application_id().to_string());
            }
            LogMsg::ArrowMsg(_, arrow) => {
                let chunk = Chunk::from_arrow_msg(&arrow)
                    .with_context(|| format!("{}: a chunk cannot be decoded", path.display()))?;
                contents.chunks += 1;
                contents.entities.insert(chunk.entity_path().to_string());
                for (name, column) in chunk.timelines() {
                    contents.timelines.insert(name.to_string());
                    if name.as_str() == "move" {
                        let last = column.times_raw().iter().copied().max();
                        contents.last_move = contents.last_move.max(last);
                    }
                }
            }
            _ => {}
        }
    }
    Ok(contents)
}
