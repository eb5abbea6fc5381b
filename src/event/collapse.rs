//! Inelastic collapse without units: each disk's collisions are compared with its own earlier
//! ones, and an episode is a run of accumulating collisions (each one's normal speed below that
//! of the collision two before, or at the same instant as the previous one) that double
//! precision can no longer follow. Also the TC rule (Luding & McNamara 1998) in the disk's own
//! time scale, which decides which collisions of a collapse in progress are made elastic, and
//! when a collapse has reached one instant, so that its cluster is settled at once (`settle`).
//!
//! Why this rule: in a collapse the relative velocities shrink geometrically (every two
//! collisions in a line, where a disk alternates between its two partners or a partner and a
//! wall), for ever. In double precision the sequence cannot go on: the gaps reach the
//! round-off of the positions (two collisions of a disk at one instant) or the normal speed
//! reaches the round-off of the disks' velocities. A finite sequence near the threshold
//! shrinks too, but ends while both are still resolved, except for rare starts that need more
//! than double precision (`tests/suite/collapse_verdict.rs` decides and counts both).

use crate::math::{Real, Vec2};
use serde::{Deserialize, Serialize};

/// Accumulating collisions of one disk in a row that, with one double precision cannot follow,
/// make an episode.
pub const ACCUMULATING: u32 = 8;
/// A normal speed at most this many ulps of the colliding velocities is at their round-off, and
/// so is a gap of at most this many ulps of the positions it is the difference of.
pub const ROUND_OFF_ULPS: Real = 16.0;
/// `Burst::partner` of a disk whose latest collision was with the container.
const CONTAINER: u32 = u32::MAX;

/// The scene's collapse rules.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CollapseRules {
    /// How long a TC contact lasts: a collision of a disk that comes within the contact of its
    /// previous one (but not at the same instant) is elastic and smooth.
    pub contact: ContactDuration,
    /// Stop the run at the first episode (otherwise record it and go on).
    pub stop: bool,
}

/// The TC model's contact duration.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum ContactDuration {
    /// No TC rule.
    Off,
    /// This fraction of the disk's free time, for a disk in an accumulating run of
    /// [`ACCUMULATING`] or more only (collapse in progress).
    FreeTime(Real),
    /// The Hertz contact time at each collision's normal speed u, t_c = prefactor · u^(-1/5),
    /// for every collision (with another disk, or a surface of the container).
    Hertz(HertzTime),
}

/// Prefactors of the Hertz contact time t_c = prefactor · u^(-1/5) (s · (m/s)^(1/5)).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct HertzTime {
    /// Between two disks.
    pub disk: Real,
    /// Between a disk and a surface of the container (same material, immovable and flat).
    pub surface: Real,
}

/// ∫₀¹ (1 − x^(5/2))^(-1/2) dx = (2/5) B(2/5, 1/2): the Hertz impact's duration in units of
/// the time its approach speed takes to cover the greatest compression (Johnson, Contact
/// Mechanics, §11.4).
const HERTZ_INTEGRAL: Real = 1.471_637_592_162_352_3;

impl HertzTime {
    /// Hertz impacts of spheres of diameter `diameter` (m) and mass `mass` (kg) of a material
    /// of Young's modulus `young` (Pa) and Poisson ratio `poisson`: with the effective mass m*,
    /// radius R* and modulus E* = E / (2 (1 − ν²)), t_c = 2 I (15 m* / (16 E* √R*))^(2/5) u^(-1/5).
    pub fn of(diameter: Real, mass: Real, young: Real, poisson: Real) -> Self {
        let modulus = young / (2.0 * (1.0 - poisson * poisson));
        let prefactor = |m: Real, r: Real| 2.0 * HERTZ_INTEGRAL * (15.0 * m / (16.0 * modulus * r.sqrt())).powf(0.4);
        HertzTime { disk: prefactor(0.5 * mass, 0.25 * diameter), surface: prefactor(mass, 0.5 * diameter) }
    }

