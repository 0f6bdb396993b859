//! Z: a magnifier that follows the cursor. The pixels round it, blown up by nearest
//! neighbour so that each stays a square of one colour, the cursor's own outlined, and under
//! them the pixel's place and linear value, as the strip says it.

use image::{Rgb, RgbImage, imageops};

use super::Class;
use super::pointer::cursor_words;
use super::text::cut;
use crate::chart::label_sized;
use crate::lesson::Lesson;
use crate::render::Frame;

/// Pixels either side of the cursor's: the magnifier shows a square of 2 × 5 + 1 = 11.
pub const REACH: u32 = 5;

/// The outline round the cursor's own pixel.
const OUTLINE: Rgb<u8> = Rgb([255, 255, 255]);

/// The pixels of `source` round `(x, y)`, `2 * REACH + 1` a side (clamped at the edges, so
/// that a corner pixel still shows), each blown up to a square `cell` pixels a side, with the
/// centre outlined.
pub fn magnified(source: &RgbImage, (x, y): (u32, u32), cell: u32) -> RgbImage {
    let side = 2 * REACH + 1;
    let (w, h) = source.dimensions();
    let small = RgbImage::from_fn(side, side, |i, j| {
        let sx = (x + i).saturating_sub(REACH).min(w.saturating_sub(1));
        let sy = (y + j).saturating_sub(REACH).min(h.saturating_sub(1));
        *source.get_pixel(sx, sy)
    });
    let cell = cell.max(1);
    let mut big = imageops::resize(
        &small,
        side * cell,
        side * cell,
        imageops::FilterType::Nearest,
    );
    let (from, to) = (REACH * cell, (REACH + 1) * cell - 1);
    for t in from..=to {
        for (px, py) in [(t, from), (t, to), (from, t), (to, t)] {
            big.put_pixel(px, py, OUTLINE);
        }
    }
    big
}

/// Draws the magnifier on `picture` (as scaled to the window) for the cursor on pixel
/// `(x, y)` of `frame`: in the top corner away from the cursor, a quarter of the picture's
/// height across, its words under it.
pub(super) fn draw<L: Lesson>(
    class: &Class<'_, L>,
    picture: &mut RgbImage,
    frame: &Frame,
    (x, y): (u32, u32),
) {
    let Some(composed) = class.composed_image() else {
        return;
    };
    let px = class.layout.px;
    let side = 2 * REACH + 1;
    let cell = (picture.height() / 3 / side).max(2);
    let big = magnified(composed, (x, y), cell);
    let words = cursor_words(&class.ab, frame, x, y).unwrap_or_default();
    let (pw, _) = picture.dimensions();
    let size = big.width();
    // Away from the cursor, so that it never hides what it magnifies.
    let cursor_x = x as u64 * pw as u64 / frame.width.max(1) as u64;
    let left = if cursor_x < pw as u64 / 2 {
        pw.saturating_sub(size + px / 2)
    } else {
        px / 2
    };
    let top = 2 * px;
    imageops::replace(picture, &big, left as i64, top as i64);
    let room = pw.saturating_sub(left + px / 2).max(size);
    label_sized(picture, &cut(&words, room, px), left, top + size, px);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_pixel_round_the_cursor_is_a_square_and_the_cursors_is_outlined() {
        let source = RgbImage::from_fn(40, 30, |x, y| Rgb([x as u8 * 5, y as u8 * 5, 7]));
        let big = magnified(&source, (20, 10), 4);
        assert_eq!(big.dimensions(), (44, 44));
        // The cell of the pixel one right of and two above the cursor, inside its square.
        let (i, j) = (REACH + 1, REACH - 2);
        for (dx, dy) in [(0, 0), (3, 3), (1, 2)] {
            assert_eq!(big.get_pixel(i * 4 + dx, j * 4 + dy).0, [21 * 5, 8 * 5, 7]);
        }
        // The centre's outline, and its inside the cursor's own colour.
        assert_eq!(big.get_pixel(REACH * 4, REACH * 4).0, OUTLINE.0);
        assert_eq!(big.get_pixel(REACH * 4 + 3, REACH * 4 + 2).0, OUTLINE.0);
        assert_eq!(big.get_pixel(REACH * 4 + 1, REACH * 4 + 1).0, [100, 50, 7]);
        // At a corner, the pixels past the edge repeat the edge's.
        let corner = magnified(&source, (0, 0), 1);
        assert_eq!(corner.get_pixel(0, 0).0, source.get_pixel(0, 0).0);
        assert_eq!(
            corner.get_pixel(side() - 1, 0).0,
            source.get_pixel(REACH, 0).0
        );
    }

    fn side() -> u32 {
        2 * REACH + 1
    }
}
