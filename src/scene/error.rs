//! The one error type of scene loading: every message names where (file:line:col, or the
//! `--set` argument) and which field (a dotted path such as `disks.placement[3].x_d`).

/// A scene that cannot be used, with the place and the field to fix. The CLI exits with code 2.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum SceneError {
    /// The file could not be read at all (no position exists).
    #[error("{origin}: cannot read the scene: {message}")]
    Read {
        /// The file as given on the command line.
        origin: String,
        /// The operating system's reason.
        message: String,
    },
    /// A problem at a place in the scene text (syntax, type or validation).
    #[error("{origin}:{line}:{col}: field `{field}`: {message}")]
    At {
        /// The file name, or `<built-in huang-fig1>` for the scene built into the binary.
        origin: String,
        /// Line, 1-based.
        line: usize,
        /// Column in characters, 1-based.
        col: usize,
        /// Dotted path of the field, e.g. `drive.gamma` (enum variants are stepped through).
        field: String,
        /// What is wrong and, where possible, what would be right.
        message: String,
    },
    /// A problem caused by a `--set path=value` argument.
    #[error("--set {arg}: field `{field}`: {message}")]
    Override {
        /// The argument as given, `path=value`.
        arg: String,
        /// Dotted path of the field concerned.
        field: String,
        /// What is wrong.
        message: String,
    },
}

impl SceneError {
    /// The dotted path of the field the error is about (empty for read errors).
    pub fn field(&self) -> &str {
        match self {
            SceneError::Read { .. } => "",
            SceneError::At { field, .. } | SceneError::Override { field, .. } => field,
        }
    }
}

/// One thing wrong with a scene.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Issue {
    /// Dotted path of the offending field, e.g. `disks.placement[3].x_d`.
    pub path: String,
    /// Other fields that take part (e.g. `disks.count` for a placement that does not fit), so
    /// that an error caused by a `--set` of one of them is reported at that `--set`.
    pub related: Vec<String>,
    /// What is wrong, with the allowed range.
    pub message: String,
}