    /// The contact time of an impact at normal speed `speed` (> 0), with another disk or not.
    pub fn at(&self, speed: Real, with_disk: bool) -> Real {
        (if with_disk { self.disk } else { self.surface }) * speed.powf(-0.2)
    }
}

/// One collapse episode as summary.json reports it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Episode {
    /// Simulated time of detection, in s.
    pub time_s: Real,
    /// The disk whose run completed the episode, then its neighbours in a run too.
    pub disks: Vec<usize>,
    /// Where: the first disk's centre, in diameters from the bottom-left corner of the
    /// container at rest.
    pub x_d: Real,
    /// Height of that centre, in diameters.
    pub z_d: Real,
    /// Accumulating collisions of the first disk in a row, the last one included.
    pub collisions: u32,
    /// When the collisions would have accumulated, in s: extrapolated from the disk's last
    /// intervals as a geometric series (the detection time if they do not shrink).
    pub accumulation_s: Real,
    /// Whether the TC rule or a settling of its cluster took the run over (otherwise
    /// round-off ended it).
    pub regularised: bool,
}

/// A disk's recent collisions.
#[derive(Debug, Clone, Copy, Serialize, Deserialize)]
struct Burst {
    /// Time of its latest collision (0 before the first: the run's start).
    last: Real,
    /// The latest three intervals between its collisions that were not zero (NaN until it has
    /// had them), for the estimate of the accumulation time.
    intervals: [Real; 3],
    /// The normal speeds of its latest two collisions (NaN until it has had them).
    speeds: [Real; 2],
    /// Accumulating collisions in a row.
    run: u32,
    /// The disk of its latest collision ([`CONTAINER`] for a wall, the bottom or the lid).
    partner: u32,
    /// Whether the current run has already filed an episode.
    filed: bool,
    /// Its free time: the longest interval of its current run (the one the run started from).
    free_time: Real,
    /// When its latest Hertz contact ends (with [`ContactDuration::Hertz`]; 0 otherwise).
    contact_until: Real,
    /// Collisions in a row each with another body than the one before, so soon after it that
    /// the gap closed by less than the positions' round-off in between (see `wedged`).
    wedge: u32,
}

impl Burst {
    /// Whether a collision with `partner` at `now` and normal speed `speed` wedges the disk:
    /// another body than its latest collision's, the gap closing by at most `resolution` since.
    #[inline]
    fn wedges(&self, partner: u32, now: Real, speed: Real, resolution: Real) -> bool {
        !self.speeds[0].is_nan() && self.partner != partner && (now - self.last) * speed <= resolution
    }
}

/// A collision as the collapse watch sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Impact {
    /// Its normal speed (relative, approaching).
    pub speed: Real,
    /// The two velocities it was computed from (a surface's as the second).
    pub velocities: [Vec2; 2],
    /// Whether the TC rule made it elastic, or it was a cluster settled at once.
    pub regularised: bool,
}

impl Impact {
    /// The sum of the magnitudes of its velocities, which its speed's round-off is relative to
    /// (taken only for a disk whose run could make an episode: two square roots).
    fn scale(&self) -> Real {
        self.velocities[0].norm() + self.velocities[1].norm()
    }
}

/// One disk's part in an impact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Side {
    /// The disk.
    pub disk: usize,
    /// The disk it collides with (None: the container).
    pub partner: Option<usize>,
    /// Whether it still touches the partner of its previous collision, another disk, to the
    /// round-off of their positions (the gaps of the sequence are no longer resolved).
    pub touching_previous: bool,
}

/// What a collision of one disk did to its burst.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Recorded {
    /// Accumulating collisions in a row, this one included.
    pub run: u32,
    /// The estimated accumulation time.
    pub accumulation: Real,
}

