//! The collapse verdict has no units: for three disks on a line and for two disks against a
//! wall, started approaching, the engine reports an episode exactly when the one-dimensional
//! collision sequence is infinite, whatever the gaps (1e-3 to 1 d), speeds (1e-4 to 100 m/s),
//! disk size (1 µm to 1 m) and so units, with the response `Stop` (the run stops at the
//! episode) and with the default TC rule (the episode is reported and the run goes on to its
//! end). Each episode's estimated accumulation time is checked against the map's.
//!
//! The expected verdict is decided here without the engine, by the 1D collision map on gaps and
//! closing rates. The map is homogeneous of degree one in the gaps and, separately, in the
//! speeds, so after every collision both are rescaled to O(1) (their scales kept as
//! logarithms): the numbers never underflow and are never differences of large positions or
//! velocities (which is what ends a collapse in the engine after some tens of collisions). A
//! sequence still going after [`ENDLESS`] collisions collapses; one that ends after more than
//! [`FINITE`] is left undecided and the case is discarded (none is, in practice: near e_c a
//! finite sequence ends within a few dozen collisions once e is more than 0.002 away).
//!
//! Two kinds of start are discarded because no program that stores positions and velocities in
//! double precision can follow them, and the map says so before the engine runs: a finite
//! sequence with a collision slower than 1e-12 of the colliding velocities, or with a gap below
//! 1e-12 of the positions (rare: the last, slow collision of a sequence near e_c), and
//! sequences longer than [`LONGEST`].
//!
//! Restitutions within [`BAND`] of the thresholds (e_c = 7 − 4√3 for three disks, 3 − 2√2 for
//! two against a wall; McNamara & Young 1994) are not drawn. CI runs the default 256 cases per
//! property; a long run (20 000 cases per line passed, 7 s):
//!
//! ```sh
//! PROPTEST_CASES=20000 cargo test --release --test suite collapse_verdict::
//! ```

use crate::common;

use common::event_runs::{disk, paper, scene_file};
use proptest::prelude::*;
use vibrobed::event::engine::Stop;
use vibrobed::event::{Options, simulate};
use vibrobed::observer::Silent;
use vibrobed::scene::model::*;
use vibrobed::scene::validate::validate;

/// Collisions after which a 1D sequence counts as infinite.
const ENDLESS: usize = 5000;
/// Longest finite sequence accepted as decided.
const FINITE: usize = 300;
/// Longest sequence drawn, in d over the speed unit: a slower one (an approach at less than about
/// 1e-3 of the speeds somewhere) carries the line 1e3 d from the origin, where the positions
/// resolve gaps 1e3 times more coarsely than the drawn ones.
const LONGEST: f64 = 200.0;
/// Restitutions this close to a threshold are not drawn.
const BAND: f64 = 0.002;
/// How far (relative) the engine's estimate of the accumulation time may be from the map's: the
/// engine follows the sequence until its gaps or speeds reach round-off, where its timings turn
/// to noise, and extrapolates the last intervals (measured over 20 000 cases per line: at most
/// 1.6e-3 for three disks, with e just below e_c, where the intervals converge slowest to a
/// geometric series, and 3.9e-4 against a wall). Detection itself comes up to 3 % of the time
/// before the accumulation and never after it.
const ACCUMULATION: f64 = 0.01;

/// The two 1D lines.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Line {
    /// Disks 0, 1, 2 from left to right; gap k between disks k and k + 1.
    Three,
    /// Disks 0, 1 right of the left wall; gap 0 between the wall and disk 0, gap 1 between the disks.
    Wall,
}

impl Line {
    fn threshold(self) -> f64 {
        match self {
            Line::Three => 7.0 - 4.0 * 3f64.sqrt(),
            Line::Wall => 3.0 - 2.0 * 2f64.sqrt(),
        }
    }
}

/// What the 1D map says about a start.
#[derive(Debug, Clone, Copy)]
struct Verdict {
    collapses: bool,
    collisions: usize,
    /// Time of the last collision (or, for a collapse, of the accumulation), in units of the
    /// gaps' unit over the speeds' unit.
    duration: f64,
    /// The smallest normal speed of a collision over the magnitudes of the two velocities.
    finest_speed: f64,
    /// The smallest gap of the pair not colliding, at a collision, in the gaps' unit.
    finest_gap: f64,
}

