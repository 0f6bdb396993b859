//! The mouse: a press and release in place is a click on a pixel, a press that moves is a
//! drag (the split view's divider follows it).

use glam::Vec3;

use super::compare::{Ab, Source};
use crate::render::Frame;

/// How far, in pixels, the mouse may move between press and release and still click.
pub const CLICK_SLACK: f32 = 3.0;

/// What the left button did since the last look.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Gesture {
    /// Nothing to act on.
    None,
    /// Pressed and released in place, on this pixel.
    Click(u32, u32),
    /// Held and moved: the pointer is here now.
    Drag(f32, f32),
}

/// The left button as polled once a frame: where it went down, and whether it has moved since.
#[derive(Clone, Copy, Debug, Default)]
pub struct Pointer {
    pressed_at: Option<(f32, f32)>,
    dragging: bool,
}

impl Pointer {
    /// Takes the pointer's position (`None` outside the window) and the button's state now.
    pub fn update(&mut self, position: Option<(f32, f32)>, down: bool) -> Gesture {
        match (self.pressed_at, down, position) {
            (None, true, Some(at)) => {
                self.pressed_at = Some(at);
                Gesture::None
            }
            (Some((x0, y0)), true, Some((x, y))) => {
                if self.dragging || (x - x0).abs().max((y - y0).abs()) > CLICK_SLACK {
                    self.dragging = true;
                    Gesture::Drag(x, y)
                } else {
                    Gesture::None
                }
            }
            (Some((x0, y0)), false, _) => {
                let clicked = !self.dragging && x0 >= 0.0 && y0 >= 0.0;
                *self = Pointer::default();
                if clicked {
                    Gesture::Click(x0 as u32, y0 as u32)
                } else {
                    Gesture::None
                }
            }
            _ => Gesture::None,
        }
    }
}

/// What a click on pixel `(x, y)` of the picture tells: the exact linear radiance there, in
/// the frame that column shows (A or B, both on the heat-map), before exposure and sRGB.
/// `None` off the picture (the heads-up strip).
pub fn pixel_report(
    ab: &Ab,
    a_label: &str,
    b: &Frame,
    b_label: &str,
    x: u32,
    y: u32,
) -> Option<String> {
    if x >= b.width || y >= b.height {
        return None;
    }
    let at = |frame: &Frame| {
        let i = (y * frame.width + x) as usize;
        let acne = if frame.acne[i] { ", acne" } else { "" };
        format!("linear radiance {}{acne}", radiance(frame.pixels[i]))
    };
    let a = ab.a.as_ref();
    let said = match (ab.source_at(b, x), a) {
        (Source::A, Some(a)) => format!("A [{a_label}]: {}", at(&a.frame)),
        (Source::Both, Some(a)) => {
            format!("A [{a_label}]: {}; B [{b_label}]: {}", at(&a.frame), at(b))
        }
        _ => format!("B [{b_label}]: {}", at(b)),
    };
    Some(format!("pixel ({x}, {y}) of {said}"))
}

/// The pixel under the cursor as the strip says it, as tev does: its place and the linear
/// radiance of the frame shown there, to four significant digits ("(40, 30) B 0.25 0.5 1.5";
/// one number where the channels agree). `None` off the picture.
pub fn cursor_words(ab: &Ab, b: &Frame, x: u32, y: u32) -> Option<String> {
    if x >= b.width || y >= b.height {
        return None;
    }
    let at = |frame: &Frame| short_radiance(frame.pixels[(y * frame.width + x) as usize]);
    let said = match (ab.source_at(b, x), &ab.a) {
        (Source::A, Some(a)) => format!("A {}", at(&a.frame)),
        (Source::Both, Some(a)) => format!("A {}, B {}", at(&a.frame), at(b)),
        (_, Some(_)) => format!("B {}", at(b)),
        (_, None) => at(b),
    };
    Some(format!("({x}, {y}) {said}"))
}

