//! The options `explore` and `bench` share: the distance and time budgets (`--max-distance`,
//! `--max-time`) and the motion model the time is counted in (`--motion`).

use anyhow::{Result, bail};
use clap::Args;
use vantage_explorer::planning::MotionModel;

/// `--max-time` and `--motion`.
#[derive(Debug, Args)]
pub struct TimeArgs {
    /// Stop once this much time has passed, seconds, by the motion model (--motion): every
    /// move's turns and drive at the robot's rates plus one view. The first budget reached
    /// (--max-moves, --max-distance, --max-time) ends the run.
    #[arg(long, value_name = "SECONDS")]
    pub max_time: Option<f64>,
    /// The motion model that times each move: drive speed in m/s, turn rate in °/s, seconds
    /// per view; any subset of the keys, the rest at their defaults (drive=0.3,turn=45,view=1).
    #[arg(long, value_name = "drive=M_PER_S,turn=DEG_PER_S,view=S")]
    pub motion: Option<String>,
}

impl TimeArgs {
    /// The checked time budget and motion model.
    pub fn resolve(&self) -> Result<(Option<f64>, MotionModel)> {
        let max_time = non_negative("--max-time", "seconds", self.max_time)?;
        let motion = match &self.motion {
            Some(text) => parse_motion(text)?,
            None => MotionModel::default(),
        };
        Ok((max_time, motion))
    }
}

/// `value` when it is a non-negative finite number (or absent); an error naming `flag`.
pub fn non_negative(flag: &str, unit: &str, value: Option<f64>) -> Result<Option<f64>> {
    match value {
        Some(v) if !(v.is_finite() && v >= 0.0) => {
            bail!("{flag} must be a non-negative number of {unit}, got {v}")
        }
        v => Ok(v),
    }
}

/// The keys `--motion` takes, with their units.
const MOTION_KEYS: &str = "drive (m/s), turn (°/s), view (s)";

/// Parses `--motion`: comma-separated `KEY=VALUE` of `drive` (m/s), `turn` (°/s) and `view`
/// (s), any subset, the rest from [`MotionModel::default`]; then [`MotionModel::validate`].
pub fn parse_motion(text: &str) -> Result<MotionModel> {
    let mut model = MotionModel::default();
    let mut given: Vec<&str> = Vec::new();
    for part in text.split(',').map(str::trim) {
        let Some((key, value)) = part.split_once('=') else {
            bail!("--motion: expected KEY=VALUE, got {part:?} (keys: {MOTION_KEYS})");
        };
        let key = key.trim();
        let value = value.trim();
        let number: f64 = value
            .parse()
            .map_err(|_| anyhow::anyhow!("--motion: {key}: {value:?} is not a number"))?;
        match key {
            "drive" => model.drive_mps = number,
            "turn" => model.turn_radps = number.to_radians(),
            "view" => model.view_s = number,
            other => bail!("--motion: unknown key {other:?} (keys: {MOTION_KEYS})"),
        }
        if given.contains(&key) {
            bail!("--motion: {key} is given twice");
        }
        given.push(key);
    }
    if let Err(e) = model.validate() {
        let (key, requirement, value) = match e.field {
            "drive_mps" => ("drive", "a positive speed in m/s", e.value),
            "turn_radps" => ("turn", "a positive rate in °/s", e.value.to_degrees()),
            _ => ("view", "a non-negative number of seconds", e.value),
        };
        bail!("--motion: {key} must be {requirement}, got {value}");
    }
    Ok(model)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn motion_takes_any_subset_of_keys() {
        let m = parse_motion("drive=0.5, view=0").unwrap();
        assert!((m.drive_mps - 0.5).abs() < 1e-12);
        assert!(m.view_s.abs() < 1e-12);
        assert!((m.turn_radps - MotionModel::default().turn_radps).abs() < 1e-12);
        let m = parse_motion("turn=90").unwrap();
        assert!((m.turn_radps - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        assert!((m.drive_mps - MotionModel::default().drive_mps).abs() < 1e-12);
    }

    #[test]
    fn bad_motion_names_the_key() {
        for (text, needle) in [
            ("speed=1", "speed"),
            ("drive=fast", "drive"),
            ("turn=0", "turn"),
            ("view=-1", "view"),
            ("drive=NaN", "drive"),
            ("drive", "KEY=VALUE"),
            ("drive=1,drive=2", "twice"),
        ] {
            let e = parse_motion(text).unwrap_err().to_string();
            assert!(e.contains("--motion") && e.contains(needle), "{text}: {e}");
        }
    }

    #[test]
    fn budgets_must_be_non_negative_and_finite() {
        assert_eq!(
            non_negative("--max-time", "seconds", Some(0.0)).unwrap(),
            Some(0.0)
        );
        assert_eq!(non_negative("--max-time", "seconds", None).unwrap(), None);
        for bad in [-1.0, f64::NAN, f64::INFINITY] {
            let e = non_negative("--max-time", "seconds", Some(bad)).unwrap_err();
            assert!(e.to_string().contains("--max-time"), "{e}");
        }
    }
}
