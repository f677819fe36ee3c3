//! Recorded camera data as the explorer's [`Sensor`]: a directory of PNG frames and
//! `odometry.csv`, read frame by frame as a camera would give them.
//!
//! Format: the PNG images and `odometry.csv`, one row per frame in the order taken, after one
//! header line:
//!
//! ```text
//! frame,file,x_m,y_m,heading_deg
//! 0,frame_000.png,4.650,3.500,0.000
//! ```
//!
//! `file` is relative to the directory; `x_m, y_m, heading_deg` is the *camera* pose reported
//! by odometry (metres, degrees anticlockwise from +x; the map builder uses only its changes
//! between frames after the first). Each [`Sensor::read`] loads the next
//! frame and hands over its central five rows (§2.3) as [`Reading::Frame`]; the odometry is
//! read beside it ([`RecordedFrame::odometry_camera_in_world`]). The explorer's vision front
//! end (`vantage mapbuild --frames-dir`) maps them as it maps a simulated camera's frames.

use std::path::{Path, PathBuf};
use vantage_explorer::robot_io::{Reading, Sensor};
use vantage_explorer::vision::ScanLines;
use vantage_explorer::vision::edges::ScanLinesError;
use vantage_geometry::Pose;

/// One recorded frame: its image file and the odometry's camera pose when it was taken.
#[derive(Debug, Clone, PartialEq)]
pub struct RecordedFrame {
    /// The PNG image.
    pub file: PathBuf,
    /// The camera pose by odometry, metres and radians.
    pub odometry_camera_in_world: Pose,
}

/// Why recorded data could not be read.
#[derive(Debug, thiserror::Error)]
pub enum RecordedError {
    /// A file could not be read.
    #[error("cannot read {}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A line of `odometry.csv` is malformed.
    #[error("{} line {line}: {message}", path.display())]
    Syntax {
        /// The odometry file.
        path: PathBuf,
        /// Line number, from 1.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// `odometry.csv` lists no frames.
    #[error("{}: no frames", .0.display())]
    NoFrames(PathBuf),
    /// An image could not be decoded.
    #[error("cannot read image {}", path.display())]
    Image {
        /// The image.
        path: PathBuf,
        /// Why.
        source: image::ImageError,
    },
    /// An image is too small for the scan lines.
    #[error("{}: no scan lines in this image", path.display())]
    ScanLines {
        /// The image.
        path: PathBuf,
        /// Why.
        source: ScanLinesError,
    },
    /// Every frame has been read.
    #[error("the recording has no more frames")]
    Exhausted,
}

/// A recorded sequence, read in order.
#[derive(Debug, Clone)]
pub struct RecordedFrames {
    frames: Vec<RecordedFrame>,
    next: usize,
}

impl RecordedFrames {
    /// The sequence in `dir` (its `odometry.csv`; images are loaded as they are read).
    pub fn open(dir: &Path) -> Result<Self, RecordedError> {
        let path = dir.join("odometry.csv");
        let text = std::fs::read_to_string(&path).map_err(|source| RecordedError::Read {
            path: path.clone(),
            source,
        })?;
        let mut frames = Vec::new();
        for (n, line) in text.lines().enumerate() {
            let line = line.trim();
            if line.is_empty() || line.starts_with('#') || line.starts_with("frame") {
                continue;
            }
            let syntax = |message: String| RecordedError::Syntax {
                path: path.clone(),
                line: n + 1,
                message,
            };
            let parts: Vec<&str> = line.split(',').map(str::trim).collect();
            if parts.len() != 5 {
                return Err(syntax("expected frame,file,x_m,y_m,heading_deg".into()));
            }
            let num = |s: &str| match s.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                Ok(_) => Err(syntax(format!("{s:?} is not finite"))),
                Err(_) => Err(syntax(format!("{s:?} is not a number"))),
            };
            let (x_m, y_m, heading_deg) = (num(parts[2])?, num(parts[3])?, num(parts[4])?);
            frames.push(RecordedFrame {
                file: dir.join(parts[1]),
                odometry_camera_in_world: Pose::new(x_m, y_m, heading_deg.to_radians()),
            });
        }
        if frames.is_empty() {
            return Err(RecordedError::NoFrames(path));
        }
        Ok(Self { frames, next: 0 })
    }

    /// Every frame of the sequence, in order.
    pub fn frames(&self) -> &[RecordedFrame] {
        &self.frames
    }
}

/// The central five rows of the image at `path` (§2.3).
fn load_scan_lines(path: &Path) -> Result<ScanLines, RecordedError> {
    let img = image::open(path)
        .map_err(|source| RecordedError::Image {
            path: path.to_path_buf(),
            source,
        })?
        .to_rgb8();
    let (w, h) = (img.width() as usize, img.height() as usize);
    ScanLines::from_frame(w, h, img.as_raw(), h / 2).map_err(|source| RecordedError::ScanLines {
        path: path.to_path_buf(),
        source,
    })
}

impl Sensor for RecordedFrames {
    type Error = RecordedError;

    /// The next frame's scan lines.
    fn read(&mut self) -> Result<Reading, RecordedError> {
        let frame = self.frames.get(self.next).ok_or(RecordedError::Exhausted)?;
        let lines = load_scan_lines(&frame.file)?;
        self.next += 1;
        Ok(Reading::Frame(lines))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn recording(csv: &str) -> (tempfile::TempDir, Result<RecordedFrames, RecordedError>) {
        let dir = tempfile::tempdir().expect("a temporary directory");
        std::fs::write(dir.path().join("odometry.csv"), csv).expect("odometry.csv written");
        let frames = RecordedFrames::open(dir.path());
        (dir, frames)
    }

    #[test]
    fn odometry_rows_become_frames_read_in_order() {
        let (dir, frames) =
            recording("frame,file,x_m,y_m,heading_deg\n0,a.png,1,2,90\n1,b.png,1,3,90\n");
        let mut frames = frames.expect("two frames");
        assert_eq!(frames.frames().len(), 2);
        let first = &frames.frames()[0];
        assert_eq!(first.file, dir.path().join("a.png"));
        assert!(
            (first.odometry_camera_in_world.heading_rad - std::f64::consts::FRAC_PI_2).abs()
                < 1e-12
        );
        // The images are loaded when read: a.png does not exist.
        assert!(matches!(frames.read(), Err(RecordedError::Image { .. })));
    }

    #[test]
    fn malformed_odometry_names_its_line() {
        let (_dir, frames) = recording("frame,file,x_m,y_m,heading_deg\n0,a.png,1,zz,0\n");
        assert!(matches!(frames, Err(RecordedError::Syntax { line: 2, .. })));
        let (_dir, frames) = recording("frame,file,x_m,y_m,heading_deg\n");
        assert!(matches!(frames, Err(RecordedError::NoFrames(_))));
    }
}