impl Verdict {
    /// Whether double precision can follow the sequence with the line's positions at most
    /// `extent` (in the gaps' unit) from the origin: no normal speed or gap within 1e-12 of the
    /// numbers it is the difference of.
    fn resolvable(&self, extent: f64) -> bool {
        self.finest_speed > 1e-12 && self.finest_gap > 1e-12 * extent
    }
}

/// The 1D collision map from `gaps` (surface gaps) and velocities `v` (left to right, positive
/// to the right; the wall, if any, is at rest).
fn verdict(line: Line, gaps: [f64; 2], v: [f64; 3], e: f64) -> Verdict {
    // State: gaps and, for three disks, the closing rates (Galilean invariant); against the
    // wall, the two velocities (the wall fixes the frame).
    let mut g = gaps;
    let mut s = match line {
        Line::Three => [v[0] - v[1], v[1] - v[2]],
        Line::Wall => [v[0], v[1]],
    };
    // The true gaps and speeds are `g` and `s` times the exponentials of `log_length` and
    // `log_speed` (which would underflow themselves in a collapse); the time unit is their
    // ratio. The centre-of-mass velocity of three disks is conserved.
    let (mut time, mut log_length, mut log_speed) = (0.0, 0.0f64, 0.0f64);
    let centre = (v[0] + v[1] + v[2]) / 3.0;
    let (mut finest_speed, mut finest_gap) = (f64::INFINITY, f64::INFINITY);
    for collisions in 0..ENDLESS {
        let rates = match line {
            Line::Three => s,
            Line::Wall => [-s[0], s[0] - s[1]],
        };
        let tau = |k: usize| if rates[k] > 0.0 { g[k] / rates[k] } else { f64::INFINITY };
        let (k, dt) = if tau(0) <= tau(1) { (0, tau(0)) } else { (1, tau(1)) };
        if dt.is_infinite() {
            return Verdict { collapses: false, collisions, duration: time, finest_speed, finest_gap };
        }
        let (length, speed) = (log_length.exp(), log_speed.exp());
        time += dt * (log_length - log_speed).exp();
        for j in 0..2 {
            g[j] -= rates[j] * dt;
        }
        g[k] = 0.0;
        finest_gap = finest_gap.min(g[1 - k] * length);
        let velocities = match line {
            Line::Three => {
                let [w1, w2] = [s[0] * speed, s[1] * speed];
                [centre + (2.0 * w1 + w2) / 3.0, centre + (w2 - w1) / 3.0, centre - (w1 + 2.0 * w2) / 3.0]
            }
            Line::Wall => [s[0] * speed, s[1] * speed, 0.0],
        };
        let magnitudes = match (line, k) {
            (Line::Wall, 0) => velocities[0].abs(),
            (Line::Wall, _) => velocities[0].abs() + velocities[1].abs(),
            (Line::Three, k) => velocities[k].abs() + velocities[k + 1].abs(),
        };
        finest_speed = finest_speed.min(rates[k] * speed / magnitudes);
        let q = 0.5 * (1.0 + e);
        match (line, k) {
            (Line::Three, k) => {
                let closing = s[k];
                s[k] = -e * closing;
                s[1 - k] += q * closing;
            }
            (Line::Wall, 0) => s[0] *= -e,
            (Line::Wall, _) => {
                let change = q * (s[0] - s[1]);
                s[0] -= change;
                s[1] += change;
            }
        }
        let (longest, fastest) = (g[0].max(g[1]), s[0].abs().max(s[1].abs()));
        if longest > 0.0 && fastest > 0.0 {
            g = [g[0] / longest, g[1] / longest];
            s = [s[0] / fastest, s[1] / fastest];
            log_length += longest.ln();
            log_speed += fastest.ln();
        }
    }
    Verdict { collapses: true, collisions: ENDLESS, duration: time, finest_speed, finest_gap }
}

/// A start drawn for the property: the line, restitution, gaps (in d), velocities (in units
/// of `speed_m_s`), disk diameter, and where the line starts (in d from the left wall).
#[derive(Debug, Clone)]
struct Start {
    line: Line,
    e: f64,
    gaps: [f64; 2],
    v: [f64; 3],
    diameter_m: f64,
    speed_m_s: f64,
    offset_d: f64,
}

