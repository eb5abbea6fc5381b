//! vibrobed's test suite, one binary (one link of the library instead of one per file): each
//! module is a former test file of its own, named for what it tests; `common` holds the
//! helpers they share. Run one module with `cargo test --test suite MODULE::`.

mod common;

mod accuracy;
mod analyze;
mod bad_corpus;
mod bad_input;
mod cli_run;
mod collapse_verdict;
mod collect;
mod collision_operators;
mod exact_cases;
mod full_disk;
mod fuzz_scenes;
mod hard_cases;
mod movie;
mod oracle;
mod output_safety;
mod periodic;
mod plot;
mod plot_input;
mod predict_plate;
mod resting_contact;
mod resume;
mod stats;
mod step_scheme;
mod stress_corpus;
mod structured_bottom;
mod sweep;
mod trajectory;
