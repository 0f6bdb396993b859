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
/// `(x, y)` of `frame`, with the pixel's words as the strip says them.
pub(super) fn draw<L: Lesson>(
    class: &Class<'_, L>,
    picture: &mut RgbImage,
    frame: &Frame,
    (x, y): (u32, u32),
) {
    if let Some(source) = class.composed_image() {
        let words = cursor_words(&class.ab, frame, x, y).unwrap_or_default();
        draw_at(picture, source, (x, y), &words, class.layout.px);
    }
}

/// The magnifier of pixel `(x, y)` of `source` (the picture at the frames' size) drawn on
/// `picture` (the same, scaled to the window): in the top corner away from the cursor, two
/// letters down, a third of the picture's height across, and `words` under it in letters of
/// `px`.
pub fn draw_at(
    picture: &mut RgbImage,
    source: &RgbImage,
    (x, y): (u32, u32),
    words: &str,
    px: u32,
) {
    let side = 2 * REACH + 1;
    let cell = (picture.height() / 3 / side).max(2);
    let big = magnified(source, (x, y), cell);
    let (pw, _) = picture.dimensions();
    let size = big.width();
    // Away from the cursor, so that it never hides what it magnifies.
    let cursor_x = x as u64 * pw as u64 / source.width().max(1) as u64;
    let left = if cursor_x < pw as u64 / 2 {
        pw.saturating_sub(size + px / 2)
    } else {
        px / 2
    };
    let top = 2 * px;
    imageops::replace(picture, &big, left as i64, top as i64);
    let room = pw.saturating_sub(left + px / 2).max(size);
    label_sized(picture, &cut(words, room, px), left, top + size, px);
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

    /// Left of the middle the magnifier stands in the top right corner, from the middle on in
    /// the top left, half a letter from the edge and two letters down, a third of the
    /// picture's height across; its words under it.
    #[test]
    fn the_magnifier_stands_away_from_the_cursor_with_its_words_under_it() {
        let source = RgbImage::from_fn(40, 30, |x, y| Rgb([x as u8 * 5, y as u8 * 5, 7]));
        // The picture scaled four times, as a resized window shows it: cells of 3.
        let scaled = imageops::resize(&source, 160, 120, imageops::FilterType::Nearest);
        let px = 8;
        let cell = 120 / 3 / side();
        assert_eq!(cell, 3);
        let words = "(19, 10) 0.1234 0.5678 0.9012, and more than fits";
        for (cursor, left) in [((19, 10), 160 - side() * cell - px / 2), ((20, 10), px / 2)] {
            let mut picture = scaled.clone();
            draw_at(&mut picture, &source, cursor, words, px);
            let big = magnified(&source, cursor, cell);
            let top = 2 * px;
            let mut expected = scaled.clone();
            imageops::replace(&mut expected, &big, left as i64, top as i64);
            // The words are cut at the picture's edge, half a letter in, or at the magnifier's
            // own width where that is wider.
            let room = (160 - left - px / 2).max(big.width());
            let cut_words = cut(words, room, px);
            assert!(cut_words.ends_with("..."), "{cut_words}");
            label_sized(&mut expected, &cut_words, left, top + big.height(), px);
            assert!(picture == expected, "cursor at {cursor:?}: left {left}");
        }
    }

    fn side() -> u32 {
        2 * REACH + 1
    }
}
