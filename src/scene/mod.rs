//! Scene files: the RON format (plain serde data), loading with file:line:col errors,
//! `--set path=value` overrides, validation and the resource budget. Nothing outside this module sees RON.

pub mod budget;
pub mod derived;
pub mod error;
pub mod initial;
pub mod load;
pub mod model;
pub mod overrides;
pub mod source;
pub mod validate;

pub use budget::{Estimate, Limits};
pub use derived::Derived;
pub use error::SceneError;
pub use load::{PAPER_SCENE, load_scene, load_scene_str, load_scene_with};
pub use model::Scene;
