//! One movie frame: the container at the frame's plate height (walls and lid as lines, the
//! plate and a structured bottom's bumps filled), the disks to scale coloured on the movie's
//! fixed scale, and a band on top with the time, cycle, phase, frame number and colour bar.

use super::color::ColorScale;
use crate::output::plot::draw::FONT;
use crate::predict::profile::Profile;
use crate::trajectory::read::TrajectoryFrame;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Pixels around the container.
const MARGIN: f64 = 12.0;
/// Height of the text band on top, in px.
const BAND: f64 = 40.0;
/// Thickness of the plate drawn under the bottom, in px.
const PLATE: f64 = 5.0;
/// Tallest image drawn, in px: taller containers are drawn at a smaller scale.
pub const MAX_HEIGHT: u32 = 4000;
/// Farthest a point is placed outside the image, in px.
const FAR: f64 = 100_000.0;
/// Largest disk radius drawn, in px.
const MAX_RADIUS: f64 = 2000.0;
/// Length of the colour bar, in px.
const BAR: i32 = 160;

/// Where the container's coordinates (m) fall in the image.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Layout {
    /// Image size in px.
    pub size: (u32, u32),
    px_per_m: f64,
    left: f64,
    top_m: f64,
}

impl Layout {
    /// An image `width_px` wide (at most [`MAX_HEIGHT`] high) showing x in [0, `width`] and y in
    /// `ys` (m), below the text band.
    pub fn new(width_px: u32, width: f64, ys: (f64, f64)) -> Layout {
        let span = (ys.1 - ys.0).max(width * 1e-3);
        let fixed = BAND + 2.0 * MARGIN + PLATE;
        let px_per_m = ((f64::from(width_px) - 2.0 * MARGIN) / width).min((f64::from(MAX_HEIGHT) - fixed) / span);
        let height = (fixed + span * px_per_m).ceil() as u32;
        let left = 0.5 * (f64::from(width_px) - width * px_per_m);
        Layout { size: (width_px, height), px_per_m, left, top_m: ys.1 }
    }

    /// Where the point (x, y) in m falls, in px (clamped to a range plotters can draw).
    fn at(&self, x: f64, y: f64) -> (f64, f64) {
        let py = BAND + MARGIN + (self.top_m - y) * self.px_per_m;
        ((self.left + x * self.px_per_m).clamp(-FAR, FAR), py.clamp(-FAR, FAR))
    }

    /// The pixel of the point (x, y) in m.
    fn px(&self, x: f64, y: f64) -> (i32, i32) {
        let (x, y) = self.at(x, y);
        (x.round() as i32, y.round() as i32)
    }
}

/// What every frame of a movie shares.
pub struct Scenery {
    /// Where things go.
    pub layout: Layout,
    /// The disks' colours.
    pub scale: ColorScale,
    /// The structured bottom, if any.
    pub profile: Option<Profile>,
    /// Drive frequency in Hz (1 / the cycle), for the cycle t · f.
    pub frequency: f64,
}

/// A drawing step: nothing, or what failed.
type Drawn = Result<(), String>;

/// A plotters failure as a message.
fn failed<E: std::fmt::Debug>(e: E) -> String {
    format!("drawing failed: {e:?}")
}

/// Three significant digits (whole numbers up to 10⁶), or an exponent for very small and very
/// large numbers.
pub fn short(x: f64) -> String {
    let a = x.abs();
    if a == 0.0 {
        "0".into()
    } else if !(0.01..1e6).contains(&a) {
        format!("{x:.2e}")
    } else {
        let decimals = (2 - a.log10().floor() as i32).max(0) as usize;
        format!("{x:.decimals$}")
    }
}

