//! Helpers shared by the modules of the test suite.

pub mod budget;
pub mod cli;
pub mod event_runs;
pub mod reference;