/// Everything the engine tracks about collapse.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct CollapseLog {
    rules: CollapseRules,
    /// The round-off of positions in the container, in m: a gap that closes by less between
    /// two collisions is not resolved (see `wedged`).
    resolution: Real,
    bursts: Vec<Burst>,
    /// Episodes detected.
    pub episodes: u64,
    /// The first episode.
    pub first: Option<Episode>,
    /// The most recent episode.
    pub latest: Option<Episode>,
    /// Collisions made elastic and smooth by the TC rule.
    pub tc_collisions: u64,
    /// Clusters settled at once (see `settle`).
    pub clusters: u64,
    /// Disks in them, summed.
    pub cluster_disks: u64,
    /// Contacts given an impulse in them, summed.
    pub cluster_impulses: u64,
    /// Clusters whose settling reached its sweep limit (left to collide pair by pair).
    pub unsettled_clusters: u64,
}

impl CollapseLog {
    /// A log for `disks` disks that have not collided yet, in a container whose positions are
    /// resolved to `resolution` (m). A log for 0 disks watches nothing: a lossless scene (elastic
    /// smooth disks, no resting contact) cannot collapse, and keeps no bursts (80 B a disk).
    pub fn new(rules: CollapseRules, disks: usize, resolution: Real) -> Self {
        let quiet = Burst {
            last: 0.0,
            intervals: [Real::NAN; 3],
            speeds: [Real::NAN; 2],
            run: 0,
            partner: CONTAINER,
            filed: false,
            free_time: 0.0,
            contact_until: 0.0,
            wedge: 0,
        };
        CollapseLog {
            rules,
            resolution,
            bursts: vec![quiet; disks],
            episodes: 0,
            first: None,
            latest: None,
            tc_collisions: 0,
            clusters: 0,
            cluster_disks: 0,
            cluster_impulses: 0,
            unsettled_clusters: 0,
        }
    }

    /// The rules in force.
    pub fn rules(&self) -> &CollapseRules {
        &self.rules
    }

    /// This log under other rules (a run resumed with another response): what it tracked of
    /// each disk stays.
    pub fn with_rules(self, rules: CollapseRules) -> Self {
        CollapseLog { rules, ..self }
    }

    /// Whether disk `i` is still in the TC contact of its previous collision at `now`, but not
    /// at its instant (that is `persists`'s, or the hard-disk law's).
    #[inline]
    fn in_contact(&self, i: usize, now: Real) -> bool {
        let Some(burst) = self.bursts.get(i) else { return false };
        match self.rules.contact {
            ContactDuration::Off => false,
            ContactDuration::FreeTime(fraction) => {
                let since = now - burst.last;
                burst.run >= ACCUMULATING && since > 0.0 && since < fraction * burst.free_time
            }
            ContactDuration::Hertz(_) => now > burst.last && now < burst.contact_until,
        }
    }

    /// Whether a collision of `disks` at `now` is one of a collapse that has reached one
    /// instant (any of them in an accumulating run of [`ACCUMULATING`] or more whose previous
    /// collision was at `now`), so that the cluster around them is settled at once; never
    /// when the response is to stop.
    #[inline]
    pub fn persists(&self, disks: &[usize], now: Real) -> bool {
        !self.rules.stop
            && disks.iter().any(|&i| self.bursts.get(i).is_some_and(|b| b.run >= ACCUMULATING && b.last == now))
    }

    /// Whether a collision of `disks` (a pair, or one disk with the container) at `now`,
    /// approaching at `approach`, wedges one of them for the [`ACCUMULATING`]th time in a row:
    /// each collision with another body than the one before, so soon after it that the gap
    /// closed by less than the positions' round-off, the disk touching both to working
    /// precision. Such a disk alternates between two contacts that double precision cannot
    /// tell apart (a free disk pressed between a halted stack and its neighbour, its x no longer
    /// moving at all while the bottom lifts the stack past it), so its cluster is settled at
    /// once, as a collapse at one instant is; never when the response is to stop.
    #[inline]
    pub fn wedged(&self, disks: &[usize], now: Real, approach: Real) -> bool {
        !self.rules.stop
            && disks.iter().enumerate().any(|(k, &i)| {
                let partner = if disks.len() == 2 { disks[1 - k] as u32 } else { CONTAINER };
                self.bursts.get(i).is_some_and(|burst| {
                    burst.wedge + 1 >= ACCUMULATING && burst.wedges(partner, now, approach, self.resolution)
                })
            })
    }

