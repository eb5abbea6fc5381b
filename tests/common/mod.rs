//! Helpers shared by the integration tests. Each test binary compiles this module on its own,
//! so helpers one binary does not use are allowed to be dead there.

#![allow(dead_code)]

pub mod cli;
pub mod event_runs;
pub mod reference;
