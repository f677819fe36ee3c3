//! The one error every reader of scenes returns: which source, which field, and why.
//!
//! The TOML format, the importers and the validation all answer with a [`SceneError`], so a
//! caller reports a bad file the same way whatever its kind, and no reader panics on user data.

/// A scene that could not be used, with where and why.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{origin}: {field}: {reason}")]
pub struct SceneError {
    /// The file path or built-in name.
    pub origin: String,
    /// The offending field, e.g. `wall[3].points[1]`, or `file` for I/O and syntax errors.
    pub field: String,
    /// What is wrong.
    pub reason: String,
}

impl SceneError {
    pub(crate) fn new(origin: &str, field: impl Into<String>, reason: impl Into<String>) -> Self {
        Self {
            origin: origin.to_string(),
            field: field.into(),
            reason: reason.into(),
        }
    }
}
