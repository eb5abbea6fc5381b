//! The GIF file: one global palette for the whole movie, the colour scale's levels and greys
//! (lines, text and its anti-aliasing), so a colour means the same in every frame and no
//! per-frame quantiser runs (plotters' GIF backend learns a palette per frame: 4× slower).

use super::MovieError;
use super::color::{ColorScale, LEVELS};
use std::collections::HashMap;
use std::fs::{File, OpenOptions};
use std::io::BufWriter;
use std::path::Path;

/// Greys in the palette, black to white: the rest of GIF's 256 colours.
const GREYS: usize = 256 - LEVELS;

/// Most colours remembered off the palette before the memory is reset.
const MAX_REMEMBERED: usize = 1 << 16;

/// The palette and the index of each colour met (its nearest entry for colours not in it).
#[derive(Debug, Clone)]
pub struct Palette {
    entries: Vec<[u8; 3]>,
    index: HashMap<[u8; 3], u8>,
}

impl Palette {
    /// The greys and the levels of `scale`.
    pub fn new(scale: &ColorScale) -> Palette {
        let greys = (0..GREYS).map(|k| [(k * 255 / (GREYS - 1)) as u8; 3]);
        let entries: Vec<[u8; 3]> = greys.chain(scale.levels().map(|c| [c.0, c.1, c.2])).collect();
        let mut palette = Palette { entries, index: HashMap::new() };
        palette.reset();
        palette
    }

    /// Forgets the colours met off the palette.
    fn reset(&mut self) {
        self.index.clear();
        for (k, &c) in self.entries.iter().enumerate().rev() {
            self.index.insert(c, k as u8);
        }
    }

    /// The index of `c`, or of its nearest entry.
    fn index_of(&mut self, c: [u8; 3]) -> u8 {
        if let Some(&k) = self.index.get(&c) {
            return k;
        }
        let distance = |e: &[u8; 3]| (0..3).map(|i| (i32::from(e[i]) - i32::from(c[i])).pow(2)).sum::<i32>();
        let k = (0..self.entries.len()).min_by_key(|&k| distance(&self.entries[k])).unwrap_or(0) as u8;
        if self.index.len() >= MAX_REMEMBERED {
            self.reset();
        }
        self.index.insert(c, k);
        k
    }

    /// The palette as GIF stores it, r g b per entry.
    fn bytes(&self) -> Vec<u8> {
        self.entries.iter().flatten().copied().collect()
    }
}

/// An animated GIF being written, frame by frame.
pub struct GifWriter {
    encoder: gif::Encoder<BufWriter<File>>,
    palette: Palette,
    indices: Vec<u8>,
    size: (u16, u16),
    delay: u16,
}

/// A failure of writing `path`.
fn failed(path: &Path, e: impl std::fmt::Display) -> MovieError {
    MovieError::Other(anyhow::anyhow!("writing {}: {e}", path.display()))
}

impl GifWriter {
    /// Writes into the existing file `path` (truncated) frames of `size` px, each shown
    /// `delay` hundredths of a second, looping forever.
    pub fn create(path: &Path, size: (u32, u32), delay: u32, palette: Palette) -> Result<GifWriter, MovieError> {
        let too_big = |_| failed(path, format!("{} × {} px is too large for a GIF", size.0, size.1));
        let size = (u16::try_from(size.0).map_err(too_big)?, u16::try_from(size.1).map_err(too_big)?);
        let file = OpenOptions::new().write(true).truncate(true).open(path).map_err(|e| failed(path, e))?;
        let writer = BufWriter::with_capacity(1 << 16, file);
        let mut encoder = gif::Encoder::new(writer, size.0, size.1, &palette.bytes()).map_err(|e| failed(path, e))?;
        encoder.set_repeat(gif::Repeat::Infinite).map_err(|e| failed(path, e))?;
        let delay = u16::try_from(delay).unwrap_or(u16::MAX);
        Ok(GifWriter { encoder, palette, indices: Vec::new(), size, delay })
    }

    /// Appends a frame given as r g b bytes, row by row.
    pub fn push(&mut self, rgb: &[u8]) -> Result<(), gif::EncodingError> {
        self.indices.clear();
        let mut last = None;
        for px in rgb.chunks_exact(3) {
            let c = [px[0], px[1], px[2]];
            let k = match last {
                Some((seen, k)) if seen == c => k,
                _ => self.palette.index_of(c),
            };
            last = Some((c, k));
            self.indices.push(k);
        }
        let frame = gif::Frame {
            width: self.size.0,
            height: self.size.1,
            delay: self.delay,
            buffer: std::borrow::Cow::Borrowed(&self.indices),
            ..gif::Frame::default()
        };
        self.encoder.write_frame(&frame)
    }

    /// Ends the file (its trailer) and flushes it.
    pub fn finish(self, path: &Path) -> Result<(), MovieError> {
        let writer = self.encoder.into_inner().map_err(|e| failed(path, e))?;
        writer.into_inner().map_err(|e| failed(path, e.error()))?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::movie::color::ColorBy;

    #[test]
    fn the_palette_holds_the_scale_and_greys() {
        let scale = ColorScale { by: ColorBy::Spin, max: 3.0 };
        let mut palette = Palette::new(&scale);
        assert_eq!(palette.bytes().len(), 768);
        assert_eq!(palette.index_of([0, 0, 0]), 0);
        assert_eq!(palette.index_of([255, 255, 255]), (GREYS - 1) as u8);
        let c = scale.color(1.234);
        let k = palette.index_of([c.0, c.1, c.2]);
        assert!(k as usize >= GREYS && palette.entries[k as usize] == [c.0, c.1, c.2]);
        // Off the palette: the nearest grey.
        let k = palette.index_of([128, 129, 127]);
        assert_eq!(palette.entries[k as usize], [127; 3]);
    }
}
