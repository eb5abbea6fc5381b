//! (c) A freely cooling gas in a periodic box: its thermal energy against Haff's law, with and
//! without TC, snapshots of the clustering, and when the collapse stops a run without TC.

use super::{GREEN_DARK, GREY, ORANGE, PURPLE, check_csv, csv_field, load, outcome, parallel_map, response_name, tc};
use anyhow::{Context, Result};
use plotters::prelude::{BLACK, BLUE, RED, RGBColor, SeriesLabelPosition};
use std::fmt::Write as _;
use std::path::Path;
use vibrobed::event::engine::Stop;
use vibrobed::event::{Options, Report, simulate};
use vibrobed::math::Vec2;
use vibrobed::observer::{CollisionEvent, CollisionKind, Frame, Observer};
use vibrobed::output::plot::panels::{Axis, Panel, Series, Style, save};
use vibrobed::scene::Scene;
use vibrobed::scene::model::{Bottom, CollapseResponse, Restitution, Sides};

const COOLING_GAS: &str = include_str!("../../scenarios/collapse-cooling-gas.ron");

const GAS_ES: [f64; 5] = [0.5, 0.7, 0.8, 0.9, 0.95];

/// Records the energy dissipated (compensated sum) against the number of disk–disk
/// collisions, and keeps the first frame (the initial state).
struct Cooling {
    every: u64,
    pairs: u64,
    walls: u64,
    dissipated: f64,
    compensation: f64,
    /// (disk–disk collisions, energy dissipated so far in J, time in s).
    samples: Vec<(u64, f64, f64)>,
    initial: Option<InitialFrame>,
}

/// The first frame: time, positions and velocities.
struct InitialFrame {
    time: f64,
    positions: Vec<(f64, f64)>,
    velocities: Vec<Vec2>,
}

impl Cooling {
    fn new(every: u64) -> Self {
        Cooling {
            every,
            pairs: 0,
            walls: 0,
            dissipated: 0.0,
            compensation: 0.0,
            samples: vec![(0, 0.0, 0.0)],
            initial: None,
        }
    }
}

impl Observer for Cooling {
    fn collision(&mut self, event: &CollisionEvent) {
        // Kahan summation: E0 − D is read down to ~1e-15 E0.
        let y = event.dissipated - self.compensation;
        let t = self.dissipated + y;
        self.compensation = (t - self.dissipated) - y;
        self.dissipated = t;
        match event.kind {
            CollisionKind::Pair(..) => {
                self.pairs += 1;
                if self.pairs.is_multiple_of(self.every) {
                    self.samples.push((self.pairs, self.dissipated, event.time));
                }
            }
            _ => self.walls += 1,
        }
    }

    fn frame(&mut self, frame: &Frame<'_>) {
        if self.initial.is_none() {
            self.initial = Some(InitialFrame {
                time: frame.time,
                positions: frame.positions.iter().map(|p| (p.x, p.y)).collect(),
                velocities: frame.velocities.to_vec(),
            });
        }
    }
}

/// Centre-of-mass velocity and the kinetic energy in the centre-of-mass frame (J) of disks of
/// mass `m`.
fn centre_of_mass(velocities: &[Vec2], m: f64) -> (Vec2, f64) {
    let v_cm = velocities.iter().sum::<Vec2>() / velocities.len() as f64;
    let thermal = 0.5 * m * velocities.iter().map(|v| (v - v_cm).norm_squared()).sum::<f64>();
    (v_cm, thermal)
}

struct GasRun {
    e: f64,
    response: CollapseResponse,
    report: Report,
    cooling: Cooling,
    /// Centre-of-mass velocity of the initial state (m/s), conserved without walls.
    v_cm: Vec2,
    /// ½ M V_cm² and the thermal energy E0 − ½ M V_cm² of the initial state, in J.
    e_cm: f64,
    e_th0: f64,
}

