//! `model.png` at the root of each FMU (the icon fmpy's GUI and other tools show): a small
//! picture of what the FMU is, drawn with plotters from shapes only (no text, so no font can
//! make two builds differ) and encoded with the png crate: the same bytes on every build.

use plotters::prelude::*;

/// What an FMU's icon shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Icon {
    /// The arm on its pivot with the two propellers (the plant model).
    Arm,
    /// A feedback block with its sampled output (the controller).
    Controller,
    /// A step and a pulse (the scenario signals).
    Signals,
    /// The arm wired to a board (the rig).
    Rig,
    /// The arm inside its feedback loop (the closed loop in one FMU).
    Loop,
}

/// Side of the square icon, pixels.
pub const SIZE: u32 = 128;

const INK: RGBColor = RGBColor(30, 50, 90);
const ACCENT: RGBColor = RGBColor(220, 120, 30);
const PAPER: RGBColor = RGBColor(250, 250, 246);

fn draw(icon: Icon, area: &DrawingArea<BitMapBackend, plotters::coord::Shift>) -> Result<(), String> {
    let e = |e: DrawingAreaErrorKind<_>| format!("icon: {e}");
    area.fill(&PAPER).map_err(e)?;
    let line = |pts: Vec<(i32, i32)>, c: RGBColor, w: u32| PathElement::new(pts, c.stroke_width(w));
    match icon {
        Icon::Arm | Icon::Rig => {
            let (px, py) = (64, if icon == Icon::Rig { 44 } else { 34 });
            // Stand, pivot, tilted arm, propellers at both ends.
            area.draw(&line(vec![(px, py), (px, 120)], INK, 4)).map_err(e)?;
            area.draw(&line(vec![(40, 120), (88, 120)], INK, 4)).map_err(e)?;
            let (ax, ay) = (50, 26);
            area.draw(&line(vec![(px - ax, py + ay), (px + ax, py - ay)], ACCENT, 5)).map_err(e)?;
            area.draw(&Circle::new((px, py), 5, INK.filled())).map_err(e)?;
            for (x, y) in [(px - ax, py + ay), (px + ax, py - ay)] {
                area.draw(&line(vec![(x - 12, y - 6), (x + 12, y - 6)], INK, 3)).map_err(e)?;
                area.draw(&Circle::new((x, y), 4, INK.filled())).map_err(e)?;
            }
            if icon == Icon::Rig {
                // The board and its cable.
                area.draw(&Rectangle::new([(90, 92), (124, 116)], INK.filled())).map_err(e)?;
                area.draw(&Rectangle::new([(96, 98), (106, 104)], ACCENT.filled())).map_err(e)?;
                area.draw(&line(vec![(90, 104), (70, 104)], ACCENT, 2)).map_err(e)?;
                area.draw(&line(vec![(124, 104), (127, 104)], INK, 3)).map_err(e)?;
            }
        }
        Icon::Controller => {
            // Sum junction, gain block, sampled (staircase) output, feedback path.
            area.draw(&Circle::new((26, 52), 10, INK.stroke_width(3))).map_err(e)?;
            area.draw(&line(vec![(4, 52), (16, 52)], INK, 3)).map_err(e)?;
            area.draw(&line(vec![(36, 52), (50, 52)], INK, 3)).map_err(e)?;
            area.draw(&Rectangle::new([(50, 34), (90, 70)], INK.stroke_width(3))).map_err(e)?;
            area.draw(&Rectangle::new([(58, 44), (82, 60)], ACCENT.filled())).map_err(e)?;
            let stairs = vec![(90, 52), (98, 52), (98, 44), (106, 44), (106, 36), (114, 36), (114, 30), (124, 30)];
            area.draw(&line(stairs, ACCENT, 3)).map_err(e)?;
            area.draw(&line(vec![(110, 36), (110, 104), (26, 104), (26, 62)], INK, 3)).map_err(e)?;
        }
        Icon::Signals => {
            // A step with its second step, and a pulse below.
            area.draw(&line(vec![(8, 60), (16, 60)], INK, 2)).map_err(e)?;
            area.draw(&line(vec![(16, 60), (16, 30), (70, 30), (70, 16), (120, 16)], ACCENT, 4)).map_err(e)?;
            area.draw(&line(vec![(8, 100), (50, 100), (50, 80), (62, 80), (62, 100), (120, 100)], INK, 4))
                .map_err(e)?;
            area.draw(&line(vec![(8, 120), (120, 120)], INK, 2)).map_err(e)?;
        }
        Icon::Loop => {
            // The arm on its pivot, its angle fed back around it to a gain block.
            let (px, py) = (64, 40);
            area.draw(&line(vec![(px, py), (px, 84)], INK, 4)).map_err(e)?;
            area.draw(&line(vec![(px - 40, py + 20), (px + 40, py - 20)], ACCENT, 5)).map_err(e)?;
            area.draw(&Circle::new((px, py), 5, INK.filled())).map_err(e)?;
            area.draw(&Rectangle::new([(48, 96), (80, 120)], ACCENT.filled())).map_err(e)?;
            area.draw(&line(vec![(px + 40, py - 20), (120, 20), (120, 108), (80, 108)], INK, 3)).map_err(e)?;
            area.draw(&line(vec![(48, 108), (8, 108), (8, 60), (px - 40, py + 20)], INK, 3)).map_err(e)?;
        }
    }
    Ok(())
}

/// The icon as PNG bytes.
pub fn png(icon: Icon) -> Result<Vec<u8>, String> {
    let mut rgb = vec![0u8; (SIZE * SIZE * 3) as usize];
    {
        let area = BitMapBackend::with_buffer(&mut rgb, (SIZE, SIZE)).into_drawing_area();
        draw(icon, &area)?;
        area.present().map_err(|e| format!("icon: {e}"))?;
    }
    let mut out = Vec::new();
    let mut encoder = png::Encoder::new(&mut out, SIZE, SIZE);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    let mut writer = encoder.write_header().map_err(|e| format!("icon: {e}"))?;
    writer.write_image_data(&rgb).map_err(|e| format!("icon: {e}"))?;
    writer.finish().map_err(|e| format!("icon: {e}"))?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn icons_are_png_and_the_same_every_time() {
        for icon in [Icon::Arm, Icon::Controller, Icon::Signals, Icon::Rig, Icon::Loop] {
            let a = png(icon).expect("drawn");
            assert_eq!(&a[..8], b"\x89PNG\r\n\x1a\n");
            assert_eq!(a, png(icon).expect("drawn"));
        }
        assert_ne!(png(Icon::Arm).ok(), png(Icon::Rig).ok());
    }
}