    /// Books a cluster of `disks` disks settled at once, `impulses` of its contacts pushed
    /// apart, and whether the settling converged.
    pub fn settled(&mut self, disks: usize, impulses: usize, converged: bool) {
        self.clusters += 1;
        self.cluster_disks += disks as u64;
        self.cluster_impulses += impulses as u64;
        self.unsettled_clusters += u64::from(!converged);
    }

    /// Whether the TC rule applies to a collision of `disks` at `now` (any of them in contact);
    /// counts it in `tc_collisions` if so.
    pub fn tc_applies(&mut self, disks: &[usize], now: Real) -> bool {
        let tc = disks.iter().any(|&i| self.in_contact(i, now));
        self.tc_collisions += u64::from(tc);
        tc
    }

    /// The disk of disk `i`'s latest collision, when it was a disk and `i` is one collision
    /// short of a run that could make an episode (the engine then checks their gap).
    #[inline]
    pub fn previous_partner(&self, i: usize) -> Option<usize> {
        let burst = self.bursts.get(i)?;
        (burst.run + 1 >= ACCUMULATING && burst.partner != CONTAINER).then_some(burst.partner as usize)
    }

    /// Records `impact` of one side at `now`; Some when it completes an episode: a run of
    /// [`ACCUMULATING`] or more accumulating collisions whose latest one double precision cannot
    /// follow (at one instant with the previous, at the round-off of the velocities, or still
    /// touching the previous partner at the round-off of the positions) or the TC rule took over.
    #[inline]
    pub fn record(&mut self, side: Side, now: Real, impact: Impact) -> Option<Recorded> {
        let burst = self.bursts.get_mut(side.disk)?;
        let partner = side.partner.map_or(CONTAINER, |k| k as u32);
        let wedged = burst.wedges(partner, now, impact.speed, self.resolution);
        burst.wedge = if wedged { burst.wedge + 1 } else { 0 };
        burst.partner = partner;
        let interval = now - burst.last;
        let accumulating = impact.speed < burst.speeds[1] || interval == 0.0;
        burst.run = if accumulating { burst.run + 1 } else { 0 };
        burst.filed &= accumulating;
        burst.last = now;
        if interval > 0.0 {
            burst.intervals = [interval, burst.intervals[0], burst.intervals[1]];
        }
        burst.speeds = [impact.speed, burst.speeds[0]];
        burst.free_time = if accumulating { burst.free_time.max(interval) } else { interval };
        if let ContactDuration::Hertz(hertz) = self.rules.contact
            && impact.speed > 0.0
        {
            let until = now + hertz.at(impact.speed, side.partner.is_some());
            burst.contact_until = burst.contact_until.max(until);
        }
        if burst.run < ACCUMULATING || burst.filed {
            return None;
        }
        let unresolved = interval == 0.0
            || impact.speed <= ROUND_OFF_ULPS * Real::EPSILON * impact.scale()
            || side.touching_previous;
        if !(unresolved || impact.regularised) {
            return None;
        }
        burst.filed = true;
        // The geometric series the last intervals follow, two collisions at a time, summed from
        // the latest one (the collision before a run of them at one instant).
        let [latest, previous, before] = burst.intervals;
        let ratio = latest / before;
        let remaining = if ratio < 1.0 { (latest + previous) * ratio / (1.0 - ratio) } else { 0.0 };
        Some(Recorded { run: burst.run, accumulation: now + remaining })
    }