impl GasRun {
    fn new(e: f64, response: CollapseResponse, report: Report, cooling: Cooling, mass: f64) -> Result<Self> {
        let initial = cooling.initial.as_ref().context("a frame")?;
        anyhow::ensure!(initial.time == 0.0, "the first frame is at t = {} s, not 0", initial.time);
        let (v_cm, _) = centre_of_mass(&initial.velocities, mass);
        let e_cm = 0.5 * mass * initial.velocities.len() as f64 * v_cm.norm_squared();
        let e_th0 = report.ledger.initial_j - e_cm;
        Ok(GasRun { e, response, report, cooling, v_cm, e_cm, e_th0 })
    }
    fn tau(&self, pairs: u64) -> f64 {
        2.0 * pairs as f64 / self.report.disks as f64
    }
    /// Total energy over E0 after `dissipated` J.
    fn total(&self, dissipated: f64) -> f64 {
        (self.report.ledger.initial_j - dissipated) / self.report.ledger.initial_j
    }
    /// Thermal (peculiar) energy over its initial value after `dissipated` J.
    fn thermal(&self, dissipated: f64) -> f64 {
        (self.report.ledger.initial_j - dissipated - self.e_cm) / self.e_th0
    }
    /// Haff's law at τ: exp(−(1 − e²)τ/2).
    fn haff(&self, tau: f64) -> f64 {
        (-(1.0 - self.e * self.e) * tau / 2.0).exp()
    }
    /// (τ, E_th/E_th0) while E_th/E_th0 is above the resolution of E0 − D.
    fn thermal_curve(&self) -> Vec<(f64, f64)> {
        self.cooling
            .samples
            .iter()
            .map(|&(p, d, _)| (self.tau(p), self.thermal(d)))
            .take_while(|&(_, r)| r > 1e-13)
            .collect::<Vec<_>>()
            .thin(1500)
    }
    /// (τ, E/E0), the total energy, centre-of-mass part included.
    fn total_curve(&self) -> Vec<(f64, f64)> {
        self.cooling.samples.iter().map(|&(p, d, _)| (self.tau(p), self.total(d))).collect::<Vec<_>>().thin(1500)
    }
    /// (t, E_th/E_th0), the same samples against time.
    fn thermal_in_time(&self) -> Vec<(f64, f64)> {
        self.cooling
            .samples
            .iter()
            .map(|&(_, d, t)| (t, self.thermal(d)))
            .take_while(|&(_, r)| r > 1e-13)
            .collect::<Vec<_>>()
            .thin(1500)
    }
    /// The initial collision rate per disk ω0, measured over the first τ ≈ 2 (1/s).
    fn initial_rate(&self) -> f64 {
        let &(p, _, t) = self.cooling.samples.iter().find(|s| self.tau(s.0) >= 2.0).unwrap_or(&(0, 0.0, 1.0));
        self.tau(p) / t
    }
    /// The first sample at which E_th/E_th0 differs from Haff's law by more than a factor 2
    /// (either way): (τ, E_th/E_th0, Haff).
    fn departure(&self) -> Option<(f64, f64, f64)> {
        self.cooling.samples.iter().map(|&(p, d, _)| (self.tau(p), self.thermal(d))).find_map(|(tau, r)| {
            let h = self.haff(tau);
            (r > 2.0 * h || r < 0.5 * h).then_some((tau, r, h))
        })
    }
    /// E_th/E_th0 at the first sample with τ ≥ `tau`, if the run got there.
    fn thermal_at(&self, tau: f64) -> Option<f64> {
        self.cooling.samples.iter().find(|s| self.tau(s.0) >= tau).map(|&(_, d, _)| self.thermal(d))
    }
    /// The check from the final state: |V_cm(end) − V_cm(0)| / |V_cm(0)| and E_th/E_th0
    /// computed from the final velocities in their centre-of-mass frame.
    fn final_check(&self, mass: f64) -> (f64, f64) {
        let velocities: Vec<Vec2> = self.report.final_state.iter().map(|s| s.1).collect();
        let (v_cm, thermal) = centre_of_mass(&velocities, mass);
        ((v_cm - self.v_cm).norm() / self.v_cm.norm(), thermal / self.e_th0)
    }
}

/// Keeps at most about `max` evenly spaced points of a curve, and its last point.
trait Thin {
    fn thin(self, max: usize) -> Self;
}