fn starts(line: Line) -> impl Strategy<Value = Start> {
    let e_c = line.threshold();
    // Half the draws within 0.05 of the threshold, where the verdict is hard.
    let e = prop_oneof![0.0..1.0, (e_c - 0.05)..(e_c + 0.05)]
        .prop_filter("outside the band around the threshold", move |e: &f64| (e - e_c).abs() > BAND);
    let gap = (-3.0..0.0f64).prop_map(|x| 10f64.powf(x));
    let velocity = -1.0..1.0f64;
    (e, [gap.clone(), gap], [velocity.clone(), velocity.clone(), velocity], -6.0..0.0f64, -4.0..2.0f64, 1.0..100.0)
        .prop_map(move |(e, gaps, v, diameter, speed, offset_d)| Start {
            line,
            e,
            gaps,
            v,
            diameter_m: 10f64.powf(diameter),
            speed_m_s: 10f64.powf(speed),
            offset_d: if line == Line::Wall { 0.0 } else { offset_d },
        })
        .prop_filter("started approaching", |s| {
            let rates = match s.line {
                Line::Three => [s.v[0] - s.v[1], s.v[1] - s.v[2]],
                Line::Wall => [-s.v[0], s.v[0] - s.v[1]],
            };
            rates[0].max(rates[1]) > 0.05
        })
}

/// The start as a scene: smooth disks, no gravity, a container at rest wide enough that no other
/// wall is reached before the end, which comes at twice the sequence's duration.
fn scene(start: &Start, verdict: &Verdict, response: CollapseResponse) -> Scene {
    let Start { line, e, gaps, v, diameter_m: d, speed_m_s: u, offset_d } = *start;
    let end_s = (2.0 * verdict.duration * d / u).max(d / u);
    // How far a disk can travel by the end (no speed grows), in d.
    let travel_d = end_s * u / d + 2.0;
    let (count, mut x) = match line {
        Line::Three => (3, travel_d + offset_d),
        Line::Wall => (2, 0.5 + gaps[0]),
    };
    let mut list = vec![disk(x, 1.5, v[0] * u, 0.0)];
    for k in 1..count {
        x += 1.0 + gaps[if line == Line::Three { k - 1 } else { 1 }];
        list.push(disk(x, 1.5, v[k] * u, 0.0));
    }
    let mut scene = paper(&[]);
    scene.name = format!("{line:?} e = {e}");
    scene.disks = Disks {
        count,
        diameter_m: d,
        mass_kg: 1e-8,
        placement: Placement::List(list),
        velocities: InitialVelocities::Rest,
    };
    scene.container = Container { width_d: x + 0.5 + travel_d, height_d: 3.0, sides: Sides::Walls };
    scene.gravity_m_s2 = 0.0;
    scene.drive = Drive::Fixed { period_s: end_s };
    scene.bottom = Bottom::Flat;
    scene.restitution = Restitution::Constant(e);
    scene.rotation = Rotation::Off;
    scene.run = Run { transient_cycles: 0.0, cycles: 1.0, max_events: Some(1_000_000), checkpoint_every_cycles: None };
    scene.sampling = Sampling { frames_per_period: 1, period_cycles: 1 };
    scene.collapse = Collapse { response: Some(response) };
    scene
}