    /// Accumulating collisions of disk `i` in a row so far.
    pub fn run(&self, i: usize) -> u32 {
        self.bursts.get(i).map_or(0, |burst| burst.run)
    }

    /// Files an episode.
    pub fn file(&mut self, episode: Episode) {
        self.episodes += 1;
        if self.first.is_none() {
            self.first = Some(episode.clone());
        }
        self.latest = Some(episode);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn log(contact_fraction: Real) -> CollapseLog {
        CollapseLog::new(CollapseRules { contact: ContactDuration::FreeTime(contact_fraction), stop: false }, 1, 0.0)
    }

    /// Disk 0 against the container.
    const ALONE: Side = Side { disk: 0, partner: None, touching_previous: false };

    /// An impact at `speed` among velocities of magnitude 1.
    fn at(speed: Real) -> Impact {
        Impact { speed, velocities: [Vec2::new(1.0, 0.0), Vec2::zeros()], regularised: false }
    }

    /// Disk 0 struck alternately by disks 1 and 2 at `speed`, `interval` apart, `times` times,
    /// in a container whose positions resolve 1e-16 m; whether its next collision, with the
    /// disk before the last, is wedged.
    fn alternating(interval: Real, speed: Real, times: usize, stop: bool) -> bool {
        let rules = CollapseRules { contact: ContactDuration::FreeTime(1e-9), stop };
        let mut log = CollapseLog::new(rules, 3, 1e-16);
        let mut now = 1.0;
        for k in 0..times {
            let partner = 1 + k % 2;
            log.record(Side { disk: 0, partner: Some(partner), touching_previous: false }, now, at(speed));
            now += interval;
        }
        log.wedged(&[0, 1 + times % 2], now, speed)
    }

    #[test]
    fn a_disk_alternating_between_contacts_the_positions_cannot_resolve_is_wedged() {
        // Closing 1e-19 m between collisions: wedged from the eighth in a row on.
        assert!(!alternating(1e-13, 1e-6, 7, false));
        assert!(alternating(1e-13, 1e-6, 8, false));
        assert!(alternating(1e-13, 1e-6, 100, false));
        // Closing 1e-15 m, resolved: a finite sequence, never.
        assert!(!alternating(1e-9, 1e-6, 100, false));
        // Never with the response to stop.
        assert!(!alternating(1e-13, 1e-6, 100, true));
        // The same partner again is no wedge (the hard-disk law resolves a pair alone).
        let rules = CollapseRules { contact: ContactDuration::FreeTime(1e-9), stop: false };
        let mut log = CollapseLog::new(rules, 2, 1e-16);
        for k in 0..20 {
            log.record(Side { disk: 0, partner: Some(1), touching_previous: false }, 1.0 + k as Real * 1e-13, at(1e-6));
        }
        assert!(!log.wedged(&[0, 1], 1.0 + 20.0 * 1e-13, 1e-6));
    }

    #[test]
    fn a_shrinking_run_that_reaches_one_instant_or_the_round_off_is_an_episode_once() {
        let mut log = log(0.0);
        let (mut t, mut interval, mut speed) = (0.0, 1.0, 1.0);
        for k in 1..=20 {
            t += interval;
            interval *= 0.5;
            speed *= 0.5;
            assert_eq!(log.record(ALONE, t, at(speed)), None, "collision {k}: time and speeds still resolved");
        }
        speed *= 0.5;
        let recorded = log.record(ALONE, t, at(speed)).expect("at one instant after a run of eighteen");
        // The series of the last intervals (2^-19, 2^-18, 2^-17) sums to 2^-19 from here on.
        assert_eq!(recorded, Recorded { run: 19, accumulation: t + 2f64.powi(-19) });
        assert_eq!(log.record(ALONE, t, at(speed * 0.5)), None, "the same run files once");
        // A faster collision ends the run; a new run must accumulate again.
        assert_eq!(log.record(ALONE, t + 10.0, at(1.0)), None);
        assert_eq!(log.run(0), 0);
        // Time resolved, but the normal speed reaches the velocities' round-off (16 ε = 3.6e-15
        // after 28 collisions at 0.3 each): an episode too.
        let mut log = self::log(0.0);
        for k in 0..30 {
            let recorded = log.record(ALONE, Real::from(k), at(0.3f64.powi(k)));
            assert_eq!(recorded.is_some(), k == 28, "collision {k}: {recorded:?}");
        }
    }

    #[test]
    fn steady_or_merely_shrinking_runs_are_not_episodes() {
        let mut log = log(0.0);
        let mut t = 0.0;
        for k in 0..1000 {
            t += if k % 2 == 0 { 1.0 } else { 0.3 };
            assert_eq!(log.record(ALONE, t, at(if k % 2 == 0 { 1.0 } else { 0.5 })), None);
        }
        assert_eq!(log.run(0), 0, "a steady alternation does not accumulate");
        // Shrinking for ever, but resolved in time and speed: no verdict.
        let (mut interval, mut speed) = (1.0, 1.0);
        for _ in 0..40 {
            t += interval;
            interval *= 0.7;
            speed *= 0.7;
            assert_eq!(log.record(ALONE, t, at(speed)), None);
        }
        assert_eq!(log.run(0), 40);
    }

    #[test]
    fn the_tc_rule_acts_in_a_run_within_its_fraction_of_the_free_time_and_the_run_is_an_episode() {
        let mut log = log(1e-3);
        log.record(ALONE, 1.0, at(1.0));
        assert_eq!(log.bursts[0].free_time, 1.0);
        assert!(!log.tc_applies(&[0], 1.0) && !log.persists(&[0], 1.0), "no run yet");
        // Halving intervals and speeds (the first two start the run) that the rule takes over
        // at the tenth: the estimate sums the rest.
        let (mut t, mut interval, mut speed) = (1.0, 0.5, 0.5);
        for _ in 0..9 {
            t += interval;
            interval *= 0.5;
            speed *= 0.5;
            log.record(ALONE, t, at(speed));
        }
        assert_eq!(log.run(0), 8);
        // Free time: the interval the run started from.
        assert_eq!(log.bursts[0].free_time, 0.5);
        assert!(!log.tc_applies(&[0], t + 2e-3 * 0.5));
        assert!(log.tc_applies(&[0], t + 0.5e-3 * 0.5));
        assert!(!log.tc_applies(&[0], t), "at the same instant the cluster is settled instead");
        assert!(log.persists(&[0], t) && !log.persists(&[0], t + 1e-12));
        assert_eq!(log.tc_collisions, 1);
        let mut off = log.clone();
        off.rules.contact = ContactDuration::Off;
        assert!(!off.tc_applies(&[0], t + 0.5e-3 * 0.5), "TC off");
        assert!(off.persists(&[0], t), "clusters are still settled with TC off");
        off.rules.stop = true;
        assert!(!off.persists(&[0], t), "but not when the response is to stop");
        t += interval;
        let recorded = log.record(ALONE, t, Impact { regularised: true, ..at(speed * 0.5) }).expect("regularised");
        assert_eq!(recorded.run, 9);
        // Remaining: (Δ_k + Δ_{k-1}) ρ / (1 − ρ) with ρ = 1/4: the geometric tail Δ_k.
        assert!((recorded.accumulation - (t + interval)).abs() < 1e-15, "{recorded:?}");
    }

    /// The duration of a Hertz impact integrated directly: μ x'' = −k x^(3/2) with
    /// k = (4/3) E* √R*, from x = 0 at speed `u` until x = 0 again (RK4, interpolated).
    fn hertz_impact(mass: Real, radius: Real, modulus: Real, u: Real) -> Real {
        let k = 4.0 / 3.0 * modulus * radius.sqrt();
        let force = |x: Real| if x > 0.0 { -k * x.powf(1.5) / mass } else { 0.0 };
        // Time scale of the impact, for the step.
        let scale = (mass * mass / (radius * modulus * modulus * u)).powf(0.2);
        let dt = scale * 1e-5;
        let (mut t, mut x, mut v) = (0.0, 0.0, u);
        loop {
            let (k1x, k1v) = (v, force(x));
            let (k2x, k2v) = (v + 0.5 * dt * k1v, force(x + 0.5 * dt * k1x));
            let (k3x, k3v) = (v + 0.5 * dt * k2v, force(x + 0.5 * dt * k2x));
            let (k4x, k4v) = (v + dt * k3v, force(x + dt * k3x));
            let next = x + dt / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
            if next <= 0.0 && t > 0.0 {
                return t + dt * x / (x - next);
            }
            v += dt / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
            (x, t) = (next, t + dt);
        }
    }

    #[test]
    fn the_hertz_time_is_the_duration_of_the_hertz_impact() {
        // Glass spheres of 300 µm (E = 63 GPa, ν = 0.23), the scene's default mass.
        let (d, m, e, nu) = (3e-4, 3.534e-8, 63e9, 0.23);
        let hertz = HertzTime::of(d, m, e, nu);
        let modulus = e / (2.0 * (1.0 - nu * nu));
        for u in [1e-4, 0.0542, 1.0] {
            let pair = hertz_impact(0.5 * m, 0.25 * d, modulus, u);
            let wall = hertz_impact(m, 0.5 * d, modulus, u);
            assert!((hertz.at(u, true) / pair - 1.0).abs() < 1e-6, "disks at {u}: {} vs {pair}", hertz.at(u, true));
            assert!((hertz.at(u, false) / wall - 1.0).abs() < 1e-6, "wall at {u}: {} vs {wall}", hertz.at(u, false));
        }
        // A few microseconds at sqrt(g d): the contact is short against the free flights.
        let t = hertz.at(0.0542, true);
        assert!((1e-6..3e-6).contains(&t), "{t}");
    }

    #[test]
    fn a_collision_within_the_hertz_contact_of_the_previous_one_is_elastic() {
        let hertz = HertzTime { disk: 2e-6, surface: 1e-6 };
        let mut log = CollapseLog::new(CollapseRules { contact: ContactDuration::Hertz(hertz), stop: false }, 2, 0.0);
        let pair = |disk, partner| Side { disk, partner: Some(partner), touching_previous: false };
        // Disks 0 and 1 collide at u = 1 at t = 1: both in contact for 2e-6 s.
        log.record(pair(0, 1), 1.0, at(1.0));
        log.record(pair(1, 0), 1.0, at(1.0));
        assert!(!log.tc_applies(&[0], 1.0), "not at the instant of the previous collision");
        assert!(log.tc_applies(&[0], 1.0 + 1.9e-6) && log.tc_applies(&[1, 0], 1.0 + 1.9e-6));
        assert!(!log.tc_applies(&[0], 1.0 + 2.1e-6));
        assert_eq!(log.tc_collisions, 2);
        // A slower impact lasts longer (u^(-1/5)): 32^(1/5) = 2; a wall's contact is its own.
        log.record(ALONE, 2.0, at(1.0 / 32.0));
        assert!(log.tc_applies(&[0], 2.0 + 1.9e-6) && !log.tc_applies(&[0], 2.0 + 2.1e-6));
        // The contact lasts as long as its longest part: a fast collision within it does not
        // shorten it.
        log.record(ALONE, 2.0 + 1e-6, at(1e6));
        assert!(log.tc_applies(&[0], 2.0 + 1.9e-6));
        // In no run at all: the rule is not limited to collapse in progress.
        assert_eq!(log.run(1), 0);
    }
}