impl<T: Copy + PartialEq> Thin for Vec<T> {
    fn thin(self, max: usize) -> Self {
        let step = self.len().div_ceil(max).max(1);
        let last = self.last().copied();
        let mut out: Vec<T> = self.into_iter().step_by(step).collect();
        if let Some(p) = last
            && out.last() != Some(&p)
        {
            out.push(p);
        }
        out
    }
}

/// Variance over mean of the number of disks in square cells of `cell_d` diameters.
fn cell_count_dispersion(positions: &[(f64, f64)], width: f64, cell: f64) -> f64 {
    let cells = (width / cell).floor() as usize;
    let mut counts = vec![0u32; cells * cells];
    for &(x, y) in positions {
        let i = ((x / width * cells as f64) as usize).min(cells - 1);
        let j = ((y / width * cells as f64) as usize).min(cells - 1);
        counts[i * cells + j] += 1;
    }
    let mean = positions.len() as f64 / counts.len() as f64;
    let var = counts.iter().map(|&c| (c as f64 - mean).powi(2)).sum::<f64>() / counts.len() as f64;
    var / mean
}

/// The container of a scene in words, from its sides and bottom.
fn box_text(scene: &Scene) -> String {
    let (w, h) = (scene.container.width_d, scene.container.height_d);
    match (scene.container.sides, scene.bottom) {
        (Sides::Periodic, Bottom::Periodic) => {
            format!("{w} d × {h} d fully periodic box (`sides: Periodic`, `bottom: Periodic`: no walls, bottom or lid)")
        }
        (Sides::Periodic, Bottom::Flat) => {
            format!("{w} d × {h} d box, periodic in x (`sides: Periodic`) with a flat bottom and a lid")
        }
        (Sides::Walls, Bottom::Periodic) => {
            format!("{w} d × {h} d box with side walls (`sides: Walls`), periodic in z (`bottom: Periodic`)")
        }
        (Sides::Walls, Bottom::Flat) => {
            format!("{w} d × {h} d box with walls on all four sides (`sides: Walls`, `bottom: Flat`, a lid)")
        }
        (_, Bottom::Structured { .. }) => format!("{w} d × {h} d box with a structured bottom (`bottom: Structured`)"),
    }
}