/// A radiance to four significant digits, once where the three channels agree.
pub fn short_radiance(value: Vec3) -> String {
    let one = |v: f32| {
        let text = format!("{:.4}", v);
        match v.abs() {
            m if m >= 1000.0 || (m > 0.0 && m < 1e-3) => format!("{v:.3e}"),
            m if m >= 100.0 => format!("{v:.1}"),
            m if m >= 10.0 => format!("{v:.2}"),
            m if m >= 1.0 => format!("{v:.3}"),
            _ => text,
        }
    };
    if value.x == value.y && value.y == value.z {
        one(value.x)
    } else {
        format!("{} {} {}", one(value.x), one(value.y), one(value.z))
    }
}

/// A radiance as three numbers, each as short as reads back to the same `f32`.
fn radiance(value: Vec3) -> String {
    format!("{} {} {}", value.x, value.y, value.z)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_press_and_release_in_place_is_a_click() {
        let mut pointer = Pointer::default();
        assert_eq!(pointer.update(Some((40.2, 30.7)), true), Gesture::None);
        assert_eq!(pointer.update(Some((41.0, 31.0)), true), Gesture::None);
        assert_eq!(
            pointer.update(Some((41.0, 31.0)), false),
            Gesture::Click(40, 30)
        );
        assert_eq!(pointer.update(Some((41.0, 31.0)), false), Gesture::None);
    }

    #[test]
    fn a_press_that_moves_is_a_drag_and_no_click() {
        let mut pointer = Pointer::default();
        pointer.update(Some((40.0, 30.0)), true);
        assert_eq!(
            pointer.update(Some((50.0, 30.0)), true),
            Gesture::Drag(50.0, 30.0)
        );
        // Back near the start, still a drag.
        assert_eq!(
            pointer.update(Some((41.0, 30.0)), true),
            Gesture::Drag(41.0, 30.0)
        );
        assert_eq!(pointer.update(Some((41.0, 30.0)), false), Gesture::None);
        // Up or down counts as much as sideways.
        pointer.update(Some((40.0, 30.0)), true);
        assert_eq!(
            pointer.update(Some((40.0, 40.0)), true),
            Gesture::Drag(40.0, 40.0)
        );
        pointer.update(Some((40.0, 40.0)), false);
        // A hand that moves by the slack and no more still clicks.
        pointer.update(Some((40.0, 30.0)), true);
        let slack = Some((40.0 + CLICK_SLACK, 30.0 - CLICK_SLACK));
        assert_eq!(pointer.update(slack, true), Gesture::None);
        assert_eq!(pointer.update(slack, false), Gesture::Click(40, 30));
        // A press that began outside the window clicks nothing.
        assert_eq!(pointer.update(None, true), Gesture::None);
        assert_eq!(pointer.update(None, false), Gesture::None);
    }

    #[test]
    fn the_cursor_tells_the_pixel_shown_in_four_digits() {
        let b = Frame::row(vec![Vec3::new(0.25, 0.5, 1.5), Vec3::splat(0.123456)]);
        let mut ab = Ab::new(2);
        assert_eq!(
            cursor_words(&ab, &b, 0, 0).as_deref(),
            Some("(0, 0) 0.2500 0.5000 1.500")
        );
        assert_eq!(
            cursor_words(&ab, &b, 1, 0).as_deref(),
            Some("(1, 0) 0.1235")
        );
        assert_eq!(cursor_words(&ab, &b, 2, 0), None);
        assert_eq!(cursor_words(&ab, &b, 0, 1), None);
        let a = Frame::row(vec![Vec3::ZERO, Vec3::splat(12.5)]);
        ab.freeze_or_release(Some((&a, crate::window::progressive::Pass::Full)));
        assert_eq!(
            cursor_words(&ab, &b, 1, 0).as_deref(),
            Some("(1, 0) B 0.1235")
        );
        ab.flip();
        assert_eq!(
            cursor_words(&ab, &b, 1, 0).as_deref(),
            Some("(1, 0) A 12.50")
        );
        ab.toggle_heat();
        assert_eq!(
            cursor_words(&ab, &b, 1, 0).as_deref(),
            Some("(1, 0) A 12.50, B 0.1235")
        );
        // Two rows: the cursor's pixel is found in the second too.
        let mut tall = Frame::row(vec![
            Vec3::ZERO,
            Vec3::ONE,
            Vec3::splat(2.0),
            Vec3::splat(3.0),
        ]);
        tall.width = 2;
        tall.height = 2;
        let plain = Ab::new(2);
        assert_eq!(
            cursor_words(&plain, &tall, 1, 1).as_deref(),
            Some("(1, 1) 3.000")
        );
        assert_eq!(
            cursor_words(&plain, &tall, 0, 1).as_deref(),
            Some("(0, 1) 2.000")
        );
        // One number only where all three channels agree.
        assert_eq!(
            short_radiance(Vec3::new(0.5, 0.5, 0.25)),
            "0.5000 0.5000 0.2500"
        );
        assert_eq!(
            short_radiance(Vec3::new(0.25, 0.5, 0.5)),
            "0.2500 0.5000 0.5000"
        );
        // 1e-3 still reads as a decimal; below it, a power of ten.
        assert_eq!(short_radiance(Vec3::splat(1e-3)), "0.0010");
        assert_eq!(short_radiance(Vec3::splat(1234.5)), "1.234e3");
        assert_eq!(short_radiance(Vec3::splat(0.0)), "0.0000");
        assert_eq!(short_radiance(Vec3::splat(2e-5)), "2.000e-5");
        assert_eq!(short_radiance(Vec3::splat(150.25)), "150.2");
    }

    #[test]
    fn a_click_finds_its_pixel_in_every_row() {
        let mut frame = Frame::row((0..6).map(|i| Vec3::splat(i as f32)).collect());
        frame.width = 3;
        frame.height = 2;
        let ab = Ab::new(3);
        let report = pixel_report(&ab, "", &frame, "r on", 1, 1).unwrap();
        assert!(report.ends_with("linear radiance 4 4 4"), "{report}");
    }

    #[test]
    fn a_click_tells_the_pixel_of_the_frame_shown_there() {
        let mut b = Frame::row(vec![Vec3::new(0.25, 0.5, 1.5), Vec3::splat(0.1)]);
        b.acne[1] = true;
        let mut ab = Ab::new(2);
        assert_eq!(
            pixel_report(&ab, "r off", &b, "r on", 0, 0).as_deref(),
            Some("pixel (0, 0) of B [r on]: linear radiance 0.25 0.5 1.5")
        );
        assert_eq!(
            pixel_report(&ab, "r off", &b, "r on", 0, 1),
            None,
            "the strip"
        );
        assert_eq!(pixel_report(&ab, "r off", &b, "r on", 2, 0), None);
        let a = Frame::row(vec![Vec3::ZERO, Vec3::ONE]);
        ab.freeze_or_release(Some((&a, crate::window::progressive::Pass::Full)));
        ab.toggle_split();
        ab.divider = 1;
        assert_eq!(
            pixel_report(&ab, "r off", &b, "r on", 0, 0).as_deref(),
            Some("pixel (0, 0) of A [r off]: linear radiance 0 0 0")
        );
        assert_eq!(
            pixel_report(&ab, "r off", &b, "r on", 1, 0).as_deref(),
            Some("pixel (1, 0) of B [r on]: linear radiance 0.1 0.1 0.1, acne")
        );
        ab.toggle_heat();
        assert_eq!(
            pixel_report(&ab, "r off", &b, "r on", 1, 0).as_deref(),
            Some(
                "pixel (1, 0) of A [r off]: linear radiance 1 1 1; \
                 B [r on]: linear radiance 0.1 0.1 0.1, acne"
            )
        );
    }
}