/// Runs `start` with `response` and checks the engine's verdict against the map's.
fn check(start: &Start, response: CollapseResponse) -> Result<(), TestCaseError> {
    let expected = verdict(start.line, start.gaps, start.v, start.e);
    prop_assume!(expected.collapses || expected.collisions <= FINITE, "undecided: {:?}", expected);
    prop_assume!(expected.duration <= LONGEST, "too slow: {:?}", expected);
    let scene = scene(start, &expected, response);
    let extent = match &scene.disks.placement {
        Placement::List(list) => list.iter().map(|s| s.x_d).fold(0.0, f64::max),
        _ => unreachable!("a list"),
    };
    prop_assume!(expected.collapses || expected.resolvable(extent), "beyond double precision: {:?}", expected);
    prop_assert_eq!(validate(&scene), vec![]);
    let report = simulate(&scene, &Options::default(), &mut Silent);
    let detected = report.scheme.collapse.episodes > 0;
    let context = format!(
        "{start:?}, {response:?}: map {expected:?}; {} after {:?}",
        report.scheme.stop.describe(),
        report.scheme.counters
    );
    prop_assert_eq!(detected, expected.collapses, "{}", context);
    let stop_expected = response == CollapseResponse::Stop && expected.collapses;
    prop_assert_eq!(matches!(report.scheme.stop, Stop::Collapse(_)), stop_expected, "{}", context);
    if !stop_expected {
        prop_assert_eq!(&report.scheme.stop, &Stop::Completed, "{}", context);
    }
    if let Some(episode) = &report.scheme.collapse.first {
        // Round-off completes an episode without TC; with it, either round-off or the rule.
        prop_assert!(response != CollapseResponse::Stop || !episode.regularised, "{}", context);
        // Detected before the accumulation, and the estimate near where the map puts it.
        let at = expected.duration * start.diameter_m / start.speed_m_s;
        prop_assert!(
            (episode.accumulation_s - at).abs() <= ACCUMULATION * at,
            "{:?} vs {} s: {}",
            episode,
            at,
            context
        );
        prop_assert!(episode.time_s <= (1.0 + 1e-6) * at, "{:?} vs {} s: {}", episode, at, context);
    }
    // No wall but the left one (against-the-wall line) was touched.
    let walls = report.scheme.counters.side_wall;
    prop_assert!(start.line == Line::Wall || walls == 0, "{}", context);
    Ok(())
}

proptest! {
    #[test]
    fn three_disks_on_a_line(start in starts(Line::Three)) {
        check(&start, CollapseResponse::Stop)?;
        check(&start, CollapseResponse::UNIT_FREE_TC)?;
    }

    #[test]
    fn two_disks_against_a_wall(start in starts(Line::Wall)) {
        check(&start, CollapseResponse::Stop)?;
        check(&start, CollapseResponse::UNIT_FREE_TC)?;
    }
}

/// The map against the counts of `tests/suite/hard_cases.rs` (its own 1D iteration in positions):
/// x = 0, 1.2, 2.5 d, v = 1, 0, −1.
#[test]
fn the_map_reproduces_the_known_three_disk_counts() {
    for (e, count) in [(0.5, 3), (0.2, 4), (0.1, 6), (0.08, 11), (0.075, 17)] {
        let v = verdict(Line::Three, [0.2, 0.3], [1.0, 0.0, -1.0], e);
        assert!(!v.collapses && v.collisions == count, "e = {e}: {v:?}");
    }
    let v = verdict(Line::Three, [0.2, 0.3], [1.0, 0.0, -1.0], 0.05);
    assert!(v.collapses && (v.duration - 0.2714286).abs() < 1e-7, "{v:?}");
}

/// Against a wall the threshold is 3 − 2√2: a disk pair started at the wall collapses just below
/// it and separates just above it.
#[test]
fn the_map_has_the_wall_threshold() {
    let e_c = Line::Wall.threshold();
    let start = ([0.1, 0.1], [-1.0, -1.0, 0.0]);
    assert!(verdict(Line::Wall, start.0, start.1, e_c - 0.01).collapses);
    assert!(!verdict(Line::Wall, start.0, start.1, e_c + 0.01).collapses);
}

/// No false alarm: an elastic gas (the cooling-gas scene with e = 1, 500 000 events) and the
/// paper's scene over its first cycle (its own law: the fall from the random start, impacts on
/// the plate, free flight), both with `response: Stop`, report no episode and end as scheduled.
/// (Later the paper's scene does have episodes, at the plate and the walls: a disk pressed
/// between the plate and a disk above collides with both eight times at one instant; see README.)
#[test]
fn no_episode_in_an_elastic_gas_or_the_paper_scene() {
    let gas = scene_file("scenarios/collapse-cooling-gas.ron", &["restitution=Constant(1.0)", "run.max_events=500000"]);
    let layer = paper(&["run.transient_cycles=0", "run.cycles=1", "collapse.response=Stop"]);
    for (scene, expected) in [(gas, Stop::EventBudget(500_000)), (layer, Stop::Completed)] {
        let report = simulate(&scene, &Options::default(), &mut Silent);
        assert_eq!(report.scheme.stop, expected, "{}: {}", scene.name, report.scheme.stop.describe());
        assert_eq!(report.scheme.collapse.episodes, 0, "{}: {:?}", scene.name, report.scheme.collapse.first);
        assert!(report.scheme.counters.collisions() > 30_000, "{}: {:?}", scene.name, report.scheme.counters);
    }
}
