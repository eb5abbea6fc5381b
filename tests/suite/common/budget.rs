//! Event budgets derived from the scene of a case, instead of copied from a printed run.

use vibrobed::scene::{Derived, Scene};

/// The event budget of a run of `scene`: a bound no correct run comes near and a run that
/// loops (a missed contact replayed for ever, a collapse or a trap at one instant that nothing
/// ends) reaches, so that it fails instead of hanging. A runaway guard, not a tuned number.
///
/// It is the events every run makes whatever its physics, plus an allowance for the rest:
/// - frames, one event each: `Derived::frames` (frames_per_period per sampling period over
///   the sampled cycles);
/// - re-plans: a disk whose plan sees nothing within one drive cycle is planned again, at
///   most once per disk per cycle, so N (C + 1) for N disks over C drive cycles (transient
///   and sampled, rounded up);
/// - `per_disk_per_cycle` events of every other kind (collisions, cell crossings, calendar
///   entries found stale) per disk per drive cycle: N C `per_disk_per_cycle`.
///
/// Each caller argues its allowance from the physics of its case (how many collisions and
/// cell crossings a disk makes in a cycle there) and sets it at least ten times that.
pub fn event_budget(scene: &Scene, per_disk_per_cycle: u64) -> u64 {
    let derived = Derived::of(scene);
    let cycles = (derived.total_time_s / derived.period_s).ceil() as u64;
    let disks = derived.disk_count as u64;
    derived.frames + disks * (cycles + 1) + disks * cycles * per_disk_per_cycle
}