/// Runs the study: `cooling-gas-energy.csv`, three figures and section (c) of the tables.
pub fn run(out: &Path, tables: &mut String) -> Result<()> {
    let base = load("scenarios/collapse-cooling-gas.ron", COOLING_GAS)?;
    let n = base.disks.count;
    let d = base.disks.diameter_m;
    let mass = base.disks.mass_kg;
    let width = base.container.width_d * d;
    let responses = [CollapseResponse::Stop, tc(1e-9)];
    let jobs: Vec<(f64, CollapseResponse)> =
        responses.iter().flat_map(|&r| GAS_ES.iter().map(move |&e| (e, r))).collect();
    let runs = parallel_map(&jobs, |&(e, response)| {
        let mut scene = base.clone();
        scene.restitution = Restitution::Constant(e);
        scene.collapse.response = Some(response);
        let mut cooling = Cooling::new((n / 20) as u64);
        let report = simulate(&scene, &Options::default(), &mut cooling);
        GasRun::new(e, response, report, cooling, mass)
    })
    .into_iter()
    .collect::<Result<Vec<_>>>()?;

    let cell_d = 5.0;
    let first = runs[0].cooling.initial.as_ref().context("a frame at t = 0")?;
    let initial_positions = first.positions.clone();
    let initial_dispersion = cell_count_dispersion(&initial_positions, width, cell_d * d);
    // The initial state is the same in every run (same seed): one V_cm, E_cm/E0.
    let r0 = &runs[0];
    let e0 = r0.report.ledger.initial_j;
    let frame_kinetic = 0.5 * mass * first.velocities.iter().map(|v| v.norm_squared()).sum::<f64>();
    anyhow::ensure!(
        runs.iter().all(|r| r.v_cm == r0.v_cm && r.report.ledger.initial_j == e0),
        "the runs start from different states"
    );

    let mut csv = String::from("response,e,tau,time_s,energy_ratio,thermal_ratio\n");
    for r in &runs {
        for &(p, dis, t) in &r.cooling.samples.clone().thin(1500) {
            writeln!(
                csv,
                "{},{},{:.3},{t:.6e},{:.6e},{:.6e}",
                csv_field(&response_name(r.response)),
                r.e,
                r.tau(p),
                r.total(dis),
                r.thermal(dis)
            )?;
        }
    }
    check_csv("cooling-gas-energy.csv", &csv)?;
    std::fs::write(out.join("cooling-gas-energy.csv"), csv)?;

    writeln!(
        tables,
        "## (c) Freely cooling gas\n\nN = {n}, {}, area fraction {:.3}, budget {} events per run. \
         τ = 2 × (disk–disk collisions) / N. Dispersion = variance / mean of the counts in {cell_d} d × {cell_d} d \
         cells ({:.0} disks per cell on average); initial state: {initial_dispersion:.3}.\n\n\
         Initial state (the same in every run): centre-of-mass velocity V_cm = ({:.4e}, {:.4e}) m/s, \
         |V_cm| = {:.4e} m/s = {:.2} d/s; ½ M V_cm² / E0 = {:.4e}. E0 from the ledger and from the \
         initial frame's velocities agree to {:.1e} (relative). The thermal (peculiar) energy is \
         E_th = E − ½ M V_cm² with E = E0 − (compensated sum of the dissipation of every collision) and V_cm \
         from the initial state; it is checked at the end against the final velocities (table below).\n",
        box_text(&base),
        n as f64 * std::f64::consts::PI / 4.0 / (base.container.width_d * base.container.height_d),
        base.run.max_events.unwrap_or(0),
        n as f64 / (base.container.width_d / cell_d).powi(2),
        r0.v_cm.x,
        r0.v_cm.y,
        r0.v_cm.norm(),
        r0.v_cm.norm() / d,
        r0.e_cm / e0,
        (frame_kinetic - e0).abs() / e0,
    )?;
    writeln!(
        tables,
        "| e | TC off: outcome | τ at stop | t at stop (s) | where (x, z in d) | disks in the episode | E_th/E_th0 at stop | \
         TC on: τ reached | episodes | TC collisions | wall / disk–disk collisions | cell crossings / events | dispersion at end |"
    )?;
    writeln!(tables, "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")?;
    let mut summary = Vec::new();
    for (k, &e) in GAS_ES.iter().enumerate() {
        let (off, on) = (&runs[k], &runs[GAS_ES.len() + k]);
        let on_final: Vec<(f64, f64)> = on.report.final_state.iter().map(|(p, _, _)| (p.x, p.y)).collect();
        let dispersion = cell_count_dispersion(&on_final, width, cell_d * d);
        let tau_on = on.tau(on.cooling.pairs);
        let (where_, members) = match &off.report.scheme.stop {
            Stop::Collapse(ep) => (format!("({:.1}, {:.1})", ep.x_d, ep.z_d), ep.disks.len().to_string()),
            _ => ("–".into(), "–".into()),
        };
        writeln!(
            tables,
            "| {e} | {} | {:.1} | {:.4} | {where_} | {members} | {:.3e} | {tau_on:.1} ({}) | {} | {} | {:.4} | {:.3} | {dispersion:.2} |",
            outcome(&off.report.scheme.stop),
            off.tau(off.cooling.pairs),
            off.report.simulated_time,
            off.thermal(off.cooling.dissipated),
            outcome(&on.report.scheme.stop),
            on.report.scheme.collapse.episodes,
            on.report.scheme.collapse.tc_collisions,
            on.cooling.walls as f64 / on.cooling.pairs.max(1) as f64,
            on.report.scheme.counters.cell_crossing as f64 / on.report.scheme.counters.total as f64,
        )?;
        summary.push((e, off.tau(off.cooling.pairs), matches!(off.report.scheme.stop, Stop::Collapse(_)), dispersion));
    }
    writeln!(
        tables,
        "\nEnergy at the end of the TC runs, and where E_th/E_th0 first differs from Haff's law \
         exp(−(1−e²)τ/2) by more than a factor 2 (samples every Δτ = {:.1}). ω0: collision rate per disk over the \
         first τ = 2, for Haff's law in time (1 + t/t0)⁻², t0 = 4/((1−e²)ω0).\n",
        2.0 * (n / 20) as f64 / n as f64
    )?;
    writeln!(
        tables,
        "| e | τ at end | E/E0 at end | E_th/E_th0 at end | the same from the final velocities | Haff at that τ | \
         V_cm change, end vs start (relative) | departs from Haff at τ | E_th/E_th0 there | Haff there | ω0 (1/s) |"
    )?;
    writeln!(tables, "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")?;
    for on in &runs[GAS_ES.len()..] {
        let tau = on.tau(on.cooling.pairs);
        let (dv, thermal_final) = on.final_check(mass);
        let dep = on.departure();
        writeln!(
            tables,
            "| {} | {tau:.1} | {:.4e} | {:.3e} | {thermal_final:.3e} | {:.2e} | {dv:.1e} | {} | {} | {} | {:.1} |",
            on.e,
            on.total(on.cooling.dissipated),
            on.thermal(on.cooling.dissipated),
            on.haff(tau),
            dep.map_or("–".into(), |x| format!("{:.1}", x.0)),
            dep.map_or("–".into(), |x| format!("{:.2e}", x.1)),
            dep.map_or("–".into(), |x| format!("{:.2e}", x.2)),
            on.initial_rate(),
        )?;
    }
    let taus = [5.0, 10.0, 20.0, 50.0, 100.0, 200.0, 300.0];
    writeln!(
        tables,
        "\nE_th/E_th0 of the TC runs at given τ (Haff's law in brackets; – where the run did not get there).\n"
    )?;
    writeln!(tables, "| e | {} |", taus.iter().map(|t| format!("τ = {t}")).collect::<Vec<_>>().join(" | "))?;
    writeln!(tables, "|{}", " --- |".repeat(taus.len() + 1))?;
    for on in &runs[GAS_ES.len()..] {
        let cells: Vec<String> = taus
            .iter()
            .map(|&t| on.thermal_at(t).map_or("–".into(), |r| format!("{r:.2e} ({:.1e})", on.haff(t))))
            .collect();
        writeln!(tables, "| {} | {} |", on.e, cells.join(" | "))?;
    }
    writeln!(tables)?;

    // Thermal energy against collisions per disk (two ranges) and against time.
    let colors = [RED, ORANGE, GREEN_DARK, BLUE, PURPLE];
    let tau_max = runs.iter().flat_map(|r| r.thermal_curve().last().map(|p| p.0)).fold(1.0, f64::max);
    let mut tau_series = Vec::new();
    let mut time_series = Vec::new();
    let mut t_max: f64 = 1.0;
    for (k, &e) in GAS_ES.iter().enumerate() {
        let on = &runs[GAS_ES.len() + k];
        tau_series.push(Series::new(&format!("e = {e}, TC on"), colors[k], Style::Line, on.thermal_curve()));
        tau_series.push(Series::new(
            "",
            colors[k],
            Style::Dashed,
            (0..=400).map(|i| tau_max * i as f64 / 400.0).map(|t| (t, on.haff(t))).collect(),
        ));
        let off = &runs[k];
        if matches!(off.report.scheme.stop, Stop::Collapse(_)) {
            tau_series.push(Series::new(
                "",
                colors[k],
                Style::Cross,
                vec![(off.tau(off.cooling.pairs), off.thermal(off.cooling.dissipated))],
            ));
        }
        // Haff in time: E_th/E_th0 = (1 + t/t0)^-2 with t0 = 4 / ((1 − e²) ω0), ω0 measured.
        let t0 = 4.0 / ((1.0 - e * e) * on.initial_rate());
        let curve = on.thermal_in_time();
        t_max = t_max.max(curve.last().map_or(1.0, |p| p.0));
        time_series.push(Series::new(&format!("e = {e}, TC on"), colors[k], Style::Line, curve));
        time_series.push(Series::new(
            "",
            colors[k],
            Style::Dashed,
            (0..=160).map(|i| 10f64.powf(-4.0 + i as f64 / 20.0)).map(|t| (t, (1.0 + t / t0).powi(-2))).collect(),
        ));
    }
    tau_series.push(Series::new("Haff: exp(-(1-e²)τ/2) (dashed)", GREY, Style::Dashed, vec![]));
    tau_series.push(Series::new("TC off: stopped by collapse", BLACK, Style::Cross, vec![]));
    time_series.push(Series::new("Haff: (1 + t/t0)^-2, t0 = 4/((1-e²)ω0) (dashed)", GREY, Style::Dashed, vec![]));
    let energy = || Axis::log("E_th / E_th0", (1e-13, 1.5));
    let energy_panel = |title: String, x_max: f64, series: Vec<Series>| {
        Panel::new(title, Axis::linear("collisions per disk τ", (0.0, x_max)), energy(), series)
    };
    let mut whole: Vec<Series> = tau_series.iter().cloned().map(Series::unlabelled).collect();
    let k09 = GAS_ES.iter().position(|&g| g == 0.9).context("e = 0.9")?;
    whole.push(Series::new(
        "total E/E0 (e = 0.9), with ½MV_cm²: not Haff's quantity",
        GREY,
        Style::Line,
        runs[GAS_ES.len() + k09].total_curve(),
    ));
    let panels = [
        energy_panel(
            format!("Freely cooling gas, N = {n}: thermal energy against collisions per disk, τ ≤ 150"),
            150.0,
            tau_series,
        ),
        energy_panel("the same, whole runs".into(), tau_max * 1.02, whole),
        Panel::new("the same against time", Axis::log("time t (s)", (1e-3, t_max * 2.0)), energy(), time_series)
            .legend(SeriesLabelPosition::LowerLeft),
    ];
    save(&out.join("cooling-gas-energy"), (1100, 1800), (3, 1), &panels)?;

    // Snapshots: the initial state and the end of the TC runs for two values of e.
    let snapshot = |title: String, points: Vec<(f64, f64)>, color: RGBColor| {
        let (x, y) = (
            Axis::linear("x / d", (0.0, base.container.width_d)),
            Axis::linear("z / d", (0.0, base.container.height_d)),
        );
        let dots = Series::new("", color, Style::Dots, points.iter().map(|&(x, y)| (x / d, y / d)).collect());
        Panel::new(title, x, y, vec![dots])
    };
    let mut panels =
        vec![snapshot(format!("initial state (dispersion {initial_dispersion:.2})"), initial_positions, BLACK)];
    for &e in &[0.9, 0.5] {
        let k = GAS_ES.iter().position(|&g| g == e).context("e")?;
        let on = &runs[GAS_ES.len() + k];
        let points: Vec<(f64, f64)> = on.report.final_state.iter().map(|(p, _, _)| (p.x, p.y)).collect();
        let dispersion = cell_count_dispersion(&points, width, cell_d * d);
        panels.push(snapshot(
            format!("e = {e}, TC on, τ = {:.0} (dispersion {dispersion:.2})", on.tau(on.cooling.pairs)),
            points,
            if e == 0.9 { BLUE } else { RED },
        ));
    }
    save(&out.join("cooling-gas-snapshots"), (1650, 600), (1, 3), &panels)?;

    // Collapse onset against e.
    let stopped = |collapse: bool| summary.iter().filter(|s| s.2 == collapse).map(|s| (s.0, s.1)).collect();
    let onset = Panel::new(
        "Cooling gas: collisions per disk before the first collapse (TC off)",
        Axis::linear("restitution e", (0.45, 1.0)),
        Axis::log("τ at the end of the run", (0.1, tau_max * 3.0)),
        vec![
            Series::new("stopped by collapse", RED, Style::Cross, stopped(true)),
            Series::new("no collapse within the budget", BLUE, Style::Hollow, stopped(false)),
        ],
    )
    .legend(SeriesLabelPosition::UpperLeft);
    save(&out.join("cooling-gas-collapse"), (900, 600), (1, 1), &[onset])?;
    Ok(())
}
