//! vibrobed: event-driven molecular dynamics of inelastic, rotating hard disks in a vertically
//! vibrated container (Huang et al.), exact collision by collision.
#![warn(missing_docs)]

pub mod analyze;
pub mod checkpoint;
pub mod cli;
pub mod event;
pub mod math;
pub mod memory;
pub mod movie;
pub mod observer;
pub mod output;
pub mod physics;
pub mod plan;
pub mod predict;
pub mod report;
pub mod resumable;
pub mod scene;
pub mod stats;
pub mod step;
pub mod sweep;
pub mod trajectory;