impl Scenery {
    /// Draws `frame` onto `root` (which it clears).
    pub fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, frame: &TrajectoryFrame) -> Drawn {
        root.fill(&WHITE).map_err(failed)?;
        self.container(root, frame)?;
        for (i, (p, &r)) in frame.positions.iter().zip(&frame.radii).enumerate() {
            let radius = (r * self.layout.px_per_m).clamp(0.0, MAX_RADIUS);
            self.disk(root, self.layout.at(p.x, p.y), radius, self.scale.disk(frame, i))?;
        }
        self.band(root, frame)
    }

    /// Fills the pixels whose centres lie within `r` px of `c`, row by row (plotters' circles of
    /// a few pixels are crosses); a disk that covers no pixel centre fills the pixel it is in.
    fn disk<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, c: (f64, f64), r: f64, color: RGBColor) -> Drawn {
        let style = color.filled();
        let rows = ((c.1 - r - 0.5).ceil().max(0.0) as i32)..=((c.1 + r - 0.5).floor().min(FAR) as i32);
        let mut filled = false;
        for j in rows.take_while(|&j| j < self.layout.size.1 as i32) {
            let dy = f64::from(j) + 0.5 - c.1;
            let half = (r * r - dy * dy).max(0.0).sqrt();
            let (a, b) = ((c.0 - half - 0.5).ceil() as i32, (c.0 + half - 0.5).floor() as i32);
            if a <= b {
                root.draw(&Rectangle::new([(a, j), (b + 1, j + 1)], style)).map_err(failed)?;
                filled = true;
            }
        }
        if !filled {
            let (i, j) = (c.0.floor() as i32, c.1.floor() as i32);
            root.draw(&Rectangle::new([(i, j), (i + 1, j + 1)], style)).map_err(failed)?;
        }
        Ok(())
    }

    /// A line from `ends.0` to `ends.1` (m): black, or thin grey where the box is periodic.
    fn line<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, ends: [(f64, f64); 2], periodic: bool) -> Drawn {
        let [a, b] = ends;
        let style = if periodic { RGBColor(170, 170, 170).stroke_width(1) } else { BLACK.stroke_width(2) };
        let path = PathElement::new(vec![self.layout.px(a.0, a.1), self.layout.px(b.0, b.1)], style);
        root.draw(&path).map_err(failed)
    }

    /// The walls, the lid and the bottom (grey lines where the box is periodic).
    fn container<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, frame: &TrajectoryFrame) -> Drawn {
        let (w, bottom) = (frame.width, frame.origin_y);
        let lid = bottom + frame.height;
        let [sides, bottomless] = frame.periodic;
        let grey = RGBColor(110, 110, 110).filled();
        if !bottomless {
            let (a, b) = (self.layout.px(0.0, bottom), self.layout.px(w, bottom));
            root.draw(&Rectangle::new([a, (b.0, b.1 + PLATE as i32)], grey)).map_err(failed)?;
            for &(left, right, level) in self.profile.iter().flat_map(|p| &p.stretches) {
                if level > 0.0 {
                    let corners = [self.layout.px(left, bottom + level), self.layout.px(right, bottom)];
                    root.draw(&Rectangle::new(corners, grey)).map_err(failed)?;
                }
            }
        }
        self.line(root, [(0.0, bottom), (w, bottom)], bottomless)?;
        self.line(root, [(0.0, lid), (w, lid)], bottomless)?;
        self.line(root, [(0.0, bottom), (0.0, lid)], sides)?;
        self.line(root, [(w, bottom), (w, lid)], sides)
    }

    /// The text band: time, cycle, phase and frame on the left, the colour bar on the right.
    fn band<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, frame: &TrajectoryFrame) -> Drawn {
        let text = format!(
            "t = {:.4} s    cycle {:.3}    phase {:.2}π    frame {}",
            frame.time,
            frame.time * self.frequency,
            frame.phase_pi,
            frame.frame
        );
        let at = |h, v| TextStyle::from((FONT, 15).into_font()).pos(Pos::new(h, v));
        root.draw(&Text::new(text, (MARGIN as i32, 12), at(HPos::Left, VPos::Top))).map_err(failed)?;
        let right = self.layout.size.0 as i32 - MARGIN as i32;
        let (x0, y0) = (right - BAR, 6);
        for k in 0..BAR {
            let (lo, hi) = self.scale.range();
            let color = self.scale.color(lo + (hi - lo) * (f64::from(k) + 0.5) / f64::from(BAR));
            root.draw(&Rectangle::new([(x0 + k, y0), (x0 + k + 1, y0 + 12)], color.filled())).map_err(failed)?;
        }
        let small = |h, v| TextStyle::from((FONT, 12).into_font()).pos(Pos::new(h, v));
        let (lo, hi) = self.scale.range();
        let label = Text::new(self.scale.by.label(), (x0 - 8, y0 + 6), small(HPos::Right, VPos::Center));
        root.draw(&label).map_err(failed)?;
        for (value, x, h) in [(lo, x0, HPos::Left), (hi, right, HPos::Right)] {
            root.draw(&Text::new(short(value), (x, y0 + 15), small(h, VPos::Top))).map_err(failed)?;
        }
        if lo < 0.0 {
            root.draw(&Text::new("0", (x0 + BAR / 2, y0 + 15), small(HPos::Center, VPos::Top))).map_err(failed)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_short() {
        assert_eq!(short(0.0), "0");
        assert_eq!(short(0.35234), "0.352");
        assert_eq!(short(-12.54), "-12.5");
        assert_eq!(short(250.2), "250");
        assert_eq!(short(-2803.7), "-2804");
        assert_eq!(short(2.5e6), "2.50e6");
        assert_eq!(short(1.5e-5), "1.50e-5");
    }

    #[test]
    fn the_layout_keeps_the_aspect_ratio() {
        // The paper's box, 0.06 m × 0.03 m, moving ± 2.5 mm.
        let layout = Layout::new(800, 0.06, (-0.0025, 0.0325));
        assert_eq!(layout.size.0, 800);
        let expected = 69.0 + 0.035 * 776.0 / 0.06;
        assert!((f64::from(layout.size.1) - expected).abs() <= 1.0, "{layout:?}");
        assert_eq!(layout.px(0.0, 0.0325), (12, 52));
        assert_eq!(layout.px(0.06, -0.0025).0, 788);
        // A tall, narrow box is scaled to fit MAX_HEIGHT, centred.
        let tall = Layout::new(800, 0.001, (0.0, 1.0));
        assert_eq!(tall.size.1, MAX_HEIGHT);
        assert!(tall.left > 300.0);
    }
}
