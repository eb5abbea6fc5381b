//! `--event-settings`: the event scheme's accuracy knobs to try, each a set of scene overrides.
//!
//! The flag takes a comma-separated list (and may be repeated); each setting is one or more
//! `PATH=VALUE` overrides joined by `+`, applied after the `--set` overrides through the same
//! machinery (`scene::overrides`), e.g.
//! `--event-settings 'resting.speed_m_s=1e-3,collapse.response=Tc(contact_fraction: 1e-6)'`.
//! Commas and `+` inside brackets (`Hertz(young_pa: 6.3e10, poisson: 0.23)`) do not split, and a
//! `+` splits only before a field name (so `1e+3` is a number). Only the event scheme's own
//! knobs may be set, the fields under `resting` and `collapse`: anything else would change the
//! physics, not the accuracy, and the comparison with the reference would mean nothing.

use crate::cli::CliError;

/// One setting of the event scheme: the text as given and its overrides.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Setting {
    /// The setting as given (trimmed), e.g. `resting.speed_m_s=1e-3+collapse.response=Stop`.
    pub text: String,
    /// Its `PATH=VALUE` overrides, in order.
    pub overrides: Vec<String>,
}

/// The top-level fields a setting may change.
pub const KNOBS: [&str; 2] = ["resting", "collapse"];

/// Splits `text` at each `separator` outside brackets for which `splits(rest after it)` holds.
fn split_top_level(text: &str, separator: char, splits: impl Fn(&str) -> bool) -> Vec<&str> {
    let mut parts = Vec::new();
    let (mut depth, mut start) = (0i32, 0);
    for (k, c) in text.char_indices() {
        match c {
            '(' | '[' | '{' => depth += 1,
            ')' | ']' | '}' => depth -= 1,
            _ if c == separator && depth == 0 && splits(&text[k + c.len_utf8()..]) => {
                parts.push(&text[start..k]);
                start = k + c.len_utf8();
            }
            _ => {}
        }
    }
    parts.push(&text[start..]);
    parts
}

/// The field path of an override `PATH=VALUE`, checked to be one of the [`KNOBS`].
fn knob_override(setting: &str, part: &str) -> Result<String, CliError> {
    let bad = |why: String| CliError::Input(format!("--event-settings `{setting}`: {why}"));
    let Some((path, _)) = part.split_once('=') else {
        return Err(bad(format!("`{part}` is not PATH=VALUE (e.g. `resting.speed_m_s=1e-5`)")));
    };
    let first = path.trim().split(['.', '[']).next().unwrap_or_default();
    if !KNOBS.contains(&first) {
        return Err(bad(format!(
            "`{}` is not one of the event scheme's accuracy knobs (fields under {})",
            path.trim(),
            KNOBS.map(|k| format!("`{k}`")).join(", ")
        )));
    }
    Ok(part.trim().to_string())
}

/// The settings of the `--event-settings` arguments, in order; an empty setting, an override
/// of another field or a setting given twice is bad input.
pub fn parse(args: &[String]) -> Result<Vec<Setting>, CliError> {
    let mut settings: Vec<Setting> = Vec::new();
    for arg in args {
        for text in split_top_level(arg, ',', |_| true).into_iter().map(str::trim) {
            if text.is_empty() {
                return Err(CliError::Input(format!("--event-settings `{arg}`: an empty setting")));
            }
            let starts_a_path =
                |rest: &str| rest.trim_start().starts_with(|c: char| c.is_ascii_alphabetic() || c == '_');
            let overrides = split_top_level(text, '+', starts_a_path)
                .into_iter()
                .map(|part| knob_override(text, part))
                .collect::<Result<Vec<_>, _>>()?;
            if settings.iter().any(|s| s.overrides == overrides) {
                return Err(CliError::Input(format!("--event-settings: `{text}` is given twice")));
            }
            settings.push(Setting { text: text.to_string(), overrides });
        }
    }
    Ok(settings)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn one(text: &str) -> Vec<Setting> {
        parse(&[text.to_string()]).unwrap()
    }

    #[test]
    fn commas_and_pluses_split_outside_brackets_only() {
        let settings = one(
            "resting.speed_m_s=1e-3, collapse.response=Hertz(young_pa: 6.3e10, poisson: 0.23)+resting.speed_m_s=1e+3",
        );
        assert_eq!(settings.len(), 2);
        assert_eq!(settings[0].overrides, vec!["resting.speed_m_s=1e-3"]);
        assert_eq!(
            settings[1].overrides,
            vec!["collapse.response=Hertz(young_pa: 6.3e10, poisson: 0.23)", "resting.speed_m_s=1e+3"]
        );
        assert_eq!(settings[1].text, "collapse.response=Hertz(young_pa: 6.3e10, poisson: 0.23)+resting.speed_m_s=1e+3");
    }

    #[test]
    fn other_fields_empty_settings_and_repeats_are_refused() {
        for bad in ["disks.count=3", "resting.speed_m_s=1e-3+drive.gamma=2", "", "a,,b", "resting", "x=1"] {
            assert!(parse(&[bad.to_string()]).is_err(), "{bad}");
        }
        let repeated = ["resting.speed_m_s=1e-3".to_string(), "resting.speed_m_s=1e-3".to_string()];
        assert!(matches!(parse(&repeated), Err(CliError::Input(m)) if m.contains("twice")));
    }
}
