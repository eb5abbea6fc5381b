//! `vibrobed check [SCENE] [--set path=value]... [--max-memory SIZE] [--max-output SIZE]`: load
//! and validate a scene exactly as `run` does (ranges, resource budget, placement: see
//! [`SceneArgs::load`]), then print what it says, what follows from it (amplitude, takeoff phase,
//! run time, frames) and the estimated memory and output of a run. Writes nothing, and
//! allocates nothing the scene sizes beyond what validation does (the Random placement).

use super::{CliError, SceneArgs, say};
use crate::event::collapse::HertzTime;
use crate::scene::model::{CollapseResponse, Drive, InitialVelocities, Placement, Restitution, Rotation, Scene};
use crate::scene::{Derived, Estimate};

/// Arguments of `vibrobed check`.
#[derive(Debug, clap::Args)]
pub struct CheckArgs {
    /// The scene and its overrides.
    #[command(flatten)]
    pub scene: SceneArgs,
}

/// Loads and validates the scene and prints a summary; bad input is exit code 2.
pub fn check(args: &CheckArgs) -> Result<(), CliError> {
    let (scene, valid) = args.scene.load()?;
    say(summary(&scene).trim_end());
    say(resources(&valid.estimate, &args.scene.limits()).trim_end());
    Ok(())
}

/// The estimate of a run's memory and output, with the limits, as `check` prints it.
pub fn resources(estimate: &Estimate, limits: &crate::scene::Limits) -> String {
    use crate::scene::budget::format_bytes;
    format!(
        "resources (limits: memory {} from {}, output {} from {})\n{estimate}",
        format_bytes(limits.memory as f64),
        limits.memory_source,
        format_bytes(limits.output as f64),
        limits.output_source,
    )
}

/// The human-readable summary printed by `check`.
pub fn summary(scene: &Scene) -> String {
    use std::fmt::Write;
    let x = Derived::of(scene);
    let d = scene.disks.diameter_m;
    let mut out = String::new();
    let mut line = |label: &str, text: String| {
        let _ = writeln!(out, "{label:<22} {text}");
    };
    line("scene", format!("{} (seed {})", scene.name, scene.seed));
    let placement = match &scene.disks.placement {
        Placement::Random => "random (sequential addition)".to_string(),
        Placement::Hexagonal(phi) => format!("hexagonal lattice at area fraction {phi}"),
        Placement::List(list) => format!("list of {} disks", list.len()),
    };
    let velocities = match scene.disks.velocities {
        InitialVelocities::Rest => "at rest".to_string(),
        InitialVelocities::RandomDirection(v) => format!("{v} m/s in random directions"),
    };
    line("disks", format!("N = {}, d = {} m ({} µm), m = {:e} kg", x.disk_count, d, d * 1e6, scene.disks.mass_kg));
    line("initial state", format!("{placement}, {velocities}"));
    let c = &scene.container;
    line(
        "container",
        format!(
            "{} d × {} d = {:.4} m × {:.4} m, sides {:?}, bottom {:?}",
            c.width_d,
            c.height_d,
            c.width_d * d,
            c.height_d * d,
            c.sides,
            scene.bottom
        ),
    );
    line("gravity", format!("{} m/s²", scene.gravity_m_s2));
    line(
        "drive",
        match scene.drive {
            Drive::Sine { frequency_hz, gamma } => format!("sine, f = {frequency_hz} Hz, Γ = {gamma}"),
            Drive::Fixed { period_s } => format!("fixed container, cycle = {period_s} s"),
        },
    );
    line(
        "restitution",
        match scene.restitution {
            Restitution::Paper { b, alpha, e, v0_m_s } => {
                let v0 = Restitution::cutoff(v0_m_s, scene.gravity_m_s2, scene.disks.diameter_m);
                let given = if v0_m_s.is_some() { "" } else { " = sqrt(g d)" };
                format!("e(v) = 1 − {b} v^{alpha} below v0{given} = {v0:.4} m/s, {e} above (eq. 2)")
            }
            Restitution::Constant(e) => format!("constant e = {e}"),
        },
    );
    line(
        "rotation",
        match scene.rotation {
            Rotation::Off => "off (smooth disks)".to_string(),
            Rotation::Rough { delta, walls } => {
                format!("rough, δ = {delta} (I = {:.4} m r²), walls {walls:?}", delta / (1.0 - delta))
            }
        },
    );
    let max_events = scene.run.max_events.map_or("no event limit".to_string(), |n| format!("at most {n} events"));
    line(
        "run",
        format!("{} transient + {} sampled cycles, {max_events}", scene.run.transient_cycles, scene.run.cycles),
    );
    line(
        "sampling",
        format!("{} frames per {} cycles", scene.sampling.frames_per_period, scene.sampling.period_cycles),
    );
    let response = match scene.collapse.response(&scene.restitution) {
        CollapseResponse::Stop => "stop at the first episode".to_string(),
        CollapseResponse::Tc { contact_fraction } => {
            format!("TC model, t_c = {contact_fraction:e} of each disk's free time")
        }
        CollapseResponse::Hertz { young_pa, poisson } => {
            let hertz = HertzTime::of(scene.disks.diameter_m, scene.disks.mass_kg, young_pa, poisson);
            let v0 = x.v0_m_s;
            format!(
                "TC model, Hertz contact time (E = {young_pa:e} Pa, ν = {poisson}): t_c = {:.3e} s between disks at sqrt(g d) = {v0:.4} m/s, ∝ u^(-1/5)",
                hertz.at(v0, true)
            )
        }
    };
    line("collapse", response);
    let resting = scene.resting.speed_m_s;
    line(
        "resting contact",
        if resting > 0.0 { format!("landings below {resting:e} m/s ride the bottom") } else { "off".to_string() },
    );
    out.push_str("derived\n");
    let mut line = |label: &str, text: String| {
        let _ = writeln!(out, "  {label:<20} {text}");
    };
    line("ω", format!("{:.6} rad/s", x.omega_rad_s));
    line("amplitude A", format!("{:.6e} m = {:.4} d", x.amplitude_m, x.amplitude_d));
    line("peak plate speed", format!("{:.6} m/s", x.peak_plate_speed_m_s));
    line("v0 = sqrt(g d)", format!("{:.6} m/s", x.v0_m_s));
    line("layer depth N d / W", format!("{:.4} d", x.layer_depth_d));
    line("area fraction", format!("{:.6}", x.area_fraction));
    line(
        "takeoff phase",
        match (x.takeoff_phase_rad, x.takeoff_phase_pi) {
            (Some(rad), Some(pi)) => format!("{rad:.6} rad = {pi:.6} π"),
            _ => "none (Γ ≤ 1 or fixed container)".to_string(),
        },
    );
    line("cycle", format!("{} s", round(x.period_s)));
    line("sampling period", format!("{} s", round(x.sampling_period_s)));
    line("transient", format!("{} s", round(x.transient_s)));
    line("total time", format!("{} s", round(x.total_time_s)));
    line("frames", format!("{}", x.frames));
    out
}

/// `x` rounded to 12 significant digits, so that 3 × 0.1 prints as 0.3.
fn round(x: f64) -> f64 {
    format!("{x:.11e}").parse().unwrap_or(x)
}
