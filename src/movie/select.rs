//! Which frames of a trajectory a movie draws: those whose time lies in `--from`…`--to` (s,
//! inclusive), thinned to every K-th of them (the first in the window always drawn).

/// The time window and the stride.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Window {
    /// Earliest time drawn, in s.
    pub from: f64,
    /// Latest time drawn, in s.
    pub to: f64,
    /// Draw every `every`-th frame of the window (at least 1).
    pub every: u64,
}

impl Window {
    /// The window of the flags (open ends for None), checked: finite ends in order, K ≥ 1.
    pub fn new(from: Option<f64>, to: Option<f64>, every: u64) -> Result<Window, String> {
        let (from, to) = (from.unwrap_or(f64::NEG_INFINITY), to.unwrap_or(f64::INFINITY));
        for (flag, t) in [("--from", from), ("--to", to)] {
            if t.is_nan() || (t.is_infinite() && (flag == "--from") == (t > 0.0)) {
                return Err(format!("{flag}: must be a time in s, not {t}"));
            }
        }
        if from > to {
            return Err(format!("--from {from} is after --to {to}"));
        }
        if every == 0 {
            return Err("--every: must be at least 1".into());
        }
        Ok(Window { from, to, every })
    }

    /// A selector that goes through the frames in order.
    pub fn selector(&self) -> Selector {
        Selector { window: *self, seen: 0 }
    }
}

/// Goes through the frames in file order and says which are drawn.
#[derive(Debug, Clone)]
pub struct Selector {
    window: Window,
    seen: u64,
}

impl Selector {
    /// Whether the next frame, at `time` s, is drawn.
    pub fn takes(&mut self, time: f64) -> bool {
        if !(self.window.from <= time && time <= self.window.to) {
            return false;
        }
        self.seen += 1;
        (self.seen - 1).is_multiple_of(self.window.every)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn taken(window: Window, times: &[f64]) -> Vec<f64> {
        let mut selector = window.selector();
        times.iter().copied().filter(|&t| selector.takes(t)).collect()
    }

    #[test]
    fn the_window_is_inclusive_and_thinned() {
        let times: Vec<f64> = (0..10).map(|k| 0.5 * f64::from(k)).collect();
        assert_eq!(taken(Window::new(None, None, 1).unwrap(), &times), times);
        assert_eq!(taken(Window::new(Some(1.0), Some(2.0), 1).unwrap(), &times), [1.0, 1.5, 2.0]);
        assert_eq!(taken(Window::new(Some(1.0), None, 3).unwrap(), &times), [1.0, 2.5, 4.0]);
        assert_eq!(taken(Window::new(None, Some(0.7), 2).unwrap(), &times), [0.0]);
        assert!(taken(Window::new(Some(9.0), Some(9.5), 1).unwrap(), &times).is_empty());
    }

    #[test]
    fn bad_windows_are_refused() {
        assert!(Window::new(Some(2.0), Some(1.0), 1).unwrap_err().contains("after"));
        assert!(Window::new(Some(f64::NAN), None, 1).is_err());
        assert!(Window::new(Some(f64::INFINITY), None, 1).is_err());
        assert!(Window::new(None, Some(f64::NEG_INFINITY), 1).is_err());
        assert!(Window::new(None, None, 0).is_err());
        assert!(Window::new(Some(1.0), Some(1.0), 1).is_ok());
    }
}
